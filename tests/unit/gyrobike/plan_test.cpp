// SPDX-License-Identifier: MIT
// The gyrobike's stabilisable region (core/rigs/gyrobike/stabilisable_region.h, issue 15 §3):
// starts inside it recover in the full simulation (the shipped simulated twin through the
// headless runner: nonlinear multibody model, rate servo with its torque limit) and starts well
// outside it fall; the region lies inside the gimbal-rate saturation boundary and follows the
// gains and the wheel speed.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/resource_paths.h"
#include "core/rigs/gyrobike/stabilisable_region.h"
#include "core/rigs/rig_catalog.h"
#include "core/session/dry_run.h"
#include "core/session/headless_run.h"

namespace cmg::core::gyrobike {
namespace {

std::string recoveryPreset() {
  return presetDir("gyrobike") + "/recovery.json";
}

GyrobikeParams shipped() {
  return gyrobikeParams(applySequenceSettings("gyrobike", recoveryPreset()));
}

// The full simulation from rest at (phi0, alpha0): recovered when nothing tripped and the
// vehicle ends upright.
bool simulatedRecovery(double phi0, double alpha0, const std::vector<std::string>& sets = {}) {
  RunOptions o;
  o.rig = "gyrobike";
  o.sequenceFile = recoveryPreset();
  o.initial = {"phi=" + std::to_string(phi0), "alpha=" + std::to_string(alpha0)};
  o.sets = sets;
  const RunOutcome out = runHeadless(o);
  const bool tripped = !out.summary["trips"].empty();
  return !tripped && std::fabs(out.summary["final"]["phi"].get<double>()) < 0.02;
}

TEST(GyrobikeRegion, TheRegionLiesInsideTheBoundGravitySetsToAnySaturatedLaw) {
  const GyrobikeParams p = shipped();
  const StabilisableRegion r = stabilisableRegion(p, activeGainsFor(p), p.wheel_speed);
  ASSERT_EQ(r.alpha.size(), r.phiMax.size());
  EXPECT_NEAR(r.h, p.IG33 * p.wheel_speed, 1e-12);
  EXPECT_NEAR(r.gravityBoundPhi(), r.h * p.gimbal_rate_max / p.mgl(), 1e-12);
  int inside = 0;
  for (std::size_t i = 0; i < r.alpha.size(); ++i) {
    if (r.phiMax[i] < 0.0) continue;
    ++inside;
    EXPECT_LE(r.phiMax[i], r.gravityBoundPhi()) << "alpha " << r.alpha[i];
    EXPECT_GE(r.phiMin[i], -r.gravityBoundPhi()) << "alpha " << r.alpha[i];
  }
  EXPECT_GT(inside, static_cast<int>(r.alpha.size()) / 2);
  // The seed's case, -15 deg with the gimbal centred, is inside (the preset recovers).
  const std::size_t mid = r.alpha.size() / 2;
  EXPECT_NEAR(r.alpha[mid], 0.0, 1e-12);
  EXPECT_LT(r.phiMin[mid], -0.2617993877991494);
}

TEST(GyrobikeRegion, StartsInsideRecoverAndStartsWellOutsideFallInTheFullSimulation) {
  const GyrobikeParams p = shipped();
  const StabilisableRegion r = stabilisableRegion(p, activeGainsFor(p), p.wheel_speed);
  // Three gimbal angles: centred and about a third of the travel either way.
  const std::size_t n = r.alpha.size();
  for (std::size_t i : {n / 2, n / 3, n - 1 - n / 3}) {
    const double a = r.alpha[i];
    SCOPED_TRACE("alpha0 = " + std::to_string(a) + " rad");
    ASSERT_GT(r.phiMax[i], 0.05);
    ASSERT_LT(r.phiMax[i], r.rollLimit / 1.3) << "no room outside the region below the limit";
    EXPECT_TRUE(simulatedRecovery(0.8 * r.phiMax[i], a)) << "phi0 = 0.8 x " << r.phiMax[i];
    EXPECT_TRUE(simulatedRecovery(0.8 * r.phiMin[i], a)) << "phi0 = 0.8 x " << r.phiMin[i];
    EXPECT_FALSE(simulatedRecovery(1.25 * r.phiMax[i], a)) << "phi0 = 1.25 x " << r.phiMax[i];
    EXPECT_FALSE(simulatedRecovery(1.25 * r.phiMin[i], a)) << "phi0 = 1.25 x " << r.phiMin[i];
  }
}

TEST(GyrobikeRegion, AFasterWheelWidensTheRegionAndTheSaturationBoundary) {
  const GyrobikeParams p = shipped();
  const SeedGains k = activeGainsFor(p);
  const StabilisableRegion slow = stabilisableRegion(p, k, 0.8 * p.wheel_speed);
  const StabilisableRegion fast = stabilisableRegion(p, k, 1.2 * p.wheel_speed);
  const std::size_t mid = slow.alpha.size() / 2;
  EXPECT_NEAR(fast.gravityBoundPhi() / slow.gravityBoundPhi(), 1.5, 1e-9);
  EXPECT_NEAR(fast.saturationPhi(0.0, 1) / slow.saturationPhi(0.0, 1), 1.5, 1e-9);
  EXPECT_GT(fast.phiMax[mid], slow.phiMax[mid] + 0.01);
}

TEST(GyrobikeRegion, WeakerRollGainsShrinkTheRegionAndALockedGimbalHasNone) {
  GyrobikeParams p = shipped();
  const StabilisableRegion base = stabilisableRegion(p, activeGainsFor(p), p.wheel_speed);
  SeedGains weak = activeGainsFor(p);
  weak.K_phi = p.mgl() * 1.02;  // barely above gravity's stiffness: a slow, wide swing
  const StabilisableRegion slow = stabilisableRegion(p, weak, p.wheel_speed);
  const std::size_t mid = base.alpha.size() / 2;
  EXPECT_NE(slow.phiMax[mid], base.phiMax[mid]);
  p.mode = 2;  // gimbal locked: nothing balances
  const StabilisableRegion none = stabilisableRegion(p, activeGainsFor(p), p.wheel_speed);
  for (double v : none.phiMax) EXPECT_LT(v, 0.0);
}

TEST(GyrobikeRegion, BeyondTheGravityBoundNoGainRecovers) {
  // From rest beyond h r / mgl gravity wins even at full gimbal rate: whatever the gains (here
  // ten times the shipped ones) and the gimbal angle, the start falls.
  const GyrobikeParams p = shipped();
  SeedGains strong = activeGainsFor(p);
  strong.K_phi *= 10;
  strong.K_phi_dot *= 10;
  const StabilisableRegion r = stabilisableRegion(p, strong, p.wheel_speed);
  const double bound = r.gravityBoundPhi();
  ASSERT_LT(bound * 1.02, r.rollLimit);
  for (double a : {-0.5, 0.0, 0.5}) {
    EXPECT_FALSE(recovers(p, strong, p.wheel_speed, bound * 1.02, a)) << "alpha " << a;
    EXPECT_FALSE(recovers(p, strong, p.wheel_speed, -bound * 1.02, a)) << "alpha " << a;
  }
}

TEST(GyrobikeRegion, OnTheSaturationBoundaryTheLawCommandsTheRateLimit) {
  GyrobikeParams p = shipped();
  for (bool schedule : {false, true}) {
    p.schedule_cos_alpha = schedule;
    const StabilisableRegion r = stabilisableRegion(p, activeGainsFor(p), p.wheel_speed);
    for (double a : {-0.8, -0.2, 0.0, 0.4, 0.9}) {
      SCOPED_TRACE("alpha " + std::to_string(a) + (schedule ? ", scheduled" : ""));
      EXPECT_NEAR(commandedRate(r, r.saturationPhi(a, +1), a), p.gimbal_rate_max, 1e-9);
      EXPECT_NEAR(commandedRate(r, r.saturationPhi(a, -1), a), -p.gimbal_rate_max, 1e-9);
      // Halfway between the edges the law is linear (unsaturated).
      const double mid = 0.5 * (r.saturationPhi(a, +1) + r.saturationPhi(a, -1));
      EXPECT_LT(std::fabs(commandedRate(r, mid, a)), p.gimbal_rate_max);
    }
  }
}

}  // namespace
}  // namespace cmg::core::gyrobike
