// The parser for light path expressions in V-Ray syntax (OSL-compatible where they agree).
//
// Grammar, loosest binding first. Whitespace outside labels is ignored.
//
//   expression  := set_expr END
//   set_expr    := and_expr (('|' | '-') and_expr)*   '|' and '-' may not mix at one level
//   and_expr    := sequence ('&' sequence)*
//   sequence    := unary+                              concatenation
//   unary       := '^' unary | repeated                complement (of vertex sequences)
//   repeated    := item quantifier?                    one quantifier at most
//   quantifier  := '?' | '*' | '+' | '{' n '}' | '{' n ',' '}' | '{' n ',' m '}'
//   item        := '(' set_expr ')' | vertex label_item*
//   vertex      := event | scatter | '.' | tuple | set | label_item
//   label_item  := label | '[' label+ ']' | '[^' label+ ']'
//   tuple       := '<' event_slot? scatter_slot? label_slot* '>'
//   event_slot  := event | '.' | '[' event+ ']' | '[^' event+ ']'
//   scatter_slot:= scatter | '.' | '[' scatter+ ']' | '[^' scatter+ ']'
//   label_slot  := label_item | '.'
//   set         := '[' member+ ']' | '[^' member+ ']'   a negated set lists one kind only
//   member      := event | scatter | label | tuple       (no tuples in a negated set)
//   event       := 'C' | 'R' | 'T' | 'V' | 'L' | 'O' | 'B'
//   scatter     := 'D' | 'G' | 'S' | 's'
//   label       := "'" any characters but "'" "'"
//
// Rules the grammar alone does not say:
// - A bare event letter X is <X.>, a bare scattering letter Y is <.Y>, '.' is any one vertex.
// - A label item right after a vertex qualifies that vertex: R'1' is <R.'1'>, .'m1'+ is
//   (<..'m1'>)+. Anywhere else (start of a sequence, after '(', '|' or a quantifier) a label
//   item is a vertex of its own: C[GD]+'wall'L.
// - Labels match order-free: 'cube' is an object label, 'm1' a material label (or an object
//   labelled m1), 'mcoat' and 'msheen' the reserved lobe labels. [^'1''2'] accepts unlabelled
//   vertices.
// - Counted repeats go up to kMaxRepeatCount; {0} is the empty sequence.
// - The complement ^e is taken over all vertex sequences; every whole expression is read inside
//   the well-formed paths (C, then R/T/V vertices, then one L/O/B), so ^e at the top level is
//   "every path e does not match".
//
// Examples (each one parsed by parser_test.cpp): C.*  CRL  C<R.>L  CR.+L  CR?L  C<RD>L
// C<R[GS]>L  C<RD'1'>L  C<RD[^'1']>L  C<RD>(.+L|.*[OB])  C<T[GS]>+<RD>L  C.'cube'.*
// C.[^'m1'].*  CR[^'1''2'].+L  (C.*)-(C.'mcoat'.*)  C<R[GS]'m1'>.'m1'+L  C<RD>.{2}L
// (C<RD>.*O)|(CO)  C<RD>(.+L|.*[OB])-(C<RD>.*B)  C[<L.>O]  ^(C<RD>.*) & C.*L
#pragma once

#include "lpe/diagnostic.h"
#include "lpe/expression.h"

#include <string_view>

namespace lpe {

constexpr int kMaxRepeatCount = 256;

/// Parses `source`. On failure, one error diagnostic whose span points at the start of the
/// offending token (at the opener for an unclosed bracket). On success, warnings() lists items
/// that can match no vertex (<VD>).
Expected<Expression> parse_expression(std::string_view source);

}  // namespace lpe
