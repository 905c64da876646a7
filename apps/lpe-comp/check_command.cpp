// lpe-comp check --aov NAME=EXPR...: whether the AOVs partition a universe (default the
// beauty, C.*), with the shortest path behind every overlap and gap.
#include "commands.h"
#include "report.h"

#include "lpe/analysis.h"
#include "lpe/path_log.h"
#include "lpe/path_notation.h"

#include <iostream>

namespace lpe::app {

namespace {

struct CheckArgs {
    std::vector<std::string> aovs;
    std::string aov_file;
    std::string universe = "C.*";
    std::size_t gaps = 3;
    std::string log;
};

// What a set of AOVs does with the energy of one render: how much lands in two layers, in
// none, or in keys the log cannot decide, and how far the layers' sum is from the universe.
struct EnergyReport {
    double overlap = 0, gap = 0, ambiguous = 0, universe = 0;  ///< luminance sums
    double max_absolute_error = 0, max_relative_error = 0;
};

double luminance(const LogValue& v) {
    return 0.2126 * v.r + 0.7152 * v.g + 0.0722 * v.b;
}

std::optional<EnergyReport> energy_report(const PathLog& log,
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
    // Verdicts per key: how many AOVs take it, and whether any is unsure.
    std::vector<KindDfa> dfas;
    for (const CompiledExpression& c : compiled) {
        dfas.push_back(c.bind(log.info.kinds));
    }
    const KindDfa universe_dfa = u->bind(log.info.kinds);
    std::vector<KeyEvaluator> evaluators;
    for (const KindDfa& d : dfas) {
        evaluators.emplace_back(d, log.info.camera);
    }
    KeyEvaluator universe_evaluator(universe_dfa, log.info.camera);
    enum class Fate { Outside, Once, Overlap, Gap, Ambiguous };
    std::vector<Fate> fate;
    for (const PathKey& key : log.keys) {
        const Verdict in_universe = universe_evaluator.verdict(key);
        int yes = 0;
        bool unsure = in_universe == Verdict::Ambiguous;
        for (KeyEvaluator& e : evaluators) {
            const Verdict v = e.verdict(key);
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
        switch (fate[log.entry_keys[e]]) {
            case Fate::Overlap:
                r.overlap += l, r.universe += l;
                break;
            case Fate::Gap:
                r.gap += l, r.universe += l;
                break;
            case Fate::Ambiguous:
                r.ambiguous += l, r.universe += l;
                break;
            case Fate::Once:
                r.universe += l;
                break;
            case Fate::Outside:
                break;
        }
    }
    // Numeric back to beauty: the layers' sum against the universe's own layer, per pixel.
    const LogAov target = evaluate_log(log, *u);
    std::vector<LogValue> sum(log.info.window_pixels());
    for (const CompiledExpression& c : compiled) {
        const LogAov layer = evaluate_log(log, c);
        for (std::size_t p = 0; p < sum.size(); ++p) {
            sum[p].r += layer.image[p].r, sum[p].g += layer.image[p].g,
                sum[p].b += layer.image[p].b;
        }
    }
    const double n = std::max(1, log.info.samples());
    for (std::size_t p = 0; p < sum.size(); ++p) {
        const LogValue& t = target.image[p];
        for (const auto& [a, b] :
             {std::pair{sum[p].r, t.r}, std::pair{sum[p].g, t.g}, std::pair{sum[p].b, t.b}}) {
            const double error = std::abs(double(a) - double(b)) / n;
            r.max_absolute_error = std::max(r.max_absolute_error, error);
            r.max_relative_error =
                std::max(r.max_relative_error, error / std::max(1e-6, std::abs(double(b)) / n));
        }
    }
    return r;
}

void print_json(const std::vector<NamedExpression>& aovs,
                const CheckArgs& args,
                const PartitionReport& report) {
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
                  << ", \"witness\": " << json_string(format_path(o.witness)) << "}";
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
    std::cout << "]}\n";
}

void print_text(const std::vector<NamedExpression>& aovs,
                const CheckArgs& args,
                const PartitionReport& report) {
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
                  << aovs[o.first].name << " and " << aovs[o.second].name << "\n";
    }
    if (report.gaps.empty()) {
        std::cout << "covers:   yes\n";
    }
    for (const Path& gap : report.gaps) {
        std::cout << "gap:      `" << format_path(gap) << "` is in no AOV\n";
    }
    for (const auto& o : report.outside) {
        std::cout << "outside:  `" << format_path(o.witness) << "` is in " << aovs[o.aov].name
                  << " but not in the universe\n";
    }
    std::cout << (report.partitions() ? "result:   the AOVs partition the universe\n"
                                      : "result:   the AOVs do not partition the universe\n");
}

int run_check(const CheckArgs& args, const GlobalOptions& options) {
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
        Expected<PathLog> read = read_path_log(args.log);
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
    std::optional<EnergyReport> energy;
    if (log) {
        energy = energy_report(*log, aovs, *universe, state_limit(options.max_states));
        if (!energy) {
            return kExitUsage;
        }
    }
    // Float sums of the same entries in another order: a relative error near 1e-6 is expected.
    constexpr double kTolerance = 1e-4;
    const bool numeric_ok =
        !energy || (energy->max_relative_error <= kTolerance && energy->ambiguous == 0);
    if (options.json) {
        print_json(aovs, args, *report);
    } else {
        print_text(aovs, args, *report);
    }
    if (energy) {
        const double u = energy->universe > 0 ? energy->universe : 1;
        std::ostream& out = options.json ? std::cerr : std::cout;
        out << "in this render (" << args.log << "): overlaps carry " << 100 * energy->overlap / u
            << "% of the universe's energy, gaps " << 100 * energy->gap / u << "%, undecided keys "
            << 100 * energy->ambiguous / u << "%\n"
            << "back to beauty: max absolute error " << energy->max_absolute_error
            << ", max relative error " << energy->max_relative_error
            << (numeric_ok ? " (within float summation)\n" : " (FAILED)\n");
    }
    return report->partitions() && numeric_ok ? kExitSuccess : kExitFailure;
}

}  // namespace

void add_check_command(CLI::App& app, const GlobalOptions& options, int& exit_code) {
    auto args = std::make_shared<CheckArgs>();
    CLI::App* sub = app.add_subcommand(
        "check", "Check that AOVs are disjoint and cover a universe, with witness paths");
    sub->add_option("--aov", args->aovs, "An AOV: NAME=EXPR, or a preset name (repeatable)");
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
