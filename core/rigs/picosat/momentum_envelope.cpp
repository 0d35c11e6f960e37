// SPDX-License-Identifier: MIT
#include "core/rigs/picosat/momentum_envelope.h"

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/common/errors.h"

namespace cmg::core::picosat {

const char* toString(SurfaceKind kind) {
  return kind == SurfaceKind::External ? "external" : "internal";
}

const char* toString(SingularClass cls) {
  switch (cls) {
    case SingularClass::Elliptic:
      return "elliptic";
    case SingularClass::Hyperbolic:
      return "hyperbolic";
    case SingularClass::Degenerate:
      return "degenerate";
  }
  return "?";
}

std::string signsText(std::uint8_t signs) {
  std::string s(4, '-');
  for (int i = 0; i < 4; ++i) {
    if (signs & (1u << i)) s[static_cast<std::size_t>(i)] = '+';
  }
  return s;
}

namespace {

constexpr double kGuard = 1e-9;          // n_i below this: u is on a gimbal axis
constexpr double kRankTol = 1e-9;        // |det| of the best 2×2 minor of the torque plane matrix
constexpr double kDegenerateTol = 1e-9;  // |det Q| relative to (scale of Q)²

// A basis of the 2-dimensional null space of a rank-2 matrix B (2×4, columns b_i), as the rows
// r_i (2-vectors) of N (4×2). Returns false when B has rank < 2. Basis change does not matter:
// definiteness of NᵀPN is invariant under N → N T (Sylvester).
bool nullBasis(const Eigen::Matrix<double, 2, 4>& b, Eigen::Matrix<double, 4, 2>& n) {
  int bj = 0, bk = 1;
  double best = 0.0, scale = 0.0;
  for (int j = 0; j < 4; ++j) {
    scale = std::max(scale, b.col(j).squaredNorm());
    for (int k = j + 1; k < 4; ++k) {
      const double d = std::abs(b(0, j) * b(1, k) - b(1, j) * b(0, k));
      if (d > best) {
        best = d;
        bj = j;
        bk = k;
      }
    }
  }
  if (!(best > kRankTol * scale)) return false;
  Eigen::Matrix2d piv;
  piv << b.col(bj), b.col(bk);
  const Eigen::Matrix2d inv = piv.inverse();
  int col = 0;
  n.setZero();
  for (int l = 0; l < 4; ++l) {
    if (l == bj || l == bk) continue;
    const Eigen::Vector2d x = -inv * b.col(l);
    n(l, col) = 1.0;
    n(bj, col) = x[0];
    n(bk, col) = x[1];
    ++col;
  }
  return true;
}

SingularClass classifyQ(double q11, double q12, double q22) {
  const double det = q11 * q22 - q12 * q12;
  const double scale = std::abs(q11) + std::abs(q22) + 2.0 * std::abs(q12);
  if (!(std::abs(det) > kDegenerateTol * scale * scale)) return SingularClass::Degenerate;
  return det > 0.0 ? SingularClass::Elliptic : SingularClass::Hyperbolic;
}

// Orthonormal e1, e2 spanning the plane ⟂ u.
void planeBasis(const Eigen::Vector3d& u, Eigen::Vector3d& e1, Eigen::Vector3d& e2) {
  const Eigen::Vector3d a =
      std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  e1 = (a - a.dot(u) * u).normalized();
  e2 = u.cross(e1);
}

// Per-direction data shared by the 16 sign sets.
struct DirectionData {
  Eigen::Matrix<double, 3, 4> p;  // (u − (g·u) g)/n_i
  Eigen::Vector4d n;              // √(1 − (g·u)²)
  bool haveNull = false;
  double m[4][3];  // n_i r_i r_iᵀ as (11, 12, 22)
};

bool prepare(const PyramidGeometry& geo, const Eigen::Vector3d& u, DirectionData& d) {
  const Matrix34& g = geo.gimbalAxes();
  for (int i = 0; i < 4; ++i) {
    // |u − (g·u) g| rather than √(1 − (g·u)²): the latter cancels catastrophically near ±g_i.
    const Eigen::Vector3d w = u - g.col(i).dot(u) * g.col(i);
    d.n[i] = w.norm();
    if (!(d.n[i] > kGuard)) return false;
    d.p.col(i) = w / d.n[i];
  }
  // Torque directions of the all-plus set, g_i × p_i, lie in the plane ⟂ u; the sign of unit i
  // flips column i of B and row i of N together, which leaves Q_ε = Σ ε_i n_i r_i r_iᵀ (below).
  Eigen::Vector3d e1, e2;
  planeBasis(u, e1, e2);
  Eigen::Matrix<double, 2, 4> b;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d c = g.col(i).cross(d.p.col(i));
    b(0, i) = c.dot(e1);
    b(1, i) = c.dot(e2);
  }
  Eigen::Matrix<double, 4, 2> nb;
  d.haveNull = nullBasis(b, nb);
  if (d.haveNull) {
    for (int i = 0; i < 4; ++i) {
      d.m[i][0] = d.n[i] * nb(i, 0) * nb(i, 0);
      d.m[i][1] = d.n[i] * nb(i, 0) * nb(i, 1);
      d.m[i][2] = d.n[i] * nb(i, 1) * nb(i, 1);
    }
  }
  return true;
}

// Direction k of the sampled set, 0 <= k < resolution + 14: the Fibonacci lattice first, then
// the six coordinate axes, then ±g_i. Computed by index so that a stream of any resolution needs
// no table of directions.
Eigen::Vector3d sampleDirection(const PyramidGeometry& geo, std::size_t resolution, std::size_t k) {
  if (k < resolution) {
    // Fibonacci lattice: near-uniform, no pole clustering.
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    const double z = 1.0 - (2.0 * static_cast<double>(k) + 1.0) / static_cast<double>(resolution);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * static_cast<double>(k);
    return {r * std::cos(phi), r * std::sin(phi), z};
  }
  k -= resolution;
  if (k < 6) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[static_cast<int>(k / 2)] = (k % 2 == 0) ? 1.0 : -1.0;
    return e;
  }
  k -= 6;
  // ±g_i, turned by 1e-6 rad about an axis ⟂ g_i (the guard).
  const Eigen::Vector3d g = ((k % 2 == 0) ? 1.0 : -1.0) * geo.gimbalAxis(static_cast<int>(k / 2));
  Eigen::Vector3d e1, e2;
  planeBasis(g, e1, e2);
  return (g + 1e-6 * e1).normalized();
}

}  // namespace

