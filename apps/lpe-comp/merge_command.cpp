// lpe-comp merge A.lpl B.lpl... -o C.lpl: farm splits (sample ranges or crops) into one log. With
// one input it rewrites that log in the current format version (a version-1 log as version 2).
// Logs of different precisions merge at the coarsest; --log-mantissa-bits rounds coarser still.
#include "commands.h"
#include "report.h"

#include "lpe/log_precision.h"
#include "lpe/path_log.h"

#include <algorithm>
#include <iostream>

namespace lpe::app {

namespace {

struct MergeArgs {
    std::vector<std::string> inputs;
    std::string output;
    int mantissa_bits = 0;  ///< 0: the inputs' (the coarsest of them)
};

int run_merge(const MergeArgs& args, ProgressMode progress) {
    std::vector<PathLog> logs;
    for (const std::string& path : args.inputs) {
        Expected<PathLog> log = read_path_log_shown(path, progress);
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
    int& bits = merged.value().info.mantissa_bits;  // the coarsest input's
    if (args.mantissa_bits > bits) {
        std::cerr << program_name() << ": error: --log-mantissa-bits " << args.mantissa_bits
                  << ": the inputs' values are already rounded to " << bits
                  << " mantissa bits; a merge cannot restore precision\n";
        return kExitUsage;
    }
    const bool mixed = std::any_of(logs.begin(), logs.end(),
                                   [&](const PathLog& l) { return l.info.mantissa_bits != bits; });
    if (mixed && args.mantissa_bits == 0) {
        std::cerr << program_name()
                  << ": note: the logs differ in precision; the merged log takes the coarsest, "
                  << describe_log_precision(bits) << "\n";
    }
    if (args.mantissa_bits > 0) {
        bits = args.mantissa_bits;
    }
    const std::vector<Diagnostic> errors = write_path_log(*merged, args.output);
    if (!errors.empty()) {
        print_diagnostics("", "", errors);
        return kExitFailure;
    }
    return kExitSuccess;
}

}  // namespace

void add_merge_command(CLI::App& app, const GlobalOptions& options, int& exit_code) {
    auto args = std::make_shared<MergeArgs>();
    CLI::App* sub =
        app.add_subcommand("merge", "Combine path logs of disjoint sample ranges or crops");
    sub->add_option("logs", args->inputs,
                    "Path logs of the same shot (one log: rewritten in the current format)")
        ->required()
        ->expected(1, -1);
    sub->add_option("-o,--output", args->output, "The merged log")->required();
    sub->add_option("--log-mantissa-bits", args->mantissa_bits,
                    "Round the merged log's sums to this many mantissa bits (1 to 23, no more "
                    "than the inputs'; default: the coarsest input's)")
        ->check(CLI::Range(kMinMantissaBits, kFullMantissaBits));
    sub->callback([args, &options, &exit_code] { exit_code = run_merge(*args, options.progress); });
}

}  // namespace lpe::app
