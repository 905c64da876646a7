// lpe-comp match EXPR PATH...: whether each path (debug notation) matches the expression.
#include "commands.h"
#include "report.h"

#include "lpe/automaton.h"
#include "lpe/path_notation.h"

#include <iostream>

namespace lpe::app {

namespace {

struct MatchArgs {
    std::string expression;
    std::vector<std::string> paths;
};

int run_match(const MatchArgs& args, const GlobalOptions& options) {
    std::optional<Expression> expression = parse_argument("expression", args.expression);
    if (!expression) {
        return kExitUsage;
    }
    Expected<CompiledExpression> compiled =
        CompiledExpression::compile(std::move(*expression), state_limit(options.max_states));
    if (!compiled) {
        print_diagnostics("expression", args.expression, compiled.errors());
        return kExitUsage;
    }
    // Every path is checked before anything is printed, so a bad one prints no partial answer.
    std::vector<Path> paths;
    for (std::size_t i = 0; i < args.paths.size(); ++i) {
        Expected<Path> path = parse_path(args.paths[i]);
        if (!path) {
            print_diagnostics("path " + std::to_string(i + 1), args.paths[i], path.errors());
            return kExitUsage;
        }
        paths.push_back(std::move(path).value());
    }
    if (options.json) {
        std::cout << "{\"expression\": " << json_string(args.expression) << ", \"results\": [";
        for (std::size_t i = 0; i < paths.size(); ++i) {
            std::cout << (i ? ", " : "") << "{\"path\": " << json_string(format_path(paths[i]))
                      << ", \"match\": " << (compiled->matches(paths[i]) ? "true" : "false") << "}";
        }
        std::cout << "]}\n";
        return kExitSuccess;
    }
    for (const Path& path : paths) {
        std::cout << (compiled->matches(path) ? "match" : "no match") << "\n";
    }
    return kExitSuccess;
}

}  // namespace

void add_match_command(CLI::App& app, const GlobalOptions& options, int& exit_code) {
    auto args = std::make_shared<MatchArgs>();
    CLI::App* sub = app.add_subcommand(
        "match", "Print, for each path, 'match' or 'no match' against an expression");
    sub->add_option("expression", args->expression, "Light path expression, e.g. 'C<RD>L'")
        ->required();
    sub->add_option("paths", args->paths,
                    "Paths in the debug notation, e.g. 'C R:D:o=floor L:o=key'")
        ->required();
    sub->footer(
        "Path notation: vertices separated by spaces, "
        "EVENT[:SCATTER]{:o=NAME|:m=NAME|:lobe=NAME}.\n"
        "Example: lpe-comp match 'C<RD>L' 'C R:D L' 'C R:G L'");
    sub->callback([args, &options, &exit_code] { exit_code = run_match(*args, options); });
}

}  // namespace lpe::app
