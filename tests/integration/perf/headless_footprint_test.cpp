// SPDX-License-Identifier: MIT
// Issue 17 through the real binary: the run set-up does not build a 65 536-event queue per
// consumer (8 MB constructed and page-faulted before every run) — a run's peak resident set
// stays close to that of `cmglab --version` — while a sequence that produces thousands of events
// still reports every one of them; and `ident --integrating` refuses a million-row response that
// is not integrating (exit 2, the file named) instead of fitting it for tens of seconds (the
// ctest TIMEOUT is the only clock here).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/child_process.h"
#include "tests/support/sanitizer.h"

namespace {

using cmg::test::runChild;
using cmg::test::tempPath;

TEST(RunSetUp, AZeroLengthRunStaysWithinAFewMegabytesOfTheVersionCommand) {
  // Best of three against allocator noise; the former queues alone were 8 MB (summary), and
  // 16 MB with a run log.
  if (cmg::test::kAddressSanitizer)
    GTEST_SKIP() << "RSS budgets are the plain build's: AddressSanitizer's shadow memory and "
                    "quarantine add megabytes to every allocation pattern";
  long version = 1L << 30, run = 1L << 30, logged = 1L << 30;
  const std::string runs = tempPath("runs");
  for (int k = 0; k < 3; ++k) {
    version = std::min(version, runChild({CMGLAB_BINARY, "--version"}).maxRssKiB);
    const auto r = runChild({CMGLAB_BINARY, "run", "--rig", "ecp750", "--duration", "0"});
    ASSERT_EQ(r.status, 0) << r.err;
    run = std::min(run, r.maxRssKiB);
    const auto l =
        runChild({CMGLAB_BINARY, "run", "--rig", "ecp750", "--duration", "0", "--runs-dir", runs});
    ASSERT_EQ(l.status, 0) << l.err;
    logged = std::min(logged, l.maxRssKiB);
  }
  std::filesystem::remove_all(runs);
  EXPECT_LT(run - version, RUN_RSS_BUDGET_KIB) << "version " << version << " KiB, run " << run;
  EXPECT_LT(logged - version, LOGGED_RSS_BUDGET_KIB)
      << "version " << version << " KiB, logged run " << logged;
}

TEST(RunSetUp, ASequenceOfThousandsOfEventsReportsEveryOne) {
  // 1500 iterations of a one-tick step: 3000 step events, every one in the summary (the queue is
  // sized from the sequence, not fixed).
  const std::string seq = tempPath("many-events.json");
  std::ofstream(seq) << R"({"name": "many events", "rig": "ecp750",
    "steps": [{"repeat": {"name": "loop", "max_iterations": 1500, "on_max": "next",
               "until": [{"signal": "q1", "above": 1e9}],
               "steps": [{"name": "tick", "mode": "hold", "duration": 0.001}]}}]})";
  const auto r =
      runChild({CMGLAB_BINARY, "run", "--rig", "ecp750", "--sequence", seq, "--summary", "-"});
  std::remove(seq.c_str());
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;
  const auto s = nlohmann::json::parse(r.out);
  int started = 0, finished = 0;
  for (const auto& e : s["events"]) {
    if (e.value("type", "") == "step_started") ++started;
    if (e.value("type", "") == "step_ended") ++finished;
  }
  EXPECT_EQ(started, 1500);
  EXPECT_EQ(finished, 1500);
}

TEST(IdentIntegrating, RefusesAMillionRowSettlingResponseAtOnce) {
  // A first-order step response (K = 2, T = 0.5 s) sampled at 100 kHz for 10 s: it settles, it
  // does not ramp.
  const std::string csv = tempPath("settling.csv");
  {
    std::FILE* f = std::fopen(csv.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("t,u,y\n", f);
    for (int k = 0; k < 1000000; ++k) {
      const double t = k * 1e-5;
      const double u = t >= 1.0 ? 1.0 : 0.0;
      const double y = t >= 1.0 ? 2.0 * (1.0 - std::exp(-(t - 1.0) / 0.5)) : 0.0;
      std::fprintf(f, "%.5f,%g,%.9g\n", t, u, y + 1e-4 * std::sin(1e3 * t));
    }
    std::fclose(f);
  }
  const auto r = runChild({CMGLAB_BINARY, "ident", "--step", csv, "--integrating"});
  std::remove(csv.c_str());
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(csv), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("does not keep ramping"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("without --integrating"), std::string::npos) << r.err;
}

}  // namespace
