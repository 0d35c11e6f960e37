// SPDX-License-Identifier: MIT
#pragma once
// Momentum envelope and internal singular surfaces of the CMG pyramid (RIGS.md Rig 3; Wie 2004,
// "Singularity analysis and visualization for single-gimbal CMG systems").
//
// For a unit direction u and signs ε_i = ±1 the singular momentum is
//   H(u, ε) = h Σ ε_i (u − (g_i·u) g_i) / √(1 − (g_i·u)²)
// (every torque direction ĉ_i is then ⟂ u, so u is the singular direction). Equal signs give the
// external envelope (momentum saturation), mixed signs the internal singular surfaces. Each point
// is classified with P = diag(u·ĥ_i) and N a basis of the null space of A:
//   NᵀPN definite   → elliptic   (null motion cannot leave it),
//   NᵀPN indefinite → hyperbolic (null motion can),
//   NᵀPN singular, or A of rank < 2 → degenerate.
// Directions: a Fibonacci lattice of `resolution` directions plus the six coordinate axes and the
// eight directions ±g_i (the kinks of the support function, where a lattice would miss the
// extrema), the latter nudged by 1e-6 rad because H(u, ε) is undefined at u = ±g_i.
//
// Units: h in N·m·s, points in N·m·s (body frame); the summary is in units of h.
// Thread: any (pure functions; the result is a value).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/rigs/picosat/pyramid_geometry.h"

namespace cmg::core::picosat {

enum class SurfaceKind : std::uint8_t { External, Internal };
enum class SingularClass : std::uint8_t { Elliptic, Hyperbolic, Degenerate };

const char* toString(SurfaceKind kind);
const char* toString(SingularClass cls);

/// One singular momentum point.
struct EnvelopePoint {
  Eigen::Vector3d momentum;   ///< H, N·m·s, body frame
  Eigen::Vector3d direction;  ///< singular direction u (unit)
  SurfaceKind kind = SurfaceKind::External;
  SingularClass cls = SingularClass::Elliptic;
  std::uint8_t signs = 0;  ///< bit i set ⇔ ε_{i+1} = +1
};

/// "+-+-" style text of a sign set (unit 1 first).
std::string signsText(std::uint8_t signs);

struct EnvelopeSummary {
  double h = 0.0;              ///< rotor momentum, N·m·s
  std::size_t points = 0;      ///< number of points
  std::size_t directions = 0;  ///< number of sampled directions
  /// Largest momentum component of the external envelope along +x −x +y −y +z −z, units of h.
  double maxAlong[6] = {0, 0, 0, 0, 0, 0};
  /// Smallest value of the support function Σ√(1 − (g_i·u)²) over the sampled u, units of h,
  /// and where it is attained.
  double minSupport = 0.0;
  Eigen::Vector3d minSupportDirection = Eigen::Vector3d::Zero();
  std::size_t counts[2][3] = {{0, 0, 0}, {0, 0, 0}};  ///< [kind][class]
};

struct Envelope {
  double beta = 0.0;  ///< rad
  double h = 0.0;     ///< N·m·s
  std::vector<EnvelopePoint> points;
  EnvelopeSummary summary;
};

/// Samples the envelope and the internal singular surfaces: 16 points (2 external, 14 internal)
/// per direction. `beta` in rad, `h` > 0 in N·m·s, `resolution` ≥ 1 lattice directions.
/// Throws InputError for h ≤ 0 or resolution 0. Keeps every point: memory grows with
/// `resolution` (about 1.3 KiB per direction); use streamEnvelope for large resolutions.
Envelope computeEnvelope(double beta, double h, std::size_t resolution);

/// Receives each point as it is computed.
using EnvelopePointSink = std::function<void(const EnvelopePoint&)>;

/// The same points as computeEnvelope, in the same order, handed to `sink` one at a time
/// (may be empty: summary only); memory is O(1) in `resolution`. Returns the summary.
EnvelopeSummary streamEnvelope(double beta, double h, std::size_t resolution,
                               const EnvelopePointSink& sink);

/// Receives the points of one sampled direction at a time (`count` ≤ 16, in stream order).
using EnvelopeBlockSink = std::function<void(const EnvelopePoint* points, std::size_t count)>;

/// streamEnvelope with one call per direction instead of one per point (for builders that copy
/// what they keep into arrays of their own). Returns the summary.
EnvelopeSummary streamEnvelopeBlocks(double beta, double h, std::size_t resolution,
                                     const EnvelopeBlockSink& sink);

/// Directions sampled for `resolution`: the lattice plus the 6 axes and the 8 directions ±g_i.
/// Each gives 16 points (fewer only where u lies on a gimbal axis).
std::size_t envelopeDirectionCount(std::size_t resolution);

/// Summary as JSON: { "h", "beta_deg", "points", "directions", "max_along": {"+x": ...},
/// "min_support", "min_support_direction", "counts": { "external": {...}, "internal": {...} } }.
nlohmann::json summaryJson(const Envelope& envelope);
nlohmann::json summaryJson(const EnvelopeSummary& summary, double beta);

/// The gimbal angles (rad, in (−π, π]) at which the cluster sits at H(u, ε).
Vector4 singularGimbalAngles(const PyramidGeometry& geometry, const Eigen::Vector3d& u,
                             std::uint8_t signs);

/// Classification of the singular configuration `delta` (rad) of singular direction `u`
/// (unit; u must be ⟂ every ĉ_i). Uses unit rotor momenta.
SingularClass classifySingular(const PyramidGeometry& geometry, const Vector4& delta,
                               const Eigen::Vector3d& u);

/// Classification of a configuration if it is singular (σ3 of A/h ≤ `sigmaTol`), with its
/// singular direction; nullopt when it is not singular.
std::optional<SingularClass> classifyConfiguration(const PyramidGeometry& geometry,
                                                   const Vector4& delta, double sigmaTol = 1e-9,
                                                   Eigen::Vector3d* direction = nullptr);

}  // namespace cmg::core::picosat
