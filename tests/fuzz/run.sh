#!/usr/bin/env bash
# Runs the wire-protocol fuzzers for SECONDS each (default 20) with clang's libFuzzer,
# AddressSanitizer and UndefinedBehaviorSanitizer, starting from tests/fuzz/corpus:
#   devices_fuzz_decoder    the host's C++ decoder and payload decoders (fuzz_decoder.cpp)
#   devices_fuzz_c_decoder  the reference firmware's C decoder against the C++ one, and its
#                           device state machine (fuzz_c_decoder.cpp, devices/firmware)
# New interesting inputs go to build-fuzz/corpus (not the checked-in corpus); crashes to
# tests/fuzz/artifacts/ (git-ignored). Exit status: 0 clean, non-zero on a finding or build error.
#
#   tests/fuzz/run.sh 20            # CI
#   tests/fuzz/run.sh 600           # a longer soak
set -euo pipefail
seconds="${1:-20}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${CMGLAB_FUZZ_BUILD:-$root/build-fuzz}"
cxx="${CXX_FUZZ:-clang++}"
cc="${CC_FUZZ:-clang}"
command -v "$cxx" >/dev/null || { echo "run.sh: $cxx not found (libFuzzer needs clang)" >&2; exit 2; }
command -v "$cc" >/dev/null || { echo "run.sh: $cc not found (libFuzzer needs clang)" >&2; exit 2; }

cmake -S "$here" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_C_COMPILER="$cc" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
ninja -C "$build" -j2 devices_fuzz_decoder devices_fuzz_c_decoder >/dev/null
mkdir -p "$here/artifacts"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for target in devices_fuzz_decoder devices_fuzz_c_decoder; do
  # Each target keeps its own new inputs (they are interesting to that target's coverage).
  mkdir -p "$build/corpus-$target"
  echo "run.sh: $target for $seconds s" >&2
  "$build/$target" -max_total_time="$seconds" -max_len=4096 -timeout=10 \
    -artifact_prefix="$here/artifacts/$target-" -print_final_stats=1 \
    "$build/corpus-$target" "$here/corpus"
done
