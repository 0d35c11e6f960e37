// SPDX-License-Identifier: MIT
// The ECP 750 planning preview (core/session/ecp_loop_plan.h, issue 15 §3): the loops a sequence
// will make, checked against the geometric-phase formula (ideal plant) and against the real
// headless run of the same sequence on the shipped simulated twin (its recorded CSV read back
// loop by loop).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/errors.h"
#include "core/common/resource_paths.h"
#include "core/rigs/ecp750/ecp750_model.h"
#include "core/rigs/ecp750/loop_plan.h"
#include "core/rigs/rig_catalog.h"
#include "core/session/dry_run.h"
#include "core/session/ecp_loop_plan.h"
#include "core/session/headless_run.h"

namespace cmg::core {
namespace {

namespace fs = std::filesystem;

std::string preset(const std::string& name) {
  return presetDir("ecp750") + "/" + name;
}

// Unique per process and test: ctest runs this binary's tests in parallel.
fs::path scratch(const std::string& tag) {
  const fs::path dir =
      fs::temp_directory_path() / ("cmglab-ecp-plan-" + std::to_string(::getpid()) + "-" + tag);
  fs::create_directories(dir);
  return dir;
}

double phaseFactorOf(const ParameterRegistry& p, double b) {
  ecp750::Ecp750Inertia j;
  j.JD = p.value("plant.JD");
  j.J1 = p.value("plant.J1");
  j.J2 = p.value("plant.J2");
  j.ICD = p.value("plant.ICD");
  return ecp750::phaseFactor(j, b);
}

// The loops of a recorded run, read back from its CSV by the same tracker the GUI uses.
std::vector<ecp750::LoopRecord> loopsOfCsv(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string col; std::getline(header, col, ',');) names.push_back(col);
  SignalLayout layout;
  for (std::size_t i = 1; i < names.size(); ++i) layout.add(names[i], "", "");
  ecp750::LoopTracker tracker;
  EXPECT_TRUE(tracker.bind(layout));
  std::vector<double> row(layout.size());
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string cell;
    std::getline(cells, cell, ',');
    const double t = std::stod(cell);
    for (std::size_t i = 0; i < row.size() && std::getline(cells, cell, ','); ++i)
      row[i] = std::stod(cell);
    tracker.observe(t, row.data());
  }
  return tracker.loops();
}

TEST(Ecp750Plan, TheIdealPlanOfTheSingleLoopIsTheGeometricPhaseFormula) {
  const ParameterRegistry p = applySequenceSettings("ecp750", preset("single-loop.json"));
  const EcpLoopPlan plan = planEcpLoops(p, preset("single-loop.json"), PlanModel::Ideal);
  ASSERT_EQ(plan.loops.size(), 1u) << toJson(plan).dump(1);
  const auto& l = plan.loops[0];
  const double f = phaseFactorOf(p, l.b);
  // a = -eta / F(b) (RIGS.md: -23.1194 for eta = pi, b = pi/4) from the eta the loop starts at
  // (Step 0 before it moves eta by a few 1e-5 rad), and the simulated loop lands on the
  // formula's eta within 0.01 rad (the controller's position tolerance is 0.01 rad).
  EXPECT_NEAR(l.etaStart, plan.eta0, 1e-3);
  EXPECT_NEAR(l.a, -l.etaStart / f, 1e-9);
  EXPECT_NEAR(l.a, -23.1194, 0.01);
  EXPECT_NEAR(l.predictedDelta, l.a * f, 1e-12);
  EXPECT_NEAR(l.etaEnd, l.formulaEta(), 0.01);
  EXPECT_LT(std::fabs(plan.etaFinal), 0.01);
  EXPECT_GT(l.duration(), 1.0);
  EXPECT_EQ(plan.state, SequenceState::Completed);
}

