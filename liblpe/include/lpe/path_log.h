// The path log: for every pixel of a render, the summed RGB of each distinct path key, with the
// tables that give the keys meaning. Written by lpe-render --log, read by lpe-comp; the file
// format is in docs/pathlog.md.
#pragma once

#include "lpe/alphabet.h"
#include "lpe/diagnostic.h"
#include "lpe/log_precision.h"
#include "lpe/log_value.h"
#include "lpe/path_key.h"
#include "lpe/path_key_cache.h"
#include "lpe/progress.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace lpe {

/// Russian roulette's first vertex in a log whose INFO does not state it (docs/pathlog.md 3.4):
/// 5, the renderer's fixed value from commit da063c4 until it became a setting. A log states the
/// start only when it differs, so that a default render writes the bytes it wrote before.
constexpr int kUnstatedRouletteStart = 5;
/// Every version-1 log is older than commit da063c4 and was rendered with roulette from vertex 3.
constexpr int kVersion1RouletteStart = 3;

/// The start a render actually runs: one past the deepest vertex means no roulette, and every
/// later start is the same render, so a log or an EXR states it as max_depth + 1.
constexpr int effective_roulette_start(int start, int max_depth) {
    return std::min(start, max_depth + 1);
}

/// What a log describes: the shot, the render settings and the vertex kinds.
struct PathLogInfo {
    int width = 0, height = 0;           ///< the full frame
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< the rendered window [x0, x1) x [y0, y1)
    int sample_begin = 0, sample_end = 0;
    int prefix_length = 0;  ///< K: scattering vertices kept exactly at the start of a key
    int max_depth = 0;
    /// The first scattering vertex at which Russian roulette may end a path, 1 to max_depth + 1
    /// (max_depth + 1: no roulette); see effective_roulette_start.
    int roulette_start = kUnstatedRouletteStart;
    std::uint64_t seed = 0;
    std::string integrator;
    std::string sampler;  ///< "sobol" or "independent"
    std::string scene;
    /// The values' precision: a log written with fewer than kFullMantissaBits has every R, G and
    /// B sum rounded to this many mantissa bits (round_to_mantissa_bits; the writer rounds).
    int mantissa_bits = kFullMantissaBits;
    KindId camera = 0;
    VertexKindTable kinds;

    int samples() const { return sample_end - sample_begin; }
    int window_width() const { return x1 - x0; }
    int window_height() const { return y1 - y0; }
    std::size_t window_pixels() const { return std::size_t(x1 - x0) * std::size_t(y1 - y0); }
};

/// A whole log in memory. Pixels of the window in row order; pixel p's entries are
/// [offsets[p], offsets[p + 1]), in increasing key id (each key at most once per pixel): the
/// order assemble_log, merge_path_logs and read_path_log give, and the file stores.
struct PathLog {
    PathLogInfo info;
    std::vector<PathKey> keys;
    std::vector<std::uint64_t> offsets;  ///< window_pixels() + 1
    std::vector<std::uint32_t> entry_keys;
    std::vector<LogValue> entry_values;  ///< sums over the samples
    std::vector<float> alpha;            ///< per pixel: sum of camera-ray coverage
};

/// Builds the log from tiles given in a fixed order (key ids by first appearance in that
/// order, so the log is the same for any thread count), on up to `nthreads` threads (0: all
/// cores; the log does not depend on it). The caches that filled the tiles must still exist.
PathLog assemble_log(PathLogInfo info, const std::vector<PathLogTile>& tiles, int nthreads = 0);

/// Writes the log in format version 2 (temporary file, then rename), compressing its bands on
/// up to `nthreads` threads (0: all cores); the bytes are the same for any thread count. A pixel
/// whose entries are not in increasing key order is written sorted, repeated keys summed. With
/// info.mantissa_bits below kFullMantissaBits every value is written rounded to it.
/// Returns the errors, empty on success.
std::vector<Diagnostic> write_path_log(const PathLog& log,
                                       const std::string& path,
                                       int nthreads = 0);
/// Reads and validates a log of format version 1 or 2: any truncation, corruption or
/// inconsistency is an error naming what is wrong and where. The bands are inflated and decoded
/// on up to `nthreads` threads (0: all cores); the log read is the same for any thread count.
/// `progress` hears of the reading, the inflating and the decoding, in bytes of the file (each
/// counted once per step); it reaches its total only when the whole log has been read and
/// checked.
Expected<PathLog> read_path_log(const std::string& path,
                                int nthreads = 0,
                                const ProgressFn& progress = {});
/// Whether the file starts like a path log (its magic), to tell logs from EXRs by their bytes.
bool is_path_log_file(const std::string& path);

