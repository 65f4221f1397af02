#!/usr/bin/env bash
# Measures flocksim-mpi's scaling (docs/cluster.md#measured-scaling): the same
# sweep of cells whose costs differ ~1000-fold (5 to 80 robots, two noise
# levels) on K = 1 and K = 2 ranks of one thread each, REPS times, and prints
# each job's wall time and every rank's busy and CPU time (DIR/mpi_ranks.json),
# after checking that both tables equal the threaded sweep's.
# Usage: bash scripts/mpi_scaling.sh [RUNS] [REPS]   (defaults 12, 3)
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-12}" reps="${2:-3}"
bin=build/release
[ -x "$bin/flocksim-mpi" ] || { echo "build flocksim-mpi first (docs/cluster.md#building)" >&2; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
args=(sweep scenarios/kim2023/scenario2.yaml --param swarm.count=5,10,20,40,80
      --param swarm.process_noise_sigma=0.1,0.5 --runs "$runs" --seed 3 --threads 1)
"$bin/flocksim" "${args[@]}" --out "$out/local" >/dev/null 2>&1
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for rep in $(seq "$reps"); do
  for k in 1 2; do
    dir="$out/k$k-$rep"
    mpirun --bind-to none --oversubscribe -n "$k" "$bin/flocksim-mpi" "${args[@]}" --out "$dir" >/dev/null 2>&1
    cmp -s <(sed "s/,[^,]*$//" "$out/local/sweep.csv") <(sed "s/,[^,]*$//" "$dir/sweep.csv") ||
      { echo "K=$k: sweep.csv differs from the threaded sweep" >&2; exit 1; }
    /usr/bin/python3 - "$dir/mpi_ranks.json" "$rep" "$k" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
ranks = "  ".join(f"rank {r['rank']}: busy {r['busy_s']:.2f} s cpu {r['cpu_s']:.2f} s runs {r['runs']}" for r in j["per_rank"])
print(f"rep {sys.argv[2]} K={sys.argv[3]}  wall {j['wall_time_s']:.2f} s  {ranks}")
PY
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