TEST(Ecp750Plan, AGivenLoopWidthMovesEtaByAFOfBInTheIdealPlan) {
  // A rectangle of a = -10 rad, b = 0.6 rad from rest at eta = 1: eta after = 1 - 10 F(0.6).
  const fs::path dir = scratch("width");
  const fs::path seq = dir / "loop.json";
  std::ofstream(seq) << R"({"name": "one given loop", "rig": "ecp750",
    "initial": {"q4": 1.0},
    "steps": [{"name": "loop", "mode": "phase_loop", "setpoints": {"a": -10.0, "b": 0.6},
               "exit": [{"signal": "gp.loop_done", "above": 0.5}], "timeout": 60}]})";
  const ParameterRegistry p = loadRigParameters("ecp750");
  const EcpLoopPlan plan = planEcpLoops(p, seq.string(), PlanModel::Ideal);
  ASSERT_EQ(plan.loops.size(), 1u) << toJson(plan).dump(1);
  EXPECT_DOUBLE_EQ(plan.loops[0].a, -10.0);
  EXPECT_NEAR(plan.loops[0].b, 0.6, 1e-12);
  EXPECT_NEAR(plan.loops[0].etaEnd, 1.0 - 10.0 * phaseFactorOf(p, 0.6), 0.01);
  fs::remove_all(dir);
}

TEST(Ecp750Plan, TheIdealPlanMatchesAFrictionlessHeadlessRun) {
  // The simulated ideal run: `cmglab run` with every friction set to zero.
  const ParameterRegistry p = applySequenceSettings("ecp750", preset("single-loop.json"));
  const EcpLoopPlan plan = planEcpLoops(p, preset("single-loop.json"), PlanModel::Ideal);
  RunOptions o;
  o.rig = "ecp750";
  o.sequenceFile = preset("single-loop.json");
  for (const char* axis : {"axis1", "axis2", "axis4"})
    for (const char* kind : {"coulomb", "viscous"})
      o.sets.push_back(std::string("plant.friction.") + axis + "." + kind + "=0");
  const RunOutcome run = runHeadless(o);
  ASSERT_EQ(run.exitCode, 0) << run.summary.dump(1);
  EXPECT_NEAR(run.summary["final"]["q4"].get<double>(), plan.etaFinal, 1e-6);
  EXPECT_EQ(run.summary["final"]["gp.loops"].get<double>(), static_cast<double>(plan.loops.size()));
}

TEST(Ecp750Plan, TheFrictionPlanOfTheMultiLoopMatchesTheSimulatedTwinLoopByLoop) {
  const fs::path dir = scratch("twin");
  const ParameterRegistry p = applySequenceSettings("ecp750", preset("multi-loop.json"));
  const EcpLoopPlan plan = planEcpLoops(p, preset("multi-loop.json"), PlanModel::Friction);
  // The same sequence through `cmglab run --record` on the shipped simulated twin.
  RunOptions o;
  o.rig = "ecp750";
  o.sequenceFile = preset("multi-loop.json");
  o.recordCsv = (dir / "run.csv").string();
  o.runsDir = (dir / "runs").string();
  const RunOutcome run = runHeadless(o);
  ASSERT_EQ(run.exitCode, 0) << run.summary.dump(1);
  const auto achieved = loopsOfCsv(dir / "run.csv");
  ASSERT_GT(plan.loops.size(), 1u) << "friction must leave a residual after the first loop";
  ASSERT_EQ(achieved.size(), plan.loops.size()) << toJson(plan).dump(1);
  // Stated tolerance: the CSV holds 10 significant digits; the time base is one tick (1 ms).
  for (std::size_t i = 0; i < plan.loops.size(); ++i) {
    SCOPED_TRACE("loop " + std::to_string(i + 1));
    EXPECT_NEAR(achieved[i].a, plan.loops[i].a, 1e-6);
    EXPECT_NEAR(achieved[i].b, plan.loops[i].b, 1e-9);
    EXPECT_NEAR(achieved[i].etaEnd, plan.loops[i].etaEnd, 1e-6);
    EXPECT_NEAR(achieved[i].duration(), plan.loops[i].duration(), 1.5e-3);
  }
  EXPECT_NEAR(run.summary["final"]["q4"].get<double>(), plan.etaFinal, 1e-6);
  fs::remove_all(dir);
}

