// SPDX-License-Identifier: MIT
#include "core/rigs/picosat/singular_point_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

namespace cmg::core::picosat {

void SingularPointIndex::sortByCell(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const std::size_t count = points_.size();
  if (count == 0) {
    cellStart_.assign(2, 0);
    n_ = 1;
    return;
  }
  // About eight points per cell on average: coarse enough that a query far from every point
  // (a failed unit moves H off the sampled surfaces) visits few empty cells, fine enough that
  // a query on a surface scans few points.
  n_ = std::clamp(static_cast<int>(std::cbrt(static_cast<double>(count) / 8.0)), 1, 64);
  const double extent = std::max((hi - lo).maxCoeff(), 1e-12);
  cell_ = extent / n_ * (1.0 + 1e-9);
  lo_ = lo;
  const std::size_t cells = static_cast<std::size_t>(n_) * n_ * n_;
  // A counting sort by cell, stable (envelope order within a cell: the order the ring search
  // and the tracker's tie rule see), applied in place: the only extra memory is one index per
  // point (the cell, then the destination), not a second copy of the points.
  std::vector<std::uint32_t> dest(count);
  cellStart_.assign(cells + 1, 0);
  for (std::size_t k = 0; k < count; ++k) {
    const Eigen::Vector3d& p = points_[k];
    std::size_t c = 0;
    for (int a = 2; a >= 0; --a) {
      const int i = std::clamp(static_cast<int>((p[a] - lo_[a]) / cell_), 0, n_ - 1);
      c = c * static_cast<std::size_t>(n_) + static_cast<std::size_t>(i);
    }
    dest[k] = static_cast<std::uint32_t>(c);
    ++cellStart_[c + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cellStart_[c + 1] += cellStart_[c];
  {
    std::vector<std::uint32_t> fill(cellStart_.begin(), cellStart_.end() - 1);
    for (std::size_t k = 0; k < count; ++k) dest[k] = fill[dest[k]]++;
  }
  // Each swap puts one point where it belongs: at most count − 1 swaps.
  for (std::size_t i = 0; i < count; ++i) {
    while (dest[i] != i) {
      const std::uint32_t d = dest[i];
      std::swap(points_[i], points_[d]);
      std::swap(meta_[i], meta_[d]);
      std::swap(original_[i], original_[d]);
      std::swap(dest[i], dest[d]);
    }
  }
}

void SingularPointIndex::build(const Envelope& envelope, bool internalOnly) {
  summary_ = envelope.summary;
  points_.clear();
  meta_.clear();
  original_.clear();
  points_.reserve(envelope.points.size());
  meta_.reserve(envelope.points.size());
  original_.reserve(envelope.points.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i = 0; i < envelope.points.size(); ++i) {
    const EnvelopePoint& p = envelope.points[i];
    if (internalOnly && p.kind != SurfaceKind::Internal) continue;
    points_.push_back(p.momentum);
    meta_.push_back(pack(p));
    original_.push_back(static_cast<std::uint32_t>(i));
    lo = lo.cwiseMin(p.momentum);
    hi = hi.cwiseMax(p.momentum);
  }
  sortByCell(lo, hi);
}

void SingularPointIndex::build(double beta, double h, std::size_t resolution, bool internalOnly) {
  // Positions and packed kind/class/signs straight from the stream (28 bytes a point, sorted in
  // place) instead of the envelope's 56 and a copy of them.
  points_.clear();
  meta_.clear();
  original_.clear();
  const std::size_t expected = resolution > 0 ? envelopeDirectionCount(resolution) * 16 : 0;
  points_.reserve(expected);
  meta_.reserve(expected);
  original_.reserve(expected);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  std::uint32_t next = 0;
  summary_ = streamEnvelopeBlocks(beta, h, resolution, [&](const EnvelopePoint* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i, ++next) {
      if (internalOnly && p[i].kind != SurfaceKind::Internal) continue;
      points_.push_back(p[i].momentum);
      meta_.push_back(pack(p[i]));
      original_.push_back(next);
      lo = lo.cwiseMin(p[i].momentum);
      hi = hi.cwiseMax(p[i].momentum);
    }
  });
  sortByCell(lo, hi);
}

NearestSingularPoint SingularPointIndex::answer(std::uint32_t packed, double d2) const noexcept {
  NearestSingularPoint a;
  a.index = original_[packed];
  a.distance = std::sqrt(d2);
  const unsigned m = meta_[packed];
  a.kind = static_cast<SurfaceKind>(m & 1u);
  a.cls = static_cast<SingularClass>((m >> 1) & 3u);
  a.signs = static_cast<std::uint8_t>((m >> 3) & 15u);
  return a;
}

NearestSingularPoint SingularPointIndex::nearest(const Eigen::Vector3d& h) const noexcept {
  NearestSingularPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  if (points_.empty()) return best;
  int c0[3];
  for (int a = 0; a < 3; ++a) {
    const double f = (h[a] - lo_[a]) / cell_;
    c0[a] = f < 0 ? 0 : (f >= n_ ? n_ - 1 : static_cast<int>(f));
  }
  double best2 = std::numeric_limits<double>::infinity();
  std::uint32_t bestPacked = 0;
  for (int r = 0; r < n_; ++r) {
    // Visit the cells at Chebyshev distance exactly r from c0.
    for (int i = c0[0] - r; i <= c0[0] + r; ++i) {
      if (i < 0 || i >= n_) continue;
      for (int j = c0[1] - r; j <= c0[1] + r; ++j) {
        if (j < 0 || j >= n_) continue;
        const bool edgeIJ = (i == c0[0] - r || i == c0[0] + r || j == c0[1] - r || j == c0[1] + r);
        for (int k = c0[2] - r; k <= c0[2] + r; ++k) {
          if (k < 0 || k >= n_) continue;
          if (!edgeIJ && k != c0[2] - r && k != c0[2] + r) continue;
          const std::size_t c = (static_cast<std::size_t>(k) * n_ + j) * n_ + i;
          for (std::uint32_t p = cellStart_[c]; p < cellStart_[c + 1]; ++p) {
            const double d2 = (points_[p] - h).squaredNorm();
            if (d2 < best2) {
              best2 = d2;
              bestPacked = p;
            }
          }
        }
      }
    }
    // Every cell beyond ring r is at least r·cell away (per axis, also for h outside the box).
    if (std::isfinite(best2) && std::sqrt(best2) <= r * cell_) break;
  }
  return answer(bestPacked, best2);
}

void NearestSingularTracker::reset() {
  candidates_.assign(kCapacity, Candidate{0.0, 0});
  positions_.assign(kCapacity, Eigen::Vector3d::Zero());
  radius_.assign(kCapacity, 0.0);
  count_ = 0;
  reach2_ = -1.0;
}

void SingularPointIndex::refresh(const Eigen::Vector3d& h,
                                 NearestSingularTracker& tracker) const noexcept {
  ++tracker.refreshes_;
  tracker.reach2_ = -1.0;
  tracker.count_ = 0;
  const NearestSingularPoint near = nearest(h);
  if (!std::isfinite(near.distance) || !h.allFinite() || tracker.candidates_.empty()) return;
  // Why the shell: with d0 the nearest distance at the centre c, any h with |h − c| = e has its
  // nearest point within d0 + e of h, so within d0 + 2e of c. Keeping every point closer to c
  // than R makes the answer exact for every h with e < (R − d0) / 2. Half a cell of travel is
  // hundreds of ticks of a slew; the shell is narrowed when it holds more than kCapacity points.
  const double d0 = near.distance;
  const double rMax = d0 + cell_;  // e up to half a cell
  const double rMax2 = rMax * rMax;
  auto* cand = tracker.candidates_.data();
  const std::size_t cap = tracker.candidates_.size();
  auto less = [](const NearestSingularTracker::Candidate& a,
                 const NearestSingularTracker::Candidate& b) { return a.d2 < b.d2; };
  std::size_t n = 0;
  bool overflow = false;
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const double f0 = (h[a] - rMax - lo_[a]) / cell_, f1 = (h[a] + rMax - lo_[a]) / cell_;
    lo[a] = f0 < 0 ? 0 : (f0 >= n_ ? n_ - 1 : static_cast<int>(f0));
    hi[a] = f1 < 0 ? 0 : (f1 >= n_ ? n_ - 1 : static_cast<int>(f1));
  }
  for (int k = lo[2]; k <= hi[2]; ++k) {
    for (int j = lo[1]; j <= hi[1]; ++j) {
      for (int i = lo[0]; i <= hi[0]; ++i) {
        const std::size_t c = (static_cast<std::size_t>(k) * n_ + j) * n_ + i;
        for (std::uint32_t p = cellStart_[c]; p < cellStart_[c + 1]; ++p) {
          const double d2 = (points_[p] - h).squaredNorm();
          if (!(d2 <= rMax2)) continue;
          if (n < cap) {
            cand[n++] = {d2, p};
            if (n == cap) std::make_heap(cand, cand + n, less);
          } else {
            overflow = true;
            if (d2 < cand[0].d2) {
              std::pop_heap(cand, cand + n, less);
              cand[n - 1] = {d2, p};
              std::push_heap(cand, cand + n, less);
            }
          }
        }
      }
    }
  }
  // Every point closer than R is kept: R = rMax, or the largest kept distance when the shell
  // overflowed (a point at exactly that distance may have been dropped, hence the strict bound).
  const double r = overflow ? std::sqrt(cand[0].d2) : rMax;
  const double reach = 0.5 * (r - d0);
  // Nearest to the centre first, with the positions beside them: a query scans them in that
  // order and stops at the first one too far from the centre to beat its best (below).
  std::sort(cand, cand + n, less);
  for (std::size_t k = 0; k < n; ++k) {
    tracker.positions_[k] = points_[cand[k].packed];
    tracker.radius_[k] = std::sqrt(cand[k].d2);
  }
  tracker.count_ = n;
  tracker.centre_ = h;
  tracker.reach2_ = reach > 0.0 ? reach * reach : -1.0;
}

NearestSingularPoint SingularPointIndex::nearest(const Eigen::Vector3d& h,
                                                 NearestSingularTracker& tracker) const noexcept {
  double e2 = (h - tracker.centre_).squaredNorm();
  if (!(tracker.reach2_ > 0.0 && e2 < tracker.reach2_)) {
    refresh(h, tracker);
    if (!(tracker.reach2_ > 0.0)) return nearest(h);
    e2 = 0.0;
  }
  // Candidates by distance r_k from the centre c, ascending: with e = |h − c|, a candidate has
  // |p − h| ≥ r_k − e, so once r_k exceeds best + e no later one can be nearer (or tie). The
  // margin (1e-12 relative) dwarfs the rounding of r_k, e and best: the same point as a scan
  // of every candidate, ties included.
  const double e = std::sqrt(e2);
  double best2 = std::numeric_limits<double>::infinity();
  double bound = std::numeric_limits<double>::infinity();
  std::uint32_t bestPacked = 0;
  const auto* cand = tracker.candidates_.data();
  const Eigen::Vector3d* pos = tracker.positions_.data();
  const double* radius = tracker.radius_.data();
  for (std::size_t k = 0; k < tracker.count_; ++k) {
    if (radius[k] > bound) break;
    const std::uint32_t p = cand[k].packed;
    const double d2 = (pos[k] - h).squaredNorm();
    // Ties: the lower position in the grid order, as a ring search visiting that cell first.
    if (d2 < best2 || (d2 == best2 && p < bestPacked)) {
      best2 = d2;
      bestPacked = p;
      bound = (std::sqrt(best2) + e) * (1.0 + 1e-12);
    }
  }
  return answer(bestPacked, best2);
}

std::shared_ptr<const SingularPointIndex> sharedSingularPointIndex(double beta, double h,
                                                                   std::size_t resolution) {
  struct Entry {
    double beta, h;
    std::size_t resolution;
    std::shared_ptr<const SingularPointIndex> index;
  };
  // A few entries: a sweep over the skew angle or the rotor momentum builds one per case anyway;
  // what is kept is bounded (about 1.9 MB per entry at the default resolution).
  constexpr std::size_t kKept = 4;
  static std::mutex mutex;
  static std::vector<Entry> cache;  // most recently used last
  // Built under the lock: workers of a sweep asking for the same index wait for one build.
  const std::lock_guard<std::mutex> lock(mutex);
  for (std::size_t i = 0; i < cache.size(); ++i) {
    if (cache[i].beta == beta && cache[i].h == h && cache[i].resolution == resolution) {
      Entry e = cache[i];
      cache.erase(cache.begin() + static_cast<std::ptrdiff_t>(i));
      cache.push_back(e);
      return e.index;
    }
  }
  auto built = std::make_shared<SingularPointIndex>();
  built->build(beta, h, resolution);
  if (cache.size() == kKept) cache.erase(cache.begin());
  cache.push_back(Entry{beta, h, resolution, built});
  return built;
}

}  // namespace cmg::core::picosat
