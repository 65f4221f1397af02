#!/usr/bin/env bash
# Runs the libFuzzer targets (docs/fuzzing.md) for SECONDS seconds each
# (default 60) under ASan + UBSan, one after the other on one core:
#   fuzz_scenario   scenario files as bytes
#   fuzz_overrides  --set overrides applied to the shipped scenarios
#   fuzz_rundir     corrupted run-directory files through the Python readers
# `scripts/fuzz.sh [SECONDS] [TARGET...]` runs only the targets named. Exits
# non-zero when a fuzzer fails or leaves a crash, leak, timeout or
# out-of-memory input in build/fuzz/artifacts/TARGET/. FUZZ_TIMEOUT (seconds,
# default 10) is libFuzzer's -timeout, which is wall time: a campaign run at
# idle priority on a busy machine needs a long one, or starved inputs count
# as hangs (docs/fuzzing.md, "Known limits").
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
timeout="${FUZZ_TIMEOUT:-10}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_scenario fuzz_overrides fuzz_rundir)
bash scripts/deps.sh --test
cmake --preset fuzz >/dev/null
# Two cores are shared with the rest of the machine: build only the targets.
cmake --build --preset fuzz -j 2 --target "${targets[@]}"

build=build/fuzz
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
failed=()
for target in "${targets[@]}"; do
  corpus="$build/corpus/$target"
  artifacts="$build/artifacts/$target"
  # The corpus is kept between runs (it is what a longer run has learnt); the
  # seeds are copied in every time so it always starts from them and from every
  # saved regression. Artifacts are per run.
  mkdir -p "$corpus"
  rm -rf "$artifacts"
  mkdir -p "$artifacts"
  dict=()
  max_len=8192
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1"
  case "$target" in
    fuzz_scenario)
      dict=(-dict=fuzz/scenario.dict)
      while IFS= read -r -d '' f; do
        cp "$f" "$corpus/seed-$(echo "$f" | tr '/' '_')"
      done < <(find scenarios tests/data/bad tests/data/fuzz -name '*.yaml' -not -path 'scenarios/stress/argos_*' -print0 2>/dev/null)
      # The ARGoS stress scenarios (10^2-10^5 robots) go in with their swarm
      # at 48 robots: as shipped, every mutation of argos_100000 cost the loader
      # 0.1-0.15 s of CPU (a hundred ordinary inputs) and no mutation of any of
      # them reached the engine (over 64 robots). The loader's cost at large
      # counts is a known limit with its own test (docs/fuzzing.md).
      for f in scenarios/stress/argos_*.yaml; do
        sed -E 's/^(  count: )[0-9]+$/\148/' "$f" > "$corpus/seed-$(echo "$f" | tr '/' '_' | sed 's/\.yaml$/-48.yaml/')"
      done
      ;;
    fuzz_overrides)
      dict=(-dict=fuzz/scenario.dict)
      while IFS= read -r -d '' f; do
        cp "$f" "$corpus/seed-$(echo "$f" | tr '/' '_')"
      done < <(find fuzz/seeds/overrides tests/data/fuzz_overrides -type f -print0 2>/dev/null)
      ;;
    fuzz_rundir)
      # The interpreter keeps its own allocations to the end: not leaks of the readers.
      export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:symbolize=1"
      # trajectory.h5 of the smallest run is about 65 KB (HDF5's metadata): room for it.
      max_len=131072
      # Seeds: every file of both template run directories, behind its selector byte.
      /usr/bin/python3 - "$corpus" <<'PY'
import os, sys
sys.path.insert(0, "fuzz")
import rundir_check
corpus = sys.argv[1]
for kind_index, kind in enumerate(("csv", "h5")):
    d = os.path.join("tests/data/rundir", kind)
    for name in sorted(os.listdir(d)):
        index = rundir_check.FILES.index(name) + kind_index * len(rundir_check.FILES)
        with open(os.path.join(d, name), "rb") as f, open(os.path.join(corpus, f"seed-{kind}-{name}"), "wb") as out:
            out.write(bytes([index]) + f.read())
PY
      # Saved inputs.
      find tests/data/fuzz_rundir -maxdepth 1 -type f -exec cp {} "$corpus/" \; 2>/dev/null || true
      ;;
  esac
  # One process, one core (the in-process default, as -jobs=1 -workers=1 would
  # be, without moving the log into fuzz-0.log): CI has two cores for everything.
  status=0
  "$build/fuzz/$target" \
    -max_total_time="$seconds" -max_len="$max_len" -timeout="$timeout" -rss_limit_mb=2048 \
    "${dict[@]}" -artifact_prefix="$artifacts/" -print_final_stats=1 \
    "$corpus" || status=$?
  found=$(find "$artifacts" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | sort)
  if [ "$status" -ne 0 ] || [ -n "$found" ]; then
    echo "fuzz.sh: $target failed (exit $status); inputs that reproduce it:" >&2
    echo "${found:-  (none written)}" >&2
    echo "replay one with: $build/fuzz/$target FILE" >&2
    failed+=("$target")
  else
    echo "fuzz.sh: $target: no crash, leak, timeout or out-of-memory input in $seconds s"
  fi
done
[ ${#failed[@]} -eq 0 ] || { echo "fuzz.sh: failed: ${failed[*]}" >&2; exit 1; }
