// lpe-render: path-trace a glTF scene into a multi-layer EXR with render-time AOVs.
#include "layer_flags.h"
#include "progress_bar.h"
#include "render_report.h"
#include "report.h"

#include "lpe/log_precision.h"
#include "lpe/output_file.h"
#include "lpe/presets.h"
#include "render/exr_output.h"
#include "render/gltf_loader.h"
#include "render/method_limits.h"
#include "render/renderer.h"
#include "render/variance_report.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>

namespace {

using namespace lpe;
using namespace lpe::app;

constexpr int kExitSuccess = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

std::atomic<bool> g_cancel{false};

extern "C" void on_interrupt(int) {
    g_cancel = true;
}

struct Options {
    std::string scene;
    std::string output;
    int spp = 16;
    std::string resolution = "256x256";
    std::string integrator = "mis";
    std::string sampler = "sobol";
    int max_depth = 8;
    int roulette_start = render::kDefaultRouletteStart;
    bool roulette_start_given = false;  ///< on the command line, not the default
    std::vector<LayerFlag> layers;      ///< --aov and --preset, in command-line order
    std::string aov_file;
    int threads = 0;
    std::uint64_t seed = 0;
    std::string samples;
    std::string crop;
    std::string camera;
    bool half = false;
    bool variance = false;
    bool data = false;
    bool quiet = false;
    std::string log;
    int log_prefix = 6;  // docs/pathlog.md 4.4: certifies every V-Ray page expression at depth 8
    int log_mantissa_bits = kFullMantissaBits;
};

bool parse_pair(const std::string& text, char separator, int& a, int& b) {
    const std::size_t at = text.find(separator);
    if (at == std::string::npos) {
        return false;
    }
    try {
        std::size_t used_a = 0, used_b = 0;
        a = std::stoi(text.substr(0, at), &used_a);
        b = std::stoi(text.substr(at + 1), &used_b);
        return used_a == at && used_b == text.size() - at - 1;
    } catch (const std::exception&) {
        return false;
    }
}

// Flag values CLI11 cannot check alone; prints the error and returns false.
bool resolve_settings(const Options& o, render::RenderSettings& s) {
    auto fail = [](const std::string& message) {
        std::cerr << "lpe-render: error: " << message << "\n";
        return false;
    };
    if (!parse_pair(o.resolution, 'x', s.width, s.height) || s.width < 1 || s.height < 1
        || s.width > 32768 || s.height > 32768) {
        return fail("--res: expected WIDTHxHEIGHT such as 640x480, got '" + o.resolution + "'");
    }
    if (!render::parse_integrator(o.integrator, s.integrator)) {
        return fail("--integrator: expected mis, bsdf or light, got '" + o.integrator + "'");
    }
    if (!render::parse_sampler(o.sampler, s.sampler)) {
        return fail("--sampler: expected sobol or independent, got '" + o.sampler + "'");
    }
    s.sample_begin = 0;
    s.sample_end = o.spp;
    if (!o.samples.empty()) {
        if (!parse_pair(o.samples, ':', s.sample_begin, s.sample_end) || s.sample_begin < 0
            || s.sample_end <= s.sample_begin) {
            return fail("--samples: expected A:B with 0 <= A < B, got '" + o.samples + "'");
        }
    }
    if (!o.crop.empty()) {
        int v[4];
        char comma[3];
        const int read = std::sscanf(o.crop.c_str(), "%d%c%d%c%d%c%d", &v[0], &comma[0], &v[1],
                                     &comma[1], &v[2], &comma[2], &v[3]);
        if (read != 7 || comma[0] != ',' || comma[1] != ',' || comma[2] != ',' || v[0] < 0
            || v[1] < 0 || v[2] > s.width || v[3] > s.height || v[2] <= v[0] || v[3] <= v[1]) {
            return fail("--crop: expected X0,Y0,X1,Y1 inside the " + o.resolution + " frame, got '"
                        + o.crop + "'");
        }
        s.crop = {v[0], v[1], v[2], v[3]};
    }
    s.max_depth = o.max_depth;
    // The default is clamped silently (a shallow render runs no roulette); a start past the
    // deepest vertex given on purpose is more likely a mistake than a way to turn roulette off.
    if (o.roulette_start < 1) {
        return fail(
            "--roulette-start: expected the first scattering vertex at which Russian "
            "roulette may end a path, 1 or more, got "
            + std::to_string(o.roulette_start));
    }
    if (o.roulette_start_given && o.roulette_start > o.max_depth + 1) {
        return fail("--roulette-start: " + std::to_string(o.roulette_start)
                    + " is past --max-depth " + std::to_string(o.max_depth)
                    + ": no path has that many scattering vertices; expected 1 to "
                    + std::to_string(o.max_depth) + ", or " + std::to_string(o.max_depth + 1)
                    + " for no roulette");
    }
    s.roulette_start = effective_roulette_start(o.roulette_start, o.max_depth);
    s.seed = o.seed;
    if (o.log_mantissa_bits < kMinMantissaBits || o.log_mantissa_bits > kFullMantissaBits) {
        return fail("--log-mantissa-bits: expected " + std::to_string(kMinMantissaBits) + " to "
                    + std::to_string(kFullMantissaBits) + " (23 is float32's full precision), got "
                    + std::to_string(o.log_mantissa_bits));
    }
    s.log_prefix_length = o.log.empty() ? -1 : o.log_prefix;
    s.scene_name = std::filesystem::path(o.scene).filename().string();
    s.threads = o.threads;
    return true;
}

// --aov NAME=EXPR and --preset NAME, compiled; errors printed with a caret.
bool resolve_aovs(const Options& o, std::vector<render::AovRequest>& out) {
    std::vector<NamedExpression> named;
    if (!o.aov_file.empty()) {
        std::optional<std::vector<NamedExpression>> from_file = read_aov_file(o.aov_file);
        if (!from_file) {
            return false;
        }
        named = std::move(*from_file);
    }
    for (const LayerFlag& flag : o.layers) {
        if (flag.preset && find_preset(flag.value) == nullptr) {
            std::cerr << "lpe-render: error: --preset: unknown preset '" << flag.value
                      << "'\n  note: did you mean '" << closest_preset_names(flag.value).front()
                      << "'? 'lpe-comp presets' lists them all\n";
            return false;
        }
    }
    for (const std::string& argument : layer_flag_values(o.layers)) {
        std::optional<NamedExpression> aov = parse_aov_argument(argument);
        if (!aov) {
            return false;
        }
        named.push_back(std::move(*aov));
    }
    for (NamedExpression& item : named) {
        std::optional<NamedExpression> aov = std::move(item);
        for (const render::AovRequest& earlier : out) {
            if (earlier.name == aov->name) {
                std::cerr << "lpe-render: error: --aov: the name '" << aov->name
                          << "' is used twice\n";
                return false;
            }
        }
        const std::string source = aov->expression.source;
        Expected<CompiledExpression> compiled =
            CompiledExpression::compile(std::move(aov->expression));
        if (!compiled) {
            print_diagnostics("--aov " + aov->name, source, compiled.errors());
            return false;
        }
        out.push_back({aov->name, std::move(compiled).value()});
    }
    return true;
}

int run(const Options& o) {
    render::RenderSettings settings;
    std::vector<render::AovRequest> aovs;
    if (!resolve_settings(o, settings) || !resolve_aovs(o, aovs)) {
        return kExitUsage;
    }
    // An output the final rename would destroy is refused before the render, not after it.
    for (const std::string& output : {o.output, o.log}) {
        if (const std::optional<std::string> problem = output_path_problem(output);
            problem && !output.empty()) {
            std::cerr << "lpe-render: error: " << output << ": " << *problem << "\n";
            return kExitUsage;
        }
    }
    Expected<render::Scene> scene = render::load_gltf(o.scene, {o.camera});
    for (const Diagnostic& d : scene.warnings()) {
        std::cerr << "lpe-render: warning: " << d.message << "\n";
    }
    if (!scene) {
        for (const Diagnostic& d : scene.errors()) {
            std::cerr << "lpe-render: error: " << d.message << "\n";
            for (const std::string& note : d.notes) {
                std::cerr << "  note: " << note << "\n";
            }
        }
        return kExitUsage;
    }

    // Before rendering: the parts of the AOVs (and of the beauty, for the report) that this
    // integrator cannot produce in this scene. The beauty is warned about only when all of it
    // would be black (bsdf with delta lights alone, say); its partial limits go to the report.
    std::vector<render::AovRequest> layers{{"beauty", CompiledExpression::compile("C.*").value()}};
    layers.insert(layers.end(), aovs.begin(), aovs.end());
    Expected<MethodReport> checked =
        render::check_method_limits(*scene, settings.integrator, layers);
    MethodReport limits;  // empty when the check fails: it never stops a render
    if (checked) {
        limits = std::move(checked).value();
    } else {
        for (const Diagnostic& d : checked.errors()) {
            std::cerr << "lpe-render: warning: the method limits were not checked: " << d.message
                      << "\n";
        }
    }
    MethodReport warned = limits;
    const bool beauty_black = limits.entirely_black_aov(0);
    auto part_of_beauty = [&](const MethodReport::Failure& f) {
        return f.aov == 0 && !beauty_black;
    };
    warned.failures.erase(
        std::remove_if(warned.failures.begin(), warned.failures.end(), part_of_beauty),
        warned.failures.end());
    print_method_warnings(std::cerr, warned, layers, true);

    ProgressBar bar(o.quiet);
    render::Progress progress;
    progress.report = [&](std::int64_t done, std::int64_t total) { bar.update(done, total); };
    progress.cancel = &g_cancel;
    std::signal(SIGINT, on_interrupt);
    Expected<render::RenderedFrame> frame = render::render(*scene, settings, aovs, progress);
    std::signal(SIGINT, SIG_DFL);
    if (!frame) {
        print_diagnostics("", "", frame.errors());
        return kExitFailure;
    }
    const render::Crop& w = frame->window;
    bar.finish(std::int64_t(w.x1 - w.x0) * (w.y1 - w.y0) * frame->samples, frame->rays);
    for (const std::string& warning : frame->warnings) {
        std::cerr << "lpe-render: warning: " << warning << "\n";
    }
    if (frame->invalid > 0) {
        std::cerr << "lpe-render: warning: " << frame->invalid
                  << " NaN or infinite contributions were dropped\n";
    }

    render::ExrOptions exr;
    exr.half = o.half;
    exr.variance = o.variance;
    exr.data = o.data;
    exr.threads = o.threads;
    exr.attributes = {{"lpe:scene", o.scene},
                      {"lpe:integrator", render::integrator_name(settings.integrator)},
                      {"lpe:sampler", render::sampler_name(settings.sampler)},
                      {"lpe:max_depth", std::to_string(settings.max_depth)},
                      {"lpe:roulette_start", std::to_string(settings.roulette_start)},
                      {"lpe:sample_range", std::to_string(settings.sample_begin) + ":"
                                               + std::to_string(settings.sample_end)},
                      {"lpe:seed", std::to_string(settings.seed)},
                      {"Software", "lpe-render 0.1.0"}};
    const std::vector<Diagnostic> errors = render::write_exr(*frame, o.output, exr);
    if (!errors.empty()) {
        for (const Diagnostic& d : errors) {
            std::cerr << "lpe-render: error: " << d.message << "\n";
        }
        return kExitFailure;
    }
    if (frame->has_log) {
        frame.value().log.info.mantissa_bits = o.log_mantissa_bits;  // the writer rounds to it
        const std::vector<Diagnostic> log_errors = write_path_log(frame->log, o.log, o.threads);
        if (!log_errors.empty()) {
            for (const Diagnostic& d : log_errors) {
                std::cerr << "lpe-render: error: " << d.message << "\n";
            }
            return kExitFailure;
        }
    }
    if (frame->partial) {
        std::cerr << "lpe-render: interrupted: wrote the finished tiles to " << o.output
                  << " (marked partial)\n";
        return kExitFailure;
    }
    if (!o.quiet) {
        std::vector<std::string> names;
        for (const render::AovRequest& layer : layers) {
            names.push_back(layer.name);
        }
        print_render_report(std::cerr, *frame, limits, names, render::variance_report(*frame));
        std::cerr << "lpe-render: wrote " << o.output << "\n";
    }
    return kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
    set_program_name("lpe-render");
    CLI::App app{"lpe-render: path-trace a glTF scene into a multi-layer EXR with light path AOVs"};
    app.set_version_flag("--version", "lpe-render 0.1.0");
    Options o;
    app.add_option("scene", o.scene, "glTF 2.0 scene (.gltf or .glb)")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option("-o,--output", o.output, "Output EXR")->required();
    app.add_option("--spp", o.spp, "Samples per pixel")
        ->check(CLI::Range(1, 1 << 20))
        ->capture_default_str();
    app.add_option("--res", o.resolution, "Resolution WIDTHxHEIGHT")->capture_default_str();
    app.add_option("--integrator", o.integrator, "mis, bsdf or light")->capture_default_str();
    app.add_option("--sampler", o.sampler,
                   "sobol (scrambled low-discrepancy points) or independent (uniform random)")
        ->capture_default_str();
    app.add_option("--max-depth", o.max_depth, "Most scattering vertices on a path")
        ->check(CLI::Range(0, 256))
        ->capture_default_str();
    CLI::Option* roulette_option =
        app.add_option("--roulette-start", o.roulette_start,
                       "First scattering vertex at which Russian roulette may end a path (1 to "
                       "the max depth; max depth + 1: none). Lower: a smaller path log, more "
                       "noise; the same expected image")
            ->capture_default_str();
    add_layer_flags(app, o.layers, "Render-time AOV NAME=EXPR (repeatable)",
                    "Render-time AOV from a preset name (repeatable)");
    app.add_option("--aov-file", o.aov_file,
                   "Render-time AOVs from a file: one 'NAME = EXPR' or preset per line");
    app.add_option("--threads", o.threads, "Threads (0 = all cores)")->check(CLI::Range(0, 4096));
    app.add_option("--seed", o.seed, "Random seed")->capture_default_str();
    app.add_option("--samples", o.samples, "Render only sample indices A to B-1 (A:B)");
    app.add_option("--crop", o.crop, "Render only the window X0,Y0,X1,Y1");
    app.add_option("--camera", o.camera, "Camera node or camera name (default: the first)");
    app.add_flag("--half", o.half, "Write half-float channels (values past 65504 clamp to it)");
    app.add_flag("--variance", o.variance, "Add variance.R/G/B: the variance of each pixel's mean");
    app.add_flag("--data", o.data, "Add the data layers depth.Z, N.X/Y/Z and albedo.R/G/B");
    app.add_flag("-q,--quiet", o.quiet, "No progress output");
    CLI::Option* log_option = app.add_option(
        "--log", o.log, "Also write the path log (.lpl) that lpe-comp evaluates AOVs from");
    app.add_option("--log-prefix", o.log_prefix,
                   "K: scattering vertices each log key keeps exactly")
        ->check(CLI::Range(0, 64))
        ->capture_default_str();
    app.add_option("--log-mantissa-bits", o.log_mantissa_bits,
                   "Round the log's R, G, B sums to this many mantissa bits (1 to 23; 23 keeps "
                   "float32's): each within 2^-(BITS+1) relative, a smaller file (12: 1.2e-4)")
        ->needs(log_option)
        ->capture_default_str();
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "lpe-render: error: " << e.what()
                  << "\n  command: " << command_line(argc, argv)
                  << "\n  note: run 'lpe-render --help' for usage\n";
        return kExitUsage;
    }
    o.roulette_start_given = roulette_option->count() > 0;
    try {
        return run(o);
    } catch (const std::bad_alloc&) {
        std::cerr << "lpe-render: error: out of memory\n";
        return kExitFailure;
    }
}
