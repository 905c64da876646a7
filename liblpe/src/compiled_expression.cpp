// Compiling an expression once, and binding its DFA to the vertex kinds of a log.
#include "lpe/automaton.h"
#include "lpe/parser.h"

#include <algorithm>

namespace lpe {

KindDfa::KindDfa(std::size_t kind_count,
                 State start,
                 std::vector<State> next,
                 std::vector<bool> accept)
    : m_kinds(kind_count),
      m_start(start),
      m_next(std::move(next)),
      m_accept(accept.begin(), accept.end()) {
    LPE_CHECK_EQ(m_next.size(), m_accept.size() * m_kinds);
}

bool KindDfa::accepts(const std::vector<VertexKindTable::KindId>& signature) const {
    State s = m_start;
    for (VertexKindTable::KindId kind : signature) {
        s = next(s, kind);
    }
    return accepting(s);
}

CompiledExpression::CompiledExpression(Expression expression, LetterClasses classes, Dfa dfa)
    : m_expression(std::move(expression)), m_classes(std::move(classes)), m_dfa(std::move(dfa)) {}

Expected<CompiledExpression> CompiledExpression::compile(std::string_view source,
                                                         std::size_t max_states) {
    Expected<Expression> parsed = parse_expression(source);
    if (!parsed) {
        return parsed.errors();
    }
    std::vector<Diagnostic> warnings = parsed.warnings();
    Expected<CompiledExpression> compiled = compile(std::move(parsed).value(), max_states);
    if (compiled) {
        compiled.warnings() = std::move(warnings);
    }
    return compiled;
}

Expected<CompiledExpression> CompiledExpression::compile(Expression expression,
                                                         std::size_t max_states) {
    // Classes over every vertex any log could hold, so that bind() finds each kind's class.
    std::vector<const VertexPredicate*> leaves;
    collect_predicates(expression.root, leaves);
    std::vector<VertexPredicate> predicates;
    for (const VertexPredicate* p : leaves) {
        if (std::find(predicates.begin(), predicates.end(), *p) == predicates.end()) {
            predicates.push_back(*p);
        }
    }
    LetterClasses classes(
        enumerate_vertices(mentioned_labels(expression.root), VertexUniverse::Any),
        std::move(predicates));
    Expected<Dfa> dfa = compile_tree(expression.root, classes, max_states);
    if (!dfa) {
        return dfa.errors();
    }
    return CompiledExpression(std::move(expression), std::move(classes), std::move(dfa).value());
}

bool CompiledExpression::matches(const Path& path) const {
    Dfa::State s = m_dfa.start();
    for (const Vertex& v : path) {
        const int cls = m_classes.class_of(v);
        LPE_CHECK(cls >= 0);
        s = m_dfa.next(s, std::size_t(cls));
    }
    return m_dfa.accepting(s);
}

KindDfa CompiledExpression::bind(const VertexKindTable& kinds) const {
    // Each kind becomes a column: the column of its class in the class DFA.
    const std::size_t n = kinds.size();
    std::vector<std::size_t> class_of_kind(n);
    for (std::size_t k = 0; k < n; ++k) {
        const int cls = m_classes.class_of(kinds[VertexKindTable::KindId(k)]);
        LPE_CHECK(cls >= 0);
        class_of_kind[k] = std::size_t(cls);
    }
    std::vector<KindDfa::State> table(m_dfa.state_count() * n);
    std::vector<bool> accept(m_dfa.state_count());
    for (std::size_t s = 0; s < m_dfa.state_count(); ++s) {
        accept[s] = m_dfa.accepting(Dfa::State(s));
        for (std::size_t k = 0; k < n; ++k) {
            table[s * n + k] = m_dfa.next(Dfa::State(s), class_of_kind[k]);
        }
    }
    return KindDfa(n, m_dfa.start(), std::move(table), std::move(accept));
}

}  // namespace lpe
