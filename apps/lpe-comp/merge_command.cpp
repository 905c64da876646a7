// lpe-comp merge A.lpl B.lpl... -o C.lpl: farm splits (sample ranges or crops) into one log. With
// one input it rewrites that log in the current format version (a version-1 log as version 2).
#include "commands.h"
#include "report.h"

#include "lpe/path_log.h"

#include <iostream>

namespace lpe::app {

namespace {

struct MergeArgs {
    std::vector<std::string> inputs;
    std::string output;
};

int run_merge(const MergeArgs& args) {
    std::vector<PathLog> logs;
    for (const std::string& path : args.inputs) {
        Expected<PathLog> log = read_path_log(path);
        if (!log) {
            print_diagnostics("", "", log.errors());
            return kExitUsage;
        }
        logs.push_back(std::move(log).value());
    }
    Expected<PathLog> merged = merge_path_logs(logs);
    if (!merged) {
        print_diagnostics("", "", merged.errors());
        return kExitUsage;
    }
    const std::vector<Diagnostic> errors = write_path_log(*merged, args.output);
    if (!errors.empty()) {
        print_diagnostics("", "", errors);
        return kExitFailure;
    }
    return kExitSuccess;
}

}  // namespace

void add_merge_command(CLI::App& app, const GlobalOptions&, int& exit_code) {
    auto args = std::make_shared<MergeArgs>();
    CLI::App* sub =
        app.add_subcommand("merge", "Combine path logs of disjoint sample ranges or crops");
    sub->add_option("logs", args->inputs,
                    "Path logs of the same shot (one log: rewritten in the current format)")
        ->required()
        ->expected(1, -1);
    sub->add_option("-o,--output", args->output, "The merged log")->required();
    sub->callback([args, &exit_code] { exit_code = run_merge(*args); });
}

}  // namespace lpe::app
