// Diagnostics to stderr, AOV argument resolution and small JSON helpers for the lpe programs.
#include "report.h"

#include "lpe/automaton.h"
#include "lpe/parser.h"
#include "lpe/presets.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

namespace lpe::app {

namespace {
std::string& name_storage() {
    static std::string name = "lpe";
    return name;
}
}  // namespace

void set_program_name(std::string name) {
    name_storage() = std::move(name);
}
const std::string& program_name() {
    return name_storage();
}

void print_diagnostics(std::string_view where,
                       std::string_view source,
                       const std::vector<Diagnostic>& diagnostics) {
    for (const Diagnostic& d : diagnostics) {
        std::cerr << program_name() << ": " << format_diagnostic(where, source, d) << "\n";
    }
}

std::optional<Expression> parse_argument(std::string_view where, std::string_view text) {
    Expected<Expression> parsed = parse_expression(text);
    if (!parsed) {
        print_diagnostics(where, text, parsed.errors());
        return std::nullopt;
    }
    print_diagnostics(where, text, parsed.warnings());
    return std::move(parsed).value();
}

namespace {}  // namespace

std::optional<NamedExpression> parse_aov_argument(std::string_view argument) {
    const std::size_t eq = argument.find('=');
    if (eq == std::string_view::npos) {
        // A bare name is a preset.
        const Preset* preset = find_preset(argument);
        if (!preset) {
            Diagnostic d{Severity::Error,
                         ErrorKind::UnknownName,
                         "'" + std::string(argument) + "' is not a preset, and NAME=EXPR needs '='",
                         {0, argument.size()},
                         {"did you mean '" + closest_preset_names(argument).front()
                          + "'? 'lpe-comp presets' lists them all"}};
            print_diagnostics("--aov", argument, {d});
            return std::nullopt;
        }
        std::optional<Expression> expression =
            parse_argument("--aov " + std::string(preset->name), preset->expression);
        if (!expression) {
            return std::nullopt;
        }
        return NamedExpression{std::string(preset->name), std::move(*expression)};
    }
    const std::string_view name = argument.substr(0, eq);
    if (!is_layer_name(name)) {
        Diagnostic d{Severity::Error,
                     ErrorKind::UnknownName,
                     "'" + std::string(name) + "' is not a valid layer name",
                     {0, std::max<std::size_t>(1, name.size())},
                     {"layer names are letters, digits and '_', not starting with a digit"}};
        print_diagnostics("--aov", argument, {d});
        return std::nullopt;
    }
    std::optional<Expression> expression =
        parse_argument("--aov " + std::string(name), argument.substr(eq + 1));
    if (!expression) {
        return std::nullopt;
    }
    return NamedExpression{std::string(name), std::move(*expression)};
}

std::optional<std::vector<NamedExpression>> read_aov_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        std::cerr << program_name() << ": error: " << path
                  << ": cannot read: " << std::strerror(errno) << "\n";
        return std::nullopt;
    }
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string text = buffer.str();

    // Errors carry offsets into the whole file, so messages show FILE:LINE:COL and the line.
    auto report = [&](ErrorKind kind, std::string message, SourceSpan span,
                      std::vector<std::string> notes = {}) {
        print_diagnostics(
            path, text,
            {Diagnostic{Severity::Error, kind, std::move(message), span, std::move(notes)}});
    };
    std::vector<NamedExpression> aovs;
    std::size_t line_start = 0;
    while (line_start < text.size()) {
        std::size_t line_end = text.find('\n', line_start);
        if (line_end == std::string::npos) {
            line_end = text.size();
        }
        std::string_view line(text.data() + line_start, line_end - line_start);
        // A '#' outside a quoted label starts a comment.
        bool in_label = false;
        for (std::size_t i = 0; i < line.size(); ++i) {
            if (line[i] == '\'') {
                in_label = !in_label;
            } else if (line[i] == '#' && !in_label) {
                line = line.substr(0, i);
                break;
            }
        }
        const std::size_t first = line.find_first_not_of(" \t\r");
        const std::size_t start = line_start;
        line_start = line_end + 1;
        if (first == std::string_view::npos) {
            continue;
        }
        const std::size_t last = line.find_last_not_of(" \t\r");
        const std::size_t eq = line.find('=');
        std::string name;
        std::string_view source;
        std::size_t source_offset = 0;
        if (eq == std::string_view::npos) {
            name = std::string(line.substr(first, last + 1 - first));
            const Preset* preset = find_preset(name);
            if (!preset) {
                report(ErrorKind::UnknownName,
                       "'" + name + "' is not a preset, and NAME = EXPR needs '='",
                       {start + first, name.size()},
                       {"did you mean '" + closest_preset_names(name).front() + "'?"});
                return std::nullopt;
            }
            Expected<Expression> parsed = parse_expression(preset->expression);
            aovs.push_back({name, std::move(parsed).value()});
            continue;
        }
        const std::size_t name_end = line.find_last_not_of(" \t", eq == 0 ? 0 : eq - 1);
        name = eq == 0 || name_end == std::string_view::npos || name_end < first
                   ? ""
                   : std::string(line.substr(first, name_end + 1 - first));
        if (!is_layer_name(name)) {
            report(ErrorKind::UnknownName, "'" + name + "' is not a valid layer name",
                   {start + first, std::max<std::size_t>(1, name.size())},
                   {"layer names are letters, digits and '_', not starting with a digit"});
            return std::nullopt;
        }
        source_offset = eq + 1;
        source = line.substr(source_offset, last + 1 - source_offset);
        Expected<Expression> parsed = parse_expression(source);
        std::vector<Diagnostic> diagnostics = parsed ? parsed.warnings() : parsed.errors();
        for (Diagnostic& d : diagnostics) {
            d.span.offset += start + source_offset;
        }
        print_diagnostics(path, text, diagnostics);
        if (!parsed) {
            return std::nullopt;
        }
        for (const NamedExpression& earlier : aovs) {
            if (earlier.name == name) {
                report(ErrorKind::UnknownName, "the name '" + name + "' is used twice",
                       {start + first, name.size()});
                return std::nullopt;
            }
        }
        Expression expression = std::move(parsed).value();
        expression.source = std::string(source.substr(source.find_first_not_of(" \t")));
        aovs.push_back({name, std::move(expression)});
    }
    return aovs;
}

