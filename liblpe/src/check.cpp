// The failure path of LPE_CHECK: report a broken invariant and stop.
#include "lpe/check.h"

#include <cstdio>
#include <cstdlib>

namespace lpe::detail {

void check_failed(const char* file, int line, const std::string& what) {
    std::fprintf(stderr, "%s:%d: internal check failed: %s\n", file, line, what.c_str());
    std::fflush(stderr);
    std::abort();
}

}  // namespace lpe::detail
