// Recursive-descent parser for light path expressions; the grammar is in lpe/parser.h.
#include "lpe/parser.h"

#include "lexer.h"

#include <algorithm>
#include <optional>

namespace lpe {

namespace {

using detail::Token;
using detail::TokenKind;

bool is_quantifier(TokenKind k) {
    return k == TokenKind::Question || k == TokenKind::Star || k == TokenKind::Plus
           || k == TokenKind::Repeat;
}

bool starts_unary(TokenKind k) {
    switch (k) {
        case TokenKind::Event:
        case TokenKind::Scatter:
        case TokenKind::Dot:
        case TokenKind::Label:
        case TokenKind::LAngle:
        case TokenKind::LBracket:
        case TokenKind::LBracketNot:
        case TokenKind::LParen:
        case TokenKind::Caret:
            return true;
        default:
            return false;
    }
}

SourceSpan join(SourceSpan first, SourceSpan last) {
    return {first.offset, last.offset + last.length - first.offset};
}

// One member of a set or slot, before it is folded into a test.
struct Member {
    enum class Kind { Event, Scatter, Label, Tuple } kind;
    Token token;
    VertexTest tuple;
};

class Parser {
public:
    // The slot of a tuple the next item fills.
    enum class Slot { Event, Scatter, Label };

    Parser(std::string_view source, std::vector<Token> tokens)
        : m_source(source), m_tokens(std::move(tokens)) {}

    Expected<Expression> run() {
        if (peek().kind == TokenKind::End) {
            return Diagnostic{Severity::Error,
                              ErrorKind::EmptyExpression,
                              "the expression is empty",
                              {0, 0},
                              {"an expression matches whole paths, as in C.* (the beauty)"}};
        }
        Node root = parse_set_expr();
        if (!m_error && peek().kind != TokenKind::End) {
            unexpected(peek());
        }
        if (m_error) {
            return *m_error;
        }
        Expected<Expression> result(Expression{std::string(m_source), std::move(root)});
        result.warnings() = std::move(m_warnings);
        return result;
    }

private:
    const Token& peek(std::size_t ahead = 0) const {
        return m_tokens[std::min(m_pos + ahead, m_tokens.size() - 1)];
    }
    const Token& take() { return m_tokens[std::min(m_pos++, m_tokens.size() - 1)]; }

    // Records the first error; later ones are consequences of it.
    void fail(ErrorKind kind,
              std::string message,
              SourceSpan span,
              std::vector<std::string> notes = {}) {
        if (!m_error) {
            m_error = Diagnostic{Severity::Error, kind, std::move(message), span, std::move(notes)};
        }
    }

    void unexpected(const Token& token) {
        switch (token.kind) {
            case TokenKind::RParen:
                return fail(ErrorKind::UnmatchedBracket, "')' without a matching '('", token.span);
            case TokenKind::RAngle:
                return fail(ErrorKind::UnmatchedBracket, "'>' without a matching '<'", token.span);
            case TokenKind::RBracket:
                return fail(ErrorKind::UnmatchedBracket, "']' without a matching '['", token.span);
            case TokenKind::Pipe:
            case TokenKind::Amp:
            case TokenKind::Minus:
                return fail(ErrorKind::SyntaxError, "'" + token.text + "' has nothing on its left",
                            token.span);
            case TokenKind::Question:
            case TokenKind::Star:
            case TokenKind::Plus:
            case TokenKind::Repeat:
                return fail(ErrorKind::BadQuantifier, "'" + token.text + "' has nothing to repeat",
                            token.span, {"a quantifier follows the item it repeats, as in R+"});
            default:
                return fail(ErrorKind::SyntaxError, "unexpected " + detail::describe(token),
                            token.span);
        }
    }

