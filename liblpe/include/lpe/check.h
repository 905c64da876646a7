// Invariant checks for bugs (never for user errors): print both values, the file and the line, abort.
#pragma once

#include <sstream>
#include <string>

namespace lpe::detail {

[[noreturn]] void check_failed(const char* file, int line, const std::string& what);

template <typename A, typename B>
[[noreturn]] void check_op_failed(
    const char* file, int line, const char* expr, const A& a, const B& b) {
    std::ostringstream out;
    out << expr << " with " << a << " vs " << b;
    check_failed(file, line, out.str());
}

}  // namespace lpe::detail

#define LPE_CHECK(cond)                                             \
    do {                                                            \
        if (!(cond)) {                                              \
            ::lpe::detail::check_failed(__FILE__, __LINE__, #cond); \
        }                                                           \
    } while (false)

#define LPE_CHECK_OP(a, op, b)                                                                 \
    do {                                                                                       \
        const auto& lpe_check_a = (a);                                                         \
        const auto& lpe_check_b = (b);                                                         \
        if (!(lpe_check_a op lpe_check_b)) {                                                   \
            ::lpe::detail::check_op_failed(__FILE__, __LINE__, #a " " #op " " #b, lpe_check_a, \
                                           lpe_check_b);                                       \
        }                                                                                      \
    } while (false)

#define LPE_CHECK_EQ(a, b) LPE_CHECK_OP(a, ==, b)
#define LPE_CHECK_LT(a, b) LPE_CHECK_OP(a, <, b)
#define LPE_CHECK_LE(a, b) LPE_CHECK_OP(a, <=, b)

#ifdef NDEBUG
#define LPE_DCHECK(cond) \
    do {                 \
    } while (false)
#else
#define LPE_DCHECK(cond) LPE_CHECK(cond)
#endif
