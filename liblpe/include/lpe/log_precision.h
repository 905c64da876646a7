// Reduced-precision path logs (lpe-render --log-mantissa-bits): every entry's R, G and B sums
// rounded to fewer mantissa bits than float32's 23, keeping float32's exponent range (half
// floats would overflow on the sums of bright emitters). The bits rounded away are zeros in the
// file, and in byte planes (docs/pathlog.md 3.7) zeros cost the codec almost nothing.
#pragma once

#include <string>

namespace lpe {

/// float32's mantissa bits: a log at this precision holds the sums exactly as they were added.
constexpr int kFullMantissaBits = 23;
/// The fewest a log may keep (a relative error of 1/4 per sum; any coarser is a power of two).
constexpr int kMinMantissaBits = 1;

/// `value` rounded to the nearest float with `bits` mantissa bits (ties to even): the nearest
/// number of the form m * 2^e with m < 2^(bits + 1), e in float32's range. Relative error at
/// most 2^-(bits + 1), subnormals included (they keep `bits` bits after their leading one).
/// The one exception is a value so close to float32's largest that its nearest `bits`-bit
/// neighbour is past it: it rounds down to the largest finite `bits`-bit float instead of to
/// infinity, within 2^-bits. Zeros keep their sign; infinities and NaN are returned as they are
/// (they never reach a log). `bits` >= kFullMantissaBits returns `value`.
float round_to_mantissa_bits(float value, int bits);

/// The relative error bound of one rounded sum, 2^-(bits + 1); 0 at full precision.
double mantissa_rounding_bound(int bits);

/// For reports: "full float32 (23 mantissa bits)" or "rounded to 12 mantissa bits: each sum
/// within 1.2e-04 of its value (relative)".
std::string describe_log_precision(int bits);

}  // namespace lpe