std::size_t envelopeDirectionCount(std::size_t resolution) {
  return resolution + 14;
}

namespace {

// The sampling loop shared by every entry point, templated on what receives the points so that
// computeEnvelope and the singular-point index write them straight into their arrays (one call
// per direction, inlined) instead of through a std::function per point.
template <class BlockSink>
EnvelopeSummary sampleEnvelope(double beta, double h, std::size_t resolution, BlockSink&& sink) {
  if (!(h > 0.0) || !std::isfinite(h)) {
    throw InputError("envelope: rotor momentum h = " + std::to_string(h) + " must be > 0");
  }
  if (resolution == 0) throw InputError("envelope: resolution must be at least 1");
  if (!std::isfinite(beta)) throw InputError("envelope: skew angle is not a finite number");
  const PyramidGeometry geo(beta);
  EnvelopeSummary s;
  s.h = h;
  for (double& m : s.maxAlong) m = -std::numeric_limits<double>::infinity();
  s.minSupport = std::numeric_limits<double>::infinity();
  DirectionData d;
  EnvelopePoint block[16];
  const std::size_t directions = envelopeDirectionCount(resolution);
  for (std::size_t k = 0; k < directions; ++k) {
    const Eigen::Vector3d u = sampleDirection(geo, resolution, k);
    if (!prepare(geo, u, d)) continue;
    ++s.directions;
    const double support = d.n.sum();  // = H(u, ++++)·u / h
    if (support < s.minSupport) {
      s.minSupport = support;
      s.minSupportDirection = u;
    }
    // Σ ε_i p_i for the 16 sign sets, summed in unit order ((±p1 ± p2) ± p3) ± p4 as a loop
    // from zero would (0 ± p1 is exact), but sharing the partial sums: 28 vector sums, not 64.
    Eigen::Vector3d s12[4], s123[8];
    for (unsigned m = 0; m < 4; ++m) {
      // 0 − p rather than −p: the same signed zeros as the former running sum.
      const Eigen::Vector3d a = (m & 1u) ? Eigen::Vector3d(d.p.col(0))
                                         : Eigen::Vector3d(Eigen::Vector3d::Zero() - d.p.col(0));
      s12[m] = (m & 2u) ? Eigen::Vector3d(a + d.p.col(1)) : Eigen::Vector3d(a - d.p.col(1));
    }
    for (unsigned m = 0; m < 8; ++m) {
      s123[m] = (m & 4u) ? Eigen::Vector3d(s12[m & 3u] + d.p.col(2))
                         : Eigen::Vector3d(s12[m & 3u] - d.p.col(2));
    }
    // Q_ε = Σ ε_i n_i r_i r_iᵀ for the 16 sign sets (prepare() above), its definiteness the
    // point's class; the sums shared the same way (in unit order from zero, as a loop would).
    double q12s[4][3], q123[8][3], q[16][3];
    if (d.haveNull) {
      for (unsigned m = 0; m < 4; ++m) {
        for (int c = 0; c < 3; ++c) {
          const double a = (m & 1u) ? 0.0 + d.m[0][c] : 0.0 - d.m[0][c];
          q12s[m][c] = (m & 2u) ? a + d.m[1][c] : a - d.m[1][c];
        }
      }
      for (unsigned m = 0; m < 8; ++m) {
        for (int c = 0; c < 3; ++c) {
          q123[m][c] = (m & 4u) ? q12s[m & 3u][c] + d.m[2][c] : q12s[m & 3u][c] - d.m[2][c];
        }
      }
      for (unsigned m = 0; m < 16; ++m) {
        for (int c = 0; c < 3; ++c) {
          q[m][c] = (m & 8u) ? q123[m & 7u][c] + d.m[3][c] : q123[m & 7u][c] - d.m[3][c];
        }
      }
    }
    for (unsigned signs = 0; signs < 16; ++signs) {
      EnvelopePoint& pt = block[signs];
      const Eigen::Vector3d hsum = (signs & 8u) ? Eigen::Vector3d(s123[signs & 7u] + d.p.col(3))
                                                : Eigen::Vector3d(s123[signs & 7u] - d.p.col(3));
      pt.momentum = h * hsum;
      pt.direction = u;
      pt.signs = static_cast<std::uint8_t>(signs);
      const bool external = signs == 0 || signs == 15;
      pt.kind = external ? SurfaceKind::External : SurfaceKind::Internal;
      pt.cls =
          d.haveNull ? classifyQ(q[signs][0], q[signs][1], q[signs][2]) : SingularClass::Degenerate;
      if (external) {
        for (int a = 0; a < 3; ++a) {
          s.maxAlong[2 * a] = std::max(s.maxAlong[2 * a], hsum[a]);
          s.maxAlong[2 * a + 1] = std::max(s.maxAlong[2 * a + 1], -hsum[a]);
        }
      }
      ++s.counts[external ? 0 : 1][static_cast<int>(pt.cls)];
      ++s.points;
    }
    sink(static_cast<const EnvelopePoint*>(block), std::size_t{16});
  }
  return s;
}

}  // namespace

