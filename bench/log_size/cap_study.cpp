// What a coarser key would save and what it would make ambiguous, simulated on an exact log
// (K >= max depth): each signature re-keyed with DESIGN.md's key at prefix length K, and its
// middle length kept exactly only below a cap L ("L or more" from there on). docs/pathlog.md 6.
//
//   cap_study EXPRESSIONS.txt EXACT.lpl OUT_DIR K:L...     (L = "-": no cap; one CSV row each)
//
// For each K:L it counts the entries per pixel, writes the re-keyed log to OUT_DIR for its bytes
// (a capped key is stored with its length's top bit set: the file is for its size only), and
// certifies every expression of the file against the capped keys. A capped key stands for every
// middle length from L to the longest the render can hold, max_depth - K - 1, so it is certain
// when the design key is certain, with one verdict, at each of those lengths: sound for this
// log's depth, which no path exceeds.
#include "lpe/path_log.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace lpe;

constexpr int kNoCap = -1;
constexpr std::uint16_t kCappedBit = 0x8000;

struct Rekeyed {
    PathKey key;
    bool at_least = false;  ///< the middle has key.middle_length vertices or more
};

Rekeyed rekey(const PathKey& exact, int k, int cap) {
    Rekeyed r{make_key(exact.prefix.data(), exact.prefix.size(), exact.emitter, k), false};
    if (cap != kNoCap && !r.key.exact() && r.key.middle_length >= cap) {
        r.key.middle_length = std::uint16_t(cap);
        r.at_least = true;
    }
    return r;
}

Verdict certify(KeyEvaluator& evaluator, const Rekeyed& r, int longest_middle) {
    if (!r.at_least) {
        return evaluator.verdict(r.key);
    }
    PathKey key = r.key;
    const int shortest = std::max<int>(r.key.middle_length, int(r.key.middle.size()));
    Verdict verdict = Verdict::Ambiguous;
    for (int length = shortest; length <= longest_middle; ++length) {
        key.middle_length = std::uint16_t(length);
        const Verdict v = evaluator.verdict(key);
        if (v == Verdict::Ambiguous || (length > shortest && v != verdict)) {
            return Verdict::Ambiguous;
        }
        verdict = v;
    }
    return verdict;
}

struct NamedExpression {
    std::string name, source;
};

std::vector<NamedExpression> read_expressions(const std::string& path) {
    std::vector<NamedExpression> out;
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) {
        const std::size_t eq = line.find('=');
        if (line.empty() || line[0] == '#' || eq == std::string::npos) {
            continue;
        }
        auto trim = [](std::string s) {
            s.erase(0, s.find_first_not_of(' '));
            s.erase(s.find_last_not_of(' ') + 1);
            return s;
        };
        out.push_back({trim(line.substr(0, eq)), trim(line.substr(eq + 1))});
    }
    return out;
}