std::size_t state_limit(std::size_t option) {
    return option == 0 ? kDefaultMaxStates : option;
}

std::string command_line(int argc, char** argv) {
    std::string out;
    for (int i = 0; i < argc; ++i) {
        const std::string arg = argv[i];
        const bool plain = !arg.empty()
                           && arg.find_first_not_of(
                                  "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                  "0123456789-_./=:,+")
                                  == std::string::npos;
        out += i > 0 ? " " : "";
        if (plain) {
            out += arg;
            continue;
        }
        out += "'";
        for (char c : arg) {
            out += c == '\'' ? std::string("'\\''") : std::string(1, c);
        }
        out += "'";
    }
    return out;
}

std::string duration_text(double seconds) {
    char buffer[32];
    if (seconds < 60) {
        std::snprintf(buffer, sizeof buffer, "%.1fs", seconds);
    } else {
        std::snprintf(buffer, sizeof buffer, "%dm%02ds", int(seconds) / 60, int(seconds) % 60);
    }
    return buffer;
}

std::string json_string(std::string_view text) {
    std::string out = "\"";
    for (char c : text) {
        switch (c) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\t':
                out += "\\t";
                break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    char buffer[8];
                    std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
                    out += buffer;
                } else {
                    out += c;
                }
        }
    }
    return out + "\"";
}

std::optional<std::vector<NamedExpression>> collect_aovs(
    const std::string& aov_file, const std::vector<std::string>& arguments) {
    std::vector<NamedExpression> named;
    if (!aov_file.empty()) {
        std::optional<std::vector<NamedExpression>> from_file = read_aov_file(aov_file);
        if (!from_file) {
            return std::nullopt;
        }
        named = std::move(*from_file);
    }
    for (const std::string& argument : arguments) {
        std::optional<NamedExpression> aov = parse_aov_argument(argument);
        if (!aov) {
            return std::nullopt;
        }
        named.push_back(std::move(*aov));
    }
    return named;
}

}  // namespace lpe::app