EnvelopeSummary streamEnvelope(double beta, double h, std::size_t resolution,
                               const EnvelopePointSink& sink) {
  return sampleEnvelope(beta, h, resolution, [&sink](const EnvelopePoint* p, std::size_t n) {
    if (!sink) return;
    for (std::size_t i = 0; i < n; ++i) sink(p[i]);
  });
}

EnvelopeSummary streamEnvelopeBlocks(double beta, double h, std::size_t resolution,
                                     const EnvelopeBlockSink& sink) {
  return sampleEnvelope(beta, h, resolution, [&sink](const EnvelopePoint* p, std::size_t n) {
    if (sink) sink(p, n);
  });
}

Envelope computeEnvelope(double beta, double h, std::size_t resolution) {
  Envelope env;
  env.beta = beta;
  env.h = h;
  if (resolution > 0) env.points.reserve(envelopeDirectionCount(resolution) * 16);
  env.summary = sampleEnvelope(beta, h, resolution, [&env](const EnvelopePoint* p, std::size_t n) {
    env.points.insert(env.points.end(), p, p + n);
  });
  return env;
}

nlohmann::json summaryJson(const Envelope& env) {
  return summaryJson(env.summary, env.beta);
}

nlohmann::json summaryJson(const EnvelopeSummary& s, double beta) {
  nlohmann::json j;
  j["h"] = s.h;
  j["beta_deg"] = beta * 180.0 / M_PI;
  j["points"] = s.points;
  j["directions"] = s.directions;
  static const char* keys[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  nlohmann::json along = nlohmann::json::object();
  for (int i = 0; i < 6; ++i) along[keys[i]] = s.maxAlong[i];
  j["max_along"] = along;
  j["min_support"] = s.minSupport;
  j["min_support_direction"] = {s.minSupportDirection.x(), s.minSupportDirection.y(),
                                s.minSupportDirection.z()};
  nlohmann::json counts;
  for (int k = 0; k < 2; ++k) {
    nlohmann::json c;
    for (int cl = 0; cl < 3; ++cl) c[toString(static_cast<SingularClass>(cl))] = s.counts[k][cl];
    counts[toString(static_cast<SurfaceKind>(k))] = c;
  }
  j["counts"] = counts;
  j["units"] = "max_along and min_support in units of h";
  return j;
}

Vector4 singularGimbalAngles(const PyramidGeometry& geo, const Eigen::Vector3d& u,
                             std::uint8_t signs) {
  // ĥ_i(δ) = cos δ ĥ_i(0) + sin δ ĉ_i(0) for a rotation about g_i, so δ = atan2(ĥ·ĉ0, ĥ·ĥ0).
  const Vector4 zero = Vector4::Zero();
  Matrix34 h0, c0;
  geo.directions(zero, h0, c0);
  Vector4 delta;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d g = geo.gimbalAxis(i);
    const double gu = g.dot(u);
    Eigen::Vector3d hi = (u - gu * g).normalized();
    if (!(signs & (1u << i))) hi = -hi;
    delta[i] = std::atan2(hi.dot(c0.col(i)), hi.dot(h0.col(i)));
  }
  return delta;
}

