#!/usr/bin/env bash
# Fails when any C++ file of the project differs from what clang-format-14 would write.
set -euo pipefail
cd "$(dirname "$0")/.."
files=$(git ls-files '*.cpp' '*.h')
if [[ -z "$files" ]]; then
    exit 0
fi
# shellcheck disable=SC2086
if ! clang-format-14 --dry-run --Werror $files; then
    echo "check_format: run 'clang-format-14 -i' on the files above" >&2
    exit 1
fi
echo "check_format: $(echo "$files" | wc -l) files clean"
