// SPDX-License-Identifier: MIT
// The picosat planning preview (core/session/momentum_path_plan.h, issue 15 §3): the planned
// momentum path is the commanded H trajectory the run follows, it is the path the real headless
// run records, and its margin is sing_dist evaluated along it (the nearest sampled singular
// point of the envelope the rig builds).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "core/common/resource_paths.h"
#include "core/rigs/picosat/momentum_envelope.h"
#include "core/rigs/picosat/singular_point_index.h"
#include "core/session/dry_run.h"
#include "core/session/headless_run.h"
#include "core/session/momentum_path_plan.h"

namespace cmg::core {
namespace {

namespace fs = std::filesystem;

std::string preset(const std::string& name) {
  return presetDir("picosat") + "/" + name;
}

double norm(const std::array<double, 3>& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

TEST(PicosatPlan, ThePlannedPathIsTheCommandedMomentumTrajectory) {
  const ParameterRegistry p = applySequenceSettings("picosat", preset("yaw-slew-30.json"));
  const MomentumPathPlan plan = planMomentumPath(p, preset("yaw-slew-30.json"));
  ASSERT_GT(plan.samples.size(), 20u);
  EXPECT_EQ(plan.state, SequenceState::Completed);
  double maxH = 0.0;
  for (const auto& s : plan.samples) maxH = std::max(maxH, norm(s.H));
  ASSERT_GT(maxH, 1e-4) << "the slew must move the cluster momentum";
  // H follows H(0) + integral(-tau_cmd - w x H): the steering law delivers the torque asked
  // for; what is left is the gimbal rate servos' lag at the start of the slew (about 5 % of
  // the largest momentum of the slew with the shipped drive model), bounded here at 10 %.
  EXPECT_LT(plan.maxCommandError, 0.10 * maxH) << toJson(plan).dump(1).substr(0, 2000);
}

TEST(PicosatPlan, TheMarginIsSingDistEvaluatedAlongThePath) {
  const ParameterRegistry p = applySequenceSettings("picosat", preset("yaw-slew-30.json"));
  const MomentumPathPlan plan = planMomentumPath(p, preset("yaw-slew-30.json"));
  picosat::SingularPointIndex index;
  index.build(picosat::computeEnvelope(p.value("cmg.beta_deg") * M_PI / 180.0, p.value("cmg.h"),
                                       static_cast<std::size_t>(p.value("envelope.resolution"))));
  ASSERT_FALSE(index.empty());
  double least = INFINITY;
  const double away = kAwayFromOrigin * p.value("cmg.h");
  for (const auto& s : plan.samples) {
    const double d = index.nearest(Eigen::Vector3d(s.H[0], s.H[1], s.H[2])).distance;
    EXPECT_NEAR(s.margin, d, 1e-9) << "t = " << s.t;
    if (norm(s.H) >= away) least = std::min(least, d);
  }
  ASSERT_TRUE(std::isfinite(least));
  EXPECT_DOUBLE_EQ(plan.closest.margin, least);
  EXPECT_GT(plan.closest.margin, 0.0);
}

TEST(PicosatPlan, ThePlannedPathIsWhatTheHeadlessRunRecords) {
  const fs::path dir =
      fs::temp_directory_path() / ("cmglab-picosat-plan-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const ParameterRegistry p = applySequenceSettings("picosat", preset("yaw-slew-30.json"));
  const MomentumPathPlan plan = planMomentumPath(p, preset("yaw-slew-30.json"));
  RunOptions o;
  o.rig = "picosat";
  o.sequenceFile = preset("yaw-slew-30.json");
  o.recordCsv = (dir / "run.csv").string();
  o.runsDir = (dir / "runs").string();
  const RunOutcome run = runHeadless(o);
  ASSERT_EQ(run.exitCode, 0) << run.summary.dump(1);
  // The recorded rows by time (ms): t, Hx, Hy, Hz, sing_dist.
  std::ifstream in(dir / "run.csv");
  std::string line;
  std::getline(in, line);
  std::map<std::string, int> col;
  {
    std::stringstream header(line);
    int i = 0;
    for (std::string c; std::getline(header, c, ',');) col[c] = i++;
  }
  std::map<long, std::array<double, 4>> rows;
  while (std::getline(in, line)) {
    std::vector<double> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(std::stod(c));
    rows[std::lround(cells[0] * 1000.0)] = {cells[col["Hx"]], cells[col["Hy"]], cells[col["Hz"]],
                                            cells[col["sing_dist"]]};
  }
  int compared = 0;
  for (const auto& s : plan.samples) {
    const auto it = rows.find(std::lround(s.t * 1000.0));
    if (it == rows.end()) continue;
    ++compared;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(it->second[i], s.H[i], 1e-8) << "t = " << s.t;
    EXPECT_NEAR(it->second[3], s.margin, 1e-8) << "t = " << s.t;
  }
  EXPECT_GT(compared, static_cast<int>(plan.samples.size()) * 9 / 10);
  fs::remove_all(dir);
}

TEST(PicosatPlan, TheEllipticSingularSlewComesCloserToASingularSurfaceThanTheYawSlew) {
  const ParameterRegistry yawParams = applySequenceSettings("picosat", preset("yaw-slew-30.json"));
  const ParameterRegistry ellParams =
      applySequenceSettings("picosat", preset("elliptic-singular-slew.json"));
  const MomentumPathPlan yaw = planMomentumPath(yawParams, preset("yaw-slew-30.json"));
  const MomentumPathPlan ell = planMomentumPath(ellParams, preset("elliptic-singular-slew.json"));
  EXPECT_LT(ell.closest.margin, yaw.closest.margin);
}

}  // namespace
}  // namespace cmg::core