    // set_expr := and_expr (('|' | '-') and_expr)*, without mixing '|' and '-'.
    Node parse_set_expr() {
        Node first = parse_and();
        if (m_error) {
            return first;
        }
        std::optional<Token> op;
        std::vector<Node> operands;
        operands.push_back(std::move(first));
        while (peek().kind == TokenKind::Pipe || peek().kind == TokenKind::Minus) {
            const Token& token = take();
            if (op && op->kind != token.kind) {
                fail(ErrorKind::AmbiguousOperators,
                     "'" + token.text + "' after '" + op->text
                         + "' at the same level needs parentheses",
                     token.span,
                     {"write (A|B)-C to subtract from the union, or A|(B-C) to subtract from B"});
                return {};
            }
            op = token;
            if (is_quantifier(peek().kind)) {
                unexpected(peek());
                return {};
            }
            if (!starts_unary(peek().kind)) {
                fail(ErrorKind::SyntaxError, "'" + token.text + "' has nothing on its right",
                     token.span);
                return {};
            }
            operands.push_back(parse_and());
            if (m_error) {
                return {};
            }
        }
        if (operands.size() == 1) {
            return std::move(operands[0]);
        }
        Node node;
        node.kind = op->kind == TokenKind::Pipe ? NodeKind::Union : NodeKind::Difference;
        node.span = join(operands.front().span, operands.back().span);
        node.children = std::move(operands);
        return node;
    }

    // and_expr := sequence ('&' sequence)*
    Node parse_and() {
        Node first = parse_sequence();
        if (m_error || peek().kind != TokenKind::Amp) {
            return first;
        }
        Node node;
        node.kind = NodeKind::Intersection;
        node.children.push_back(std::move(first));
        while (peek().kind == TokenKind::Amp) {
            const Token& token = take();
            if (is_quantifier(peek().kind)) {
                unexpected(peek());
                return {};
            }
            if (!starts_unary(peek().kind)) {
                fail(ErrorKind::SyntaxError, "'&' has nothing on its right", token.span);
                return {};
            }
            node.children.push_back(parse_sequence());
            if (m_error) {
                return {};
            }
        }
        node.span = join(node.children.front().span, node.children.back().span);
        return node;
    }

    // sequence := unary+
    Node parse_sequence() {
        if (!starts_unary(peek().kind)) {
            unexpected(peek());
            return {};
        }
        std::vector<Node> items;
        while (starts_unary(peek().kind)) {
            items.push_back(parse_unary());
            if (m_error) {
                return {};
            }
        }
        if (items.size() == 1) {
            return std::move(items[0]);
        }
        Node node;
        node.kind = NodeKind::Sequence;
        node.span = join(items.front().span, items.back().span);
        node.children = std::move(items);
        return node;
    }

    // unary := '^' unary | repeated
    Node parse_unary() {
        if (peek().kind != TokenKind::Caret) {
            return parse_repeated();
        }
        const Token caret = take();
        const DepthGuard guard(*this, caret);
        if (m_error) {
            return {};
        }
        if (!starts_unary(peek().kind)) {
            fail(ErrorKind::SyntaxError, "'^' has nothing to complement", caret.span,
                 {"'^' complements the item after it, as in ^(C<RD>.*)"});
            return {};
        }
        Node child = parse_unary();
        Node node;
        node.kind = NodeKind::Complement;
        node.span = join(caret.span, child.span);
        node.children.push_back(std::move(child));
        return node;
    }

    // repeated := item quantifier?
    Node parse_repeated() {
        Node item = parse_item();
        if (m_error || !is_quantifier(peek().kind)) {
            return item;
        }
        const Token& q = take();
        Node node;
        node.kind = NodeKind::Repeat;
        node.span = join(item.span, q.span);
        switch (q.kind) {
            case TokenKind::Question:
                node.min = 0, node.max = 1;
                break;
            case TokenKind::Star:
                node.min = 0, node.max = -1;
                break;
            case TokenKind::Plus:
                node.min = 1, node.max = -1;
                break;
            default:
                node.min = q.min, node.max = q.max;
                break;
        }
        node.children.push_back(std::move(item));
        if (is_quantifier(peek().kind)) {
            fail(ErrorKind::BadQuantifier, "'" + peek().text + "' cannot follow another quantifier",
                 peek().span,
                 {"to repeat a repetition, put it in parentheses, as in (R" + q.text + ")"
                  + peek().text});
            return {};
        }
        return node;
    }

