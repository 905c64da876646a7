// The path log's key: what it keeps of a path signature so that entries per pixel stay bounded
// however many samples are taken, and the certified evaluation of expressions over such keys.
//
// A signature C v1 ... vn E is kept exactly when n <= K + 1. Otherwise the key holds the first
// K scattering vertices exactly, the last one exactly, the emitter exactly, and only the *set*
// of kinds and the *length* of what lies between (DESIGN.md, "The path log"). A key therefore
// stands for every signature that shares those parts; an expression is certain about a key when
// it accepts all of them or rejects all of them, and ambiguous otherwise.
#pragma once

#include "lpe/alphabet.h"
#include "lpe/automaton.h"

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

namespace lpe {

using KindId = VertexKindTable::KindId;

struct PathKey {
    std::vector<KindId> prefix;  ///< the first scattering vertices, exactly (all when exact)
    std::vector<KindId> middle;  ///< distinct kinds between prefix and last, sorted
    std::uint16_t middle_length = 0;
    std::int32_t last = -1;  ///< the last scattering vertex; -1 for an exact key
    KindId emitter = 0;

    bool exact() const { return last < 0; }
    friend bool operator==(const PathKey& a, const PathKey& b) {
        return a.prefix == b.prefix && a.middle == b.middle && a.middle_length == b.middle_length
               && a.last == b.last && a.emitter == b.emitter;
    }
};

/// The key of the signature C scattering[0..n) emitter with prefix length `k`.
PathKey make_key(const KindId* scattering, std::size_t n, KindId emitter, int k);

/// A compact byte encoding (the log's key table stores it), and back. decode() returns false on
/// malformed bytes.
std::string encode_key(const PathKey& key);
/// The same into `out`, reusing its storage.
void encode_key(const PathKey& key, std::string& out);
/// encode_key(make_key(...)) without building the key: what the renderer calls per
/// contribution. `scratch` holds the middle while it is sorted.
void encode_signature_key(const KindId* scattering,
                          std::size_t n,
                          KindId emitter,
                          int k,
                          std::vector<KindId>& scratch,
                          std::string& out);
bool decode_key(std::string_view bytes, PathKey& key);

/// How an expression relates to a key.
enum class Verdict : std::uint8_t { No, Yes, Ambiguous };

/// Certifies keys against one automaton bound to the log's kinds. The middle is followed
/// exactly, remembering which of its kinds have occurred, when it has at most kExactMiddleKinds
/// kinds; beyond that, the sound over-approximation "any word over those kinds" is used (it can
/// only turn a certain verdict into Ambiguous, never into a wrong one). Not thread-safe (memo).
class KeyEvaluator {
public:
    static constexpr std::size_t kExactMiddleKinds = 10;

    KeyEvaluator(const KindDfa& dfa, KindId camera) : m_dfa(dfa), m_camera(camera) {}
    Verdict verdict(const PathKey& key);

private:
    const KindDfa& m_dfa;
    KindId m_camera;
    // The states a middle (start, kinds, length) can end in. Transparent comparison: a lookup
    // compares against the key's own fields and copies nothing.
    std::map<std::tuple<KindDfa::State, std::vector<KindId>, std::uint16_t>,
             std::vector<KindDfa::State>,
             std::less<>>
        m_middle_memo;
    /// A reference into the memo, valid as long as the evaluator.
    const std::vector<KindDfa::State>& reachable(KindDfa::State from,
                                                 const std::vector<KindId>& kinds,
                                                 std::uint16_t length);
};

}  // namespace lpe
