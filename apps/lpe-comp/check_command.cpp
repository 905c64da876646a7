// lpe-comp check --aov NAME=EXPR...: whether the AOVs partition a universe (default the
// beauty, C.*), with the shortest path behind every overlap and gap.
#include "commands.h"
#include "report.h"

#include "lpe/analysis.h"
#include "lpe/path_notation.h"

#include <iostream>

namespace lpe::app {

namespace {

struct CheckArgs {
    std::vector<std::string> aovs;
    std::string aov_file;
    std::string universe = "C.*";
    std::size_t gaps = 3;
};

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
    Expected<PartitionReport> report =
        check_partition(aovs, *universe, args.gaps, state_limit(options.max_states));
    if (!report) {
        print_diagnostics("check", "", report.errors());
        return kExitUsage;
    }
    if (options.json) {
        print_json(aovs, args, *report);
    } else {
        print_text(aovs, args, *report);
    }
    return report->partitions() ? kExitSuccess : kExitFailure;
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
    sub->add_option("--gaps", args->gaps, "How many uncovered paths to list")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    sub->footer("Exit status: 0 when the AOVs partition the universe, 1 when not, 2 on bad input.");
    sub->callback([args, &options, &exit_code] { exit_code = run_check(*args, options); });
}

}  // namespace lpe::app
