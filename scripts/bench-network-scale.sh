#!/usr/bin/env bash
# Issue 5: cost per Newton iteration and peak memory of fibre networks of N = 100, 1000 and
# 10000 fibres, each N and thread count in its own process (bench/network_scale.cpp), with
# 1 and 2 OpenMP threads. Collects the JSON lines into bench/results/network_scale.json (a
# JSON array, one run per line) and draws docs/images/network_scale.png
# (python/tools/plot_scaling.py). Usage:
#   scripts/bench-network-scale.sh [build-dir]          (default build, Release)
# Environment: SIZES (default "100 1000 10000"), THREADS ("1 2"), REPEATS (3; REPEATS_BIG,
# default 1, for N >= 1000: each timing is then one call after a warm-up call), SOLVERS
# (linear solvers for N <= 1000, default "sparse_lu"; names that make_linear_solver does
# not know are reported as unavailable), SOLVERS_BIG (for N > 1000, default "petsc": MUMPS,
# the one direct solver that factorizes ~1e6 dofs in minutes here), THREADS_BIG (for
# N > 1000, default "1"; such runs take one call per timing, no warm-up), MODEL_DIR (instead of --fibres N,
# run the model files MODEL_DIR/network_N.yaml), OUT (default bench/results/network_scale.json),
# NO_PLOT=1 to skip the plot.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
exe="$build/bench/network_scale"
[ -x "$exe" ] || { echo "build it first: ninja -C $build network_scale" >&2; exit 2; }
out=${OUT:-bench/results/network_scale.json}
mkdir -p "$(dirname "$out")"
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
export OMP_DYNAMIC=false
for n in ${SIZES:-100 1000 10000}; do
  threads=${THREADS:-1 2}
  [ "$n" -gt 1000 ] && threads=${THREADS_BIG:-1}
  for t in $threads; do
    solvers=${SOLVERS:-sparse_lu}
    extra=()
    [ "$n" -gt 1000 ] && solvers=${SOLVERS_BIG:-petsc} && extra=(--no-warmup)
    repeats=${REPEATS:-3}
    [ "$n" -ge 1000 ] && repeats=${REPEATS_BIG:-1}
    if [ -n "${MODEL_DIR:-}" ]; then
      src=(--model "$MODEL_DIR/network_$n.yaml")
    else
      # the boxes of examples/network_scale/README.md (side sqrt(N / 50), 4 decimals)
      side=$(/usr/bin/python3 -c "print('%.4f' % ($n / 50) ** 0.5)")
      src=(--fibres "$n" --box "$side,$side,0.1")
    fi
    echo "N = $n, $t thread(s), solvers $solvers ..." >&2
    line=$(OMP_NUM_THREADS=$t "$exe" "${src[@]}" --label "N=$n" --repeats "$repeats" \
             --solvers "$solvers" "${extra[@]}")
    echo "$line" | tee -a "$tmp" >&2
  done
done
{ echo "["; sed '$!s/$/,/' "$tmp"; echo "]"; } > "$out"
echo "wrote $out" >&2
if [ "${NO_PLOT:-0}" != 1 ]; then
  /usr/bin/python3 python/tools/plot_scaling.py "$out" docs/images/network_scale.png
fi
