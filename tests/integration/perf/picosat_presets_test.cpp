// SPDX-License-Identifier: MIT
// The picosat speed-ups of issue 17 (block elimination of the [ω̇; δ̈] system, the tracked
// nearest-singular-point search for sing_dist) change no result: every picosat preset, run
// through the real `cmglab run`, ends with the same status, tick count and step outcomes, and
// every final signal within 1e-6 relative (1e-9 absolute for values that end near zero) of the
// references recorded from main before the change (picosat_finals.json, made by
// record_picosat_finals.sh — its header says when to rerun it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/child_process.h"

namespace {

using cmg::test::runChild;
using cmg::test::tempPath;

const nlohmann::json& reference() {
  static const nlohmann::json j = [] {
    std::ifstream in(std::string(CMGLAB_SOURCE_DIR) +
                     "/tests/integration/perf/picosat_finals.json");
    return nlohmann::json::parse(in);
  }();
  return j;
}

std::vector<std::string> presetNames() {
  std::vector<std::string> names;
  for (const auto& [name, value] : reference()["presets"].items()) names.push_back(name);
  return names;
}

class PicosatPreset : public ::testing::TestWithParam<std::string> {};

TEST_P(PicosatPreset, EndsWithTheFinalsRecordedBeforeTheSpeedUps) {
  const std::string name = GetParam();
  const nlohmann::json& ref = reference()["presets"][name];
  const std::string seq =
      std::string(CMGLAB_SOURCE_DIR) + "/resources/sequences/picosat/" + name + ".json";
  const std::string summaryPath = tempPath(name + "-summary.json");
  const auto r = runChild(
      {CMGLAB_BINARY, "run", "--rig", "picosat", "--sequence", seq, "--summary", summaryPath});
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;
  std::ifstream in(summaryPath);
  const nlohmann::json s = nlohmann::json::parse(in);
  std::remove(summaryPath.c_str());

  EXPECT_EQ(s["status"], ref["status"]);
  EXPECT_EQ(s["ticks"], ref["ticks"]);
  ASSERT_EQ(s["steps"].size(), ref["steps"].size());
  for (std::size_t k = 0; k < s["steps"].size(); ++k) {
    EXPECT_EQ(s["steps"][k]["name"], ref["steps"][k][0]);
    EXPECT_EQ(s["steps"][k]["status"], ref["steps"][k][1]);
    EXPECT_NEAR(s["steps"][k]["t_end"].get<double>(), ref["steps"][k][2].get<double>(), 1e-9);
  }
  // Every signal of the reference is still there and ends where it ended.
  int compared = 0;
  for (const auto& [signal, expected] : ref["final"].items()) {
    ASSERT_TRUE(s["final"].contains(signal)) << signal;
    const auto& got = s["final"][signal];
    if (expected.is_null()) {
      EXPECT_TRUE(got.is_null()) << signal;
      continue;
    }
    const double a = got.get<double>(), b = expected.get<double>();
    const double tol = std::max(1e-6 * std::max(std::fabs(a), std::fabs(b)), 1e-9);
    EXPECT_NEAR(a, b, tol) << name << ": final " << signal;
    ++compared;
  }
  EXPECT_GT(compared, 40);  // the picosat rig has ~60 signals: the fixture is not empty
}

INSTANTIATE_TEST_SUITE_P(EveryPreset, PicosatPreset, ::testing::ValuesIn(presetNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

// The fixture covers every preset in the repository: a new preset needs its reference.
TEST(PicosatPresetFixture, CoversEveryPresetInTheRepository) {
  std::vector<std::string> files;
  const std::string dir = std::string(CMGLAB_SOURCE_DIR) + "/resources/sequences/picosat";
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".json") files.push_back(e.path().stem().string());
  }
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, presetNames());
}

}  // namespace
