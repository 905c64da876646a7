// Signatures stored as a prefix trie (node = parent + vertex kind), and the one-pass evaluation
// of many expressions over every node: state[node] = next[state[parent]][kind[node]].
#pragma once

#include "lpe/alphabet.h"
#include "lpe/automaton.h"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace lpe {

/// Nodes are numbered in insertion order, so every parent precedes its children. Node 0 is the
/// root (the empty signature). Not thread-safe for writes.
class SignatureTrie {
public:
    using NodeId = std::uint32_t;
    using KindId = VertexKindTable::KindId;
    static constexpr NodeId kRoot = 0;

    SignatureTrie();

    /// The node of `signature`, adding the missing nodes.
    NodeId insert(const KindId* signature, std::size_t length);
    NodeId insert(const std::vector<KindId>& signature) {
        return insert(signature.data(), signature.size());
    }
    /// The child of `parent` along `kind`, adding it if new.
    NodeId child(NodeId parent, KindId kind);

    std::size_t size() const { return m_parent.size(); }
    NodeId parent(NodeId node) const { return m_parent[node]; }
    KindId kind(NodeId node) const { return m_kind[node]; }

private:
    std::vector<NodeId> m_parent;
    std::vector<KindId> m_kind;
    std::unordered_map<std::uint64_t, NodeId> m_children;
};

/// Runs every DFA over every node in one pass. Returns, for node n and expression e,
/// accepted[n * dfas.size() + e]: whether the signature ending at n matches e.
std::vector<std::uint8_t> evaluate(const SignatureTrie& trie,
                                   const std::vector<const KindDfa*>& dfas);

}  // namespace lpe
