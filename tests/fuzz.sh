#!/usr/bin/env bash
# The libFuzzer targets (fuzz/, docs/validation.md section 5): builds them with
# clang-14 and the `fuzz` preset's flags (ASan+UBSan) into EDL_FUZZ_BUILD and
# runs each for EDL_FUZZ_SECONDS (default 25 s) from its seed corpus in
# fuzz/corpus/<target>/ (new inputs go to a scratch copy, not the repo). Any
# crash, leak, sanitizer report, slow input (> 10 s) or out-of-memory fails.
source "$(dirname "$0")/lib.sh"
FUZZ_BUILD="${EDL_FUZZ_BUILD:?EDL_FUZZ_BUILD must name the fuzz build folder}"
secs=${EDL_FUZZ_SECONDS:-25}
command -v clang++-14 > /dev/null || fail "clang++-14 not found (deploy/install-deps.sh installs clang-14 and libclang-rt-14-dev)"
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
(cd "$SRC" && cmake --preset fuzz -B "$FUZZ_BUILD" "${launcher[@]}") > "$WORK/configure.log" 2>&1 ||
  { cat "$WORK/configure.log"; fail "configuring the fuzz build"; }
cmake --build "$FUZZ_BUILD" --target edl_fuzzers -j "$(nproc)" > "$WORK/build.log" 2>&1 ||
  { tail -60 "$WORK/build.log"; fail "building the fuzz targets"; }
for t in scenario esri_dem gdal_dem messages; do
  mkdir -p "$WORK/corpus_$t"
  rc=0
  (cd "$WORK" && "$FUZZ_BUILD/bin/edl_fuzz_$t" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 "$WORK/corpus_$t" "$SRC/fuzz/corpus/$t") > "$WORK/$t.log" 2>&1 || rc=$?
  [[ $rc == 0 ]] || { tail -80 "$WORK/$t.log"; fail "edl_fuzz_$t: exit $rc (artifact in $WORK; KEEP=1 keeps it)"; }
  runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$WORK/$t.log" | grep -o '[0-9]*$')
  pass "edl_fuzz_$t: $runs executions in $secs s, no finding"
done
