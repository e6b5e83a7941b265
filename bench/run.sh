#!/usr/bin/env bash
# Runs Apprentice's solver and learner benchmarks and the Python baseline (bench/ref_irl.py,
# numpy + scipy.sparse, in this repository) on the same worlds in the same run, and prints the
# medians, the ratios and one summary table headed by the date, the machine and its load.
#   bench/run.sh [--quick]     (--quick: sizes up to 128 and no 512² learner iteration)
# ./build.sh bench builds the benchmarks and calls this; it installs the baseline's Debian packages
# (python3-numpy, python3-scipy) itself when they are missing.
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/bench
mkdir -p "$out"
quick=0
[ "${1:-}" = "--quick" ] && quick=1
sizes="32 64 128 256 512"
[ $quick = 1 ] && sizes="32 64 128"

# the baseline's packages (the ones build.sh installs for the build are not enough)
missing=()
for p in python3 python3-numpy python3-scipy; do
  [ "$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null)" = installed ] || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing the baseline's Debian packages: ${missing[*]}" >&2
  sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
ref=bench/ref_irl.py
/usr/bin/python3 -c 'import numpy, scipy' || { echo "bench/run.sh: /usr/bin/python3 cannot import numpy and scipy" >&2; exit 1; }
for b in build/bench/apprentice_bench build/bench/learners_bench; do
  [ -x "$b" ] || { echo "bench/run.sh: $b is missing (./build.sh bench builds it)" >&2; exit 1; }
done

# the machine and its load before the run, for the table's heading
{
  echo "date: $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "machine: $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1), $(nproc) cores"
  echo "load: $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min) at the start"
} >"$out/machine.txt"

sizes_re=$(echo $sizes | tr ' ' '|')
filter="BM_(ValueIteration(Jacobi|Jacobi2Threads|GaussSeidel)|SoftValueIteration(2Threads)?|PolicyIterationSparseLU)/($sizes_re)/"
echo "apprentice_bench ($filter), 3 repetitions, medians" >&2
build/bench/apprentice_bench --benchmark_filter="$filter" --benchmark_repetitions=3 \
  --benchmark_report_aggregates_only=true --benchmark_format=json >"$out/solvers.json"

# one MaxEnt iteration at 128² against ref_irl.py's (run by the benchmark itself), the 30-iteration
# projection run and, without --quick, the first projection iteration at 512²
lfilter="BM_(MaxEntIteration128_(Cold|Warm)|RefIrlPy_MaxEntIteration128|Projection128_Run30)"
[ $quick = 1 ] || lfilter="BM_(MaxEntIteration128_(Cold|Warm)|RefIrlPy_MaxEntIteration128|Projection128_Run30|Projection512_FirstIteration)"
echo "learners_bench ($lfilter)" >&2
build/bench/learners_bench --benchmark_filter="$lfilter" --benchmark_format=json >"$out/learners.json"

: >"$out/ref.jsonl"
for n in $sizes; do
  echo "ref_irl.py value iteration n=$n" >&2
  /usr/bin/python3 "$ref" --algo vi --n "$n" --gamma 0.99 --tol 1e-6 --repeat 3 >>"$out/ref.jsonl"
  if [ "$n" -le 256 ]; then
    echo "ref_irl.py soft value iteration (one MaxEnt backward pass) n=$n" >&2
    /usr/bin/python3 "$ref" --algo maxent --n "$n" --gamma 0.99 --tol 1e-6 --iters 1 --trajs 50 >>"$out/ref.jsonl"
  fi
done
/usr/bin/python3 bench/compare.py "$out/solvers.json" "$out/ref.jsonl" "$out/learners.json" "$out/machine.txt"
