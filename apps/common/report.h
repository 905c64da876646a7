// Printing diagnostics and resolving AOV arguments, shared by the lpe command-line programs.
#pragma once

#include "lpe/analysis.h"
#include "lpe/diagnostic.h"
#include "lpe/expression.h"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lpe::app {

/// The name messages start with ("lpe-comp", "lpe-render").
void set_program_name(std::string name);
const std::string& program_name();

/// Prints each diagnostic to stderr as "PROGRAM: error: WHERE:1:2: kind: message", with the
/// source line, a caret and the notes.
void print_diagnostics(std::string_view where,
                       std::string_view source,
                       const std::vector<Diagnostic>& diagnostics);

/// Parses an expression argument, printing errors and warnings. nullopt on error.
std::optional<Expression> parse_argument(std::string_view where, std::string_view text);

/// Resolves "--aov NAME=EXPR" or "--aov PRESET" into a named expression; prints errors.
std::optional<NamedExpression> parse_aov_argument(std::string_view argument);

/// Reads an AOV list: one "NAME = EXPR" or preset name per line, '#' starts a comment.
/// Prints errors as FILE:LINE:COL; nullopt on any error.
std::optional<std::vector<NamedExpression>> read_aov_file(const std::string& path);

/// The AOVs of --aov-file, then of the --aov and --preset arguments (NAME=EXPR or a preset
/// name) in the order given; prints errors.
std::optional<std::vector<NamedExpression>> collect_aovs(const std::string& aov_file,
                                                         const std::vector<std::string>& arguments);

/// max_states from the options, or the library default when 0.
std::size_t state_limit(std::size_t option);

/// The command line as a shell would need it typed (arguments quoted where needed).
std::string command_line(int argc, char** argv);

/// The string with JSON escapes applied, in double quotes.
std::string json_string(std::string_view text);

/// A duration for progress lines: "4.2s" under a minute, "3m07s" from there.
std::string duration_text(double seconds);

}  // namespace lpe::app
