#!/usr/bin/env bash
# The ARGoS workload (docs/baseline-models.md §C.5) at 10^2..10^4 robots on 1 and 2 threads,
# and 10^5 with --full: robot-steps/s from summary.json's wall
# time (set-up included), peak RSS from /usr/bin/time -v. Two configurations: everything
# optional off (per-step swarm metrics off, trajectory logged once: the simulation alone,
# as ARGoS's figures are) and the defaults a user gets (metrics on, every step logged in
# the default format), the latter on 2 threads. The markdown table
# replaces the one between <!-- scaling:begin --> and <!-- scaling:end --> in
# docs/performance.md.
#
# Usage: scripts/scaling.sh [--quick] [--full] [--full-defaults] [--bin PATH] [--no-write]
#   --quick     smoke run: few steps, 10^2 and 10^3 only; prints, never writes docs
#   --full      also 10^5 robots, 5 and 25 steps (2 threads; ~380 MB): the per-step
#               rate from their difference, set-up and teardown from the rest
#   --full-defaults  with --full, also 10^5 robots with the defaults (λ₂ of a 10^5-node
#               graph every step and every step logged: many minutes; "—" without it)
#   --bin PATH  the flocksim binary (default build/ci/flocksim, a Release build)
#   --no-write  print the table only
# Timings are only comparable on a quiet machine: the load average is recorded
# with the table.
set -euo pipefail
cd "$(dirname "$0")/.."
py=/usr/bin/python3
bin=build/ci/flocksim
quick=0 full=0 full_defaults=0 write=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=1; write=0 ;;
    --full) full=1 ;;
    --full-defaults) full=1; full_defaults=1 ;;
    --bin) bin=$2; shift ;;
    --no-write) write=0 ;;
    *) echo "scaling.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
[[ -x "$bin" ]] || { echo "scaling.sh: no binary at $bin (build the ci or release preset)" >&2; exit 1; }
[[ -x /usr/bin/time ]] || { echo "scaling.sh: needs /usr/bin/time (GNU time) for peak RSS" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
load_before=$(cut -d' ' -f1-3 /proc/loadavg)

# robots:steps:threads, and ARGoS's 2-thread robot-steps/s (docs/baseline-models.md §C.5; — = not measured).
if [[ $quick == 1 ]]; then
  cases="100:20 1000:5"
else
  cases="100:1000 1000:200 10000:50"
fi
declare -A argos=([100]="43.7 k" [1000]="21.5 k" [10000]="9.43 k" [100000]="—")

# One run: prints "robot-steps/s peak-RSS-kB wall-s". $4 = "defaults" runs as a user
# would (metrics on, every step logged, the default --format auto); otherwise optional work is off.
measure() {
  local n=$1 steps=$2 threads=$3 config=${4:-off} out=$work/run_${1}_${3}_${4:-off}
  local extra=(--set metrics.enabled=false --format hdf5 --log-every 1000000)
  [[ $config == defaults ]] && extra=()
  /usr/bin/time -v -o "$work/time" "$bin" run "scenarios/stress/argos_$n.yaml" --threads "$threads" \
    --set time.max_steps="$steps" "${extra[@]}" --out "$out" >/dev/null
  "$py" - "$out/summary.json" "$work/time" "$n" "$steps" <<'EOF'
import json, re, sys
wall = json.load(open(sys.argv[1]))["wall_time_s"]
rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(sys.argv[2]).read()).group(1)
print(int(sys.argv[3]) * int(sys.argv[4]) / wall, rss, wall)
EOF
  rm -rf "$out"
}

fmt_rate() { "$py" -c "import sys; r=float(sys.argv[1]); print(f'{r/1e3:.3g} k' if r < 1e6 else f'{r/1e6:.3g} M')" "$1"; }

commas() { "$py" -c "import sys; print(f'{int(sys.argv[1]):,}')" "$1"; }

rows=""
for c in $cases; do
  n=${c%%:*} steps=${c##*:}
  echo "argos_$n: $steps steps, 1 and 2 threads, optional work off; 2 threads, defaults" >&2
  read -r r1 _ _ < <(measure "$n" "$steps" 1)
  read -r r2 rss2 _ < <(measure "$n" "$steps" 2)
  read -r rd _ _ < <(measure "$n" "$steps" 2 defaults)
  us=$("$py" -c "import sys; print(f'{1e6/float(sys.argv[1]):.1f}')" "$r2")
  rss=$("$py" -c "import sys; k=int(sys.argv[1]); n=int(sys.argv[2]); print(f'{k/1024:.0f} MB ({k*1.024/n:.1f} kB/robot)')" "$rss2" "$n")
  rows+="| $(commas "$n") | $(commas "$steps") | $(fmt_rate "$r1") | $(fmt_rate "$r2") | $(fmt_rate "$rd") | ${argos[$n]} | $us | $rss |"$'\n'
done
if [[ $full == 1 ]]; then
  # Two runs, 5 and 25 steps: their difference is 20 steps without set-up and
  # teardown, the per-step rate; the rest of the short run is set-up + teardown.
  echo "argos_100000: 5 and 25 steps, 2 threads, optional work off and defaults" >&2
  rate100k() {
    local config=$1
    read -r _ _ wall5 < <(measure 100000 5 2 "$config")
    read -r _ rss2 wall25 < <(measure 100000 25 2 "$config")
    "$py" -c "import sys; a, b = float(sys.argv[1]), float(sys.argv[2]); step = (b - a) / 20; print(1e5 / step, f'{step * 1e6 / 1e5:.1f}', f'{a - 5 * step:.1f}', sys.argv[3])" "$wall5" "$wall25" "$rss2"
  }
  read -r r2 us setup rss2 < <(rate100k off)
  defaults_cell="— (\`--full-defaults\`)"
  if [[ $full_defaults == 1 ]]; then
    read -r rd _ setupd _ < <(rate100k defaults)
    defaults_cell="$(fmt_rate "$rd") (set-up and teardown $setupd s)"
  fi
  rows+="| 100,000 | 25 − 5 | — | $(fmt_rate "$r2") (set-up and teardown $setup s) | $defaults_cell | — | $us | $("$py" -c "import sys; k=int(sys.argv[1]); print(f'{k/1024:.0f} MB ({k*1.024/1e5:.1f} kB/robot)')" "$rss2") |"$'\n'
fi
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

table="Generated by \`scripts/scaling.sh$([[ $full == 1 ]] && echo ' --full')\` on $(date -u +%Y-%m-%d) ($(nproc) cores; load average $load_before before, $load_after after; \`$bin\`).

| robots | steps | flocksim 1 thread, optional off (robot-steps/s) | flocksim 2 threads, optional off | flocksim 2 threads, defaults | ARGoS 2 threads | cost per robot-step, 2 threads, optional off (µs) | peak RSS (2 threads, optional off) |
|---|---|---|---|---|---|---|---|
${rows%$'\n'}"
echo "$table"

if [[ $write == 1 ]]; then
  printf '%s\n' "$table" | "$py" scripts/docs_block.py docs/performance.md scaling
  echo "wrote docs/performance.md" >&2
fi
