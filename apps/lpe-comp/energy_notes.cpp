// Where a render's energy goes, in words (see energy_notes.h).
#include "energy_notes.h"

#include "report.h"

#include "lpe/path_notation.h"

#include <iomanip>
#include <sstream>

namespace lpe::app {

std::string percent(double fraction) {
    std::ostringstream out;
    out << std::setprecision(3) << 100 * fraction << "%";
    return out.str();
}

std::string overlap_energy_note(const comp::EnergyReport& energy, std::size_t i, std::size_t j) {
    return " (they share " + percent(energy.fraction(energy.overlap_between(i, j)))
           + " of this render's energy)";
}

std::string gap_energy_note(const comp::EnergyReport& energy,
                            const PathLog& log,
                            const Path& witness) {
    const double e = energy.witness_energy(log, witness, comp::KeyFate::Gap);
    return e > 0 ? " (its key holds " + percent(energy.fraction(e)) + " of this render's energy)"
                 : " (no energy in this render)";
}

void print_heaviest_gaps(std::ostream& out,
                         const comp::EnergyReport& energy,
                         const PathLog& log,
                         std::size_t count,
                         const std::string& indent) {
    const std::vector<std::size_t> keys = energy.heaviest(comp::KeyFate::Gap, count);
    if (keys.empty()) {
        return;
    }
    out << indent << "heaviest gaps in this render:\n";
    for (std::size_t k : keys) {
        const std::string share = percent(energy.fraction(energy.key_energy[k]));
        out << indent << "  " << share << std::string(share.size() < 8 ? 8 - share.size() : 1, ' ')
            << "`" << format_key(log.keys[k], log.info.kinds) << "`\n";
    }
}

std::string heaviest_gaps_json(const comp::EnergyReport& energy,
                               const PathLog& log,
                               std::size_t count) {
    std::string out = "[";
    bool first = true;
    for (std::size_t k : energy.heaviest(comp::KeyFate::Gap, count)) {
        std::ostringstream fraction;
        fraction << std::setprecision(9) << energy.fraction(energy.key_energy[k]);
        out += std::string(first ? "" : ", ")
               + "{\"key\": " + json_string(format_key(log.keys[k], log.info.kinds))
               + ", \"fraction\": " + fraction.str() + "}";
        first = false;
    }
    return out + "]";
}

}  // namespace lpe::app
