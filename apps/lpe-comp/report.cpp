// Diagnostics to stderr, AOV argument resolution and small JSON helpers for lpe-comp.
#include "report.h"

#include <cstdio>
#include <iostream>

#include "lpe/automaton.h"
#include "lpe/parser.h"
#include "lpe/presets.h"

namespace lpe::app {

void print_diagnostics(std::string_view where,
                       std::string_view source,
                       const std::vector<Diagnostic>& diagnostics) {
    for (const Diagnostic& d : diagnostics) {
        std::cerr << "lpe-comp: " << format_diagnostic(where, source, d) << "\n";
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

namespace {

// Nuke reads layer names made of letters, digits and underscores, not starting with a digit.
bool is_layer_name(std::string_view name) {
    if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) {
        return false;
    }
    for (char c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') {
            return false;
        }
    }
    return true;
}

}  // namespace

std::optional<NamedExpression> parse_aov_argument(std::string_view argument) {
    const std::size_t eq = argument.find('=');
    if (eq == std::string_view::npos) {
        // A bare name is a preset.
        const Preset* preset = find_preset(argument);
        if (!preset) {
            Diagnostic d{Severity::Error, ErrorKind::UnknownName,
                         "'" + std::string(argument) + "' is not a preset, and NAME=EXPR needs '='",
                         {0, argument.size()},
                         {"did you mean '" + closest_preset_names(argument).front() +
                          "'? 'lpe-comp presets' lists them all"}};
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
        Diagnostic d{Severity::Error, ErrorKind::UnknownName,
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

std::size_t state_limit(std::size_t option) { return option == 0 ? kDefaultMaxStates : option; }

std::string json_string(std::string_view text) {
    std::string out = "\"";
    for (char c : text) {
        switch (c) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\t': out += "\\t"; break;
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

}  // namespace lpe::app
