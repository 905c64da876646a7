// Golden tests of error messages: each invalid expression in expressions.golden must produce
// exactly the text recorded there, caret included. LPE_UPDATE_REFS=1 rewrites the file.
#include "lpe/automaton.h"
#include "lpe/diagnostic.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace lpe {
namespace {

struct GoldenCase {
    std::string name;
    std::string expression;
    std::string expected;
};

const std::string kGoldenPath =
    std::string(LPE_SOURCE_DIR) + "/tests/diagnostics/expressions.golden";

// Blocks: "=== name", then "expr: <expression>", then the expected text up to the next block.
std::vector<GoldenCase> load_cases() {
    std::ifstream in(kGoldenPath);
    std::vector<GoldenCase> cases;
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("=== ", 0) == 0) {
            cases.push_back({line.substr(4), "", ""});
        } else if (!cases.empty() && line.rfind("expr:", 0) == 0 && cases.back().expected.empty()) {
            cases.back().expression = line.size() > 6 ? line.substr(6) : "";
        } else if (!cases.empty() && !line.empty() && line[0] != '#') {
            cases.back().expected += (cases.back().expected.empty() ? "" : "\n") + line;
        }
    }
    return cases;
}

std::string actual_text(const std::string& expression) {
    Expected<CompiledExpression> compiled = CompiledExpression::compile(expression);
    if (compiled) {
        return "(no error)";
    }
    std::string text;
    for (const Diagnostic& d : compiled.errors()) {
        text += (text.empty() ? "" : "\n") + format_diagnostic("expression", expression, d);
    }
    return text;
}

class DiagnosticsTest : public testing::TestWithParam<GoldenCase> {};

TEST_P(DiagnosticsTest, MessageMatchesGolden) {
    EXPECT_EQ(actual_text(GetParam().expression), GetParam().expected)
        << "expression: " << GetParam().expression;
}

INSTANTIATE_TEST_SUITE_P(Golden,
                         DiagnosticsTest,
                         testing::ValuesIn(load_cases()),
                         [](const testing::TestParamInfo<GoldenCase>& param) {
                             return param.param.name;
                         });

TEST(DiagnosticsFileTest, HasEnoughCasesWithUniqueNames) {
    const std::vector<GoldenCase> cases = load_cases();
    EXPECT_GE(cases.size(), 40u);
    std::set<std::string> names;
    for (const GoldenCase& c : cases) {
        EXPECT_TRUE(names.insert(c.name).second) << "duplicate case " << c.name;
        EXPECT_FALSE(c.expected.empty()) << c.name;
    }
}

// With LPE_UPDATE_REFS=1, rewrites the golden file from the current messages.
TEST(DiagnosticsFileTest, UpdateReferencesWhenAsked) {
    const char* update = std::getenv("LPE_UPDATE_REFS");
    if (update == nullptr || std::string(update) != "1") {
        GTEST_SKIP() << "set LPE_UPDATE_REFS=1 to rewrite " << kGoldenPath;
    }
    std::ifstream in(kGoldenPath);
    std::stringstream header;
    std::string line;
    while (std::getline(in, line) && line.rfind("=== ", 0) != 0) {
        header << line << "\n";
    }
    std::ofstream out(kGoldenPath + ".tmp");
    out << header.str();
    for (const GoldenCase& c : load_cases()) {
        out << "=== " << c.name << "\nexpr: " << c.expression << "\n"
            << actual_text(c.expression) << "\n\n";
    }
    out.close();
    ASSERT_EQ(std::rename((kGoldenPath + ".tmp").c_str(), kGoldenPath.c_str()), 0);
}

}  // namespace
}  // namespace lpe
