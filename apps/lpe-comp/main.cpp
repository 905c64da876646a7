// lpe-comp: evaluate light path expressions and check sets of AOVs. A thin front end: flags
// in, library calls, reports out.
#include "commands.h"

#include <iostream>
#include <new>
#include <string>

namespace {

// An argument as a shell would need it typed: single-quoted when it holds anything special.
std::string shell_quoted(const std::string& arg) {
    const bool plain = !arg.empty()
                       && arg.find_first_not_of(
                              "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                              "0123456789-_./=:,+")
                              == std::string::npos;
    if (plain) {
        return arg;
    }
    std::string out = "'";
    for (char c : arg) {
        out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    return out + "'";
}

}  // namespace

int main(int argc, char** argv) {
    using namespace lpe::app;
    CLI::App app{"lpe-comp: light path expressions over a finished render"};
    app.set_version_flag("--version", "lpe-comp 0.1.0");
    app.require_subcommand(1);
    app.fallthrough();

    GlobalOptions options;
    app.add_option("--max-states", options.max_states,
                   "Limit on automaton states per expression (default 20000)")
        ->check(CLI::Range(std::size_t(16), std::size_t(10'000'000)));
    app.add_flag("--json", options.json, "Print reports as JSON");

    int exit_code = kExitSuccess;
    add_match_command(app, options, exit_code);
    add_check_command(app, options, exit_code);
    add_explain_command(app, options, exit_code);
    add_presets_command(app, options, exit_code);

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
        std::cerr << "lpe-comp: error: " << e.what() << "\n  command:";
        for (int i = 0; i < argc; ++i) {
            std::cerr << " " << shell_quoted(argv[i]);
        }
        std::cerr << "\n  note: run 'lpe-comp --help' for usage\n";
        return kExitUsage;
    } catch (const std::bad_alloc&) {
        std::cerr << "lpe-comp: error: out of memory\n";
        return kExitFailure;
    }
    return exit_code;
}
