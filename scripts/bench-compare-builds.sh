#!/usr/bin/env bash
# Issue 16.6: one Newton iteration of the 1,000-fibre network (bench/network_scale.cpp, the
# network of examples/network_scale/README.md) in two builds side by side, alternating
# BASE and NEW runs so that both see the same machine, with a per-part breakdown and a
# relative comparison of the results (python/tools/compare_dumps.py).
#   scripts/bench-compare-builds.sh BASE_BUILD NEW_BUILD
# BASE_BUILD/bench/network_scale and NEW_BUILD/bench/network_scale must exist (the base
# needs the --dump option: bench/network_scale.cpp of 2070b50 or later, or that patch).
# Env: FIBRES (1000), THREADS ("2"), ROUNDS (2), REPEATS (3, medians inside a run),
#      BASE_BLAS_DIRS (LD_LIBRARY_PATH of the base runs; default Debian's reference BLAS and
#      LAPACK, what the base build ran on), NEW_BLAS_DIRS (default: the system's BLAS),
#      OUT (bench/results/compare_builds.json).
set -euo pipefail
cd "$(dirname "$0")/.."
base=$1 new=$2
fibres=${FIBRES:-1000}
out=${OUT:-bench/results/compare_builds.json}
ref_blas=/usr/lib/x86_64-linux-gnu/blas:/usr/lib/x86_64-linux-gnu/lapack
base_blas=${BASE_BLAS_DIRS-$ref_blas}
new_blas=${NEW_BLAS_DIRS-}
side=$(/usr/bin/python3 -c "print('%.4f' % ($fibres / 50) ** 0.5)")
dumps=$(mktemp -d)
trap 'rm -rf "$dumps"' EXIT
mkdir -p "$(dirname "$out")"
: > "$out.tmp"
export OMP_DYNAMIC=false
for round in $(seq 1 "${ROUNDS:-2}"); do
  for t in ${THREADS:-2}; do
    for which in base new; do
      if [ "$which" = base ]; then exe=$base/bench/network_scale blas=$base_blas
      else exe=$new/bench/network_scale blas=$new_blas; fi
      echo "[$(date +%T)] round $round, $which, $t threads" >&2
      LD_LIBRARY_PATH=$blas OMP_NUM_THREADS=$t "$exe" --fibres "$fibres" --box "$side,$side,0.1" \
        --solvers umfpack --repeats "${REPEATS:-3}" --label "$which-t$t-r$round" \
        --dump "$dumps/$which-t$t" > "$dumps/run.out" 2> "$dumps/run.err" \
        || { echo "$exe failed:" >&2; tail -5 "$dumps/run.err" >&2; exit 1; }
      tail -1 "$dumps/run.out" >> "$out.tmp"
    done
    /usr/bin/python3 python/tools/compare_dumps.py "$dumps/base-t$t" "$dumps/new-t$t" >&2 || true
  done
done
mv "$out.tmp" "$out"
/usr/bin/python3 - "$out" <<'PY'
import json, statistics, sys
runs = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
parts = [('boxes + pair search', lambda r: r['t_boxes'] + r['t_pair_search']),
         ('residual', lambda r: r['t_residual']),
         ('residual + tangent', lambda r: r['t_tangent']),
         ('sparse matrix', lambda r: r['t_to_sparse']),
         ('factorize', lambda r: r['solvers']['umfpack']['t_factorize']),
         ('solve', lambda r: r['solvers']['umfpack']['t_solve']),
         ('Newton iteration', lambda r: r['t_newton_iteration'])]
groups = {}
for r in runs:
    which, t, _ = r['label'].split('-')
    groups.setdefault((t, which), []).append(r)
print('| threads | part | base (s) | new (s) | new / base (spread) |')
print('|---|---|---:|---:|---:|')
for t in sorted({k[0] for k in groups}):
    b, n = groups.get((t, 'base'), []), groups.get((t, 'new'), [])
    for name, f in parts:
        try:
            vb, vn = [f(r) for r in b], [f(r) for r in n]
        except KeyError:
            continue
        ratios = [y / x for x, y in zip(vb, vn)]
        print(f'| {t[1:]} | {name} | {statistics.median(vb):.3g} | {statistics.median(vn):.3g} '
              f'| {statistics.median(ratios):.3f} ({min(ratios):.3f}-{max(ratios):.3f}) |')
PY
