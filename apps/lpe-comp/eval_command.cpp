// lpe-comp eval LOG --aov NAME=EXPR... -o layers.exr: AOVs from a path log, without a re-render,
// each certified exact or reported with the share of its energy that is ambiguous.
#include "commands.h"
#include "layer_flags.h"
#include "progress_line.h"
#include "report.h"

#include "comp/checks.h"
#include "comp/layers_exr.h"
#include "lpe/automaton.h"
#include "lpe/log_precision.h"
#include "lpe/path_log.h"

#include <iomanip>
#include <iostream>

namespace lpe::app {

namespace {

struct EvalArgs {
    std::string log;
    std::vector<LayerFlag> layers;  ///< --aov and --preset, in command-line order
    std::string aov_file;
    std::string output;
    bool require_exact = false;
    bool ambiguous_layers = false;
    bool half = false;
};

double total_luminance(const std::vector<LogValue>& image) {
    double sum = 0;
    for (const LogValue& v : image) {
        sum += luminance(v);
    }
    return sum;
}

int run_eval(const EvalArgs& args, const GlobalOptions& options) {
    // The AOVs, from the file, then the --aov and --preset flags in the order given.
    std::vector<NamedExpression> named;
    if (std::optional<std::vector<NamedExpression>> collected =
            collect_aovs(args.aov_file, layer_flag_values(args.layers))) {
        named = std::move(*collected);
    } else {
        return kExitUsage;
    }
    if (named.empty()) {
        std::cerr
            << "lpe-comp: error: eval needs --aov NAME=EXPR, --preset NAME or --aov-file FILE\n";
        return kExitUsage;
    }
    for (std::size_t i = 0; i < named.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) {
            if (named[i].name == named[j].name) {
                std::cerr << "lpe-comp: error: the layer name '" << named[i].name
                          << "' is used twice\n";
                return kExitUsage;
            }
        }
    }
    Expected<PathLog> log = read_path_log_shown(args.log, options.progress);
    if (!log) {
        print_diagnostics("", "", log.errors());
        return kExitUsage;
    }

    // A layer no path of this render can match is black for a reason worth saying.
    if (Expected<std::vector<std::size_t>> empty =
            comp::aovs_empty_in(named, log->info.kinds, state_limit(options.max_states))) {
        for (std::size_t i : *empty) {
            std::cerr << program_name() << ": warning: layer '" << named[i].name
                      << "' is black: no path this render holds matches "
                      << named[i].expression.source
                      << " (a label or event the scene lacks? 'lpe-comp info' lists the vertex "
                         "kinds)\n";
        }
    }
    // Compile every layer first, then evaluate them all in one pass over the log.
    std::vector<CompiledExpression> compiled;
    std::vector<std::string> sources;
    compiled.reserve(named.size());
    sources.reserve(named.size());
    for (NamedExpression& aov : named) {
        const std::string& source = sources.emplace_back(aov.expression.source);
        Expected<CompiledExpression> c =
            CompiledExpression::compile(std::move(aov.expression), state_limit(options.max_states));
        if (!c) {
            print_diagnostics("--aov " + aov.name, source, c.errors());
            return kExitUsage;
        }
        compiled.push_back(std::move(c).value());
    }
    std::vector<const CompiledExpression*> pointers;
    for (const CompiledExpression& c : compiled) {
        pointers.push_back(&c);
    }
    const std::vector<LogValue> beauty = log_beauty(*log);
    const double beauty_luminance = total_luminance(beauty);
    const std::vector<LogAov> results = evaluate_log_shown(*log, pointers, options.progress);
    std::vector<comp::ExrLayer> layers;
    for (std::size_t i = 0; i < named.size(); ++i) {
        const std::string& source = sources[i];
        layers.push_back({named[i].name, source, comp::log_image(log->info, results[i].image)});
        if (args.ambiguous_layers && !results[i].exact()) {
            layers.push_back({named[i].name + "_ambiguous", "ambiguous part of " + source,
                              comp::log_image(log->info, results[i].ambiguous)});
        }
    }

