// Many expressions evaluated over a log in one pass: each result is, bit for bit, what a plain
// entry-by-entry evaluation of that expression alone gives, and the same for any thread count.
#include "progress_record.h"
#include "test_scenes.h"

#include "lpe/path_log.h"
#include "lpe/presets.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstdint>
#include <cstring>

namespace lpe::render {
namespace {

// V-Ray's page, every preset, and order-dependent deep patterns a short prefix cannot decide:
// twice over, past 64 expressions, so that the per-key bit sets take more than one word.
std::vector<CompiledExpression> many_expressions() {
    std::vector<std::string> sources = {"C.*L",
                                        "CRL",
                                        "CR.+L",
                                        "C<RD>L",
                                        "C<R[GS]>L",
                                        "C<RD'1'>L",
                                        "C<RD>(.+L|.*[OB])",
                                        "C<T[GS]>+<RD>L",
                                        "C.'cube'.*",
                                        "C.[^'m1'].*",
                                        "(C.*)-(C.'mcoat'.*)",
                                        "C.{3}<TS><RD>L",
                                        "C.{2}<RD><RS>.*",
                                        "C<RD>.+<RS>L",
                                        "C<RD>.*B"};
    for (const Preset& p : presets()) {
        sources.emplace_back(p.expression);
    }
    const std::size_t once = sources.size();
    for (std::size_t i = 0; i < once; ++i) {
        sources.push_back(sources[i]);
    }
    std::vector<CompiledExpression> out;
    for (const std::string& s : sources) {
        out.push_back(CompiledExpression::compile(s).value());
    }
    return out;
}

std::vector<const CompiledExpression*> pointers(const std::vector<CompiledExpression>& c) {
    std::vector<const CompiledExpression*> out;
    for (const CompiledExpression& e : c) {
        out.push_back(&e);
    }
    return out;
}

// A log with many ambiguous keys (K = 1) over a window that does not start at the origin.
PathLog short_prefix_log() {
    RenderSettings s = testing::small_room_settings();
    s.crop = Crop{3, 2, 29, 21};
    s.log_prefix_length = 1;
    return testing::render_room(s).log;
}

// What evaluate_log promises, written the plain way: one verdict per key, each pixel's entries
// in order, luminance per row and then the rows in order.
LogAov reference(const PathLog& log, const CompiledExpression& expression) {
    const KindDfa dfa = expression.bind(log.info.kinds);
    KeyEvaluator evaluator(dfa, log.info.camera);
    std::vector<Verdict> verdicts;
    for (const PathKey& key : log.keys) {
        verdicts.push_back(evaluator.verdict(key));
    }
    LogAov aov;
    aov.image.resize(log.info.window_pixels());
    aov.ambiguous.resize(log.info.window_pixels());
    std::vector<bool> counted(log.keys.size(), false);
    const std::size_t width = std::size_t(log.info.window_width());
    for (std::size_t y = 0; y < std::size_t(log.info.window_height()); ++y) {
        double row = 0, ambiguous_row = 0;
        for (std::size_t p = y * width; p < (y + 1) * width; ++p) {
            for (std::uint64_t e = log.offsets[p]; e < log.offsets[p + 1]; ++e) {
                const LogValue& v = log.entry_values[e];
                const std::uint32_t key = log.entry_keys[e];
                LogValue* sum = verdicts[key] == Verdict::Yes         ? &aov.image[p]
                                : verdicts[key] == Verdict::Ambiguous ? &aov.ambiguous[p]
                                                                      : nullptr;
                if (sum == nullptr) {
                    continue;
                }
                sum->r += v.r, sum->g += v.g, sum->b += v.b;
                (verdicts[key] == Verdict::Yes ? row : ambiguous_row) += luminance(v);
                if (verdicts[key] == Verdict::Ambiguous && !counted[key]) {
                    counted[key] = true;
                    ++aov.ambiguous_keys;
                }
            }
        }
        aov.luminance += row;
        aov.ambiguous_luminance += ambiguous_row;
    }
    if (aov.exact()) {
        aov.ambiguous.clear();
    }
    return aov;
}

bool same_bits(const std::vector<LogValue>& a, const std::vector<LogValue>& b) {
    return a.size() == b.size()
           && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(LogValue)) == 0);
}

bool same_bits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

