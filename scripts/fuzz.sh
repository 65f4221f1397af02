#!/usr/bin/env bash
# Fuzzes the scenario loader (fuzz/fuzz_scenario.cpp) for SECONDS seconds
# (default 60) with libFuzzer under ASan + UBSan; see docs/fuzzing.md. Exits
# non-zero when the fuzzer fails or leaves a crash, leak, timeout or
# out-of-memory input in build/fuzz/artifacts/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
bash scripts/deps.sh --test
cmake --preset fuzz >/dev/null
# Two cores are shared with the rest of the machine: build only the target.
cmake --build --preset fuzz -j 2

build=build/fuzz
corpus="$build/corpus"
artifacts="$build/artifacts"
# The corpus is kept between runs (it is what a longer run has learnt); the
# seeds are copied in every time so it always starts from every shipped and bad
# scenario and every saved regression. Artifacts are per run.
mkdir -p "$corpus"
rm -rf "$artifacts"
mkdir -p "$artifacts"
while IFS= read -r -d '' f; do
  cp "$f" "$corpus/seed-$(echo "$f" | tr '/' '_')"
done < <(find scenarios tests/data/bad tests/data/fuzz -name '*.yaml' -print0 2>/dev/null)

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# One process, one core (the in-process default, as -jobs=1 -workers=1 would
# be, without moving the log into fuzz-0.log): CI has two cores for everything.
status=0
"$build/fuzz/fuzz_scenario" \
  -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
  -dict=fuzz/scenario.dict -artifact_prefix="$artifacts/" -print_final_stats=1 \
  "$corpus" || status=$?

found=$(find "$artifacts" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | sort)
if [ "$status" -ne 0 ] || [ -n "$found" ]; then
  echo "fuzz.sh: the fuzzer failed (exit $status); inputs that reproduce it:" >&2
  echo "${found:-  (none written)}" >&2
  echo "replay one with: $build/fuzz/fuzz_scenario FILE" >&2
  exit 1
fi
echo "fuzz.sh: no crash, leak, timeout or out-of-memory input in $seconds s"