// One K:L configuration: the re-keyed log (written for its size) and the ambiguous expressions.
void study(const PathLog& exact,
           const std::vector<NamedExpression>& expressions,
           const std::vector<KindDfa>& dfas,
           int k,
           int cap,
           const std::string& out_dir) {
    // Re-key: ids by first appearance over the exact keys.
    std::map<std::string, std::uint32_t> ids;
    std::vector<Rekeyed> keys;
    std::vector<std::uint32_t> id_of_exact(exact.keys.size());
    for (std::size_t e = 0; e < exact.keys.size(); ++e) {
        const Rekeyed r = rekey(exact.keys[e], k, cap);
        const std::string bytes = encode_key(r.key) + (r.at_least ? "+" : "=");
        const auto [at, added] = ids.emplace(bytes, std::uint32_t(keys.size()));
        if (added) {
            keys.push_back(r);
        }
        id_of_exact[e] = at->second;
    }
    PathLog log;
    log.info = exact.info;
    log.info.prefix_length = k;
    log.alpha = exact.alpha;
    for (const Rekeyed& r : keys) {
        PathKey stored = r.key;
        stored.middle_length |= r.at_least ? kCappedBit : 0;
        log.keys.push_back(stored);
    }
    std::vector<double> key_energy(keys.size(), 0.0);
    log.offsets.push_back(0);
    std::vector<std::uint64_t> counts;
    for (std::size_t p = 0; p + 1 < exact.offsets.size(); ++p) {
        std::map<std::uint32_t, LogValue> pixel;
        for (std::uint64_t e = exact.offsets[p]; e < exact.offsets[p + 1]; ++e) {
            const std::uint32_t id = id_of_exact[exact.entry_keys[e]];
            LogValue& sum = pixel[id];
            const LogValue& v = exact.entry_values[e];
            sum.r += v.r, sum.g += v.g, sum.b += v.b;
            key_energy[id] += luminance(v);
        }
        for (const auto& [id, value] : pixel) {
            log.entry_keys.push_back(id);
            log.entry_values.push_back(value);
        }
        log.offsets.push_back(log.entry_keys.size());
        counts.push_back(pixel.size());
    }
    std::sort(counts.begin(), counts.end());
    const std::string file = out_dir + "/cap_k" + std::to_string(k) + "_l"
                             + (cap == kNoCap ? std::string("none") : std::to_string(cap)) + ".lpl";
    const std::vector<Diagnostic> errors = write_path_log(log, file, 1);
    const double bytes = errors.empty() ? double(std::filesystem::file_size(file)) : -1;
    std::filesystem::remove(file);

    // Certify every expression over the keys that carry energy.
    double total = 0;
    for (double e : key_energy) {
        total += e;
    }
    const int longest_middle = exact.info.max_depth - k - 1;
    std::ostringstream ambiguous;
    for (std::size_t x = 0; x < dfas.size(); ++x) {
        KeyEvaluator evaluator(dfas[x], exact.info.camera);
        double energy = 0;
        std::size_t count = 0;
        for (std::size_t id = 0; id < keys.size(); ++id) {
            if (certify(evaluator, keys[id], longest_middle) == Verdict::Ambiguous) {
                energy += key_energy[id];
                ++count;
            }
        }
        if (count > 0) {
            ambiguous << expressions[x].name << " (" << count << " keys, " << energy / total
                      << " of the energy) ";
        }
    }
    const double pixels = double(counts.size());
    std::printf("%s,%d,%d,%s,%zu,%.2f,%llu,%llu,%.1f,\"%s\"\n", exact.info.scene.c_str(),
                exact.info.max_depth, k, cap == kNoCap ? "none" : std::to_string(cap).c_str(),
                keys.size(), double(log.entry_keys.size()) / pixels,
                (unsigned long long)counts[std::min(counts.size() - 1, counts.size() * 95 / 100)],
                (unsigned long long)counts.back(), bytes / pixels, ambiguous.str().c_str());
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 5) {
        std::fprintf(stderr, "usage: cap_study EXPRESSIONS.txt EXACT.lpl OUT_DIR K:L...\n");
        return 2;
    }
    Expected<PathLog> exact = read_path_log(argv[2]);
    if (!exact) {
        std::fprintf(stderr, "cap_study: %s\n", exact.errors().front().message.c_str());
        return 2;
    }
    if (exact->info.prefix_length < exact->info.max_depth) {
        std::fprintf(stderr, "cap_study: %s is not an exact log (K %d < max depth %d)\n", argv[2],
                     exact->info.prefix_length, exact->info.max_depth);
        return 2;
    }
    const std::vector<NamedExpression> expressions = read_expressions(argv[1]);
    std::vector<CompiledExpression> compiled;
    std::vector<KindDfa> dfas;
    for (const NamedExpression& e : expressions) {
        Expected<CompiledExpression> c = CompiledExpression::compile(e.source);
        if (!c) {
            std::fprintf(stderr, "cap_study: %s: %s\n", e.name.c_str(),
                         c.errors().front().message.c_str());
            return 2;
        }
        dfas.push_back(c->bind(exact->info.kinds));
    }
    std::printf(
        "scene,max_depth,k,cap,keys,entries_mean,entries_p95,entries_max,bytes_per_pixel,"
        "ambiguous\n");
    for (int a = 4; a < argc; ++a) {
        int k = 0;
        char cap[16] = {};
        if (std::sscanf(argv[a], "%d:%15s", &k, cap) != 2 || k < 0) {
            std::fprintf(stderr, "cap_study: expected K:L or K:-, got '%s'\n", argv[a]);
            return 2;
        }
        study(*exact, expressions, dfas, k, cap[0] == '-' ? kNoCap : std::atoi(cap), argv[3]);
    }
    return 0;
}
