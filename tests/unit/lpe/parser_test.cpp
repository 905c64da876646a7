// Tests of the expression parser: every grammar example parses, implicit rules become explicit,
// precedence, warnings, and error kinds with their spans.
#include "lpe/parser.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>

namespace lpe {
namespace {

std::string explicit_form(const std::string& source) {
    Expected<Expression> parsed = parse_expression(source);
    EXPECT_TRUE(parsed.has_value())
        << source << ": " << (parsed ? "" : parsed.errors().front().message);
    return parsed ? to_explicit_string(parsed->root) : "";
}

Diagnostic first_error(const std::string& source) {
    Expected<Expression> parsed = parse_expression(source);
    EXPECT_FALSE(parsed.has_value()) << source << " should not parse";
    return parsed ? Diagnostic{} : parsed.errors().front();
}

TEST(ParserTest, EveryExampleInTheGrammarCommentParses) {
    // The examples block of parser.h, read from the header itself so the two cannot drift.
    // Examples are separated by two spaces, lines start with "// ".
    std::ifstream header(std::string(LPE_SOURCE_DIR) + "/liblpe/include/lpe/parser.h");
    ASSERT_TRUE(header.good());
    std::string line;
    std::string block;
    bool in_block = false;
    while (std::getline(header, line)) {
        if (line.rfind("// Examples", 0) == 0) {
            in_block = true;
            line = line.substr(line.find("):") + 2);
        } else if (in_block && line.rfind("//", 0) == 0) {
            line = line.substr(2);
        } else if (in_block) {
            break;
        } else {
            continue;
        }
        block += "  " + line + "  ";
    }
    std::vector<std::string> examples;
    for (std::size_t at = 0; at < block.size();) {
        const std::size_t next = std::min(block.find("  ", at), block.size());
        std::string item =
            std::regex_replace(block.substr(at, next - at), std::regex("^ +| +$"), "");
        if (!item.empty()) {
            examples.push_back(item);
        }
        at = next + 2;
    }
    ASSERT_GE(examples.size(), 20u);
    for (const std::string& example : examples) {
        Expected<Expression> parsed = parse_expression(example);
        EXPECT_TRUE(parsed.has_value()) << "example '" << example << "' does not parse";
    }
}

TEST(ParserTest, BareLettersBecomeTuples) {
    EXPECT_EQ(explicit_form("CRL"), "C <R.> L");
    EXPECT_EQ(explicit_form("C<R.>L"), "C <R.> L");
    EXPECT_EQ(explicit_form("CDL"), "C <.D> L");
    EXPECT_EQ(explicit_form("C.*L"), "C .* L");
    EXPECT_EQ(explicit_form("C<RD>L"), "C <RD> L");
    EXPECT_EQ(explicit_form("C<T[GS]>+<RD>L"), "C <T[GS]>+ <RD> L");
}

TEST(ParserTest, PostfixLabelsQualifyTheirVertex) {
    EXPECT_EQ(explicit_form("C.'1'.*"), "C <..'1'> .*");
    EXPECT_EQ(explicit_form("CR'1'L"), "C <R.'1'> L");
    EXPECT_EQ(explicit_form("C<RD>'1'L"), "C <RD'1'> L");
    EXPECT_EQ(explicit_form("C<R[GS]'m1'>.'m1'+L"), "C <R[GS]'m1'> <..'m1'>+ L");
    EXPECT_EQ(explicit_form("CR[^'1''2'].+L"), "C <R.[^'1''2']> .+ L");
    EXPECT_EQ(explicit_form("C.[^'m1'].*"), "C <..[^'m1']> .*");
    // Two labels on one vertex must both hold.
    EXPECT_EQ(explicit_form("CR'a''b'L"), "C <R.'a''b'> L");
}

TEST(ParserTest, LabelsElsewhereAreVerticesOfTheirOwn) {
    // After a quantifier, at the start of a sequence or group: a vertex of its own.
    EXPECT_EQ(explicit_form("C[GD]+'leftwall'L"), "C <.[DG]>+ <..'leftwall'> L");
    EXPECT_EQ(explicit_form("C('a'|R)L"), "C (<..'a'> | <R.>) L");
    EXPECT_EQ(explicit_form("'a'"), "<..'a'>");
    EXPECT_EQ(explicit_form("C(R)'1'L"), "C <R.> <..'1'> L");
}

TEST(ParserTest, SetsAndNegatedSets) {
    EXPECT_EQ(explicit_form("C[OB]"), "C [OB]");
    EXPECT_EQ(explicit_form("C[<L.>O]"), "C [LO]");
    EXPECT_EQ(explicit_form("C[^RT]L"), "C [^RT] L");
    EXPECT_EQ(explicit_form("C[^RTL]L"), "C [^RTL] L");
    EXPECT_EQ(explicit_form("C[^RTLV]L"), "C [COB] L");
    EXPECT_EQ(explicit_form("C[^D]L"), "C <.[^D]> L");
    EXPECT_EQ(explicit_form("C[RD]L"), "C [RD] L");
    EXPECT_EQ(explicit_form("CR['a''b']L"), "C <R.['a''b']> L");
    EXPECT_EQ(explicit_form("C.[ ^ 'a' ]L"), "C <..[^'a']> L");
    // A label set right after the camera qualifies the camera, like any postfix label.
    EXPECT_EQ(explicit_form("C['a''b']L"), "<C.['a''b']> L");
    EXPECT_EQ(explicit_form("C[<R.><.D>'x']L"), "C [RD'x'] L");
    EXPECT_EQ(explicit_form("C[OB'a'<RD>]L"), "C [OB'a'<RD>] L");
}

TEST(ParserTest, QuantifiersAndCounts) {
    EXPECT_EQ(explicit_form("CR?L"), "C <R.>? L");
    EXPECT_EQ(explicit_form("C.{2}L"), "C .{2} L");
    EXPECT_EQ(explicit_form("C.{2,}L"), "C .{2,} L");
    EXPECT_EQ(explicit_form("C.{2,4}L"), "C .{2,4} L");
    EXPECT_EQ(explicit_form("C.{0}L"), "C .{0} L");
    EXPECT_EQ(explicit_form("C.{0,1}L"), "C .? L");
    EXPECT_EQ(explicit_form("C.{ 1 , }L"), "C .+ L");
    EXPECT_EQ(explicit_form("C(RD)+L"), "C (<R.> <.D>)+ L");
}

TEST(ParserTest, AlternationHasTheLowestPrecedence) {
    EXPECT_EQ(explicit_form("C<RD>(.+L|.*[OB])"), "C <RD> ((.+ L) | (.* [OB]))");
    EXPECT_EQ(explicit_form("CL|CO"), "(C L) | (C O)");
}

TEST(ParserTest, BooleanPrecedence) {
    // '^' binds tighter than concatenation, looser than a quantifier.
    EXPECT_EQ(explicit_form("C^R*L"), "C ^(<R.>*) L");
    EXPECT_EQ(explicit_form("^C.*"), "^C .*");
    // '&' binds tighter than '|' and '-'.
    EXPECT_EQ(explicit_form("C.*&CRL|CO"), "((C .*) & (C <R.> L)) | (C O)");
    EXPECT_EQ(explicit_form("(C.*)-(C.'mcoat'.*)"), "(C .*) - (C <..'mcoat'> .*)");
    EXPECT_EQ(explicit_form("C<RD>(.+L|.*[OB])-(C<RD>.*B)"),
              "(C <RD> ((.+ L) | (.* [OB]))) - (C <RD> .* B)");
    EXPECT_EQ(explicit_form("CL-CO-CB"), "(C L) - (C O) - (C B)");
}

TEST(ParserTest, ExplicitFormParsesToTheSameForm) {
    for (const char* source :
         {"CRL", "C<RD>(.+L|.*[OB])", "C.'1'.*", "CR[^'1''2'].+L", "(C.*)-(C.'mcoat'.*)",
          "C<R[GS]'m1'>.'m1'+L", "C[<L.>O]", "C^R*L", "C[^D]L", "C[RD]L", "C<.[^D]>L"}) {
        const std::string once = explicit_form(source);
        EXPECT_EQ(explicit_form(once), once) << source;
    }
}

TEST(ParserTest, WhitespaceIsIgnoredOutsideLabels) {
    EXPECT_EQ(explicit_form(" C < R D > ( . + L | . * [ O B ] ) "), "C <RD> ((.+ L) | (.* [OB]))");
    Expected<Expression> parsed = parse_expression("C.'my label'.*");
    ASSERT_TRUE(parsed.has_value());
    EXPECT_EQ(to_explicit_string(parsed->root), "C <..'my label'> .*");
}

TEST(ParserTest, ImpossibleTuplesWarn) {
    Expected<Expression> parsed = parse_expression("C<VD>L");
    ASSERT_TRUE(parsed.has_value());
    ASSERT_EQ(parsed.warnings().size(), 1u);
    EXPECT_EQ(parsed.warnings()[0].kind, ErrorKind::NeverMatches);
    EXPECT_EQ(parsed.warnings()[0].span.offset, 1u);
    EXPECT_EQ(parsed.warnings()[0].span.length, 4u);
    EXPECT_TRUE(parse_expression("C<RD>L").warnings().empty());
}

TEST(ParserTest, LabelsOnTheCameraWarn) {
    Expected<Expression> parsed = parse_expression("C'cube'.*L");
    ASSERT_TRUE(parsed.has_value());
    ASSERT_EQ(parsed.warnings().size(), 1u);
    EXPECT_EQ(parsed.warnings()[0].kind, ErrorKind::NeverMatches);
    EXPECT_EQ(parsed.warnings()[0].span.offset, 1u);
    EXPECT_EQ(parsed.warnings()[0].span.length, 6u);
    EXPECT_NE(parsed.warnings()[0].notes.at(0).find("C.'cube'"), std::string::npos);
    // The camera with no such label, and labels on any other vertex, are fine.
    EXPECT_TRUE(parse_expression("C[^'cube'].*L").warnings().empty());
    EXPECT_TRUE(parse_expression("C.'cube'.*L").warnings().empty());
    EXPECT_TRUE(parse_expression("CR'cube'L").warnings().empty());
    EXPECT_TRUE(parse_expression("C<RD'cube'>L").warnings().empty());
}

TEST(ParserTest, ErrorsPointAtTheOffendingToken) {
    struct Case {
        const char* source;
        ErrorKind kind;
        std::size_t offset;
    };
    for (const Case& c : std::vector<Case>{
             {"", ErrorKind::EmptyExpression, 0},
             {"C(.'mcoat'.*", ErrorKind::UnclosedBracket, 1},
             {"C<RD L", ErrorKind::UnclosedBracket, 1},
             {"C'abc", ErrorKind::UnclosedBracket, 1},
             {"C<RD>L)", ErrorKind::UnmatchedBracket, 6},
             {"C()L", ErrorKind::EmptyGroup, 1},
             {"CR**L", ErrorKind::BadQuantifier, 3},
             {"C.{3,2}L", ErrorKind::BadRepeatCount, 2},
             {"C[^R'1']L", ErrorKind::BadSet, 4},
             {"C<D>L", ErrorKind::BadTuple, 2},
             {"CL|CO-CB", ErrorKind::AmbiguousOperators, 5},
             {"L.*E", ErrorKind::UnknownSymbol, 3},
         }) {
        const Diagnostic d = first_error(c.source);
        EXPECT_EQ(d.kind, c.kind) << c.source << ": " << d.message;
        EXPECT_EQ(d.span.offset, c.offset) << c.source << ": " << d.message;
    }
}

TEST(ParserTest, DeepNestingIsAnErrorNotACrash) {
    const std::string deep = std::string(100000, '(') + "C" + std::string(100000, ')');
    EXPECT_EQ(first_error(deep).kind, ErrorKind::SyntaxError);
    const std::string carets = std::string(100000, '^') + "C";
    EXPECT_EQ(first_error(carets).kind, ErrorKind::SyntaxError);
    // Within the limit it parses.
    EXPECT_EQ(explicit_form(std::string(150, '(') + "CL" + std::string(150, ')')), "C L");
}

TEST(ParserTest, FuzzerFindingsStayFixed) {
    // A stray UTF-8 continuation byte: an error at column 1, not a crash while formatting it.
    for (const char* source : {"\xa2",
                               "\xa2"
                               "C",
                               "\xb3]>L"}) {
        Expected<Expression> parsed = parse_expression(source);
        ASSERT_FALSE(parsed.has_value());
        const std::string text = format_diagnostic("expression", source, parsed.errors().front());
        EXPECT_NE(text.find("expression:1:1:"), std::string::npos) << text;
    }
    // 101 complements: the explicit form must parse again (it once bracketed every level).
    const std::string carets = std::string(101, '^') + "C";
    const std::string once = explicit_form(carets);
    EXPECT_EQ(explicit_form(once), once);
}

TEST(ParserTest, RepeatCountsHaveALimit) {
    EXPECT_TRUE(parse_expression("C.{256}L").has_value());
    EXPECT_EQ(first_error("C.{257}L").kind, ErrorKind::BadRepeatCount);
    EXPECT_EQ(first_error("C.{99999999999999999999}L").kind, ErrorKind::BadRepeatCount);
}

}  // namespace
}  // namespace lpe
