#!/usr/bin/env bash
# Builds everything and runs the whole test suite, as a new user and CI do.
#   scripts/test.sh        release build, all tests
#   scripts/test.sh --ci   warnings as errors, and clang-format must report no difference
#                          (LPE_STRICT=1 in the environment does the same; .ci/run uses it)
set -euo pipefail
cd "$(dirname "$0")/.."

preset=release
if [[ "${1:-}" == "--ci" || "${LPE_STRICT:-}" == "1" ]]; then
    preset=ci
fi

bash scripts/setup.sh
if [[ "$preset" == "ci" ]]; then
    bash scripts/check_format.sh
fi
cmake --preset "$preset"
cmake --build --preset "$preset"
ctest --preset "$preset"
