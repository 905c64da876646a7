// Where a render's energy goes, in words: the share each overlap, each gap witness and the
// heaviest gap keys carry. `check` and `run` print the same lines, so that a gap that matters is
// told from one that holds no light.
#pragma once

#include "comp/checks.h"
#include "lpe/path_log.h"

#include <ostream>
#include <string>

namespace lpe::app {

/// A fraction as a percentage with three significant digits ("7.25%").
std::string percent(double fraction);

/// " (they share 29.1% of this render's energy)" for the overlap of AOVs i and j.
std::string overlap_energy_note(const comp::EnergyReport& energy, std::size_t i, std::size_t j);

/// " (its key holds 1.2% of this render's energy)" for a gap witness, or " (no energy in this
/// render)" when no entry of the log is that path.
std::string gap_energy_note(const comp::EnergyReport& energy,
                            const PathLog& log,
                            const Path& witness);

/// The `count` gap keys with the most energy, one per line after `indent`, heaviest first:
/// the gaps that matter, which the shortest witnesses need not show. Nothing when the gaps
/// carry no energy.
void print_heaviest_gaps(std::ostream& out,
                         const comp::EnergyReport& energy,
                         const PathLog& log,
                         std::size_t count,
                         const std::string& indent);

/// The same keys as a JSON array of {"key", "fraction"} objects.
std::string heaviest_gaps_json(const comp::EnergyReport& energy,
                               const PathLog& log,
                               std::size_t count);

}  // namespace lpe::app
