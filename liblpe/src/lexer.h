// Tokens of the expression language (private to the parser).
#pragma once

#include "lpe/diagnostic.h"

#include <string>
#include <string_view>
#include <vector>

namespace lpe::detail {

enum class TokenKind {
    Event,        ///< C R T V L O B (text holds the letter)
    Scatter,      ///< D G S s
    Dot,          ///< .
    Label,        ///< 'text' (text holds the label without quotes)
    LAngle,       ///< <
    RAngle,       ///< >
    LBracket,     ///< [
    LBracketNot,  ///< [^ (whitespace allowed between)
    RBracket,     ///< ]
    LParen,       ///< (
    RParen,       ///< )
    Question,     ///< ?
    Star,         ///< *
    Plus,         ///< +
    Repeat,       ///< {n} {n,} {n,m}
    Pipe,         ///< |
    Amp,          ///< &
    Minus,        ///< -
    Caret,        ///< ^
    End,          ///< end of input (span at the end, length 0)
};

struct Token {
    TokenKind kind = TokenKind::End;
    SourceSpan span;
    std::string text;
    int min = 0;  ///< Repeat only
    int max = 0;  ///< Repeat only; -1 unbounded
};

/// Splits `source` into tokens, ending with End. Fails on the first character that starts no
/// token, an unclosed label or count, or a malformed count.
Expected<std::vector<Token>> tokenize(std::string_view source);

/// How a token reads in a message: "'('", "label 'cube'", "the end of the expression".
std::string describe(const Token& token);

}  // namespace lpe::detail
