// lpe-comp: evaluate light path expressions and check sets of AOVs. A thin front end: flags
// in, library calls, reports out.
#include "commands.h"
#include "report.h"

#include <iostream>
#include <new>
#include <string>

int main(int argc, char** argv) {
    using namespace lpe::app;
    set_program_name("lpe-comp");
    CLI::App app{"lpe-comp: light path expressions over a finished render"};
    app.set_version_flag("--version", "lpe-comp 0.1.0");
    app.require_subcommand(1);
    app.fallthrough();

    GlobalOptions options;
    app.add_option("--max-states", options.max_states,
                   "Limit on automaton states per expression (default 20000)")
        ->check(CLI::Range(std::size_t(16), std::size_t(10'000'000)));
    app.add_flag("--json", options.json, "Print reports as JSON");
    app.add_option_function<std::string>(
           "--progress",
           [&options](const std::string& when) { parse_progress_mode(when, options.progress); },
           "Progress of long steps on stderr: auto (on a terminal, default), always (plain lines "
           "off a terminal too), never")
        ->check(CLI::IsMember({"auto", "always", "never"}));

    int exit_code = kExitSuccess;
    add_match_command(app, options, exit_code);
    add_check_command(app, options, exit_code);
    add_explain_command(app, options, exit_code);
    add_presets_command(app, options, exit_code);
    add_eval_command(app, options, exit_code);
    add_info_command(app, options, exit_code);
    add_merge_command(app, options, exit_code);
    add_run_command(app, options, exit_code);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // Name the problem and echo the command line, as a usage error.
        std::cerr << "lpe-comp: error: " << e.what() << "\n  command: " << command_line(argc, argv)
                  << "\n  note: run 'lpe-comp --help' for usage\n";
        return kExitUsage;
    } catch (const std::bad_alloc&) {
        std::cerr << "lpe-comp: error: out of memory\n";
        return kExitFailure;
    }
    return exit_code;
}