/// Combines logs of the same shot rendered with disjoint sample ranges (same window) or
/// disjoint windows (same samples) into the log a single render would have written. Refuses
/// logs of different shots, settings or kind tables with a message naming the difference. Logs
/// of different precisions merge at the coarsest one: the result's mantissa_bits is the least
/// of the inputs' (its values are rounded to it when written).
Expected<PathLog> merge_path_logs(const std::vector<PathLog>& logs);

/// One AOV evaluated from a log: the certainly matching energy per pixel, and what is ambiguous.
struct LogAov {
    std::vector<LogValue> image;  ///< per window pixel, sums over the samples
    /// Energy of keys the expression is unsure about, per window pixel; empty when exact().
    std::vector<LogValue> ambiguous;
    double luminance = 0;            ///< total luminance of the entries summed into `image`
    double ambiguous_luminance = 0;  ///< total luminance of those summed into `ambiguous`
    std::size_t ambiguous_keys = 0;  ///< distinct keys of the entries summed into `ambiguous`
    bool exact() const { return ambiguous_keys == 0; }
};

/// Every key of a log certified against each of n expressions, once: whether the expression
/// takes the key (Yes), leaves it (No) or cannot tell from the key alone (Ambiguous). Keys are
/// certified in parallel on up to `nthreads` threads (0: all cores); the table does not depend
/// on the thread count. Evaluation and the energy report share one table, so no key is
/// certified twice. `progress` counts the keys certified.
class KeyVerdicts {
public:
    KeyVerdicts(const PathLog& log,
                const std::vector<const CompiledExpression*>& expressions,
                int nthreads = 0,
                const ProgressFn& progress = {});

    std::size_t expressions() const { return m_n; }
    Verdict verdict(std::size_t key, std::size_t expression) const {
        const std::uint64_t* bits = m_bits.data() + key * m_words;
        const std::size_t unsure = m_n + expression;
        return (bits[expression / 64] >> (expression % 64)) & 1 ? Verdict::Yes
               : (bits[unsure / 64] >> (unsure % 64)) & 1       ? Verdict::Ambiguous
                                                                : Verdict::No;
    }
    /// Whether expression j is unsure about any key of the log.
    bool ever_unsure(std::size_t j) const { return m_ever_unsure[j] != 0; }

    /// The table as the entry pass reads it: with n expressions there are 2n targets, target
    /// j < n expression j's image, target n + j its ambiguous part; key k's bit set over the
    /// targets is words() words from table() + k * words() (target t is bit t % 64 of word
    /// t / 64), so that an entry visits only the targets it adds to.
    std::size_t words() const { return m_words; }
    const std::uint64_t* table() const { return m_bits.data(); }
    /// The bits of the ambiguous targets.
    const std::uint64_t* unsure_mask() const { return m_unsure_mask.data(); }

    /// Calls f(j) for each expression j unsure about key k.
    template <typename F>
    void for_each_unsure(std::size_t k, const F& f) const {
        const std::uint64_t* bits = m_bits.data() + k * m_words;
        for (std::size_t w = 0; w < m_words; ++w) {
            for (std::uint64_t m = bits[w] & m_unsure_mask[w]; m != 0; m &= m - 1) {
                f(w * 64 + std::size_t(__builtin_ctzll(m)) - m_n);
            }
        }
    }

private:
    std::size_t m_n;
    std::size_t m_words;
    std::vector<std::uint64_t> m_bits;
    std::vector<std::uint64_t> m_unsure_mask;
    std::vector<std::uint8_t> m_ever_unsure;
};

/// Evaluates compiled expressions over every entry of the log; result i is expressions[i]'s.
/// Each key is certified once per expression, then one pass over the entries serves every
/// expression, pixel rows on up to `nthreads` threads (0: all cores). A pixel's sums run over
/// its entries in log order; a luminance total sums each row's entries in order, then the rows
/// in order. So the results do not depend on the thread count, nor on which expressions are
/// evaluated together.
/// `progress` counts the pixel rows summed.
std::vector<LogAov> evaluate_log(const PathLog& log,
                                 const std::vector<const CompiledExpression*>& expressions,
                                 int nthreads = 0,
                                 const ProgressFn& progress = {});
/// The same, with the keys already certified: result i is expression i of `verdicts`, which
/// must have been built from this log.
std::vector<LogAov> evaluate_log(const PathLog& log,
                                 const KeyVerdicts& verdicts,
                                 int nthreads = 0,
                                 const ProgressFn& progress = {});
/// One expression: the same as its entry in a call with several.
LogAov evaluate_log(const PathLog& log, const CompiledExpression& expression, int nthreads = 0);
/// The beauty: every entry, per window pixel, pixel rows on up to `nthreads` threads.
std::vector<LogValue> log_beauty(const PathLog& log, int nthreads = 0);

}  // namespace lpe
