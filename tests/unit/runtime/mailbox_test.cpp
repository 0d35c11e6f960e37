// SPDX-License-Identifier: MIT
// Mailbox: latest value wins, freshness flag, and no torn reads under a concurrent writer.
#include "core/runtime/mailbox.h"

#include <atomic>
#include <cstdint>
#include <thread>

#include <gtest/gtest.h>

#include "tests/support/sanitizer.h"

namespace cmg::core {
namespace {

struct Snapshot {
  std::uint64_t v[16] = {};
};

TEST(runtime_Mailbox, LatestValueAndFreshness) {
  Mailbox<int> m(7);
  int out = 0;
  EXPECT_FALSE(m.readFresh(out));
  EXPECT_EQ(out, 7);
  m.write(1);
  m.write(2);
  m.write(3);
  EXPECT_TRUE(m.readFresh(out));
  EXPECT_EQ(out, 3);  // intermediate values are skipped
  EXPECT_FALSE(m.readFresh(out));
  EXPECT_EQ(out, 3);  // still the latest
  m.write(4);
  EXPECT_EQ(m.read(), 4);
}

TEST(runtime_Mailbox, ConcurrentWriterNeverTearsAndNeverGoesBack) {
  Mailbox<Snapshot> m;
  constexpr std::uint64_t kWrites = test::stressCount(1'000'000, 10);
  std::atomic<bool> stop{false};
  std::atomic<bool> bad{false};
  std::thread reader([&] {
    std::uint64_t last = 0;
    Snapshot s;
    while (!stop.load(std::memory_order_relaxed)) {
      m.readFresh(s);
      for (auto x : s.v)
        if (x != s.v[0]) bad.store(true);
      if (s.v[0] < last) bad.store(true);
      last = s.v[0];
    }
  });
  Snapshot s;
  for (std::uint64_t i = 1; i <= kWrites; ++i) {
    for (auto& x : s.v) x = i;
    m.write(s);
  }
  stop.store(true);
  reader.join();
  EXPECT_FALSE(bad.load());
  Snapshot last;
  m.readFresh(last);
  EXPECT_EQ(last.v[0], kWrites);
}

}  // namespace
}  // namespace cmg::core
