// The tokenizer of the expression language: letters, brackets, labels, counts and operators.
#include "lexer.h"

#include "lpe/alphabet.h"
#include "lpe/parser.h"

#include <cctype>

namespace lpe::detail {

namespace {

Diagnostic error(ErrorKind kind,
                 std::string message,
                 SourceSpan span,
                 std::vector<std::string> notes = {}) {
    return Diagnostic{Severity::Error, kind, std::move(message), span, std::move(notes)};
}

bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

// Notes for letters people bring from other renderers' syntaxes.
std::vector<std::string> notes_for_unknown(char c) {
    switch (c) {
        case 'E':
            return {
                "the camera is 'C': expressions read from the camera to the emitter, as in C.*L"};
        case 'A':
            return {"albedo ('A' in Arnold) is not a light path event here"};
        case 'U':
            return {"'U' is not an event; write a label in quotes, as in 'myLabel'"};
        case '"':
            return {"labels are quoted with single quotes: 'name'"};
        default:
            return {
                "events are C R T V L O B, scattering types D G S s; labels go in single "
                "quotes"};
    }
}

// Reads the count of {n}, {n,} or {n,m} starting at the '{' at `open`.
Expected<Token> read_repeat(std::string_view source, std::size_t open) {
    std::size_t i = open + 1;
    auto skip_space = [&] {
        while (i < source.size() && is_space(source[i])) {
            ++i;
        }
    };
    auto read_number = [&](int& value) -> std::optional<Diagnostic> {
        skip_space();
        if (i >= source.size()) {
            return error(ErrorKind::UnclosedBracket, "'{' is never closed", {open, 1},
                         {"expected '}' before the end of the expression"});
        }
        if (!std::isdigit(static_cast<unsigned char>(source[i]))) {
            return error(ErrorKind::BadRepeatCount,
                         std::string("expected a count in '{...}', found '") + source[i] + "'",
                         {i, 1}, {"counted repeats are {n}, {n,} and {n,m}"});
        }
        const std::size_t start = i;
        long long number = 0;
        while (i < source.size() && std::isdigit(static_cast<unsigned char>(source[i]))) {
            number = std::min<long long>(number * 10 + (source[i] - '0'), 1'000'000'000LL);
            ++i;
        }
        if (number > kMaxRepeatCount) {
            return error(ErrorKind::BadRepeatCount,
                         "count " + std::string(source.substr(start, i - start))
                             + " is above the limit of " + std::to_string(kMaxRepeatCount),
                         {start, i - start});
        }
        value = int(number);
        return std::nullopt;
    };

    Token token;
    token.kind = TokenKind::Repeat;
    if (auto failure = read_number(token.min)) {
        return *failure;
    }
    token.max = token.min;
    skip_space();
    if (i < source.size() && source[i] == ',') {
        ++i;
        skip_space();
        if (i < source.size() && source[i] == '}') {
            token.max = -1;
        } else if (auto failure = read_number(token.max)) {
            return *failure;
        }
        skip_space();
    }
    if (i >= source.size()) {
        return error(ErrorKind::UnclosedBracket, "'{' is never closed", {open, 1},
                     {"expected '}' before the end of the expression"});
    }
    if (source[i] != '}') {
        return error(ErrorKind::BadRepeatCount,
                     std::string("expected '}' or ',' in a count, found '") + source[i] + "'",
                     {i, 1}, {"counted repeats are {n}, {n,} and {n,m}"});
    }
    token.span = {open, i + 1 - open};
    token.text = std::string(source.substr(open, i + 1 - open));
    if (token.max >= 0 && token.max < token.min) {
        return error(ErrorKind::BadRepeatCount,
                     token.text + " asks for at least " + std::to_string(token.min)
                         + " and at most " + std::to_string(token.max) + " repetitions",
                     token.span);
    }
    return token;
}

}  // namespace

Expected<std::vector<Token>> tokenize(std::string_view source) {
    std::vector<Token> tokens;
    std::size_t i = 0;
    while (i < source.size()) {
        const char c = source[i];
        if (is_space(c)) {
            ++i;
            continue;
        }
        Token token;
        token.span = {i, 1};
        token.text = std::string(1, c);
        if (event_from_letter(c)) {
            token.kind = TokenKind::Event;
        } else if (scatter_from_letter(c)) {
            token.kind = TokenKind::Scatter;
        } else if (c == '\'') {
            // A label runs to the next quote; anything but a quote may be in it.
            const std::size_t close = source.find('\'', i + 1);
            if (close == std::string_view::npos) {
                return error(ErrorKind::UnclosedBracket, "the quote ' is never closed", {i, 1},
                             {"expected a closing ' before the end of the expression"});
            }
            if (close == i + 1) {
                return error(ErrorKind::EmptyGroup, "empty label ''", {i, 2});
            }
            token.kind = TokenKind::Label;
            token.text = std::string(source.substr(i + 1, close - i - 1));
            token.span = {i, close + 1 - i};
        } else if (c == '[') {
            // "[^" opens a negated set, with or without spaces between.
            std::size_t j = i + 1;
            while (j < source.size() && is_space(source[j])) {
                ++j;
            }
            if (j < source.size() && source[j] == '^') {
                token.kind = TokenKind::LBracketNot;
                token.span = {i, j + 1 - i};
                token.text = "[^";
            } else {
                token.kind = TokenKind::LBracket;
            }
        } else if (c == '{') {
            auto repeat = read_repeat(source, i);
            if (!repeat) {
                return repeat.errors();
            }
            token = std::move(repeat).value();
        } else {
            switch (c) {
                case '.':
                    token.kind = TokenKind::Dot;
                    break;
                case '<':
                    token.kind = TokenKind::LAngle;
                    break;
                case '>':
                    token.kind = TokenKind::RAngle;
                    break;
                case ']':
                    token.kind = TokenKind::RBracket;
                    break;
                case '(':
                    token.kind = TokenKind::LParen;
                    break;
                case ')':
                    token.kind = TokenKind::RParen;
                    break;
                case '?':
                    token.kind = TokenKind::Question;
                    break;
                case '*':
                    token.kind = TokenKind::Star;
                    break;
                case '+':
                    token.kind = TokenKind::Plus;
                    break;
                case '|':
                    token.kind = TokenKind::Pipe;
                    break;
                case '&':
                    token.kind = TokenKind::Amp;
                    break;
                case '-':
                    token.kind = TokenKind::Minus;
                    break;
                case '^':
                    token.kind = TokenKind::Caret;
                    break;
                case '}':
                    return error(ErrorKind::UnmatchedBracket, "'}' without a matching '{'", {i, 1});
                default: {
                    // Report the whole character, UTF-8 sequence included.
                    std::size_t length = 1;
                    while (i + length < source.size()
                           && (static_cast<unsigned char>(source[i + length]) & 0xC0) == 0x80) {
                        ++length;
                    }
                    return error(ErrorKind::UnknownSymbol,
                                 "'" + std::string(source.substr(i, length))
                                     + "' is not part of the expression language",
                                 {i, length}, notes_for_unknown(c));
                }
            }
        }
        i = token.span.offset + token.span.length;
        tokens.push_back(std::move(token));
    }
    Token end;
    end.kind = TokenKind::End;
    end.span = {source.size(), 0};
    tokens.push_back(std::move(end));
    return tokens;
}

std::string describe(const Token& token) {
    switch (token.kind) {
        case TokenKind::End:
            return "the end of the expression";
        case TokenKind::Label:
            return "label '" + token.text + "'";
        default:
            return "'" + token.text + "'";
    }
}

}  // namespace lpe::detail
