// What a reduced-precision log (lpe-render --log-mantissa-bits) costs in accuracy and saves in
// bytes: for logs of one render written at several precisions, the file size, the largest
// relative error of an entry's sums against the full-precision log's, and for each layer of a
// comp file (and the beauty) the largest error of a pixel, relative to that pixel's value and
// to the beauty's. docs/pathlog.md 6.
//
//   precision_study COMP.toml FULL.lpl REDUCED.lpl...     (one CSV row per log)
#include "comp/comp_file.h"
#include "lpe/log_precision.h"
#include "lpe/path_log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

struct LayerError {
    double relative = 0;   ///< max over pixels and channels of |reduced - full| / |full|
    double of_beauty = 0;  ///< max of |reduced - full| / the beauty pixel's largest channel
};

LayerError compare(const std::vector<lpe::LogValue>& full,
                   const std::vector<lpe::LogValue>& reduced,
                   const std::vector<lpe::LogValue>& beauty) {
    LayerError e;
    for (std::size_t p = 0; p < full.size(); ++p) {
        const double scale =
            std::max({double(beauty[p].r), double(beauty[p].g), double(beauty[p].b)});
        const double a[3] = {full[p].r, full[p].g, full[p].b};
        const double b[3] = {reduced[p].r, reduced[p].g, reduced[p].b};
        for (int c = 0; c < 3; ++c) {
            const double d = std::abs(b[c] - a[c]);
            if (a[c] != 0) {
                e.relative = std::max(e.relative, d / std::abs(a[c]));
            }
            if (scale > 0) {
                e.of_beauty = std::max(e.of_beauty, d / scale);
            }
        }
    }
    return e;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: precision_study COMP.toml FULL.lpl REDUCED.lpl...\n");
        return 2;
    }
    const lpe::comp::CompFileRead comp = lpe::comp::read_comp_file(argv[1]);
    if (!comp.spec) {
        std::fprintf(stderr, "precision_study: %s: %s\n", argv[1],
                     comp.spec.errors().front().message.c_str());
        return 2;
    }
    std::vector<std::string> names = {"beauty"};
    std::vector<lpe::CompiledExpression> compiled;
    compiled.push_back(lpe::CompiledExpression::compile("C.*").value());
    for (const lpe::comp::CompLayer& layer : comp.spec->layers) {
        if (layer.expression) {
            names.push_back(layer.name);
            compiled.push_back(lpe::CompiledExpression::compile(*layer.expression).value());
        }
    }
    std::vector<const lpe::CompiledExpression*> expressions;
    for (const lpe::CompiledExpression& c : compiled) {
        expressions.push_back(&c);
    }
    std::vector<lpe::LogAov> full_aovs;
    lpe::PathLog full;
    std::printf("log,mantissa_bits,bytes,bytes_per_pixel,entries,max_entry_relative_error,bound");
    for (const std::string& name : names) {
        std::printf(",%s_relative,%s_of_beauty", name.c_str(), name.c_str());
    }
    std::printf("\n");
    for (int i = 2; i < argc; ++i) {
        lpe::Expected<lpe::PathLog> log = lpe::read_path_log(argv[i]);
        if (!log) {
            std::fprintf(stderr, "precision_study: %s\n", log.errors().front().message.c_str());
            return 2;
        }
        std::vector<lpe::LogAov> aovs = lpe::evaluate_log(*log, expressions);
        if (i == 2) {
            full = *log;
            full_aovs = aovs;
        }
        if (log->entry_keys != full.entry_keys || log->offsets != full.offsets
            || !(log->keys == full.keys)) {
            std::fprintf(stderr, "precision_study: %s is not the same render as %s\n", argv[i],
                         argv[2]);
            return 2;
        }
        double worst_entry = 0;
        for (std::size_t e = 0; e < full.entry_values.size(); ++e) {
            const lpe::LogValue &a = full.entry_values[e], &b = log->entry_values[e];
            const std::pair<float, float> channels[3] = {{a.r, b.r}, {a.g, b.g}, {a.b, b.b}};
            for (const auto& [x, y] : channels) {
                if (x != 0) {
                    worst_entry = std::max(worst_entry, std::abs(double(y) - x) / std::abs(x));
                }
            }
        }
        const auto bytes = std::filesystem::file_size(argv[i]);
        std::printf("%s,%d,%llu,%.1f,%zu,%.3e,%.3e", argv[i], log->info.mantissa_bits,
                    static_cast<unsigned long long>(bytes),
                    double(bytes) / double(log->info.window_pixels()), log->entry_keys.size(),
                    worst_entry, lpe::mantissa_rounding_bound(log->info.mantissa_bits));
        for (std::size_t a = 0; a < aovs.size(); ++a) {
            const LayerError e = compare(full_aovs[a].image, aovs[a].image, full_aovs[0].image);
            std::printf(",%.3e,%.3e", e.relative, e.of_beauty);
        }
        std::printf("\n");
    }
    return 0;
}
