// Evaluating expressions over a path log: every key certified once per expression, then one pass
// over the entries for all the expressions, pixel rows in parallel.
#include "parallel_ranges.h"
#include "progress_counter.h"

#include "lpe/automaton.h"
#include "lpe/path_log.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <atomic>

namespace lpe {

namespace {

void add(LogValue& sum, const LogValue& v) {
    sum.r += v.r, sum.g += v.g, sum.b += v.b;
}

}  // namespace

KeyVerdicts::KeyVerdicts(const PathLog& log,
                         const std::vector<const CompiledExpression*>& expressions,
                         int nthreads,
                         const ProgressFn& progress)
    : m_n(expressions.size()),
      m_words((2 * m_n + 63) / 64),
      m_bits(log.keys.size() * m_words, 0),
      m_unsure_mask(m_words, 0),
      m_ever_unsure(m_n, 0) {
    std::vector<KindDfa> dfas;
    dfas.reserve(m_n);
    for (const CompiledExpression* e : expressions) {
        dfas.push_back(e->bind(log.info.kinds));
    }
    // Evaluators per thread: their memo of middles is not thread-safe, and a verdict does not
    // depend on what the memo already holds.
    tbb::enumerable_thread_specific<std::vector<KeyEvaluator>> evaluators([&] {
        std::vector<KeyEvaluator> v;
        v.reserve(dfas.size());
        for (const KindDfa& dfa : dfas) {
            v.emplace_back(dfa, log.info.camera);
        }
        return v;
    });
    ProgressCounter keys_done(progress, log.keys.size());
    parallel_ranges(log.keys.size(), 64, nthreads, [&](std::size_t begin, std::size_t end) {
        std::vector<KeyEvaluator>& evaluator = evaluators.local();
        for (std::size_t k = begin; k < end; ++k) {
            std::uint64_t* bits = m_bits.data() + k * m_words;
            for (std::size_t j = 0; j < m_n; ++j) {
                const Verdict v = evaluator[j].verdict(log.keys[k]);
                if (v != Verdict::No) {
                    const std::size_t t = v == Verdict::Yes ? j : m_n + j;
                    bits[t / 64] |= std::uint64_t(1) << (t % 64);
                }
            }
        }
        keys_done.add(end - begin);
    });
    keys_done.finish();
    for (std::size_t t = m_n; t < 2 * m_n; ++t) {
        m_unsure_mask[t / 64] |= std::uint64_t(1) << (t % 64);
    }
    for (std::size_t k = 0; k < log.keys.size(); ++k) {
        for_each_unsure(k, [&](std::size_t j) { m_ever_unsure[j] = 1; });
    }
}

namespace {

// The pass over the entries. A pixel's sums for all the targets are kept together and stored
// when the pixel is done; luminance is summed per row, so that the totals add the same numbers in
// the same order whatever the threads.
struct RowPass {
    const PathLog& log;
    const KeyVerdicts& targets;
    std::vector<LogValue*> images;      ///< per target; null for an ambiguous part not kept
    std::vector<double> row_luminance;  ///< per row, per target
    std::vector<std::atomic<std::uint8_t>> ambiguous_seen;  ///< per key, zeroed

