// libFuzzer target: arbitrary bytes through the expression parser, the compiler, the explicit
// form and the path notation; aborts when a round trip breaks.
#include "lpe/automaton.h"
#include "lpe/diagnostic.h"
#include "lpe/expression.h"
#include "lpe/parser.h"
#include "lpe/path_notation.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace {

// Small enough that the worst inputs fail fast with TooManyStates instead of timing out.
constexpr std::size_t kFuzzMaxStates = 2000;

[[noreturn]] void fail(const char* what, std::string_view source, const std::string& detail) {
    std::fprintf(stderr, "parser_fuzz: %s\n  input: %.*s\n  %s\n", what, int(source.size()),
                 source.data(), detail.c_str());
    std::abort();
}

// Every diagnostic must format, whatever its span.
void format_all(std::string_view source, const std::vector<lpe::Diagnostic>& diagnostics) {
    for (const lpe::Diagnostic& d : diagnostics) {
        const std::string text = lpe::format_diagnostic("fuzz", source, d);
        if (text.empty()) {
            fail("format_diagnostic returned nothing", source, d.message);
        }
    }
}

void check_expression(std::string_view source) {
    lpe::Expected<lpe::Expression> parsed = lpe::parse_expression(source);
    format_all(source, parsed.errors());
    format_all(source, parsed.warnings());
    if (!parsed) {
        return;
    }

    // The explicit form must parse again, and to the same tree: its own explicit form is the
    // same text.
    const std::string explicit_form = lpe::to_explicit_string(parsed->root);
    lpe::Expected<lpe::Expression> reparsed = lpe::parse_expression(explicit_form);
    if (!reparsed) {
        fail("the explicit form does not parse", source,
             explicit_form + "\n"
                 + lpe::format_diagnostic("explicit", explicit_form, reparsed.errors().front()));
    }
    const std::string explicit_again = lpe::to_explicit_string(reparsed->root);
    if (explicit_again != explicit_form) {
        fail("the explicit form is not stable", source, explicit_form + "\n  " + explicit_again);
    }

    lpe::Expected<lpe::CompiledExpression> compiled =
        lpe::CompiledExpression::compile(std::move(parsed).value(), kFuzzMaxStates);
    format_all(source, compiled.errors());
}

void check_path(std::string_view source) {
    lpe::Expected<lpe::Path> path = lpe::parse_path(source);
    format_all(source, path.errors());
    if (path) {
        // A parsed path formats to text that parses to the same path.
        const std::string text = lpe::format_path(*path);
        lpe::Expected<lpe::Path> again = lpe::parse_path(text);
        if (!again || *again != *path) {
            fail("format_path does not round-trip", source, text);
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view source(reinterpret_cast<const char*>(data), size);
    check_expression(source);
    check_path(source);
    return 0;
}
