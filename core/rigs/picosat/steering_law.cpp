// SPDX-License-Identifier: MIT
#include "core/rigs/picosat/steering_law.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace cmg::core::picosat {

const char* toString(SteeringLawKind kind) {
  switch (kind) {
    case SteeringLawKind::Pinv:
      return "pinv";
    case SteeringLawKind::Sr:
      return "sr";
    case SteeringLawKind::Gsr:
      return "gsr";
    case SteeringLawKind::Sda:
      return "sda";
    case SteeringLawKind::Sea:
      return "sea";
  }
  return "?";
}

std::optional<SteeringLawKind> steeringLawFromName(std::string_view name) {
  for (SteeringLawKind k : kAllSteeringLaws) {
    if (name == toString(k)) return k;
  }
  return std::nullopt;
}

namespace {

// E (GSR) / V (SEA): unit diagonal, dithered off-diagonals.
Eigen::Matrix3d ditherMatrix(const SteeringParams& p, double t) {
  const double e1 = p.eps0 * std::sin(p.epsOmega * t);
  const double e2 = p.eps0 * std::sin(p.epsOmega * t + 0.5 * M_PI);
  const double e3 = p.eps0 * std::sin(p.epsOmega * t + M_PI);
  Eigen::Matrix3d e;
  e << 1.0, e3, e2, e3, 1.0, e1, e2, e1, 1.0;
  return e;
}

// SDA blend weight w(σ²): 1 at or below sdaBlendLow, 0 at or above sdaBlendHigh, a C¹
// smoothstep between (so δ̇ is continuously differentiable in the Jacobian there too).
double sdaBlend(const SteeringParams& p, double s2) noexcept {
  if (s2 <= p.sdaBlendLow) return 1.0;
  if (s2 >= p.sdaBlendHigh) return 0.0;
  const double x = (p.sdaBlendHigh - s2) / (p.sdaBlendHigh - p.sdaBlendLow);
  return x * x * (3.0 - 2.0 * x);
}

// Eigen-decomposition of a symmetric 3×3 matrix by cyclic Jacobi rotations: eigenvalues
// ascending in `ev`, orthonormal eigenvectors as the columns of `v`. A quarter of the cost of
// the general SelfAdjointEigenSolver (tridiagonalisation, implicit QL) for the same accuracy:
// every rotation is orthogonal to rounding, so V stays orthonormal and the eigenvalues carry an
// absolute error of a few ulp of ‖M‖ (closed-form cubic solutions lose far more near repeated
// eigenvalues, which δ = 0 has). A 3×3 converges quadratically: 3–5 sweeps.
void symmetricEigen3(const Eigen::Matrix3d& m, Eigen::Vector3d& ev, Eigen::Matrix3d& v) noexcept {
  double a[3][3] = {
      {m(0, 0), m(0, 1), m(0, 2)}, {m(0, 1), m(1, 1), m(1, 2)}, {m(0, 2), m(1, 2), m(2, 2)}};
  double w[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  constexpr int kPairs[3][3] = {{0, 1, 2}, {0, 2, 1}, {1, 2, 0}};  // p, q and the third index
  for (int sweep = 0; sweep < 32; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
    if (!(off > 1e-34 * diag)) break;  // off-diagonal below 1e-17 ‖M‖: converged (or zero)
    for (const auto& pq : kPairs) {
      const int p = pq[0], q = pq[1], r = pq[2];
      const double apq = a[p][q];
      if (apq == 0.0) continue;
      // The rotation that zeroes a[p][q], its smaller angle (Rutishauser's formulas).
      const double theta = (a[q][q] - a[p][p]) / (2.0 * apq);
      const double t =
          std::isfinite(theta * theta)
              ? std::copysign(1.0, theta) / (std::abs(theta) + std::sqrt(theta * theta + 1.0))
              : 0.5 / theta;
      const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
      a[p][p] -= t * apq;
      a[q][q] += t * apq;
      a[p][q] = a[q][p] = 0.0;
      const double arp = a[r][p], arq = a[r][q];
      a[r][p] = a[p][r] = c * arp - s * arq;
      a[r][q] = a[q][r] = s * arp + c * arq;
      for (auto& row : w) {
        const double vp = row[p], vq = row[q];
        row[p] = c * vp - s * vq;
        row[q] = s * vp + c * vq;
      }
    }
  }
  // Ascending order (three compares), columns following their eigenvalues.
  int order[3] = {0, 1, 2};
  auto swapIf = [&](int i, int j) {
    if (a[order[j]][order[j]] < a[order[i]][order[i]]) std::swap(order[i], order[j]);
  };
  swapIf(0, 1);
  swapIf(1, 2);
  swapIf(0, 1);
  for (int k = 0; k < 3; ++k) {
    const int c = order[k];
    ev[k] = a[c][c];
    v.col(k) << w[0][c], w[1][c], w[2][c];
  }
}

}  // namespace

void SteeringLaw::compute(const Matrix34& a, const Eigen::Vector3d& b, double t,
                          SteeringResult& out) const noexcept {
  const SteeringParams& p = params_;
  const Eigen::Matrix3d aat = a * a.transpose();
  // The SVD of Ā through the eigen-decomposition of ĀĀᵀ = U Σ² Uᵀ: V Σ⁻¹ = Āᵀ U Σ⁻², so every
  // law below is Āᵀ U diag(f(σ²)) Uᵀ b̄ and needs no 4×4 V. Fixed-size solver: no allocation.
  Eigen::Vector3d ev;
  Eigen::Matrix3d u;
  symmetricEigen3(aat, ev, u);
  ev = ev.cwiseMax(0.0);  // ascending σ3², σ2², σ1²
  out.singularValues << std::sqrt(ev[2]), std::sqrt(ev[1]), std::sqrt(ev[0]);
  out.weakestDirection = u.col(0);
  out.detAAT = ev[0] * ev[1] * ev[2];
  const double lambda = p.lambda0 * std::exp(-p.mu * out.detAAT);
  const double cut = p.pinvTol * p.pinvTol * ev[2];  // on σ², relative to σ1²

  Eigen::Vector3d x = Eigen::Vector3d::Zero();  // (..)⁻¹ b̄, then δ̇ = Āᵀ x (or W Āᵀ x)
  const Eigen::Vector3d ub = u.transpose() * b;
  switch (p.law) {
    case SteeringLawKind::Pinv: {
      Eigen::Vector3d f;
      for (int i = 0; i < 3; ++i) f[i] = (ev[i] > cut && ev[i] > 0.0) ? 1.0 / ev[i] : 0.0;
      x = u * f.cwiseProduct(ub);
      out.lambda = 0.0;
      break;
    }
    case SteeringLawKind::Sr: {
      Eigen::Vector3d f = (ev.array() + lambda).inverse().matrix();
      if (!(lambda > 0.0)) {
        for (int i = 0; i < 3; ++i) f[i] = ev[i] > cut ? 1.0 / ev[i] : 0.0;
      }
      x = u * f.cwiseProduct(ub);
      out.lambda = lambda;
      break;
    }
    case SteeringLawKind::Sda: {
      // One function of σ² for every singular value: continuous at repeated singular values.
      Eigen::Vector3d f;
      for (int i = 0; i < 3; ++i) {
        const double d = ev[i] + p.sdaAlpha * sdaBlend(p, ev[i]);
        f[i] = (d > cut && d > 0.0) ? 1.0 / d : 0.0;
      }
      x = u * f.cwiseProduct(ub);
      out.lambda = p.sdaAlpha;
      break;
    }
    case SteeringLawKind::Gsr: {
      const Eigen::Matrix3d m = aat + lambda * ditherMatrix(p, t);
      x = m.partialPivLu().solve(b);
      out.lambda = lambda;
      break;
    }
    case SteeringLawKind::Sea: {
      Eigen::Matrix4d w = Eigen::Matrix4d::Constant(lambda);
      for (int i = 0; i < 4; ++i) w(i, i) = p.seaWeights[static_cast<std::size_t>(i)];
      const Matrix34 aw = a * w;
      const Eigen::Matrix3d m = aw * a.transpose() + lambda * ditherMatrix(p, t);
      x = m.partialPivLu().solve(b);
      out.rates = aw.transpose() * x;  // W Āᵀ x (W symmetric)
      out.lambda = lambda;
      break;
    }
  }
  if (p.law != SteeringLawKind::Sea) out.rates = a.transpose() * x;
  // A singular regularised matrix (λ = 0 at a singularity) would give NaN: report zero rates and
  // the whole command as error rather than poison the servo.
  if (!out.rates.allFinite()) out.rates.setZero();
  out.error = a * out.rates - b;
  out.errorNorm = out.error.norm();
}

}  // namespace cmg::core::picosat