    // item := '(' set_expr ')' | vertex label_item*
    Node parse_item() {
        if (peek().kind == TokenKind::LParen) {
            const Token open = take();
            const DepthGuard guard(*this, open);
            if (m_error) {
                return {};
            }
            if (peek().kind == TokenKind::RParen) {
                fail(ErrorKind::EmptyGroup, "empty parentheses ()", join(open.span, peek().span));
                return {};
            }
            if (peek().kind == TokenKind::End) {
                fail_unclosed(open, ')');
                return {};
            }
            Node inner = parse_set_expr();
            if (m_error) {
                return {};
            }
            if (peek().kind == TokenKind::End) {
                fail_unclosed(open, ')');
                return {};
            }
            if (peek().kind != TokenKind::RParen) {
                unexpected(peek());
                return {};
            }
            take();
            return inner;
        }
        Node node;
        node.kind = NodeKind::Vertex;
        const std::size_t first = m_pos;
        node.predicate = parse_vertex();
        if (m_error) {
            return {};
        }
        // Label items right after a vertex qualify it: R'1' is <R.'1'>.
        bool qualified = false;
        while (starts_label_item()) {
            const std::size_t label_start = m_pos;
            const LabelTest test = parse_label_item();
            warn_if_camera_label(node.predicate, test, label_start);
            for (VertexTest& t : node.predicate.any_of) {
                t.labels.push_back(test);
            }
            qualified = true;
        }
        if (qualified) {
            node.predicate = canonical_union(node.predicate.any_of);
        }
        node.span = join(m_tokens[first].span, m_tokens[m_pos - 1].span);
        return node;
    }

    // C'cube' labels the camera, which never carries a label (V-Ray and lpe-render give labels
    // to surfaces and lights): the item matches no path. Users who write it almost always mean
    // the next vertex, C.'cube'.
    void warn_if_camera_label(const VertexPredicate& vertex,
                              const LabelTest& test,
                              std::size_t label_start) {
        const bool camera_only = std::all_of(
            vertex.any_of.begin(), vertex.any_of.end(),
            [](const VertexTest& t) { return t.events == event_bit(EventType::Camera); });
        if (!camera_only || test.mode != LabelTest::Mode::AnyOf) {
            return;
        }
        const SourceSpan labels = join(m_tokens[label_start].span, m_tokens[m_pos - 1].span);
        const std::string text(m_source.substr(labels.offset, labels.length));
        m_warnings.push_back(
            Diagnostic{Severity::Warning,
                       ErrorKind::NeverMatches,
                       text + " right after C labels the camera, and the camera carries no labels",
                       labels,
                       {"for the vertex after the camera, write C." + text}});
    }

    // Whether a `closer` token comes anywhere after the current one.
    bool closes_later(TokenKind closer) const {
        for (std::size_t i = m_pos; i < m_tokens.size(); ++i) {
            if (m_tokens[i].kind == closer) {
                return true;
            }
        }
        return false;
    }

    void fail_unclosed(const Token& open, char closer) {
        fail(ErrorKind::UnclosedBracket, "'" + open.text.substr(0, 1) + "' is never closed",
             {open.span.offset, 1},
             {std::string("expected '") + closer + "' before the end of the expression"});
    }

    // A label, or a set holding labels only.
    bool starts_label_item() const {
        if (peek().kind == TokenKind::Label) {
            return true;
        }
        if (peek().kind != TokenKind::LBracket && peek().kind != TokenKind::LBracketNot) {
            return false;
        }
        std::size_t i = 1;
        while (peek(i).kind == TokenKind::Label) {
            ++i;
        }
        return i > 1 && peek(i).kind == TokenKind::RBracket;
    }

    LabelTest parse_label_item() {
        LabelTest test;
        if (peek().kind == TokenKind::Label) {
            test.labels.push_back(take().text);
            return test;
        }
        test.mode = take().kind == TokenKind::LBracketNot ? LabelTest::Mode::NoneOf
                                                          : LabelTest::Mode::AnyOf;
        while (peek().kind == TokenKind::Label) {
            test.labels.push_back(take().text);
        }
        take();  // ']'
        return test;
    }