TEST(Ecp750Plan, FrictionMakesEachPlannedLoopFallShortOfTheFormula) {
  const ParameterRegistry p = applySequenceSettings("ecp750", preset("multi-loop.json"));
  const EcpLoopPlan plan = planEcpLoops(p, preset("multi-loop.json"), PlanModel::Friction);
  ASSERT_GT(plan.loops.size(), 1u);
  double eta = plan.eta0;
  for (const auto& l : plan.loops) {
    EXPECT_NEAR(l.etaStart, eta, 0.01);  // each loop is planned from where the last one left eta
    EXPECT_LT(std::fabs(l.etaEnd), std::fabs(l.etaStart));  // and removes part of it
    // but not what the formula promises: Coulomb friction costs a share of every loop.
    EXPECT_GT(std::fabs(l.etaEnd - l.formulaEta()), 0.05 * std::fabs(l.predictedDelta));
    eta = l.etaEnd;
  }
  EXPECT_LT(std::fabs(plan.etaFinal), 0.02);
}

TEST(Ecp750Plan, MoreBaseFrictionPlansMoreLoops) {
  ParameterRegistry p = applySequenceSettings("ecp750", preset("multi-loop.json"));
  const std::size_t shipped =
      planEcpLoops(p, preset("multi-loop.json"), PlanModel::Friction).loops.size();
  p.set(p.indexOf("plant.friction.axis4.coulomb"), 0.012);
  const std::size_t more =
      planEcpLoops(p, preset("multi-loop.json"), PlanModel::Friction).loops.size();
  EXPECT_GT(more, shipped);
}

TEST(Ecp750Plan, ASequenceOfAnotherRigIsRefusedNamingTheFile) {
  const std::string file = presetDir("gyrobike") + "/recovery.json";
  try {
    planEcpLoops(loadRigParameters("ecp750"), file, PlanModel::Friction);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("recovery.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gyrobike"), std::string::npos) << e.what();
  }
}

TEST(Ecp750LoopTracker, AFrameThatSettlesOneLoopAndPlansTheNextClosesThenOpens) {
  SignalLayout layout;
  for (const char* n :
       {"gp.leg", "gp.loops", "gp.a", "gp.b", "gp.eta_start", "gp.predicted_dq4", "q4"})
    layout.add(n, "", "");
  ecp750::LoopTracker tracker;
  ASSERT_TRUE(tracker.bind(layout));
  // leg, loops, a, b, eta_start, predicted, q4
  const std::vector<std::vector<double>> frames = {
      {0, 0, 0, 0, 0, 0, 3.0},          {1, 0, -20, 0.7, 3.0, -2.7, 3.0},
      {2, 0, -20, 0.7, 3.0, -2.7, 3.0}, {4, 0, -20, 0.7, 3.0, -2.7, 1.0},
      {0, 0, -20, 0.7, 3.0, -2.7, 0.5}, {1, 1, -5, 0.7, 0.5, -0.5, 0.5},
      {3, 1, -5, 0.7, 0.5, -0.5, 0.3},  {0, 2, -5, 0.7, 0.5, -0.5, 0.1}};
  for (std::size_t i = 0; i < frames.size(); ++i) tracker.observe(double(i), frames[i].data());
  ASSERT_EQ(tracker.loops().size(), 2u);
  EXPECT_EQ(tracker.loops()[0].loop, 1);
  EXPECT_DOUBLE_EQ(tracker.loops()[0].a, -20);
  EXPECT_DOUBLE_EQ(tracker.loops()[0].etaEnd, 0.5);
  EXPECT_DOUBLE_EQ(tracker.loops()[0].duration(), 4.0);
  EXPECT_DOUBLE_EQ(tracker.loops()[1].a, -5);
  EXPECT_DOUBLE_EQ(tracker.loops()[1].etaStart, 0.5);
  EXPECT_DOUBLE_EQ(tracker.loops()[1].etaEnd, 0.1);
  EXPECT_DOUBLE_EQ(tracker.loops()[1].formulaEta(), 0.0);
  EXPECT_FALSE(tracker.open().has_value());
}

TEST(Ecp750LoopTracker, ALayoutWithoutTheControllerSignalsTracksNothing) {
  SignalLayout layout;
  layout.add("q4", "rad", "");
  ecp750::LoopTracker tracker;
  EXPECT_FALSE(tracker.bind(layout));
  const double frame[] = {1.0};
  tracker.observe(0.0, frame);
  EXPECT_TRUE(tracker.loops().empty());
}

}  // namespace
}  // namespace cmg::core
