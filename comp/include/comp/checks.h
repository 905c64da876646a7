// Back-to-beauty checks. Numeric: do these images sum to that one? Over a log, also where the
// energy goes: into two layers at once (overlaps), into none (gaps), or into keys the log cannot
// decide — the symbolic partition check says which paths, this says how much light they carry.
#pragma once

#include "comp/image.h"
#include "lpe/analysis.h"
#include "lpe/automaton.h"
#include "lpe/path_log.h"

#include <cstdint>
#include <vector>

namespace lpe::comp {

/// How far a sum of layers is from its target, per channel of every pixel.
struct SumCheck {
    double max_absolute_error = 0;
    double max_relative_error = 0;  ///< |sum − target| / max(|target|, floor)
    int worst_x = 0, worst_y = 0;   ///< the pixel of the largest relative error
    RgbImage error;                 ///< sum − target, per pixel (the picture of what is wrong)
    bool within(double tolerance) const { return max_relative_error <= tolerance; }
};

/// Compares the sum of `parts` with `target`. Relative errors are taken against at least `floor`
/// and against a thousandth of the target's mean absolute value, so that near-black channels
/// (which a colour conversion can leave at 1e-7 beside values near 1) do not dominate the
/// verdict with float noise. All images must have the target's size.
SumCheck check_sum(const std::vector<const RgbImage*>& parts,
                   const RgbImage& target,
                   double floor = 1e-6);

/// What a set of AOVs does with one key of the log.
enum class KeyFate : std::uint8_t { Outside, Once, Overlap, Gap, Ambiguous };

/// What a set of AOVs does with the energy of one render (luminance sums over the log).
struct EnergyReport {
    double overlap = 0;    ///< in two or more AOVs
    double gap = 0;        ///< in the universe but in no AOV
    double ambiguous = 0;  ///< in keys some AOV or the universe cannot decide
    double universe = 0;   ///< all of the universe's energy
    SumCheck sum;          ///< the AOVs' images summed against the universe's, means per pixel

    std::vector<KeyFate> fates;       ///< per key of the log
    std::vector<double> key_energy;   ///< per key: the luminance of its entries
    std::size_t aov_count = 0;        ///< n, the AOVs the report is about
    std::vector<double> pair_energy;  ///< n x n: [i * n + j] the energy both i and j take

    double fraction(double part) const { return universe > 0 ? part / universe : 0.0; }
    /// The energy AOVs i and j both take (certain keys only).
    double overlap_between(std::size_t i, std::size_t j) const {
        return pair_energy[i * aov_count + j];
    }
    /// The `count` keys of that fate with the most energy, heaviest first (ties: lower key id
    /// first); keys that carry none are left out.
    std::vector<std::size_t> heaviest(KeyFate fate, std::size_t count) const;
    /// The energy of the key a witness path is logged under, when that key has `fate` in this
    /// report (a witness of a gap, say, whose key is a gap); 0 otherwise.
    double witness_energy(const PathLog& log, const Path& witness, KeyFate fate) const;
};

/// Evaluates the AOVs and the universe over `log` and sorts its energy by fate.
EnergyReport energy_report(const PathLog& log,
                           const std::vector<CompiledExpression>& aovs,
                           const CompiledExpression& universe);

/// The AOVs (indices) that can match no path made of `kinds`: a label or an event the scene does
/// not have. Their layers are black for a reason the user should hear about.
Expected<std::vector<std::size_t>> aovs_empty_in(const std::vector<NamedExpression>& aovs,
                                                 const VertexKindTable& kinds,
                                                 std::size_t max_states);

}  // namespace lpe::comp
