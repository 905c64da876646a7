#!/usr/bin/env bash
# Builds the libFuzzer target in build/fuzz and fuzzes the parser for SECONDS (default 60) on a
# copy of the seed corpus, then prints the executions, coverage and findings. Not part of CI.
#
#   bench/fuzz/run_fuzz.sh 600
#
# Crashes, leaks and timeouts are written to bench/fuzz/findings/ (crash-*, leak-*, timeout-*,
# slow-unit-*); reproduce one with build/fuzz/bench/parser_fuzz bench/fuzz/findings/crash-<hash>.
set -euo pipefail

seconds="${1:-60}"
if ! [[ "$seconds" =~ ^[0-9]+$ ]]; then
    echo "usage: $0 [SECONDS]" >&2
    exit 2
fi

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$root/build/fuzz"
findings="$root/bench/fuzz/findings"
corpus="$build/corpus"
log="$build/fuzz.log"

# clang-14 and libFuzzer's runtime, plus the usual build dependencies.
bash "$root/scripts/setup.sh" fuzz

CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -G Ninja \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DLPE_FUZZ=ON -DLPE_BUILD_TESTS=OFF -DLPE_BUILD_BENCH=OFF
cmake --build "$build" --target parser_fuzz

# Fuzz a copy: libFuzzer adds every input that finds new coverage to its first corpus directory.
rm -rf "$corpus"
mkdir -p "$corpus" "$findings"
cp "$root"/bench/fuzz/corpus/* "$corpus"/

# -timeout: an input slower than this is a finding (compile() has a small state limit, so
# nothing legitimate gets near it). -max_len: expressions are short; longer inputs mostly
# exercise the same paths more slowly. The full log goes to $log; only status lines are shown.
start_marker="$build/fuzz.start"
touch "$start_marker"
set +e
(cd "$build" && exec ./bench/parser_fuzz "$corpus" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=512 \
    -print_final_stats=1 -artifact_prefix="$findings/") >"$log" 2>&1 &
fuzz_pid=$!
tail -n +1 -f --pid="$fuzz_pid" "$log" \
    | grep --line-buffered -E 'INITED|pulse|DONE|ERROR|SUMMARY|artifact|Done [0-9]+ runs|^parser_fuzz:|what\(\)|runtime error|terminate called' &
tail_pid=$!
wait "$fuzz_pid"
status=$?
wait "$tail_pid"
set -e

echo
echo "run_fuzz: $seconds s, exit status $status, log in $log"
grep -E '^stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)' \
    "$log" || true
grep -E '^#[0-9]+' "$log" | tail -n 1 | sed 's/^/run_fuzz: last status line: /' || true
echo "run_fuzz: corpus grew from $(ls "$root"/bench/fuzz/corpus | wc -l) to $(ls "$corpus" | wc -l) inputs"
shopt -s nullglob
found=()
for f in "$findings"/{crash,leak,timeout,oom,slow-unit}-*; do
    if [[ "$f" -nt "$start_marker" ]]; then
        found+=("$f")
    fi
done
if [[ ${#found[@]} -eq 0 ]]; then
    echo "run_fuzz: no new findings"
else
    echo "run_fuzz: ${#found[@]} new finding(s):"
    for f in "${found[@]}"; do
        printf '  %s  %q\n' "$f" "$(head -c 200 "$f")"
    done
fi
exit "$status"