    /// Rows [y0, y1). kWords: targets.words() when known at compile time (0: not).
    template <std::size_t kWords>
    void sum_rows(std::size_t y0, std::size_t y1) {
        const std::size_t count = images.size();
        const std::size_t words = kWords != 0 ? kWords : targets.words();
        const std::size_t width = std::size_t(log.info.window_width());
        const std::uint64_t* const table = targets.table();
        const std::uint64_t* const unsure_mask = targets.unsure_mask();
        const std::uint64_t* const offsets = log.offsets.data();
        const std::uint32_t* const keys = log.entry_keys.data();
        const LogValue* const values = log.entry_values.data();
        std::vector<LogValue> pixel_sums(count);
        LogValue* const sums = pixel_sums.data();
        for (std::size_t y = y0; y < y1; ++y) {
            double* const row = row_luminance.data() + y * count;
            for (std::size_t p = y * width; p < (y + 1) * width; ++p) {
                std::fill(sums, sums + count, LogValue{});
                for (std::uint64_t e = offsets[p]; e < offsets[p + 1]; ++e) {
                    const std::uint32_t key = keys[e];
                    const LogValue v = values[e];
                    const double l = luminance(v);
                    const std::uint64_t* const bits = table + std::size_t(key) * words;
                    std::uint64_t unsure = 0;
                    for (std::size_t w = 0; w < words; ++w) {
                        unsure |= bits[w] & unsure_mask[w];
                        for (std::uint64_t m = bits[w]; m != 0; m &= m - 1) {
                            const std::size_t t = w * 64 + std::size_t(__builtin_ctzll(m));
                            add(sums[t], v);
                            row[t] += l;
                        }
                    }
                    if (unsure != 0) {
                        // Several rows may see the key at once; they all store the same 1.
                        ambiguous_seen[key].store(1, std::memory_order_relaxed);
                    }
                }
                for (std::size_t t = 0; t < count; ++t) {
                    if (images[t] != nullptr) {
                        images[t][p] = sums[t];
                    }
                }
            }
        }
    }
};

}  // namespace

std::vector<LogValue> log_beauty(const PathLog& log, int nthreads) {
    std::vector<LogValue> image(log.info.window_pixels());
    const std::size_t width = std::size_t(log.info.window_width());
    parallel_ranges(std::size_t(log.info.window_height()), 1, nthreads,
                    [&](std::size_t y0, std::size_t y1) {
                        for (std::size_t p = y0 * width; p < y1 * width; ++p) {
                            for (std::uint64_t e = log.offsets[p]; e < log.offsets[p + 1]; ++e) {
                                add(image[p], log.entry_values[e]);
                            }
                        }
                    });
    return image;
}

std::vector<LogAov> evaluate_log(const PathLog& log,
                                 const std::vector<const CompiledExpression*>& expressions,
                                 int nthreads,
                                 const ProgressFn& progress) {
    return evaluate_log(log, KeyVerdicts(log, expressions, nthreads), nthreads, progress);
}

std::vector<LogAov> evaluate_log(const PathLog& log,
                                 const KeyVerdicts& targets,
                                 int nthreads,
                                 const ProgressFn& progress) {
    const std::size_t n = targets.expressions();

    // The images, zeroed (and so first touched) on several threads; an ambiguous part only for
    // an expression unsure about some key.
    const std::size_t pixels = log.info.window_pixels();
    std::vector<LogAov> aovs(n);
    parallel_ranges(n, 1, nthreads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t j = begin; j < end; ++j) {
            aovs[j].image.assign(pixels, LogValue{});
            if (targets.ever_unsure(j)) {
                aovs[j].ambiguous.assign(pixels, LogValue{});
            }
        }
    });

    // One pass over the entries, pixel rows in parallel.
    const std::size_t height = std::size_t(log.info.window_height());
    RowPass pass{log, targets, std::vector<LogValue*>(2 * n, nullptr),
                 std::vector<double>(height * 2 * n, 0.0),
                 std::vector<std::atomic<std::uint8_t>>(log.keys.size())};
    for (std::size_t j = 0; j < n; ++j) {
        pass.images[j] = aovs[j].image.data();
        pass.images[n + j] = aovs[j].ambiguous.empty() ? nullptr : aovs[j].ambiguous.data();
    }
    ProgressCounter rows_done(progress, height);
    parallel_ranges(height, 1, nthreads, [&](std::size_t y0, std::size_t y1) {
        if (targets.words() == 1) {
            pass.sum_rows<1>(y0, y1);
        } else {
            pass.sum_rows<0>(y0, y1);
        }
        rows_done.add(y1 - y0);
    });
    rows_done.finish();

    // Totals: rows in order; the distinct keys some entry of which was ambiguous.
    for (std::size_t y = 0; y < height; ++y) {
        const double* row = pass.row_luminance.data() + y * 2 * n;
        for (std::size_t j = 0; j < n; ++j) {
            aovs[j].luminance += row[j];
            aovs[j].ambiguous_luminance += row[n + j];
        }
    }
    for (std::size_t k = 0; k < log.keys.size(); ++k) {
        if (pass.ambiguous_seen[k].load(std::memory_order_relaxed) != 0) {
            targets.for_each_unsure(k, [&](std::size_t j) { ++aovs[j].ambiguous_keys; });
        }
    }
    for (LogAov& aov : aovs) {
        if (aov.exact()) {
            aov.ambiguous = {};
        }
    }
    return aovs;
}

LogAov evaluate_log(const PathLog& log, const CompiledExpression& expression, int nthreads) {
    return std::move(evaluate_log(log, {&expression}, nthreads).front());
}

}  // namespace lpe
