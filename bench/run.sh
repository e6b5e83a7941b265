#!/usr/bin/env bash
# Runs Apprentice's solver benchmarks and the Python baseline (bench/ref_irl.py,
# numpy + scipy.sparse) on the same worlds in the same run, and prints medians and ratios.
#   bench/run.sh [--quick]     (--quick: sizes up to 128 only)
# Needs: build/bench/apprentice_bench (./build.sh bench builds it) and, for the baseline,
# /usr/bin/python3 with python3-numpy and python3-scipy.
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/bench
mkdir -p "$out"
sizes="32 64 128 256 512"
[ "${1:-}" = "--quick" ] && sizes="32 64 128"
filter="BM_(ValueIteration(Jacobi|Jacobi2Threads|GaussSeidel)|SoftValueIteration(2Threads)?)/($(echo $sizes | tr ' ' '|'))/"
echo "apprentice_bench ($filter), 3 repetitions, medians" >&2
build/bench/apprentice_bench --benchmark_filter="$filter" --benchmark_repetitions=3 \
  --benchmark_report_aggregates_only=true --benchmark_format=json >"$out/solvers.json"

ref=bench/ref_irl.py
: >"$out/ref.jsonl"
if [ -f "$ref" ] && /usr/bin/python3 -c 'import numpy, scipy' 2>/dev/null; then
  for n in $sizes; do
    echo "ref_irl.py value iteration n=$n" >&2
    /usr/bin/python3 "$ref" --algo vi --n "$n" --gamma 0.99 --tol 1e-6 --repeat 3 >>"$out/ref.jsonl"
    if [ "$n" -le 256 ]; then
      echo "ref_irl.py soft value iteration (one MaxEnt backward pass) n=$n" >&2
      /usr/bin/python3 "$ref" --algo maxent --n "$n" --gamma 0.99 --tol 1e-6 --iters 1 --trajs 50 >>"$out/ref.jsonl"
    fi
  done
else
  echo "baseline skipped: $ref or /usr/bin/python3 with numpy+scipy is missing" >&2
fi
/usr/bin/python3 bench/compare.py "$out/solvers.json" "$out/ref.jsonl"
