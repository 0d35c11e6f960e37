// SPDX-License-Identifier: MIT
#include "core/rigs/gyrobike/stabilisable_region.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/rigs/gyrobike/gyrobike_lqr.h"

namespace cmg::core::gyrobike {
namespace {

using State = std::array<double, 3>;  // phi, phi_dot, alpha

struct Model {
  double I, mgl, h, c, rateMax, alphaMax, rollLimit;
  SeedGains k;
  bool schedule;

  double rate(const State& x) const {
    double u = (k.K_phi * x[0] + k.K_alpha * x[2] + k.K_phi_dot * x[1]) / h;
    if (schedule) u /= std::max(std::cos(x[2]), 0.5);
    u = std::clamp(u, -rateMax, rateMax);
    // The servo's stop: the gimbal does not go past +-alphaMax.
    if ((x[2] >= alphaMax && u > 0.0) || (x[2] <= -alphaMax && u < 0.0)) u = 0.0;
    return u;
  }
  State f(const State& x) const {
    const double ad = rate(x);
    return {x[1], (mgl * x[0] - h * std::cos(x[2]) * ad - c * x[1]) / I, ad};
  }
};

Model modelOf(const GyrobikeParams& p, const SeedGains& k, double Omega) {
  return Model{p.rollInertia(),     p.mgl(),
               p.IG33 * Omega,      p.roll_viscous,
               p.gimbal_rate_max,   p.gimbal_angle_max,
               p.limit_roll_angle,  k,
               p.schedule_cos_alpha};
}

bool simulate(const Model& m, State x, const RegionOptions& o) {
  if (!(m.h > 0.0)) return false;  // no wheel momentum: nothing to balance with
  const int n = static_cast<int>(std::ceil(o.horizon_s / o.dt));
  const double dt = o.dt;
  for (int i = 0; i < n; ++i) {
    const State k1 = m.f(x);
    State y;
    for (int j = 0; j < 3; ++j) y[j] = x[j] + 0.5 * dt * k1[j];
    const State k2 = m.f(y);
    for (int j = 0; j < 3; ++j) y[j] = x[j] + 0.5 * dt * k2[j];
    const State k3 = m.f(y);
    for (int j = 0; j < 3; ++j) y[j] = x[j] + dt * k3[j];
    const State k4 = m.f(y);
    for (int j = 0; j < 3; ++j) x[j] += dt / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    x[2] = std::clamp(x[2], -m.alphaMax, m.alphaMax);
    if (!(std::fabs(x[0]) <= m.rollLimit)) return false;  // the roll limit trips: it falls
  }
  return std::fabs(x[0]) < o.recoverTol && std::fabs(x[1]) < o.recoverTol;
}

}  // namespace

double StabilisableRegion::saturationPhi(double a, int sign) const {
  if (gains.K_phi == 0.0) return NAN;
  const double scale = schedule ? std::max(std::cos(a), 0.5) : 1.0;
  return (sign * h * rateMax * scale - gains.K_alpha * a) / gains.K_phi;
}

double StabilisableRegion::gravityBoundPhi() const {
  return mgl > 0.0 ? h * rateMax / mgl : 0.0;
}

double commandedRate(const StabilisableRegion& r, double phi, double alpha) {
  if (!(r.h > 0.0)) return 0.0;
  double u = (r.gains.K_phi * phi + r.gains.K_alpha * alpha) / r.h;
  if (r.schedule) u /= std::max(std::cos(alpha), 0.5);
  return u;
}

GyrobikeParams gyrobikeParams(const ParameterRegistry& params) {
  GyrobikeParams p;
  GyrobikeParamBinding binding;
  binding.bind(params, p);
  return p;
}

SeedGains activeGainsFor(const GyrobikeParams& p) {
  // As GyrobikeRig::activeGains(): LQR when it designs, the PD gains otherwise; none when off.
  if (p.mode == 2) return SeedGains{};
  if (p.mode == 1) {
    const LqrDesign d = GyrobikeLqr::design(p);
    if (d.status == LqrStatus::Ok) return SeedGains{d.K_phi, d.K_alpha, d.K_phi_dot};
  }
  return SeedGains{p.K_phi, p.K_alpha, p.K_phi_dot};
}

bool recovers(const GyrobikeParams& p, const SeedGains& k, double Omega, double phi0, double alpha0,
              double phiDot0, const RegionOptions& o) {
  return simulate(modelOf(p, k, Omega), State{phi0, phiDot0, alpha0}, o);
}

StabilisableRegion stabilisableRegion(const GyrobikeParams& p, const SeedGains& k, double Omega,
                                      const RegionOptions& o) {
  const Model m = modelOf(p, k, Omega);
  StabilisableRegion r;
  r.h = m.h;
  r.mgl = m.mgl;
  r.rateMax = m.rateMax;
  r.rollLimit = m.rollLimit;
  r.gains = k;
  r.schedule = m.schedule;
  const int n = std::max(o.alphaSamples, 3) | 1;  // odd: alpha = 0 is a sample
  std::vector<double> up(n);
  for (int i = 0; i < n; ++i) {
    const double a = m.alphaMax * (2.0 * i / (n - 1) - 1.0);
    r.alpha.push_back(a);
    // Bisection on phi0 >= 0: recovery is taken as monotone in phi0 along a ray from the
    // upright state (true for the saturated linear law away from the gimbal stop).
    // The smallest start probed is 1 mrad: the upright state itself is an equilibrium (if an
    // unstable one) even with the gimbal locked.
    double lo = 1e-3, hi = m.rollLimit;
    if (!simulate(m, State{lo, 0.0, a}, o)) {
      up[i] = -1.0;
      continue;
    }
    if (simulate(m, State{hi, 0.0, a}, o)) {
      up[i] = hi;
      continue;
    }
    for (int b = 0; b < o.bisections; ++b) {
      const double mid = 0.5 * (lo + hi);
      (simulate(m, State{mid, 0.0, a}, o) ? lo : hi) = mid;
    }
    up[i] = lo;
  }
  r.phiMax = up;
  r.phiMin.resize(n);
  for (int i = 0; i < n; ++i) r.phiMin[i] = -up[n - 1 - i];  // odd symmetry
  return r;
}

}  // namespace cmg::core::gyrobike