void expect_identical(const LogAov& a, const LogAov& b, const std::string& what) {
    EXPECT_TRUE(same_bits(a.image, b.image)) << what;
    EXPECT_TRUE(same_bits(a.ambiguous, b.ambiguous)) << what;
    EXPECT_TRUE(same_bits(a.luminance, b.luminance))
        << what << ": " << a.luminance << " against " << b.luminance;
    EXPECT_TRUE(same_bits(a.ambiguous_luminance, b.ambiguous_luminance)) << what;
    EXPECT_EQ(a.ambiguous_keys, b.ambiguous_keys) << what;
}

TEST(PathLogEvalTest, OnePassEqualsEachExpressionAloneBitForBit) {
    const PathLog log = short_prefix_log();
    const std::vector<CompiledExpression> expressions = many_expressions();
    ASSERT_GT(expressions.size(), 64u);
    const std::vector<LogAov> together = evaluate_log(log, pointers(expressions));
    ASSERT_EQ(together.size(), expressions.size());
    std::size_t ambiguous = 0, exact_and_lit = 0;
    for (std::size_t i = 0; i < expressions.size(); ++i) {
        const std::string what = expressions[i].expression().source;
        expect_identical(together[i], reference(log, expressions[i]), what + " (reference)");
        expect_identical(together[i], evaluate_log(log, expressions[i]), what + " (alone)");
        ambiguous += together[i].exact() ? 0 : 1;
        exact_and_lit += together[i].exact() && together[i].luminance > 0 ? 1 : 0;
    }
    // The log exercises both kinds of result.
    EXPECT_GE(ambiguous, 4u);
    EXPECT_GE(exact_and_lit, 10u);
}

TEST(PathLogEvalTest, ResultsDoNotDependOnTheThreadCount) {
    const PathLog log = short_prefix_log();
    const std::vector<CompiledExpression> expressions = many_expressions();
    std::vector<std::vector<LogAov>> runs;
    for (int threads : {1, 2}) {
        const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        runs.push_back(evaluate_log(log, pointers(expressions)));
    }
    runs.push_back(evaluate_log(log, pointers(expressions), 1));
    runs.push_back(evaluate_log(log, pointers(expressions), 2));
    for (std::size_t r = 1; r < runs.size(); ++r) {
        for (std::size_t i = 0; i < expressions.size(); ++i) {
            expect_identical(runs[0][i], runs[r][i],
                             expressions[i].expression().source + ", run " + std::to_string(r));
        }
    }
    EXPECT_TRUE(same_bits(log_beauty(log, 1), log_beauty(log, 2)));
}

// What a ProgressFn heard: never past the total, ending at it, and more than the closing report
// alone (which would reach the total even if no unit of work were counted).
void expect_ended_at(const testing::ProgressRecord& record, std::uint64_t total) {
    std::uint64_t largest = 0;
    for (const auto& [done, its_total] : record.calls) {
        EXPECT_LE(done, its_total);
        largest = std::max(largest, done);
    }
    EXPECT_EQ(largest, total);
    ASSERT_FALSE(record.calls.empty());
    EXPECT_EQ(record.calls.back().second, total);
    EXPECT_GE(record.calls.size(), 2u);
}

TEST(PathLogEvalTest, ProgressCountsEveryRowOnceAndChangesNothing) {
    const PathLog log = short_prefix_log();
    const std::vector<CompiledExpression> expressions = many_expressions();
    const std::vector<LogAov> unwatched = evaluate_log(log, pointers(expressions), 2);
    testing::ProgressRecord record;
    const std::vector<LogAov> watched =
        evaluate_log(log, pointers(expressions), 2, record.watcher());
    expect_ended_at(record, std::uint64_t(log.info.window_height()));
    for (std::size_t i = 0; i < expressions.size(); ++i) {
        expect_identical(unwatched[i], watched[i], expressions[i].expression().source);
    }
}

TEST(PathLogEvalTest, CertifyingReportsEveryKeyAndChangesNoVerdict) {
    const PathLog log = short_prefix_log();
    const std::vector<CompiledExpression> expressions = many_expressions();
    const KeyVerdicts unwatched(log, pointers(expressions), 2);
    testing::ProgressRecord record;
    const KeyVerdicts watched(log, pointers(expressions), 2, record.watcher());
    expect_ended_at(record, log.keys.size());
    for (std::size_t k = 0; k < log.keys.size(); ++k) {
        for (std::size_t j = 0; j < expressions.size(); ++j) {
            ASSERT_EQ(unwatched.verdict(k, j), watched.verdict(k, j)) << "key " << k << ", " << j;
        }
    }
}

TEST(PathLogEvalTest, NoExpressionsGiveNoResults) {
    EXPECT_TRUE(evaluate_log(short_prefix_log(), std::vector<const CompiledExpression*>{}).empty());
}

}  // namespace
}  // namespace lpe::render
