// lpe-comp explain EXPR: the expression with every implicit rule spelled out, its automaton
// size, and the shortest paths it matches.
#include "commands.h"
#include "report.h"

#include "lpe/analysis.h"
#include "lpe/automaton.h"
#include "lpe/path_notation.h"

#include <iostream>

namespace lpe::app {

namespace {

struct ExplainArgs {
    std::string expression;
    std::size_t count = 5;
};

std::string counted(std::size_t n, const std::string& noun) {
    const bool sibilant = noun.back() == 's';
    return std::to_string(n) + " " + noun + (n == 1 ? "" : sibilant ? "es" : "s");
}

int run_explain(const ExplainArgs& args, const GlobalOptions& options) {
    std::optional<Expression> expression = parse_argument("expression", args.expression);
    if (!expression) {
        return kExitUsage;
    }
    const std::size_t limit = state_limit(options.max_states);
    Expected<CompiledExpression> compiled = CompiledExpression::compile(*expression, limit);
    if (!compiled) {
        print_diagnostics("expression", args.expression, compiled.errors());
        return kExitUsage;
    }
    Expected<Analyzer> analyzer = Analyzer::create({&expression->root}, limit);
    if (!analyzer) {
        print_diagnostics("expression", args.expression, analyzer.errors());
        return kExitUsage;
    }
    const std::vector<Path> paths = analyzer->shortest_paths(analyzer->language(0), args.count);
    const std::string explicit_form = to_explicit_string(expression->root);

    if (options.json) {
        std::cout << "{\"expression\": " << json_string(args.expression)
                  << ", \"explicit\": " << json_string(explicit_form)
                  << ", \"dfa_states\": " << compiled->dfa().state_count()
                  << ", \"letter_classes\": " << compiled->classes().size()
                  << ", \"well_formed_dfa_states\": " << analyzer->language(0).state_count()
                  << ", \"shortest_paths\": [";
        for (std::size_t i = 0; i < paths.size(); ++i) {
            std::cout << (i ? ", " : "") << json_string(format_path(paths[i]));
        }
        std::cout << "]}\n";
        return kExitSuccess;
    }
    std::cout << "expression:  " << args.expression << "\n"
              << "explicit:    " << explicit_form << "\n"
              << "automaton:   " << counted(compiled->dfa().state_count(), "state") << " over "
              << counted(compiled->classes().size(), "vertex class") << " ("
              << analyzer->language(0).state_count() << " inside well-formed paths)\n";
    if (args.count == 0) {
        std::cout << "matches:     not listed (-n 0)\n";
        return kExitSuccess;
    }
    if (paths.empty()) {
        std::cout << "matches:     no well-formed path (C, then R/T/V vertices, then one L/O/B)\n";
        return kExitSuccess;
    }
    std::cout << "matches, shortest first:\n";
    for (const Path& path : paths) {
        std::cout << "  " << format_path(path) << "\n";
    }
    return kExitSuccess;
}

}  // namespace

void add_explain_command(CLI::App& app, const GlobalOptions& options, int& exit_code) {
    auto args = std::make_shared<ExplainArgs>();
    CLI::App* sub = app.add_subcommand(
        "explain", "Show an expression fully bracketed, its automaton size and its shortest paths");
    sub->add_option("expression", args->expression, "Light path expression")->required();
    sub->add_option("-n,--paths", args->count, "How many shortest paths to print")
        ->check(CLI::Range(0, 1000));
    sub->callback([args, &options, &exit_code] { exit_code = run_explain(*args, options); });
}

}  // namespace lpe::app
