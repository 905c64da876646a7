// Numeric back-to-beauty checks and the energy report of a partition over a log.
#include "comp/checks.h"

#include "comp/layers_exr.h"
#include "lpe/parser.h"
#include "lpe/path_key.h"

#include <algorithm>
#include <cmath>

namespace lpe::comp {

SumCheck check_sum(const std::vector<const RgbImage*>& parts,
                   const RgbImage& target,
                   double floor) {
    SumCheck result;
    result.error = RgbImage(target.width, target.height);
    double mean = 0;
    for (float v : target.rgb) {
        mean += std::abs(double(v));
    }
    mean /= double(std::max<std::size_t>(1, target.rgb.size()));
    floor = std::max(floor, 1e-3 * mean);
    for (std::size_t i = 0; i < target.rgb.size(); ++i) {
        // Sum in double, in the order given: the check must not add error of its own.
        double sum = 0;
        for (const RgbImage* part : parts) {
            sum += part->rgb[i];
        }
        const double difference = sum - double(target.rgb[i]);
        result.error.rgb[i] = float(difference);
        const double absolute = std::abs(difference);
        const double relative = absolute / std::max(floor, std::abs(double(target.rgb[i])));
        result.max_absolute_error = std::max(result.max_absolute_error, absolute);
        if (relative > result.max_relative_error) {
            result.max_relative_error = relative;
            const std::size_t pixel = i / 3;
            result.worst_x = int(pixel % std::size_t(std::max(target.width, 1)));
            result.worst_y = int(pixel / std::size_t(std::max(target.width, 1)));
        }
    }
    return result;
}

EnergyReport energy_report(const PathLog& log,
                           const std::vector<CompiledExpression>& aovs,
                           const CompiledExpression& universe) {
    // Every key certified once, in parallel, for the AOVs and the universe (the last); the same
    // table gives each key's fate and the images.
    std::vector<const CompiledExpression*> expressions;
    for (const CompiledExpression& c : aovs) {
        expressions.push_back(&c);
    }
    expressions.push_back(&universe);
    const KeyVerdicts verdicts(log, expressions);
    const std::size_t n = aovs.size();
    enum class Fate { Outside, Once, Overlap, Gap, Ambiguous };
    std::vector<Fate> fate;
    fate.reserve(log.keys.size());
    for (std::size_t k = 0; k < log.keys.size(); ++k) {
        const Verdict in_universe = verdicts.verdict(k, n);
        int yes = 0;
        bool unsure = in_universe == Verdict::Ambiguous;
        for (std::size_t j = 0; j < n; ++j) {
            const Verdict v = verdicts.verdict(k, j);
            yes += v == Verdict::Yes ? 1 : 0;
            unsure = unsure || v == Verdict::Ambiguous;
        }
        fate.push_back(unsure                       ? Fate::Ambiguous
                       : in_universe == Verdict::No ? Fate::Outside
                       : yes == 0                   ? Fate::Gap
                       : yes == 1                   ? Fate::Once
                                                    : Fate::Overlap);
    }
    EnergyReport r;
    for (std::size_t e = 0; e < log.entry_keys.size(); ++e) {
        const double l = luminance(log.entry_values[e]);
        const Fate f = fate[log.entry_keys[e]];
        r.universe += f == Fate::Outside ? 0.0 : l;
        r.overlap += f == Fate::Overlap ? l : 0.0;
        r.gap += f == Fate::Gap ? l : 0.0;
        r.ambiguous += f == Fate::Ambiguous ? l : 0.0;
    }
    // Numeric back to beauty: the layers' sum against the universe's own layer, per pixel. The
    // layers and the universe in one pass over the log.
    std::vector<RgbImage> images;
    for (const LogAov& aov : evaluate_log(log, verdicts)) {
        images.push_back(log_image(log.info, aov.image));
    }
    const RgbImage universe_image = std::move(images.back());
    images.pop_back();
    std::vector<const RgbImage*> parts;
    for (const RgbImage& image : images) {
        parts.push_back(&image);
    }
    r.sum = check_sum(parts, universe_image);
    return r;
}

Expected<std::vector<std::size_t>> aovs_empty_in(const std::vector<NamedExpression>& aovs,
                                                 const VertexKindTable& kinds,
                                                 std::size_t max_states) {
    std::vector<std::size_t> empty;
    const Expression universe = parse_expression("C.*").value();
    // One AOV at a time: no pairs to compare, and each answer stands alone.
    for (std::size_t i = 0; i < aovs.size(); ++i) {
        Expected<PartitionReport> report =
            check_partition({aovs[i]}, universe, kinds, 1, max_states);
        if (!report) {
            return report.errors();
        }
        if (!report->empty_aovs.empty()) {
            empty.push_back(i);
        }
    }
    return empty;
}

}  // namespace lpe::comp
