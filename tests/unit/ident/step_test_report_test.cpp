// SPDX-License-Identifier: MIT
// The whole report of a step test (what `cmglab ident` prints and the GUI's "Identify & tune"
// panel shows), and CHR from the reaction curve of an integrating plant.
#include <cmath>

#include <gtest/gtest.h>

#include "core/common/errors.h"
#include "core/ident/step_test_report.h"

namespace cmg::core {
namespace {

TEST(IdentReactionCurve, RegulationRowsAreChrsOwnFormulasInSlopeAndApparentDelay) {
  const double R = 2.0, L = 0.05;  // a = R L = 0.1
  const auto rows = chrRegulationFromReactionCurve(R, L);
  ASSERT_EQ(rows.size(), 6u);
  // 0 %: P 0.3/a; PI 0.6/a, Ti 4L; PID 0.95/a, Ti 2.4L, Td 0.42L.
  EXPECT_DOUBLE_EQ(rows[0].gains.Kc, 3.0);
  EXPECT_TRUE(std::isinf(rows[0].gains.Ti));
  EXPECT_DOUBLE_EQ(rows[1].gains.Kc, 6.0);
  EXPECT_DOUBLE_EQ(rows[1].gains.Ti, 0.2);
  EXPECT_DOUBLE_EQ(rows[2].gains.Kc, 9.5);
  EXPECT_DOUBLE_EQ(rows[2].gains.Ti, 0.12);
  EXPECT_DOUBLE_EQ(rows[2].gains.Td, 0.021);
  // 20 %: PI 0.7/a, Ti 2.3L.
  EXPECT_EQ(rows[4].overshootPct, 20);
  EXPECT_EQ(rows[4].type, ControllerType::PI);
  EXPECT_DOUBLE_EQ(rows[4].gains.Kc, 7.0);
  EXPECT_DOUBLE_EQ(rows[4].gains.Ti, 0.115);
  for (const auto& r : rows) EXPECT_EQ(r.objective, ChrObjective::Regulation);
  EXPECT_THROW(chrRegulationFromReactionCurve(0.0, L), InputError);
  EXPECT_THROW(chrRegulationFromReactionCurve(R, 0.0), InputError);
}

TEST(IdentReactionCurve, IsTheLimitOfTheFopdtTableForAVerySlowLag) {
  // K/T -> R with T -> inf: the FOPDT's regulation rows tend to the reaction curve's.
  const double R = 1.5, L = 0.02, T = 1e6;
  const auto fopdt = chrTable({R * T, T, L});
  const auto rc = chrRegulationFromReactionCurve(R, L);
  for (std::size_t i = 0; i < rc.size(); ++i) {
    EXPECT_NEAR(fopdt[i].gains.Kc, rc[i].gains.Kc, 1e-9 * rc[i].gains.Kc);
    if (std::isfinite(rc[i].gains.Ti)) {
      EXPECT_NEAR(fopdt[i].gains.Ti, rc[i].gains.Ti, 1e-12);
    }
    EXPECT_NEAR(fopdt[i].gains.Td, rc[i].gains.Td, 1e-12);
  }
}

TEST(IdentStepTestReport, IntegratingReportDesignsThePositionLoopFromTheIntegratingModel) {
  const IntegratingModel truth{1.0, 0.002, 0.0015};
  const StepData d = simulateIntegratingStep(truth, -0.3, 0.001, 801, 1.0, 0.1);
  const StepTestReport r = identifyStepTest(d, true);
  EXPECT_TRUE(r.integrating);
  EXPECT_EQ(r.samples, d.size());
  const PositionPiGains simc = simcPositionPi(r.integratingFit.model);
  EXPECT_EQ(r.positionPi.Kc, simc.Kc);
  EXPECT_EQ(r.positionPi.Ti, simc.Ti);
  EXPECT_DOUBLE_EQ(r.apparentDelay, r.integratingFit.model.L + r.integratingFit.model.T);
  EXPECT_NEAR(r.apparentDelay, 0.0035, 1e-5);
  ASSERT_EQ(r.chrReaction.size(), 6u);
  EXPECT_DOUBLE_EQ(r.chrReaction[1].gains.Kc, 0.6 / (r.reactionSlope * r.apparentDelay));
  // The velocity record's FOPDT and its 12 CHR rows, as the CLI always printed them.
  EXPECT_EQ(r.chr.size(), 12u);
  const nlohmann::json j = toJson(r);
  EXPECT_EQ(j["integrating"]["chr"]["model"], "reaction_curve");
  EXPECT_EQ(j["integrating"]["chr"]["entries"].size(), 6u);
  EXPECT_TRUE(j["integrating"]["chr"]["entries"][0]["Ti"].is_null());  // P: no integral action
  EXPECT_EQ(j["integrating"]["position_pi"]["Kc"].get<double>(), simc.Kc);
  EXPECT_EQ(j["samples"].get<std::size_t>(), d.size());
  EXPECT_EQ(j["chr"]["entries"].size(), 12u);
}

TEST(IdentStepTestReport, SelfRegulatingReportHasNoIntegratingPart) {
  const StepData d = simulateFopdtStep({2.0, 1.5, 0.3}, -1.0, 0.01, 1100, 1.0);
  const StepTestReport r = identifyStepTest(d, false);
  EXPECT_FALSE(r.integrating);
  EXPECT_NEAR(r.leastSquares.model.T, 1.5, 1e-6);
  EXPECT_TRUE(r.chrReaction.empty());
  EXPECT_FALSE(toJson(r).contains("integrating"));
}

TEST(IdentStepTestReport, DataThatCannotBeFittedThrowsAndReturnsNothingPartial) {
  StepData flat;
  for (int k = 0; k < 100; ++k) {
    flat.t.push_back(0.01 * k);
    flat.u.push_back(k >= 10 ? 1.0 : 0.0);
    flat.y.push_back(1.0);
  }
  EXPECT_THROW(identifyStepTest(flat, true), InputError);
  EXPECT_THROW(identifyStepTest(flat, false), InputError);
}

}  // namespace
}  // namespace cmg::core
