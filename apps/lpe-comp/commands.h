// The subcommands of lpe-comp: each file registers one with CLI11 and runs it.
#pragma once

#include "progress_line.h"

#include <CLI/CLI.hpp>

namespace lpe::app {

/// Options every subcommand shares.
struct GlobalOptions {
    std::size_t max_states = 0;  ///< 0: the library default
    bool json = false;
    ProgressMode progress = ProgressMode::Automatic;  ///< progress lines of long steps
};

/// Each add_* registers a subcommand whose callback stores its exit code in `exit_code`.
void add_match_command(CLI::App& app, const GlobalOptions& options, int& exit_code);
void add_check_command(CLI::App& app, const GlobalOptions& options, int& exit_code);
void add_explain_command(CLI::App& app, const GlobalOptions& options, int& exit_code);
void add_presets_command(CLI::App& app, const GlobalOptions& options, int& exit_code);
void add_eval_command(CLI::App& app, const GlobalOptions& options, int& exit_code);
void add_info_command(CLI::App& app, const GlobalOptions& options, int& exit_code);
void add_merge_command(CLI::App& app, const GlobalOptions& options, int& exit_code);
void add_run_command(CLI::App& app, const GlobalOptions& options, int& exit_code);

/// Exit codes of every lpe command.
constexpr int kExitSuccess = 0;
constexpr int kExitFailure = 1;  ///< a check failed, or the work failed
constexpr int kExitUsage = 2;    ///< a bad flag, expression, path, scene or log

}  // namespace lpe::app
