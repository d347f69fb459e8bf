#!/usr/bin/env bash
# Hardening checks (docs/hardening.md):
#   (a) libFuzzer targets fuzz/fuzz_model_reader.cpp and fuzz/fuzz_section.cpp, built with
#       clang -fsanitize=fuzzer,address,undefined, replaying fuzz/regressions/<target>/ and
#       then fuzzing FUZZ_SECONDS (default 60) each from a seed corpus made from examples/;
#   (b) the whole project built with clang -fsanitize=address,undefined -O1 in build-asan,
#       ctest there. One library build serves both: it also carries the coverage
#       instrumentation (-fsanitize=fuzzer-no-link) the fuzz targets need.
#   (c) valgrind memcheck (--error-exitcode=1) on `sectio run` of examples/rollup and
#       examples/elastica, with the Release build of scripts/setup.sh (build/).
# Usage: scripts/run-hardening.sh [fuzz|asan|valgrind ...]   (default: all three)
# Env: FUZZ_SECONDS, JOBS (default 2), SECTIO_HARDENING_KEEP=1 keeps the fuzz corpus.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
jobs="${JOBS:-2}"
fuzz_seconds="${FUZZ_SECONDS:-60}"
parts=("$@")
[ ${#parts[@]} -eq 0 ] && parts=(asan fuzz valgrind)
asan_dir="$root/build-asan"
san_flags="-O1 -g -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"

configure_asan() {
  # No Python module here: a sanitized extension cannot be loaded into the unsanitized
  # interpreter (undefined __asan/__ubsan symbols); the bindings are covered by ctest in
  # the ordinary build, the library they wrap by everything below.
  # No PETSc either: Open MPI under ASan reports its own leaks and uninitialized reads
  # (noise); the PETSc backend is tested in the ordinary build. No tests/examples: its
  # whole solves run in the normal suite only (see run_asan), building them cost a minute.
  cmake -S "$root" -B "$asan_dir" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DSECTIO_BUILD_BENCHMARKS=OFF \
    -DSECTIO_BUILD_PYTHON=OFF -DSECTIO_WITH_PETSC=OFF -DSECTIO_BUILD_EXAMPLE_TESTS=OFF \
    -DCMAKE_CXX_COMPILER=clang++ "-DCMAKE_CXX_FLAGS=$san_flags -fsanitize=fuzzer-no-link" \
    "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
    "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined" \
    > "$asan_dir.cmake.log" 2>&1 || { cat "$asan_dir.cmake.log"; return 1; }
}
t_start=$(date +%s)
stamp() { echo "[run-hardening $(( $(date +%s) - t_start )) s] $*"; }

run_fuzz() {
  local bdir="$root/build-fuzz"
  mkdir -p "$bdir"
  stamp "fuzz: sectio_core (clang, address, undefined, fuzzer-no-link) in build-asan"
  configure_asan
  ninja -C "$asan_dir" -j "$jobs" sectio_core > "$bdir.build.log" 2>&1 || { tail -50 "$bdir.build.log"; return 1; }
  local libs
  libs="$asan_dir/libsectio_core.a $(pkg-config --libs yaml-cpp 2>/dev/null || echo -lyaml-cpp)"
  libs+=" -lumfpack -lamd -lsuitesparseconfig -fopenmp -lpthread"  # UMFPACK backend
  local incs="-I$root/src -I/usr/include/eigen3 -I/usr/include/suitesparse"
  for t in fuzz_model_reader fuzz_section; do
    stamp "fuzz: linking $t"
    clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
      -fno-omit-frame-pointer $incs "$root/fuzz/$t.cpp" $libs -o "$bdir/$t" \
      || return 1
  done
  # Seed corpora from examples/ as they are (fuzz_section.cpp bounds the work of fine
  # resolutions and graded rules itself), plus a section and a model file that read the
  # harness's table (fuzz/fuzz_table.hpp writes table.json).
  local corpus="$bdir/corpus"
  rm -rf "$corpus"
  mkdir -p "$corpus/fuzz_model_reader" "$corpus/fuzz_section"
  for f in "$root"/examples/*/*.yaml; do
    case "$f" in */sections/*) ;; *) cp "$f" "$corpus/fuzz_model_reader/";; esac
  done
  for f in "$root"/examples/sections/*; do
    cp "$f" "$corpus/fuzz_section/"
  done
  sed -e '$a ssip: {type: table, file: table.json}' -e '/^resolution/d' \
    "$root/examples/sections/disks_vdw_table.yaml" > "$corpus/fuzz_section/table_seed.yaml"
  sed -e 's/^    ssip: quadrature$/    ssip: {type: table, file: table.json}/' \
    -e '/^    potential:/d' -e '/^    resolution:/d' -e '/^    density:/d' \
    "$root/examples/crossed_fibers_debye/circle.yaml" > "$corpus/fuzz_model_reader/table_seed.yaml"
  for t in fuzz_model_reader fuzz_section; do
    local reg="$root/fuzz/regressions/$t"
    if [ -d "$reg" ] && [ -n "$(ls -A "$reg" 2>/dev/null)" ]; then
      stamp "fuzz: $t replaying regressions in fuzz/regressions/$t"
      (cd "$bdir" && OMP_NUM_THREADS=1 "./$t" -runs=1 "$reg"/*)
    fi
    stamp "fuzz: $t for $fuzz_seconds s"
    mkdir -p "$bdir/artifacts/$t"
    (cd "$bdir" && OMP_NUM_THREADS=1 "./$t" -max_total_time="$fuzz_seconds" -max_len=2048 \
       -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$bdir/artifacts/$t/" "$corpus/$t" > "$bdir/$t.log" 2>&1) || {
      tail -60 "$bdir/$t.log"
      echo "fuzz: $t found a failure; input in $bdir/artifacts/$t/ -- copy it to"
      echo "      fuzz/regressions/$t/ (and fix) so that it stays a regression test"
      return 1
    }
    grep -E "stat::number_of_executed_units|cov:" "$bdir/$t.log" | tail -2
  done
}

run_asan() {
  local bdir="$asan_dir"
  stamp "asan: building the project with clang -fsanitize=address,undefined -O1 in build-asan"
  configure_asan
  ninja -C "$bdir" -j "$jobs" > "$bdir.build.log" 2>&1 || { tail -50 "$bdir.build.log"; return 1; }
  stamp "asan: ctest"
  # detect_leaks stays on; UBSan stops at the first report (no-recover above).
  # The worked examples of tests/examples (whole nonlinear solves with quadrature laws, a
  # minute each in Release, ten times that at -O1 with sanitizers) run in the normal suite
  # only: they use the same code paths as the unit tests that run here.
  # So do the whole solves below, each 45-300 s here (1,600 s of the 2,300 s serial time
  # measured on the clean clone, CTestCostData): backend and thread comparisons of a network,
  # long time integrations, the graded-rule sweeps, the Newton floor runs and the Python
  # guide. Their code paths run here through the unit tests; they run unsanitized above.
  local long='^examples\.|^py\.test_ssip_guide$'
  long+='|^solve\.LinearSolvers\.CrosslinkedNetwork|^solve\.NewtonFloor\.'
  long+='|^dynamics\.TimeIntegration\.(FreeSpinningBeam|AdaptiveSteps|CantileverFirstBending)'
  long+='|^model\.NetworkGenerator\.SmallNetworkSolves|^model\.ThreadDeterminism\.StaticSolve'
  long+='|^molecular\.GradedMolecularLaw\.(OverlappingSections|NonCircularShapes)'
  long+='|^interaction\.SectionBeamModel\.CrossedFibresAgainstDerjaguin'
  long+='|^model\.ShortRangeLimit\.SsipBeamConverges'
  (cd "$bdir" && ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
     OMP_NUM_THREADS=2 ctest -j "$jobs" --output-on-failure --timeout 1200 -E "$long")
}

run_valgrind() {
  # The Release build of scripts/setup.sh (build/), not a build of its own: memcheck needs no
  # debug build to find invalid reads or leaks, and a separate -O1 -g build of the library
  # cost 5-14 minutes of the test command (docs/hardening.md). Only configured here when
  # this script runs without setup.sh before it.
  local bdir="$root/build"
  if [ ! -f "$bdir/build.ninja" ]; then
    cmake -S "$root" -B "$bdir" -G Ninja -DCMAKE_BUILD_TYPE=Release > "$bdir.cmake.log" 2>&1 \
      || { cat "$bdir.cmake.log"; return 1; }
  fi
  stamp "valgrind: sectio of the Release build in build/"
  ninja -C "$bdir" -j "$jobs" sectio > "$root/build-valgrind.build.log" 2>&1 \
    || { tail -50 "$root/build-valgrind.build.log"; return 1; }
  local out
  out="$(mktemp -d)"
  for ex in rollup/rollup.yaml elastica/elastica.yaml; do
    stamp "valgrind: sectio run examples/$ex"
    OMP_NUM_THREADS=1 valgrind --tool=memcheck --error-exitcode=1 --leak-check=full \
      --errors-for-leak-kinds=definite --track-origins=yes --quiet \
      "$bdir/sectio" run "$root/examples/$ex" --out "$out/$(dirname "$ex")" --quiet > "$out/log" 2>&1 \
      || { cat "$out/log"; rm -rf "$out"; return 1; }
  done
  rm -rf "$out"
}

for p in "${parts[@]}"; do
  case "$p" in
    fuzz) run_fuzz ;;
    asan) run_asan ;;
    valgrind) run_valgrind ;;
    *) echo "unknown part '$p' (fuzz, asan, valgrind)"; exit 2 ;;
  esac
done
stamp "all passed (${parts[*]})"
