// SPDX-License-Identifier: MIT
#pragma once
// The gyrobike's stabilisable region in the roll–gimbal plane (issue 15 §3, FEATURES.md "Beyond
// every peer" 7): from which initial roll phi0 and gimbal angle alpha0 (vehicle at rest,
// phi_dot0 = 0) the balancing law with the current gains and wheel speed brings the vehicle
// upright, given that the gimbal rate saturates at plant.gimbal_rate_max.
//
// Model: RIGS.md's corrected linear model with the rate servo taken as ideal but saturated,
//
//   I phi_ddot = m g l phi - h cos(alpha) alpha_dot - c_roll phi_dot,   h = IG33 Omega
//   alpha_dot  = sat( (K_phi phi + K_alpha alpha + K_phi_dot phi_dot) / h [/ max(cos alpha, 0.5)],
//                     +-gimbal_rate_max ),  alpha held at +-gimbal_angle_max (the servo's stop),
//
// integrated with RK4 (step `dt`) for `horizon_s`. A start "recovers" when |phi| stays within
// limits.roll_angle throughout and ends with |phi| < recoverTol and |phi_dot| < recoverTol
// (rad, rad/s); otherwise it "falls". The region is found, for each of `alphaSamples` gimbal
// angles in [-gimbal_angle_max, gimbal_angle_max], by bisection on phi0 in [0, limits.roll_angle]
// for the largest phi0 that recovers (phiMax); the model is odd in (phi, alpha), so the smallest
// is phiMin(alpha) = -phiMax(-alpha).
//
// The gimbal-rate saturation boundary is where the law's command from rest reaches the limit,
// |K_phi phi + K_alpha alpha| / h [/ max(cos alpha, 0.5)] = gimbal_rate_max: between its two
// edges the balancing is linear, beyond them it starts saturated (a start there may still
// recover, for a while at full rate). Both edges move with the gains and with h.
//
// Whatever the law, nothing recovers from rest beyond |phi| = h gimbal_rate_max / (m g l): the
// gyroscopic torque h cos(alpha) alpha_dot never exceeds h gimbal_rate_max, so gravity keeps
// winning (gravityBoundPhi; the region lies inside it).
//
// Gains: the rig's active ones (activeGains(): the PD gains, the LQR's in lqr mode, none when the
// gimbal is locked). Thread: any; allocates (owner thread, not the control tick).

#include <vector>

#include "core/params/parameter_registry.h"
#include "core/rigs/gyrobike/gyrobike_controller.h"
#include "core/rigs/gyrobike/gyrobike_params.h"

namespace cmg::core::gyrobike {

struct RegionOptions {
  int alphaSamples = 31;
  double horizon_s = 10.0;
  double dt = 0.002;         ///< s
  double recoverTol = 0.01;  ///< rad and rad/s
  int bisections = 16;
};

struct StabilisableRegion {
  double h = 0.0;              ///< wheel momentum used, N*m*s
  double mgl = 0.0;            ///< N*m/rad
  double rateMax = 0.0;        ///< rad/s
  double rollLimit = 0.0;      ///< rad
  SeedGains gains;             ///< the gains the region is for
  std::vector<double> alpha;   ///< rad, ascending
  std::vector<double> phiMax;  ///< rad, per alpha: largest phi0 >= 0 that recovers (-1: none)
  std::vector<double> phiMin;  ///< rad, per alpha: smallest phi0 <= 0 that recovers (+1: none)
  bool schedule = false;       ///< the law divides by max(cos alpha, 0.5)
  /// The edge of the saturation boundary at gimbal angle `a` (rad) where the command from rest
  /// is +rateMax (`sign` +1) or -rateMax (-1): phi in rad (NaN when K_phi = 0).
  double saturationPhi(double a, int sign) const;
  /// h rateMax / mgl, rad: no start from rest beyond it recovers, whatever the law.
  double gravityBoundPhi() const;
};

/// The law's gimbal-rate command before saturation at (phi, alpha) from rest, rad/s.
double commandedRate(const StabilisableRegion& r, double phi, double alpha);

/// Typed parameters from a gyrobike registry (throws InputError for a missing name).
GyrobikeParams gyrobikeParams(const ParameterRegistry& params);
/// The gains the rig would balance with for `p` (PD, LQR or none by controller.mode).
SeedGains activeGainsFor(const GyrobikeParams& p);

/// True when the start (phi0, alpha0, phi_dot0) recovers in the model above.
bool recovers(const GyrobikeParams& p, const SeedGains& k, double Omega, double phi0, double alpha0,
              double phiDot0 = 0.0, const RegionOptions& o = {});

/// The region for `p` at wheel speed `Omega` (rad/s) with gains `k`.
StabilisableRegion stabilisableRegion(const GyrobikeParams& p, const SeedGains& k, double Omega,
                                      const RegionOptions& o = {});

}  // namespace cmg::core::gyrobike