    VertexPredicate parse_vertex() {
        VertexPredicate predicate;
        const Token& token = peek();
        VertexTest test;
        switch (token.kind) {
            case TokenKind::Event:
                take();
                test.events = event_bit(*event_from_letter(token.text[0]));
                break;
            case TokenKind::Scatter:
                take();
                test.scatters = scatter_bit(*scatter_from_letter(token.text[0]));
                break;
            case TokenKind::Dot:
                take();
                break;
            case TokenKind::Label:
                test.labels.push_back(parse_label_item());
                break;
            case TokenKind::LAngle:
                test = parse_tuple();
                break;
            case TokenKind::LBracket:
            case TokenKind::LBracketNot:
                if (starts_label_item()) {
                    test.labels.push_back(parse_label_item());
                    break;
                }
                return parse_set();
            default:
                unexpected(token);
                break;
        }
        predicate.any_of.push_back(std::move(test));
        return predicate;
    }

    // Reads the members of a '[' or '[^' set up to its ']'; tuples only when allowed.
    std::optional<std::vector<Member>> parse_members(const Token& open, bool allow_tuples) {
        std::vector<Member> members;
        while (!m_error) {
            const Token& token = peek();
            switch (token.kind) {
                case TokenKind::RBracket:
                    take();
                    if (members.empty()) {
                        fail(ErrorKind::EmptyGroup, "empty set " + open.text + "]",
                             join(open.span, token.span));
                        return std::nullopt;
                    }
                    return members;
                case TokenKind::Event:
                    members.push_back({Member::Kind::Event, take(), {}});
                    break;
                case TokenKind::Scatter:
                    members.push_back({Member::Kind::Scatter, take(), {}});
                    break;
                case TokenKind::Label:
                    members.push_back({Member::Kind::Label, take(), {}});
                    break;
                case TokenKind::LAngle: {
                    if (!allow_tuples) {
                        fail(open.kind == TokenKind::LBracketNot ? ErrorKind::BadSet
                                                                 : ErrorKind::BadTuple,
                             open.kind == TokenKind::LBracketNot
                                 ? "a negated set cannot hold a tuple"
                                 : "tuples cannot be nested",
                             token.span);
                        return std::nullopt;
                    }
                    const Token tuple_start = token;
                    VertexTest tuple = parse_tuple();
                    members.push_back({Member::Kind::Tuple, tuple_start, std::move(tuple)});
                    break;
                }
                case TokenKind::Dot:
                    fail(ErrorKind::BadSet, "'.' in a set matches every vertex", token.span,
                         {"list the members, or use '.' without brackets"});
                    return std::nullopt;
                case TokenKind::LBracket:
                case TokenKind::LBracketNot:
                    fail(ErrorKind::BadSet, "sets cannot be nested", token.span);
                    return std::nullopt;
                case TokenKind::End:
                    fail_unclosed(open, ']');
                    return std::nullopt;
                case TokenKind::Question:
                case TokenKind::Star:
                case TokenKind::Plus:
                case TokenKind::Repeat:
                    fail(ErrorKind::BadQuantifier, "quantifiers cannot appear inside a set",
                         token.span, {"put the quantifier after the ']'"});
                    return std::nullopt;
                default:
                    fail(ErrorKind::SyntaxError,
                         detail::describe(token) + " cannot appear inside a set", token.span);
                    return std::nullopt;
            }
        }
        return std::nullopt;
    }

    // A set outside a tuple: one vertex matching any member, or none of the members.
    VertexPredicate parse_set() {
        const Token open = take();
        const bool negated = open.kind == TokenKind::LBracketNot;
        std::optional<std::vector<Member>> members = parse_members(open, !negated);
        if (!members) {
            return {};
        }
        VertexPredicate predicate;
        if (negated) {
            const Member::Kind kind = members->front().kind;
            for (const Member& m : *members) {
                if (m.kind != kind) {
                    fail(ErrorKind::BadSet,
                         "a negated set lists one kind only: events, scattering types or labels",
                         m.token.span,
                         {"'" + m.token.text + "' does not belong with '"
                          + members->front().token.text + "'"});
                    return {};
                }
            }
            VertexTest test;
            fold_members(*members, kind, test, true);
            predicate.any_of.push_back(std::move(test));
            return predicate;
        }
        // One spelling per set: [GS] is one <.[GS]>, [OB] one <[OB].>, labels one ['a''b'].
        std::vector<VertexTest> tests;
        for (Member& m : *members) {
            VertexTest test;
            switch (m.kind) {
                case Member::Kind::Event:
                    test.events = event_bit(*event_from_letter(m.token.text[0]));
                    break;
                case Member::Kind::Scatter:
                    test.scatters = scatter_bit(*scatter_from_letter(m.token.text[0]));
                    break;
                case Member::Kind::Label:
                    test.labels.push_back(LabelTest{LabelTest::Mode::AnyOf, {m.token.text}});
                    break;
                case Member::Kind::Tuple:
                    test = std::move(m.tuple);
                    break;
            }
            tests.push_back(std::move(test));
        }
        predicate = canonical_union(tests);
        return predicate;
    }

