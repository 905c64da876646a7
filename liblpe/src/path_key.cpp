// Path keys: construction, byte encoding, and certified verdicts.
#include "lpe/path_key.h"

#include <algorithm>
#include <set>

namespace lpe {

PathKey make_key(const KindId* scattering, std::size_t n, KindId emitter, int k) {
    PathKey key;
    key.emitter = emitter;
    const auto prefix = std::size_t(std::max(k, 0));
    if (n <= prefix + 1) {
        key.prefix.assign(scattering, scattering + n);
        return key;
    }
    key.prefix.assign(scattering, scattering + prefix);
    key.last = scattering[n - 1];
    key.middle.assign(scattering + prefix, scattering + n - 1);
    std::sort(key.middle.begin(), key.middle.end());
    key.middle.erase(std::unique(key.middle.begin(), key.middle.end()), key.middle.end());
    key.middle_length = std::uint16_t(n - 1 - prefix);
    return key;
}

namespace {

void put16(std::string& out, std::uint32_t v) {
    out += char(v & 0xFF);
    out += char((v >> 8) & 0xFF);
}

bool get16(std::string_view in, std::size_t& at, std::uint32_t& v) {
    if (at + 2 > in.size()) {
        return false;
    }
    v = std::uint32_t(std::uint8_t(in[at])) | (std::uint32_t(std::uint8_t(in[at + 1])) << 8);
    at += 2;
    return true;
}

}  // namespace

// Layout (little-endian 16-bit fields): prefix count, prefix kinds, middle count, middle kinds,
// middle length, last + 1 (0: exact), emitter.
std::string encode_key(const PathKey& key) {
    std::string out;
    encode_key(key, out);
    return out;
}

void encode_key(const PathKey& key, std::string& out) {
    out.clear();
    put16(out, std::uint32_t(key.prefix.size()));
    for (KindId k : key.prefix) {
        put16(out, k);
    }
    put16(out, std::uint32_t(key.middle.size()));
    for (KindId k : key.middle) {
        put16(out, k);
    }
    put16(out, key.middle_length);
    put16(out, std::uint32_t(key.last + 1));
    put16(out, key.emitter);
}

void encode_signature_key(const KindId* scattering,
                          std::size_t n,
                          KindId emitter,
                          int k,
                          std::vector<KindId>& scratch,
                          std::string& out) {
    out.clear();
    const auto prefix = std::size_t(std::max(k, 0));
    const bool exact = n <= prefix + 1;
    const std::size_t kept = exact ? n : prefix;
    put16(out, std::uint32_t(kept));
    for (std::size_t i = 0; i < kept; ++i) {
        put16(out, scattering[i]);
    }
    if (exact) {
        put16(out, 0);  // no middle
        put16(out, 0);  // middle length
        put16(out, 0);  // no last vertex
    } else {
        scratch.assign(scattering + prefix, scattering + n - 1);
        std::sort(scratch.begin(), scratch.end());
        scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
        put16(out, std::uint32_t(scratch.size()));
        for (KindId kind : scratch) {
            put16(out, kind);
        }
        put16(out, std::uint32_t(n - 1 - prefix));
        put16(out, std::uint32_t(scattering[n - 1]) + 1);
    }
    put16(out, emitter);
}

bool decode_key(std::string_view bytes, PathKey& key) {
    std::size_t at = 0;
    std::uint32_t n = 0, v = 0;
    key = PathKey{};
    if (!get16(bytes, at, n)) {
        return false;
    }
    key.prefix.reserve(std::min<std::size_t>(n, bytes.size() / 2));  // one allocation per key
    for (std::uint32_t i = 0; i < n; ++i) {
        if (!get16(bytes, at, v)) {
            return false;
        }
        key.prefix.push_back(KindId(v));
    }
    if (!get16(bytes, at, n)) {
        return false;
    }
    key.middle.reserve(std::min<std::size_t>(n, bytes.size() / 2));
    for (std::uint32_t i = 0; i < n; ++i) {
        if (!get16(bytes, at, v)) {
            return false;
        }
        key.middle.push_back(KindId(v));
    }
    std::uint32_t length = 0, last = 0, emitter = 0;
    if (!get16(bytes, at, length) || !get16(bytes, at, last) || !get16(bytes, at, emitter)
        || at != bytes.size()) {
        return false;
    }
    key.middle_length = std::uint16_t(length);
    key.last = std::int32_t(last) - 1;
    key.emitter = KindId(emitter);
    // A summarised key has a middle of at least one vertex drawn from its kinds.
    const bool consistent = key.exact()
                                ? (key.middle.empty() && key.middle_length == 0)
                                : (!key.middle.empty() && key.middle_length >= key.middle.size()
                                   && std::is_sorted(key.middle.begin(), key.middle.end()));
    return consistent;
}

const std::vector<KindDfa::State>& KeyEvaluator::reachable(KindDfa::State from,
                                                           const std::vector<KindId>& kinds,
                                                           std::uint16_t length) {
    if (auto it = m_middle_memo.find(std::tie(from, kinds, length)); it != m_middle_memo.end()) {
        return it->second;
    }
    std::vector<KindDfa::State> out;
    if (kinds.size() <= kExactMiddleKinds) {
        // Exact: words of the given length over the kinds in which every kind occurs. The
        // frontier holds (state, mask of kinds seen).
        const std::uint32_t all = (1u << kinds.size()) - 1;
        std::set<std::pair<KindDfa::State, std::uint32_t>> frontier{{from, 0}};
        for (std::uint16_t step = 0; step < length; ++step) {
            std::set<std::pair<KindDfa::State, std::uint32_t>> next;
            for (const auto& [s, mask] : frontier) {
                for (std::size_t i = 0; i < kinds.size(); ++i) {
                    next.emplace(m_dfa.next(s, kinds[i]), mask | (1u << i));
                }
            }
            frontier = std::move(next);
        }
        std::set<KindDfa::State> states;
        for (const auto& [s, mask] : frontier) {
            if (mask == all) {
                states.insert(s);
            }
        }
        out.assign(states.begin(), states.end());
    } else {
        // Sound over-approximation: any word of the length over the kinds.
        std::set<KindDfa::State> frontier{from};
        for (std::uint16_t step = 0; step < length; ++step) {
            std::set<KindDfa::State> next;
            for (KindDfa::State s : frontier) {
                for (KindId k : kinds) {
                    next.insert(m_dfa.next(s, k));
                }
            }
            frontier = std::move(next);
        }
        out.assign(frontier.begin(), frontier.end());
    }
    return m_middle_memo.emplace(std::make_tuple(from, kinds, length), std::move(out))
        .first->second;
}

Verdict KeyEvaluator::verdict(const PathKey& key) {
    KindDfa::State s = m_dfa.next(m_dfa.start(), m_camera);
    for (KindId k : key.prefix) {
        s = m_dfa.next(s, k);
    }
    if (key.exact()) {
        return m_dfa.accepting(m_dfa.next(s, key.emitter)) ? Verdict::Yes : Verdict::No;
    }
    bool any_yes = false, any_no = false;
    for (KindDfa::State m : reachable(s, key.middle, key.middle_length)) {
        const KindDfa::State end = m_dfa.next(m_dfa.next(m, KindId(key.last)), key.emitter);
        (m_dfa.accepting(end) ? any_yes : any_no) = true;
    }
    if (any_yes && any_no) {
        return Verdict::Ambiguous;
    }
    return any_yes ? Verdict::Yes : Verdict::No;
}

}  // namespace lpe
