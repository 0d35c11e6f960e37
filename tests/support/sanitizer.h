// SPDX-License-Identifier: MIT
#pragma once
// Whether this test binary was built with a sanitizer (scripts/sanitize.sh, CMGLAB_SANITIZE).
//
// Stress tests scale their iteration counts with it: ThreadSanitizer makes every atomic access
// and every spin of a busy-wait 5–15× slower, so a two-thread stress of millions of elements
// that takes a second in the plain build takes many minutes there, and on two shared cores a
// spinning peer starves the thread it waits for. The tests keep their structure (the same ring
// size, so the same full/empty transitions per element); only the count shrinks.

#include <thread>

namespace cmg::test {

#if defined(__SANITIZE_THREAD__)
inline constexpr bool kThreadSanitizer = true;
#else
inline constexpr bool kThreadSanitizer = false;
#endif

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif

inline constexpr bool kAnySanitizer = kThreadSanitizer || kAddressSanitizer;

/// `plain` iterations in a plain build, `plain / divisor` under a sanitizer (at least 1).
constexpr unsigned long long stressCount(unsigned long long plain, unsigned long long divisor) {
  if (!kAnySanitizer) return plain;
  const unsigned long long n = plain / divisor;
  return n > 0 ? n : 1;
}

/// One failed attempt of a busy-wait: nothing in a plain build (the stress is the spinning),
/// a yield under a sanitizer so that the peer the loop waits for gets the core.
inline void spinPause() {
  if constexpr (kAnySanitizer) std::this_thread::yield();
}

}  // namespace cmg::test