    // Folds the members of `kind` into `test`; returns whether there were any.
    static bool fold_members(const std::vector<Member>& members,
                             Member::Kind kind,
                             VertexTest& test,
                             bool negated) {
        std::uint8_t events = 0;
        std::uint8_t scatters = 0;
        LabelTest labels;
        labels.mode = negated ? LabelTest::Mode::NoneOf : LabelTest::Mode::AnyOf;
        bool any = false;
        for (const Member& m : members) {
            if (m.kind != kind) {
                continue;
            }
            any = true;
            switch (kind) {
                case Member::Kind::Event:
                    events |= event_bit(*event_from_letter(m.token.text[0]));
                    break;
                case Member::Kind::Scatter:
                    scatters |= scatter_bit(*scatter_from_letter(m.token.text[0]));
                    break;
                case Member::Kind::Label:
                    labels.labels.push_back(m.token.text);
                    break;
                case Member::Kind::Tuple:
                    break;
            }
        }
        if (!any) {
            return false;
        }
        if (kind == Member::Kind::Event) {
            test.events = negated ? std::uint8_t(kAllEvents & ~events) : events;
        } else if (kind == Member::Kind::Scatter) {
            test.scatters = negated ? std::uint8_t(kAllScatters & ~scatters) : scatters;
        } else if (kind == Member::Kind::Label) {
            test.labels.push_back(std::move(labels));
        }
        return true;
    }

    // tuple := '<' event_slot? scatter_slot? label_slot* '>'
    VertexTest parse_tuple() {
        const Token open = take();
        VertexTest test;
        Slot slot = Slot::Event;
        bool any_item = false;
        auto out_of_place = [&](const Token& token, bool is_event) {
            if (!closes_later(TokenKind::RAngle)) {
                // Without a '>' anywhere after, the missing closer is the real mistake.
                fail_unclosed(open, '>');
            } else if (slot == Slot::Event && !is_event) {
                fail(ErrorKind::BadTuple,
                     "'" + token.text + "' is a scattering type, but the first slot of a tuple "
                     "is the event type",
                     token.span, {"write <." + token.text + "> for any event with that scattering"});
            } else {
                fail(ErrorKind::BadTuple,
                     "'" + token.text + "' is out of place: a tuple lists the event type, then "
                     "the scattering type, then labels",
                     token.span);
            }
        };
        while (!m_error) {
            const Token& token = peek();
            switch (token.kind) {
                case TokenKind::RAngle:
                    take();
                    if (!any_item) {
                        fail(ErrorKind::EmptyGroup, "empty tuple <>", join(open.span, token.span));
                        return {};
                    }
                    if (!test.satisfiable()) {
                        m_warnings.push_back(Diagnostic{
                            Severity::Warning,
                            ErrorKind::NeverMatches,
                            std::string(m_source.substr(open.span.offset,
                                                        token.span.offset + 1 - open.span.offset))
                                + " matches no vertex",
                            join(open.span, token.span),
                            {"C, V, L, O and B vertices have no scattering type"}});
                    }
                    return test;
                case TokenKind::Event:
                    if (slot != Slot::Event) {
                        out_of_place(token, true);
                        return {};
                    }
                    test.events = event_bit(*event_from_letter(take().text[0]));
                    slot = Slot::Scatter;
                    break;
                case TokenKind::Scatter:
                    if (slot != Slot::Scatter) {
                        out_of_place(token, false);
                        return {};
                    }
                    test.scatters = scatter_bit(*scatter_from_letter(take().text[0]));
                    slot = Slot::Label;
                    break;
                case TokenKind::Dot:
                    take();
                    slot = slot == Slot::Event ? Slot::Scatter : Slot::Label;
                    break;
                case TokenKind::Label:
                    test.labels.push_back(parse_label_item());
                    slot = Slot::Label;
                    break;
                case TokenKind::LBracket:
                case TokenKind::LBracketNot:
                    if (!parse_slot_set(test, slot)) {
                        return {};
                    }
                    break;
                case TokenKind::LAngle:
                    fail(ErrorKind::BadTuple, "tuples cannot be nested", token.span);
                    return {};
                case TokenKind::End:
                    fail_unclosed(open, '>');
                    return {};
                case TokenKind::Question:
                case TokenKind::Star:
                case TokenKind::Plus:
                case TokenKind::Repeat:
                    fail(ErrorKind::BadQuantifier, "quantifiers cannot appear inside a tuple",
                         token.span, {"put the quantifier after the '>'"});
                    return {};
                default:
                    if (!closes_later(TokenKind::RAngle)) {
                        fail_unclosed(open, '>');
                    } else {
                        fail(ErrorKind::SyntaxError,
                             detail::describe(token) + " cannot appear inside a tuple", token.span);
                    }
                    return {};
            }
            any_item = true;
        }
        return {};
    }

