#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Benchmark of issue 16: N gyrobike recovery cases (default 1000; the LQR with the hardware
# imperfections on, as resources/sweeps/gyrobike-lqr-backlash.json; case i with plant.noise_seed
# = 1 + i, what `--seeds N` gives) three ways on the same machine, side by side:
#   1. a shell loop of `cmglab run` (one process per case, what users did before `cmglab sweep`)
#   2. `cmglab sweep --jobs 1`
#   3. `cmglab sweep --jobs 2`
# and prints wall time, CPU time (user + sys, children included), the load average before and
# after each, and checks that every way counts the same passing cases. Results: docs/PERFORMANCE.md.
#
#   scripts/bench-sweep.sh [BUILD_DIR] [N]      (BUILD_DIR default: build)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
n="${2:-1000}"
cmglab="$build/cmglab"
seq="$here/resources/sequences/gyrobike/recovery.json"
work="$(mktemp -d "${TMPDIR:-/tmp}/cmglab-bench-sweep.XXXXXX")"
trap 'rm -rf "$work"' EXIT

TIMEFORMAT='%R %U %S'
load() { cut -d' ' -f1-3 /proc/loadavg; }
measure() {  # name command...: prints "name wall cpu load-before load-after"
  local name="$1"; shift
  local before; before="$(load)"
  local t; t="$( { time "$@" >/dev/null 2>&1; } 2>&1 | tail -1)"
  read -r wall user sys <<<"$t"
  printf '%-22s wall %8.2f s   cpu %8.2f s   load before %s   after %s\n' \
    "$name" "$wall" "$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }')" "$before" "$(load)"
}

loop() {
  local pass=0
  for ((i = 0; i < n; i++)); do
    if "$cmglab" run --rig gyrobike --sequence "$seq" --set controller.mode=lqr \
         --set plant.imperfections=true \
         --set plant.noise_seed=$((1 + i)) >/dev/null 2>&1; then
      pass=$((pass + 1))
    fi
  done
  echo "$pass" >"$work/loop.pass"
}
sweep() {  # jobs
  "$cmglab" sweep --rig gyrobike --sequence "$seq" --set controller.mode=lqr \
    --set plant.imperfections=true --seeds "$n" \
    --jobs "$1" --quiet --out "$work/sweep-$1" || true
}

echo "cmglab sweep benchmark: $n gyrobike recovery cases; $(nproc) cores; $(uname -srm); $(date -u +%FT%TZ)"
measure "shell loop (cmglab run)" loop
measure "cmglab sweep --jobs 1" sweep 1
measure "cmglab sweep --jobs 2" sweep 2
passed() { sed -n 's/^  "passed": \([0-9]*\),$/\1/p' "$work/sweep-$1/summary.json"; }
echo "passing cases: loop $(cat "$work/loop.pass"), sweep --jobs 1 $(passed 1), sweep --jobs 2 $(passed 2)"
if cmp -s "$work/sweep-1/results.csv" "$work/sweep-2/results.csv"; then
  echo "results.csv of --jobs 1 and --jobs 2: identical"
else
  echo "results.csv of --jobs 1 and --jobs 2: DIFFER" >&2
  exit 1
fi
[ "$(cat "$work/loop.pass")" = "$(passed 2)" ] || { echo "pass counts differ" >&2; exit 1; }
