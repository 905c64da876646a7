// lpe-comp info LOG: what a path log holds and what it costs.
#include "commands.h"
#include "report.h"

#include "lpe/log_precision.h"
#include "lpe/path_log.h"
#include "lpe/path_notation.h"

#include <algorithm>
#include <filesystem>
#include <iostream>

namespace lpe::app {

namespace {

// Where Russian roulette started; a start past the deepest vertex is none at all.
std::string describe_roulette(const PathLogInfo& i) {
    if (i.roulette_start > i.max_depth) {
        return "no Russian roulette";
    }
    return "Russian roulette from vertex " + std::to_string(i.roulette_start);
}

int run_info(const std::string& path, const GlobalOptions& options) {
    Expected<PathLog> log = read_path_log_shown(path, options.progress);
    if (!log) {
        print_diagnostics("", "", log.errors());
        return kExitUsage;
    }
    const PathLogInfo& i = log->info;
    std::vector<std::uint64_t> counts;
    for (std::size_t p = 0; p < i.window_pixels(); ++p) {
        counts.push_back(log->offsets[p + 1] - log->offsets[p]);
    }
    std::sort(counts.begin(), counts.end());
    const double mean =
        double(log->entry_keys.size()) / double(std::max<std::size_t>(1, counts.size()));
    const std::uint64_t p95 =
        counts.empty() ? 0 : counts[std::min(counts.size() - 1, counts.size() * 95 / 100)];
    const std::uint64_t max = counts.empty() ? 0 : counts.back();
    const auto bytes = std::filesystem::file_size(path);
    const double per_pixel = double(bytes) / double(std::max<std::size_t>(1, i.window_pixels()));
    std::size_t exact_keys = 0;
    for (const PathKey& key : log->keys) {
        exact_keys += key.exact() ? 1 : 0;
    }
    if (options.json) {
        std::cout << "{\"resolution\": [" << i.width << ", " << i.height << "], \"window\": ["
                  << i.x0 << ", " << i.y0 << ", " << i.x1 << ", " << i.y1 << "], \"samples\": ["
                  << i.sample_begin << ", " << i.sample_end
                  << "], \"prefix_length\": " << i.prefix_length
                  << ", \"max_depth\": " << i.max_depth
                  << ", \"roulette_start\": " << i.roulette_start
                  << ", \"integrator\": " << json_string(i.integrator)
                  << ", \"sampler\": " << json_string(i.sampler)
                  << ", \"scene\": " << json_string(i.scene)
                  << ", \"mantissa_bits\": " << i.mantissa_bits
                  << ", \"value_rounding_bound\": " << mantissa_rounding_bound(i.mantissa_bits)
                  << ", \"keys\": " << log->keys.size() << ", \"exact_keys\": " << exact_keys
                  << ", \"entries\": " << log->entry_keys.size()
                  << ", \"entries_per_pixel\": {\"mean\": " << mean << ", \"p95\": " << p95
                  << ", \"max\": " << max << "}, \"bytes\": " << bytes
                  << ", \"bytes_per_pixel\": " << per_pixel << ", \"kinds\": [";
        for (std::size_t k = 0; k < i.kinds.size(); ++k) {
            std::cout << (k ? ", " : "") << json_string(format_vertex(i.kinds[KindId(k)]));
        }
        std::cout << "]}\n";
        return kExitSuccess;
    }
    std::cout << "log:          " << path << "\n"
              << "scene:        " << i.scene << "\n"
              << "resolution:   " << i.width << "x" << i.height << ", window " << i.x0 << ","
              << i.y0 << " to " << i.x1 << "," << i.y1 << "\n"
              << "samples:      " << i.sample_begin << ":" << i.sample_end << " (" << i.samples()
              << " per pixel)\n"
              << "settings:     " << i.integrator << ", " << i.sampler << " sampler, max depth "
              << i.max_depth << ", " << describe_roulette(i) << ", seed " << i.seed << "\n"
              << "key prefix:   K = " << i.prefix_length << "\n"
              << "values:       " << describe_log_precision(i.mantissa_bits) << "\n"
              << "keys:         " << log->keys.size() << " (" << exact_keys
              << " exact full signatures)\n"
              << "entries:      " << log->entry_keys.size() << "; per pixel mean " << mean
              << ", p95 " << p95 << ", max " << max << "\n"
              << "size:         " << bytes << " bytes, " << per_pixel << " bytes per pixel\n"
              << "vertex kinds: " << i.kinds.size() << "\n";
    for (std::size_t k = 0; k < i.kinds.size(); ++k) {
        std::cout << "  " << k << "  " << format_vertex(i.kinds[KindId(k)]) << "\n";
    }
    return kExitSuccess;
}

}  // namespace

void add_info_command(CLI::App& app, const GlobalOptions& options, int& exit_code) {
    auto path = std::make_shared<std::string>();
    CLI::App* sub = app.add_subcommand("info", "Print what a path log holds and its size");
    sub->add_option("log", *path, "Path log")->required();
    sub->callback([path, &options, &exit_code] { exit_code = run_info(*path, options); });
}

}  // namespace lpe::app
