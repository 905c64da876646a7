// The signature trie and the one-pass evaluation of many DFAs over it.
#include "lpe/trie.h"

namespace lpe {

SignatureTrie::SignatureTrie() {
    m_parent.push_back(kRoot);
    m_kind.push_back(0);
}

SignatureTrie::NodeId SignatureTrie::child(NodeId parent, KindId kind) {
    const std::uint64_t key = (std::uint64_t(parent) << 16) | kind;
    auto [it, inserted] = m_children.try_emplace(key, NodeId(m_parent.size()));
    if (inserted) {
        m_parent.push_back(parent);
        m_kind.push_back(kind);
    }
    return it->second;
}

SignatureTrie::NodeId SignatureTrie::insert(const KindId* signature, std::size_t length) {
    NodeId node = kRoot;
    for (std::size_t i = 0; i < length; ++i) {
        node = child(node, signature[i]);
    }
    return node;
}

std::vector<std::uint8_t> evaluate(const SignatureTrie& trie,
                                   const std::vector<const KindDfa*>& dfas) {
    // Parents precede children, so one forward pass sees every parent state before it is used.
    const std::size_t e = dfas.size();
    const std::size_t n = trie.size();
    std::vector<KindDfa::State> state(n * e);
    std::vector<std::uint8_t> accepted(n * e);
    for (std::size_t j = 0; j < e; ++j) {
        state[j] = dfas[j]->start();
        accepted[j] = dfas[j]->accepting(state[j]);
    }
    for (std::size_t node = 1; node < n; ++node) {
        const std::size_t parent = trie.parent(SignatureTrie::NodeId(node));
        const VertexKindTable::KindId kind = trie.kind(SignatureTrie::NodeId(node));
        for (std::size_t j = 0; j < e; ++j) {
            const KindDfa::State s = dfas[j]->next(state[parent * e + j], kind);
            state[node * e + j] = s;
            accepted[node * e + j] = dfas[j]->accepting(s);
        }
    }
    return accepted;
}

}  // namespace lpe
