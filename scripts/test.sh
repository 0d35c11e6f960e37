#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One command for CI (.ci/run) and developers. Stages, in this order:
#   deps     installs what is missing (scripts/install-deps.sh --test)
#   hygiene  SPDX lines and clang-format (scripts/check-hygiene.sh)
#   build    the RelWithDebInfo tree (scripts/build.sh, build/)
#   test     every test of build/ — unit, integration, GUI — under xvfb-run
#   asan     the whole suite under AddressSanitizer + UBSan (scripts/sanitize.sh asan, build-asan/)
#   tsan     runtime, devices and conformance tests under ThreadSanitizer (build-tsan/)
#   fuzz     each libFuzzer target for CMGLAB_FUZZ_SECONDS (20) s (tests/fuzz/run.sh)
# Usage:
#   scripts/test.sh                  # what CI runs: every stage (= --all)
#   scripts/test.sh --all            # every stage, asan and tsan included
#   scripts/test.sh --sanitize       # deps, asan, tsan
#   scripts/test.sh --no-sanitize    # every stage but asan and tsan (a quick local run)
#   scripts/test.sh --stages hygiene,fuzz
# A failing stage does not stop the later ones (a failed build skips its tests); the stage table
# at the end gives each stage's result, wall time, CPU time and the load average at its start.
# The CI budget per stage is in docs/testing.md. Exit status: non-zero when any stage failed.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CMGLAB_BUILD_DIR:-$here/build}"
jobs="${CMGLAB_TEST_JOBS:-2}"
all_stages=(deps hygiene build test asan tsan fuzz)
# The default is CI's: every stage, the sanitizer trees included (their budget: docs/testing.md).
stages=("${all_stages[@]}")
while [ $# -gt 0 ]; do
  case "$1" in
    --all) stages=("${all_stages[@]}") ;;
    --sanitize) stages=(deps asan tsan) ;;
    --no-sanitize) stages=(deps hygiene build test fuzz) ;;
    --stages)
      [ $# -ge 2 ] || { echo "test.sh: --stages needs a list (${all_stages[*]})" >&2; exit 2; }
      IFS=, read -r -a stages <<<"$2"
      shift
      ;;
    *) echo "test.sh: unknown option '$1' (--all, --sanitize, --no-sanitize, --stages LIST)" >&2; exit 2 ;;
  esac
  shift
done
for s in "${stages[@]}"; do
  case " ${all_stages[*]} " in
    *" $s "*) ;;
    *) echo "test.sh: unknown stage '$s' (${all_stages[*]})" >&2; exit 2 ;;
  esac
done

# GUI tests need a display; everything runs under one virtual X server. Nothing headless
# constructs a 3D view (Qt DataVisualization segfaults on the offscreen platform).
in_xvfb() {
  if command -v xvfb-run >/dev/null 2>&1; then
    xvfb-run -a -s "-screen 0 1920x1200x24" "$@"
  else
    echo "test.sh: xvfb-run missing; GUI tests will fail" >&2
    "$@"
  fi
}

stage_hygiene() { bash "$here/scripts/check-hygiene.sh"; }
# The test, fuzz and packaging toolchain on top of what the application needs.
stage_deps() { "$here/scripts/install-deps.sh" --test; }
# Tests and benchmarks on (scripts/run.sh configures a fresh tree without them); warnings are
# errors in CI.
stage_build() {
  "$here/scripts/build.sh" -DCMGLAB_BUILD_TESTS=ON -DCMGLAB_BUILD_BENCH=ON -DCMGLAB_WERROR=ON
}
stage_test() { in_xvfb ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 600; }
stage_asan() { "$here/scripts/sanitize.sh" asan; }
stage_tsan() { "$here/scripts/sanitize.sh" tsan; }
stage_fuzz() { "$here/tests/fuzz/run.sh" "${CMGLAB_FUZZ_SECONDS:-20}"; }

# CPU seconds (user + system) used by finished children so far, from bash's `times` (run in
# this shell, not a subshell: a forked shell would start from zero).
cpu_file="$(mktemp "${TMPDIR:-/tmp}/cmglab-test-times.XXXXXX")"
trap 'rm -f "$cpu_file"' EXIT
children_cpu() {
  awk 'NR == 2 { s = 0; for (i = 1; i <= 2; ++i) { split($i, p, /[ms]/); s += p[1] * 60 + p[2] }
                 printf "%.0f", s }' "$cpu_file"
}

report=()
status=0
build_failed=0
started=$(date +%s)
for s in "${stages[@]}"; do
  if [ "$s" = test ] && [ $build_failed -eq 1 ]; then
    report+=("$(printf '%-8s %-7s' "$s" skipped)")
    continue
  fi
  load="$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo '?')"
  echo "test.sh: ---- stage $s (load average $load) ----"
  t0=$(date +%s)
  times >"$cpu_file"
  c0=$(children_cpu)
  if "stage_$s"; then result=ok; else result=FAILED; status=1; fi
  [ "$s" = build ] && [ $result = FAILED ] && build_failed=1
  t1=$(date +%s)
  times >"$cpu_file"
  c1=$(children_cpu)
  report+=("$(printf '%-8s %-7s %6d s wall %7d s CPU   load %s' "$s" "$result" $((t1 - t0)) \
    $((c1 - c0)) "$load")")
done
echo "test.sh: ---- stages ($(($(date +%s) - started)) s in all) ----"
printf '  %s\n' "${report[@]}"
exit $status
