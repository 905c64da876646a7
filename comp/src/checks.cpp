// Numeric back-to-beauty checks and the energy report of a partition over a log.
#include "comp/checks.h"

#include "comp/layers_exr.h"
#include "lpe/parser.h"
#include "lpe/path_key.h"
#include "lpe/path_notation.h"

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
    EnergyReport r;
    r.aov_count = n;
    r.fates.reserve(log.keys.size());
    for (std::size_t k = 0; k < log.keys.size(); ++k) {
        const Verdict in_universe = verdicts.verdict(k, n);
        int yes = 0;
        bool unsure = in_universe == Verdict::Ambiguous;
        for (std::size_t j = 0; j < n; ++j) {
            const Verdict v = verdicts.verdict(k, j);
            yes += v == Verdict::Yes ? 1 : 0;
            unsure = unsure || v == Verdict::Ambiguous;
        }
        r.fates.push_back(unsure                       ? KeyFate::Ambiguous
                          : in_universe == Verdict::No ? KeyFate::Outside
                          : yes == 0                   ? KeyFate::Gap
                          : yes == 1                   ? KeyFate::Once
                                                       : KeyFate::Overlap);
    }
    r.key_energy.assign(log.keys.size(), 0.0);
    for (std::size_t e = 0; e < log.entry_keys.size(); ++e) {
        const double l = luminance(log.entry_values[e]);
        r.key_energy[log.entry_keys[e]] += l;
        const KeyFate f = r.fates[log.entry_keys[e]];
        r.universe += f == KeyFate::Outside ? 0.0 : l;
        r.overlap += f == KeyFate::Overlap ? l : 0.0;
        r.gap += f == KeyFate::Gap ? l : 0.0;
        r.ambiguous += f == KeyFate::Ambiguous ? l : 0.0;
    }
    // Which pairs of AOVs share each overlapping key's energy.
    r.pair_energy.assign(n * n, 0.0);
    std::vector<std::size_t> takers;
    for (std::size_t k = 0; k < log.keys.size(); ++k) {
        if (r.fates[k] != KeyFate::Overlap) {
            continue;
        }
        takers.clear();
        for (std::size_t j = 0; j < n; ++j) {
            if (verdicts.verdict(k, j) == Verdict::Yes) {
                takers.push_back(j);
            }
        }
        for (std::size_t i : takers) {
            for (std::size_t j : takers) {
                r.pair_energy[i * n + j] += i != j ? r.key_energy[k] : 0.0;
            }
        }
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

std::vector<std::size_t> EnergyReport::heaviest(KeyFate fate, std::size_t count) const {
    std::vector<std::size_t> keys;
    for (std::size_t k = 0; k < fates.size(); ++k) {
        if (fates[k] == fate && key_energy[k] > 0) {
            keys.push_back(k);
        }
    }
    const auto heavier = [&](std::size_t a, std::size_t b) {
        return key_energy[a] != key_energy[b] ? key_energy[a] > key_energy[b] : a < b;
    };
    const std::size_t kept = std::min(count, keys.size());
    std::partial_sort(keys.begin(), keys.begin() + std::ptrdiff_t(kept), keys.end(), heavier);
    keys.resize(kept);
    return keys;
}

double EnergyReport::witness_energy(const PathLog& log, const Path& witness, KeyFate fate) const {
    const std::optional<PathKey> key = key_of_path(witness, log.info.kinds, log.info.prefix_length);
    if (!key) {
        return 0;
    }
    for (std::size_t k = 0; k < log.keys.size(); ++k) {
        if (log.keys[k] == *key) {
            return fates[k] == fate ? key_energy[k] : 0.0;
        }
    }
    return 0;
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
