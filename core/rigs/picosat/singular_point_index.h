// SPDX-License-Identifier: MIT
#pragma once
// Nearest singular momentum point to a given H: a uniform grid over the sampled singular points
// (momentum_envelope.h), searched ring by ring, so the control tick can publish the distance of
// the current cluster momentum to the nearest singular surface without scanning every point.
//
// A control tick asks for the nearest point of an H that moves little from one tick to the next:
// NearestSingularTracker keeps the few points that can be nearest to any H within a radius of the
// last full search (a shell just beyond the nearest distance found there), so most ticks scan a
// few dozen candidates instead of the 27+ cells of a ring search. The answer is the same point
// and the same distance as nearest() (exact, not an approximation; only an exact tie between two
// points at the same distance may resolve to the other one).
//
// Units: N·m·s, body frame. Thread: build on the owning thread (allocates); nearest() is const,
// allocation-free and safe to call from the control thread (or several threads) afterwards. A
// tracker belongs to one thread; reset() (allocates) on the owning thread after every build().

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "core/rigs/picosat/momentum_envelope.h"

namespace cmg::core::picosat {

struct NearestSingularPoint {
  std::size_t index = 0;  ///< into the envelope's points (stream order)
  double distance = 0.0;  ///< |H − point|, N·m·s (infinity when the index is empty)
  SurfaceKind kind = SurfaceKind::External;     ///< of that point (meaningless when empty)
  SingularClass cls = SingularClass::Elliptic;  ///< of that point
  std::uint8_t signs = 0;                       ///< of that point (EnvelopePoint::signs)
};

class NearestSingularTracker;

class SingularPointIndex {
 public:
  SingularPointIndex() = default;
  /// Indexes the points of `envelope` that pass the filter: internal only when
  /// `internalOnly`, else every point. Keeps no reference to `envelope`.
  void build(const Envelope& envelope, bool internalOnly = false);
  /// The same index as build(computeEnvelope(beta, h, resolution), internalOnly), built from
  /// the stream: no Envelope (56 bytes a point) is ever held. Throws as computeEnvelope.
  void build(double beta, double h, std::size_t resolution, bool internalOnly = false);

  bool empty() const { return points_.empty(); }
  std::size_t size() const { return points_.size(); }
  /// Nearest indexed point to `h`. Never allocates.
  NearestSingularPoint nearest(const Eigen::Vector3d& h) const noexcept;
  /// Same answer as nearest(h), reusing `tracker`'s candidates while h stays near the point of
  /// its last full search. Never allocates (the tracker was reset() against this index).
  NearestSingularPoint nearest(const Eigen::Vector3d& h,
                               NearestSingularTracker& tracker) const noexcept;
  /// Edge of a grid cell, N·m·s.
  double cellSize() const { return cell_; }
  /// Summary of the envelope the index was built from (zero before a build).
  const EnvelopeSummary& summary() const { return summary_; }

 private:
  // What an indexed point keeps besides its position: kind (bit 0), class (bits 1–2), signs
  // (bits 3–6) — the envelope point's 56 bytes are not copied.
  static std::uint8_t pack(const EnvelopePoint& p) noexcept {
    return static_cast<std::uint8_t>(static_cast<unsigned>(p.kind) |
                                     (static_cast<unsigned>(p.cls) << 1) |
                                     (static_cast<unsigned>(p.signs & 15u) << 3));
  }
  NearestSingularPoint answer(std::uint32_t packed, double d2) const noexcept;
  // Grids points_, meta_, original_ (filled in envelope order, within the box lo..hi) by cell,
  // keeping envelope order within each cell.
  void sortByCell(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
  void refresh(const Eigen::Vector3d& h, NearestSingularTracker& tracker) const noexcept;

  std::vector<Eigen::Vector3d> points_;  // indexed positions, grouped by cell
  std::vector<std::uint32_t> original_;  // envelope index of points_[k]
  std::vector<std::uint8_t> meta_;       // pack() of points_[k]
  EnvelopeSummary summary_;
  std::vector<std::uint32_t> cellStart_;  // CSR: cell c holds points_[cellStart_[c] .. [c+1])
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  double cell_ = 1.0;
  int n_ = 1;  // cells per axis
};

/// The index of every point of computeEnvelope(beta, h, resolution), shared: the process keeps
/// the last few it built (keyed by the exact values), so the runs of a sweep with the same
/// cmg.beta_deg, cmg.h and envelope.resolution build it once. The index is immutable; hold the
/// pointer as long as it is used. Thread: any owning thread (allocates; a mutex), never the
/// control thread. Throws as computeEnvelope.
std::shared_ptr<const SingularPointIndex> sharedSingularPointIndex(double beta, double h,
                                                                   std::size_t resolution);

/// Caller-owned candidate cache for SingularPointIndex::nearest(h, tracker).
class NearestSingularTracker {
 public:
  /// Most candidates kept around the last full search (the shell is narrowed to fit).
  static constexpr std::size_t kCapacity = 64;
  /// Drops the candidates and preallocates; call after the index was (re)built. Owning thread.
  void reset();
  /// Full searches done so far (for tests and benchmarks).
  std::uint64_t refreshes() const { return refreshes_; }

 private:
  friend class SingularPointIndex;
  struct Candidate {
    double d2;             // squared distance to centre_ (heap key while gathering)
    std::uint32_t packed;  // index into the index's points_
  };
  std::vector<Candidate> candidates_;       // by distance to centre_, ascending, after a refresh
  std::vector<Eigen::Vector3d> positions_;  // of candidates_[k] (no lookup into the index)
  std::vector<double> radius_;              // |positions_[k] − centre_|
  std::size_t count_ = 0;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  double reach2_ = -1.0;  // valid while |h − centre_|² < reach2_ (negative: invalid)
  std::uint64_t refreshes_ = 0;
};

}  // namespace cmg::core::picosat