SingularClass classifySingular(const PyramidGeometry& geo, const Vector4& delta,
                               const Eigen::Vector3d& u) {
  Matrix34 hd, cd;
  geo.directions(delta, hd, cd);
  Eigen::Vector3d e1, e2;
  planeBasis(u, e1, e2);
  Eigen::Matrix<double, 2, 4> b;
  for (int i = 0; i < 4; ++i) {
    b(0, i) = cd.col(i).dot(e1);
    b(1, i) = cd.col(i).dot(e2);
  }
  Eigen::Matrix<double, 4, 2> n;
  if (!nullBasis(b, n)) return SingularClass::Degenerate;
  Eigen::Vector4d pdiag;
  for (int i = 0; i < 4; ++i) pdiag[i] = u.dot(hd.col(i));
  const Eigen::Matrix2d q = n.transpose() * pdiag.asDiagonal() * n;
  return classifyQ(q(0, 0), 0.5 * (q(0, 1) + q(1, 0)), q(1, 1));
}

std::optional<SingularClass> classifyConfiguration(const PyramidGeometry& geo, const Vector4& delta,
                                                   double sigmaTol, Eigen::Vector3d* direction) {
  const Matrix34 a = geo.torqueDirections(delta);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a * a.transpose());
  const double s3 = std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
  if (s3 > sigmaTol) return std::nullopt;
  const Eigen::Vector3d u = eig.eigenvectors().col(0);
  if (direction) *direction = u;
  return classifySingular(geo, delta, u);
}

}  // namespace cmg::core::picosat
