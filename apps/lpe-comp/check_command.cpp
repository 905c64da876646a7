// lpe-comp check --aov NAME=EXPR...: whether the AOVs partition a universe (default the
// beauty, C.*), with the shortest path behind every overlap and gap.
#include "commands.h"
#include "energy_notes.h"
#include "report.h"

#include "comp/checks.h"
#include "comp/layers_exr.h"
#include "lpe/analysis.h"
#include "lpe/log_precision.h"
#include "lpe/method_limits.h"
#include "lpe/parser.h"
#include "lpe/path_log.h"
#include "lpe/path_notation.h"

#include <fstream>
#include <iostream>

namespace lpe::app {

namespace {

struct CheckArgs {
    std::vector<std::string> aovs;
    std::string aov_file;
    std::string universe = "C.*";
    std::size_t gaps = 3;
    std::string log;
    std::string input;                ///< a log or a layers EXR, told apart by their bytes
    std::vector<std::string> layers;  ///< for an EXR: which of its layers (default all)
    double tolerance = 1e-4;
    std::string error_image;
};

// Compiles the AOVs and the universe for the energy report; errors are printed.
std::optional<comp::EnergyReport> energy_report(const PathLog& log,
                                                const std::vector<NamedExpression>& aovs,
                                                const Expression& universe,
                                                std::size_t max_states) {
    std::vector<CompiledExpression> compiled;
    for (const NamedExpression& aov : aovs) {
        Expected<CompiledExpression> c = CompiledExpression::compile(aov.expression, max_states);
        if (!c) {
            print_diagnostics("--aov " + aov.name, aov.expression.source, c.errors());
            return std::nullopt;
        }
        compiled.push_back(std::move(c).value());
    }
    Expected<CompiledExpression> u = CompiledExpression::compile(universe, max_states);
    if (!u) {
        print_diagnostics("--universe", universe.source, u.errors());
        return std::nullopt;
    }
    return comp::energy_report(log, compiled, *u);
}

// With a log (log and energy both set), each overlap and gap carries its share of the energy.
void print_json(const std::vector<NamedExpression>& aovs,
                const CheckArgs& args,
                const PartitionReport& report,
                const PathLog* log,
                const comp::EnergyReport* energy) {
    std::cout << "{\"universe\": " << json_string(args.universe) << ", \"aovs\": [";
    for (std::size_t i = 0; i < aovs.size(); ++i) {
        std::cout << (i ? ", " : "") << "{\"name\": " << json_string(aovs[i].name)
                  << ", \"expression\": " << json_string(aovs[i].expression.source) << "}";
    }
    std::cout << "], \"disjoint\": " << (report.disjoint() ? "true" : "false")
              << ", \"covers\": " << (report.covers() ? "true" : "false")
              << ", \"partitions\": " << (report.partitions() ? "true" : "false")
              << ", \"overlaps\": [";
    for (std::size_t i = 0; i < report.overlaps.size(); ++i) {
        const auto& o = report.overlaps[i];
        std::cout << (i ? ", " : "") << "{\"first\": " << json_string(aovs[o.first].name)
                  << ", \"second\": " << json_string(aovs[o.second].name)
                  << ", \"witness\": " << json_string(format_path(o.witness));
        if (energy != nullptr) {
            std::cout << ", \"energy_fraction\": "
                      << energy->fraction(energy->overlap_between(o.first, o.second));
        }
        std::cout << "}";
    }
    std::cout << "], \"gaps\": [";
    for (std::size_t i = 0; i < report.gaps.size(); ++i) {
        std::cout << (i ? ", " : "") << json_string(format_path(report.gaps[i]));
    }
    std::cout << "], \"outside\": [";
    for (std::size_t i = 0; i < report.outside.size(); ++i) {
        const auto& o = report.outside[i];
        std::cout << (i ? ", " : "") << "{\"aov\": " << json_string(aovs[o.aov].name)
                  << ", \"witness\": " << json_string(format_path(o.witness)) << "}";
    }
    std::cout << "], \"empty\": [";
    for (std::size_t i = 0; i < report.empty_aovs.size(); ++i) {
        std::cout << (i ? ", " : "") << json_string(aovs[report.empty_aovs[i]].name);
    }
    std::cout << "]";
    if (energy != nullptr) {
        std::cout << ", \"energy\": {\"overlap_fraction\": " << energy->fraction(energy->overlap)
                  << ", \"gap_fraction\": " << energy->fraction(energy->gap)
                  << ", \"undecided_fraction\": " << energy->fraction(energy->ambiguous)
                  << ", \"gap_witnesses\": [";
        for (std::size_t i = 0; i < report.gaps.size(); ++i) {
            std::cout << (i ? ", " : "")
                      << "{\"witness\": " << json_string(format_path(report.gaps[i]))
                      << ", \"fraction\": "
                      << energy->fraction(
                             energy->witness_energy(*log, report.gaps[i], comp::KeyFate::Gap))
                      << "}";
        }
        std::cout << "], \"heaviest_gaps\": " << heaviest_gaps_json(*energy, *log, args.gaps)
                  << "}";
    }
    std::cout << "}\n";
}

void print_text(const std::vector<NamedExpression>& aovs,
                const CheckArgs& args,
                const PartitionReport& report,
                const PathLog* log,
                const comp::EnergyReport* energy) {
    std::size_t width = 0;
    for (const NamedExpression& aov : aovs) {
        width = std::max(width, aov.name.size());
    }
    std::cout << "universe: " << args.universe << "\n";
    for (const NamedExpression& aov : aovs) {
        std::cout << "  " << aov.name << std::string(width - aov.name.size(), ' ') << " = "
                  << aov.expression.source << "\n";
    }
    for (std::size_t i : report.empty_aovs) {
        std::cout << "empty:    " << aovs[i].name << " matches no well-formed path\n";
    }
    if (report.overlaps.empty()) {
        std::cout << "disjoint: yes\n";
    }
    for (const auto& o : report.overlaps) {
        std::cout << "overlap:  `" << format_path(o.witness) << "` is in both "
                  << aovs[o.first].name << " and " << aovs[o.second].name
                  << (energy != nullptr ? overlap_energy_note(*energy, o.first, o.second) : "")
                  << "\n";
    }
    if (report.gaps.empty()) {
        std::cout << "covers:   yes\n";
    }
    for (const Path& gap : report.gaps) {
        std::cout << "gap:      `" << format_path(gap) << "` is in no AOV"
                  << (energy != nullptr ? gap_energy_note(*energy, *log, gap) : "") << "\n";
    }
    for (const auto& o : report.outside) {
        std::cout << "outside:  `" << format_path(o.witness) << "` is in " << aovs[o.aov].name
                  << " but not in the universe\n";
    }
    std::cout << (report.partitions() ? "result:   the AOVs partition the universe\n"
                                      : "result:   the AOVs do not partition the universe\n");
}

// The parts of the AOVs the log's integrator cannot produce, over the log's vertex kinds: they
// are black in this render, and in the layers evaluated from it, whatever the sample count.
void print_method_limits(std::ostream& out,
                         const PathLog& log,
                         const std::vector<NamedExpression>& aovs,
                         std::size_t max_states) {
    const std::optional<Estimator> estimator = estimator_from_name(log.info.integrator);
    if (!estimator) {
        return;  // a log from another renderer: its integrator's limits are unknown
    }
    std::vector<CompiledExpression> compiled;
    for (const NamedExpression& aov : aovs) {
        Expected<CompiledExpression> c = CompiledExpression::compile(aov.expression, max_states);
        if (!c) {
            return;  // energy_report() has printed why
        }
        compiled.push_back(std::move(c).value());
    }
    std::vector<const CompiledExpression*> pointers;
    for (const CompiledExpression& c : compiled) {
        pointers.push_back(&c);
    }
    Expected<MethodReport> report =
        check_method_limits(pointers, *estimator, log.info.kinds, max_states);
    if (!report) {
        return;
    }
    for (const MethodReport::Failure& f : report->failures) {
        const MethodLimitText& text = method_limit_text(f.limit);
        out << "black:    " << aovs[f.aov].name
            << (report->entirely_black_aov(f.aov) ? " (all of it)" : "") << ": `"
            << format_path(f.witness) << "` is " << text.name << ", which --integrator "
            << log.info.integrator << " (this render's) cannot produce\n"
            << "  note: " << text.why << "; " << text.remedy << "\n";
    }
}

// A layers EXR from anywhere: do the named layers sum to its beauty? When lpe wrote it, the
// layers' expressions are in the header, and the symbolic check runs on them too.
int run_exr_check(const CheckArgs& args, const GlobalOptions& options) {
    Expected<comp::LayersImage> image = comp::read_layers_exr(args.input);
    if (!image) {
        print_diagnostics("", "", image.errors());
        return kExitUsage;
    }
    std::vector<const comp::ExrLayer*> chosen;
    if (args.layers.empty()) {
        for (const comp::ExrLayer& layer : image->layers) {
            // lpe-comp run's own error picture is not a layer of the beauty.
            if (layer.name != "check_error") {
                chosen.push_back(&layer);
            }
        }
    }
    for (const std::string& name : args.layers) {
        const comp::ExrLayer* layer = image->find(name);
        if (!layer) {
            std::string names;
            for (const comp::ExrLayer& l : image->layers) {
                names += (names.empty() ? "" : ", ") + l.name;
            }
            std::cerr << program_name() << ": error: " << args.input << ": has no layer '" << name
                      << "'; its layers are: " << (names.empty() ? "(none)" : names) << "\n";
            return kExitUsage;
        }
        chosen.push_back(layer);
    }
    if (chosen.empty()) {
        std::cerr << program_name() << ": error: " << args.input << ": has no layers to check\n";
        return kExitUsage;
    }
    std::vector<const comp::RgbImage*> parts;
    std::vector<NamedExpression> named;
    for (const comp::ExrLayer* layer : chosen) {
        parts.push_back(&layer->image);
        if (!layer->expression.empty()) {
            if (Expected<Expression> e = parse_expression(layer->expression)) {
                named.push_back({layer->name, std::move(e).value()});
            }
        }
    }
    comp::SumCheck sum = comp::check_sum(parts, image->beauty);
    // The pixel in the file's own coordinates (EXR's, y down), not the data window's.
    sum.worst_x += image->frame.x0, sum.worst_y += image->frame.y0;
    bool ok = sum.within(args.tolerance);
    std::ostream& out = options.json ? std::cerr : std::cout;
    out << args.input << ": " << image->beauty.width << "x" << image->beauty.height << ", "
        << chosen.size() << " layers\n";
    for (const comp::ExrLayer* layer : chosen) {
        out << "  " << layer->name << (layer->expression.empty() ? "" : " = " + layer->expression)
            << "\n";
    }
    for (const std::string& skipped : image->skipped) {
        out << "  (not a colour layer: " << skipped << ")\n";
    }
    // The expressions, when every chosen layer has one. Without the log's vertex kinds this
    // covers every path any scene could hold, so it explains a failed sum but does not decide:
    // the pixels do.
    if (named.size() == chosen.size()) {
        out << "symbolic check of the layers' expressions (informative: without the log it "
               "covers paths this render may not hold):\n";
        std::optional<Expression> universe = parse_argument("--universe", args.universe);
        if (!universe) {
            return kExitUsage;
        }
        Expected<PartitionReport> report =
            check_partition(named, *universe, args.gaps, state_limit(options.max_states));
        if (report) {
            if (options.json) {
                print_json(named, args, *report, nullptr, nullptr);
            } else {
                print_text(named, args, *report, nullptr, nullptr);
            }
        }
    }
    out << "back to beauty: the layers' sum against R G B: max absolute error "
        << sum.max_absolute_error << ", max relative error " << sum.max_relative_error
        << " at pixel (" << sum.worst_x << ", " << sum.worst_y << ")"
        << (sum.within(args.tolerance) ? " (within " : " (FAILED, tolerance ") << args.tolerance
        << ")\n";
    if (!args.error_image.empty()) {
        comp::LayersImage error;
        error.frame = image->frame;
        error.beauty = sum.error;
        error.colour_space = image->colour_space;
        const std::vector<Diagnostic> errors =
            comp::write_layers_exr(args.error_image, error, false);
        if (!errors.empty()) {
            print_diagnostics("", "", errors);
            return kExitFailure;
        }
    }
    return ok ? kExitSuccess : kExitFailure;
}

int run_check(CheckArgs args, const GlobalOptions& options) {
    if (!args.input.empty()) {
        if (!is_path_log_file(args.input)) {
            return run_exr_check(args, options);
        }
        if (!args.log.empty()) {
            std::cerr << program_name() << ": error: check takes one log: " << args.input
                      << " or --log " << args.log << "\n";
            return kExitUsage;
        }
        args.log = args.input;
    }
    if (!args.layers.empty()) {
        std::cerr << program_name()
                  << ": error: --layer names layers of an EXR; for a log, "
                     "use --aov NAME=EXPR\n";
        return kExitUsage;
    }
    if (args.aovs.empty() && args.aov_file.empty()) {
        std::cerr << "lpe-comp: error: check needs --aov NAME=EXPR or --aov-file FILE\n";
        return kExitUsage;
    }
    std::vector<NamedExpression> aovs;
    if (!args.aov_file.empty()) {
        std::optional<std::vector<NamedExpression>> from_file = read_aov_file(args.aov_file);
        if (!from_file) {
            return kExitUsage;
        }
        aovs = std::move(*from_file);
    }
    for (const std::string& argument : args.aovs) {
        std::optional<NamedExpression> aov = parse_aov_argument(argument);
        if (!aov) {
            return kExitUsage;
        }
        for (const NamedExpression& earlier : aovs) {
            if (earlier.name == aov->name) {
                std::cerr << "lpe-comp: error: --aov: the name '" << aov->name
                          << "' is used twice\n";
                return kExitUsage;
            }
        }
        aovs.push_back(std::move(*aov));
    }
    std::optional<Expression> universe = parse_argument("--universe", args.universe);
    if (!universe) {
        return kExitUsage;
    }
    std::optional<PathLog> log;
    if (!args.log.empty()) {
        Expected<PathLog> read = read_path_log_shown(args.log, options.progress);
        if (!read) {
            print_diagnostics("", "", read.errors());
            return kExitUsage;
        }
        log = std::move(read).value();
    }
    // With a log, the symbolic check is over the kinds this render holds.
    Expected<PartitionReport> report =
        log ? check_partition(aovs, *universe, log->info.kinds, args.gaps,
                              state_limit(options.max_states))
            : check_partition(aovs, *universe, args.gaps, state_limit(options.max_states));
    if (!report) {
        print_diagnostics("check", "", report.errors());
        return kExitUsage;
    }
    std::optional<comp::EnergyReport> energy;
    if (log) {
        energy = energy_report(*log, aovs, *universe, state_limit(options.max_states));
        if (!energy) {
            return kExitUsage;
        }
    }
    const bool numeric_ok =
        !energy || (energy->sum.within(args.tolerance) && energy->ambiguous == 0);
    const PathLog* log_read = log ? &*log : nullptr;
    const comp::EnergyReport* energy_read = energy ? &*energy : nullptr;
    if (options.json) {
        print_json(aovs, args, *report, log_read, energy_read);
    } else {
        print_text(aovs, args, *report, log_read, energy_read);
    }
    if (energy) {
        std::ostream& out = options.json ? std::cerr : std::cout;
        out << "in this render (" << args.log << "): overlaps carry "
            << 100 * energy->fraction(energy->overlap) << "% of the universe's energy, gaps "
            << 100 * energy->fraction(energy->gap) << "%, undecided keys "
            << 100 * energy->fraction(energy->ambiguous) << "%\n";
        print_heaviest_gaps(out, *energy, *log, args.gaps, "");
        out << "back to beauty: max absolute error " << energy->sum.max_absolute_error
            << ", max relative error " << energy->sum.max_relative_error
            << (numeric_ok ? " (within float summation)\n" : " (FAILED)\n");
        if (const int bits = log->info.mantissa_bits; bits < kFullMantissaBits) {
            // The layers and the universe sum the same rounded entries: the check above does not
            // see the rounding, a comparison with the renderer's own beauty would.
            out << "values: " << describe_log_precision(bits)
                << "; the layers and the beauty are sums of the same rounded entries, so a pixel "
                   "is within "
                << mantissa_rounding_bound(bits)
                << " of the renderer's own (relative, plus float summation)\n";
        }
        print_method_limits(out, *log, aovs, state_limit(options.max_states));
    }
    return report->partitions() && numeric_ok ? kExitSuccess : kExitFailure;
}

}  // namespace

void add_check_command(CLI::App& app, const GlobalOptions& options, int& exit_code) {
    auto args = std::make_shared<CheckArgs>();
    CLI::App* sub = app.add_subcommand(
        "check", "Check that AOVs are disjoint and cover a universe, with witness paths");
    sub->add_option("input", args->input,
                    "A path log (as --log), or a layers EXR from lpe or any renderer: do its "
                    "layers sum to its beauty?");
    sub->add_option("--aov", args->aovs, "An AOV: NAME=EXPR, or a preset name (repeatable)");
    sub->add_option("--layer", args->layers,
                    "For an EXR: a layer to sum (repeatable; default all)");
    sub->add_option("--tolerance", args->tolerance,
                    "Largest relative error of the sum (float sums: 1e-6; half-float files need "
                    "about 2e-3)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1.0));
    sub->add_option("--error-image", args->error_image,
                    "For an EXR: write the layers' sum minus the beauty here");
    sub->add_option("--aov-file", args->aov_file,
                    "A file of AOVs: one 'NAME = EXPR' or preset name per line, # comments");
    sub->add_option("--universe", args->universe, "What the AOVs should partition")
        ->capture_default_str();
    sub->add_option("--log", args->log,
                    "Also check a render: the symbolic check over its vertex kinds, the energy in "
                    "overlaps and gaps, and the layers' sum against the beauty");
    sub->add_option("--gaps", args->gaps, "How many uncovered paths to list")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    sub->footer("Exit status: 0 when the AOVs partition the universe, 1 when not, 2 on bad input.");
    sub->callback([args, &options, &exit_code] { exit_code = run_check(*args, options); });
}

}  // namespace lpe::app