    // A set in a tuple slot: events in the first slot, scattering types in the second, labels
    // anywhere after the event.
    bool parse_slot_set(VertexTest& test, Slot& slot) {
        const Token open = take();
        const bool negated = open.kind == TokenKind::LBracketNot;
        std::optional<std::vector<Member>> members = parse_members(open, false);
        if (!members) {
            return false;
        }
        const Member::Kind kind = members->front().kind;
        for (const Member& m : *members) {
            if (m.kind != kind) {
                fail(ErrorKind::BadSet,
                     "a set inside a tuple lists one kind only: events, scattering types or labels",
                     m.token.span,
                     {"'" + m.token.text + "' does not belong with '" + members->front().token.text
                      + "'"});
                return false;
            }
        }
        if ((kind == Member::Kind::Event && slot != Slot::Event)
            || (kind == Member::Kind::Scatter && slot != Slot::Scatter)) {
            fail(
                ErrorKind::BadTuple,
                "this set is out of place: a tuple lists the event type, then the scattering "
                "type, then labels",
                join(open.span, m_tokens[m_pos - 1].span),
                kind == Member::Kind::Scatter && slot == Slot::Event
                    ? std::vector<std::string>{"write <."
                                               + std::string(m_source.substr(
                                                   open.span.offset, m_tokens[m_pos - 1].span.offset
                                                                         + 1 - open.span.offset))
                                               + "> for any event with those scattering types"}
                    : std::vector<std::string>{});
            return false;
        }
        fold_members(*members, kind, test, negated);
        slot = kind == Member::Kind::Event ? Slot::Scatter : Slot::Label;
        return true;
    }

    // Nesting is bounded so that no input can exhaust the stack of this recursive parser.
    struct DepthGuard {
        DepthGuard(Parser& parser, const Token& token) : m_parser(parser) {
            if (++m_parser.m_depth > kMaxNesting) {
                m_parser.fail(
                    ErrorKind::SyntaxError,
                    "the expression nests deeper than " + std::to_string(kMaxNesting) + " levels",
                    token.span);
            }
        }
        ~DepthGuard() { --m_parser.m_depth; }
        DepthGuard(const DepthGuard&) = delete;
        DepthGuard& operator=(const DepthGuard&) = delete;
        Parser& m_parser;
    };
    static constexpr int kMaxNesting = 200;
    int m_depth = 0;

    std::string_view m_source;
    std::vector<Token> m_tokens;
    std::size_t m_pos = 0;
    std::optional<Diagnostic> m_error;
    std::vector<Diagnostic> m_warnings;
};

}  // namespace

Expected<Expression> parse_expression(std::string_view source) {
    Expected<std::vector<Token>> tokens = detail::tokenize(source);
    if (!tokens) {
        return tokens.errors();
    }
    return Parser(source, std::move(tokens).value()).run();
}

}  // namespace lpe
