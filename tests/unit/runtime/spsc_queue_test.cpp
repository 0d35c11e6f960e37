// SPDX-License-Identifier: MIT
// SpscQueue / FrameQueue: full/empty, wrap-around, and a two-thread stress test in which a
// checker thread verifies that every element arrives once, in order, untorn.
#include "core/runtime/spsc_queue.h"

#include <atomic>
#include <cstdint>
#include <thread>

#include <gtest/gtest.h>

#include "core/runtime/frame_queue.h"
#include "tests/support/sanitizer.h"

namespace cmg::core {
namespace {

TEST(runtime_SpscQueue, CapacityRoundsUpToPowerOfTwo) {
  SpscQueue<int> q(5);
  EXPECT_EQ(q.capacity(), 8u);
  EXPECT_THROW(SpscQueue<int>(0), std::invalid_argument);
}

TEST(runtime_SpscQueue, FullAndEmpty) {
  SpscQueue<int> q(4);
  int out = -1;
  EXPECT_TRUE(q.empty());
  EXPECT_FALSE(q.tryPop(out));
  EXPECT_EQ(q.front(), nullptr);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.tryPush(i)) << i;
  EXPECT_FALSE(q.tryPush(99));  // full: refused, nothing overwritten
  EXPECT_EQ(q.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.tryPop(out));
    EXPECT_EQ(out, i);
  }
  EXPECT_FALSE(q.tryPop(out));
  EXPECT_TRUE(q.empty());
}

TEST(runtime_SpscQueue, WrapsAroundManyTimesKeepingOrder) {
  SpscQueue<std::uint64_t> q(8);
  std::uint64_t next = 0, expect = 0, out = 0;
  // Fill partly, drain partly, so head and tail cross the end of the ring at every phase.
  for (int round = 0; round < 1000; ++round) {
    const int pushes = 1 + round % 7;
    for (int i = 0; i < pushes; ++i)
      if (q.tryPush(next)) ++next;
    const int pops = 1 + (round * 3) % 6;
    for (int i = 0; i < pops && q.tryPop(out); ++i) {
      ASSERT_EQ(out, expect);
      ++expect;
    }
    ASSERT_LE(q.size(), q.capacity());
  }
  while (q.tryPop(out)) ASSERT_EQ(out, expect++);
  EXPECT_EQ(expect, next);
  EXPECT_GT(next, 2000u);
}

struct Wide {
  std::uint64_t seq = 0;
  std::uint64_t copy[7] = {};  // all equal to seq: a torn read shows as a mismatch
};

TEST(runtime_SpscQueue, StressTwoThreadsEveryElementOnceInOrderUntorn) {
  // 2e6 elements; a tenth under a sanitizer (tests/support/sanitizer.h).
  constexpr std::uint64_t kCount = test::stressCount(2'000'000, 10);
  SpscQueue<Wide> q(64);  // small ring: many full/empty transitions
  std::atomic<std::uint64_t> received{0};
  std::atomic<bool> bad{false};
  std::thread checker([&] {
    std::uint64_t expect = 0;
    Wide w;
    while (expect < kCount) {
      if (!q.tryPop(w)) {
        test::spinPause();
        continue;
      }
      bool ok = w.seq == expect;
      for (auto c : w.copy) ok = ok && c == w.seq;
      if (!ok) bad.store(true);
      ++expect;
    }
    received.store(expect);
  });
  std::uint64_t fullHits = 0;
  for (std::uint64_t i = 0; i < kCount;) {
    Wide w;
    w.seq = i;
    for (auto& c : w.copy) c = i;
    if (q.tryPush(w)) {
      ++i;
    } else {
      ++fullHits;
      test::spinPause();
    }
  }
  checker.join();
  EXPECT_FALSE(bad.load());
  EXPECT_EQ(received.load(), kCount);
  EXPECT_TRUE(q.empty());
  (void)fullHits;
}

TEST(runtime_FrameQueue, FullEmptyAndWidth) {
  FrameQueue q(3, 2);
  EXPECT_EQ(q.width(), 5u);
  EXPECT_EQ(q.signalCount(), 3u);
  EXPECT_EQ(q.front(), nullptr);
  for (int i = 0; i < 2; ++i) {
    double* s = q.beginPush();
    ASSERT_NE(s, nullptr);
    for (std::size_t k = 0; k < q.width(); ++k) s[k] = i * 10 + static_cast<double>(k);
    q.commitPush();
  }
  EXPECT_EQ(q.beginPush(), nullptr);  // full
  const double* f = q.front();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f[0], 0.0);
  EXPECT_EQ(f[4], 4.0);
  q.pop();
  f = q.front();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f[4], 14.0);
  q.pop();
  EXPECT_EQ(q.front(), nullptr);
}

TEST(runtime_FrameQueue, StressFramesArriveInOrderUntorn) {
  constexpr std::uint64_t kFrames = test::stressCount(300'000, 10);
  FrameQueue q(64, 32);
  std::atomic<bool> bad{false};
  std::thread checker([&] {
    std::uint64_t expect = 0;
    while (expect < kFrames) {
      const double* f = q.front();
      if (!f) {
        test::spinPause();
        continue;
      }
      bool ok = f[0] == static_cast<double>(expect);
      for (std::size_t k = 1; k < q.width(); ++k) ok = ok && f[k] == f[0] + static_cast<double>(k);
      if (!ok) bad.store(true);
      q.pop();
      ++expect;
    }
  });
  for (std::uint64_t i = 0; i < kFrames;) {
    double* s = q.beginPush();
    if (!s) {
      test::spinPause();
      continue;
    }
    for (std::size_t k = 0; k < q.width(); ++k) s[k] = static_cast<double>(i + k);
    q.commitPush();
    ++i;
  }
  checker.join();
  EXPECT_FALSE(bad.load());
}

}  // namespace
}  // namespace cmg::core