    // The report: one line per AOV.
    bool all_exact = true;
    if (options.json) {
        std::cout << "{\"log\": " << json_string(args.log) << ", \"aovs\": [";
    }
    for (std::size_t i = 0; i < named.size(); ++i) {
        const LogAov& r = results[i];
        all_exact = all_exact && r.exact();
        const double of_aov = r.luminance + r.ambiguous_luminance > 0
                                  ? r.ambiguous_luminance / (r.luminance + r.ambiguous_luminance)
                                  : 0.0;
        const double of_beauty =
            beauty_luminance > 0 ? r.ambiguous_luminance / beauty_luminance : 0.0;
        if (options.json) {
            std::cout << (i ? ", " : "") << "{\"name\": " << json_string(named[i].name)
                      << ", \"expression\": " << json_string(sources[i])
                      << ", \"exact\": " << (r.exact() ? "true" : "false")
                      << ", \"ambiguous_keys\": " << r.ambiguous_keys
                      << ", \"ambiguous_fraction_of_aov\": " << of_aov
                      << ", \"ambiguous_fraction_of_beauty\": " << of_beauty << "}";
        } else if (r.exact()) {
            std::cout << "  " << std::left << std::setw(24) << named[i].name << " exact\n";
        } else {
            std::cout << "  " << std::left << std::setw(24) << named[i].name
                      << " ambiguous: " << std::setprecision(3) << 100 * of_aov
                      << "% of the layer, " << 100 * of_beauty << "% of the beauty ("
                      << r.ambiguous_keys << " keys)\n";
        }
    }
    const int bits = log->info.mantissa_bits;
    if (options.json) {
        std::cout << "], \"mantissa_bits\": " << bits
                  << ", \"value_rounding_bound\": " << mantissa_rounding_bound(bits) << "}\n";
    } else if (bits < kFullMantissaBits) {
        // Certification is about which keys a layer takes; the values carry the log's rounding.
        std::cout << "values: " << describe_log_precision(bits)
                  << "; 'exact' is about which paths a layer takes, its pixels carry this "
                     "rounding\n";
    }
    if (args.require_exact && !all_exact) {
        std::cerr << "lpe-comp: error: --require-exact: some layers are ambiguous in this log; "
                     "render with a "
                     "larger --log-prefix, or use a render-time --aov in lpe-render\n";
        return kExitFailure;
    }
    if (!args.output.empty()) {
        comp::LayersImage image;
        image.frame = comp::log_frame(log->info);
        image.beauty = comp::log_image(log->info, beauty);
        const float n = float(std::max(log->info.samples(), 1));
        for (const float a : log->alpha) {
            image.alpha.push_back(a / n);
        }
        image.layers = std::move(layers);
        image.colour_space = "Linear Rec.709 (sRGB)";
        image.samples = log->info.samples();
        image.attributes = {"lpe:scene=" + log->info.scene};
        const std::vector<Diagnostic> errors = [&] {
            ProgressLine line("writing " + args.output, options.progress);  // ended before errors
            return comp::write_layers_exr(args.output, image, args.half, line.callback());
        }();
        if (!errors.empty()) {
            print_diagnostics("", "", errors);
            return kExitFailure;
        }
    }
    return kExitSuccess;
}

}  // namespace

void add_eval_command(CLI::App& app, const GlobalOptions& options, int& exit_code) {
    auto args = std::make_shared<EvalArgs>();
    CLI::App* sub =
        app.add_subcommand("eval", "Evaluate AOVs from a path log into a multi-layer EXR");
    sub->add_option("log", args->log, "Path log written by lpe-render --log")->required();
    add_layer_flags(*sub, args->layers, "A layer: NAME=EXPR, or a preset name (repeatable)",
                    "A layer from a preset (repeatable)");
    sub->add_option("--aov-file", args->aov_file,
                    "Layers from a file: one 'NAME = EXPR' or preset per line");
    sub->add_option("-o,--output", args->output, "The layers EXR to write");
    sub->add_flag("--require-exact", args->require_exact,
                  "Fail when a layer is not certified exact");
    sub->add_flag("--ambiguous-layers", args->ambiguous_layers,
                  "Also write NAME_ambiguous for inexact layers");
    sub->add_flag("--half", args->half, "Write half-float channels");
    sub->callback([args, &options, &exit_code] { exit_code = run_eval(*args, options); });
}

}  // namespace lpe::app
