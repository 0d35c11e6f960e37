// SPDX-License-Identifier: MIT
#pragma once
// The loops of an ECP 750 geometric-phase run, read from its telemetry (planned in a dry run
// before arming, or achieved in the run itself): one LoopRecord per rectangle, with the plan the
// controller chose at its start (a, b, eta at the start, a F(b)) and the eta the base settled at.
//
// LoopTracker watches the rig's signals frame by frame (ecp750_rig.h): a loop opens on the frame
// whose gp.leg turns 1 (the controller has just planned it: gp.a, gp.b, gp.eta_start and
// gp.predicted_dq4 are that loop's) and closes on the frame whose gp.loops count grows (the base
// has settled: q4 is the eta it left). In multi_loop mode both happen in one frame (the next
// loop is planned as the last one settles): the tracker closes first, then opens. A decimated
// stream (the GUI's) is fine as long as every leg spans at least one frame; the durations are then
// only as fine as the frames.
//
// idealParameters() zeroes the Coulomb and viscous friction of axes 1, 2 and 4: the plant the
// geometric-phase formula assumes (RIGS.md "Rig 1"), torque limits and gains unchanged.
//
// Thread: any (owner of the tracker); observe() does not allocate unless a loop closes.

#include <cstddef>
#include <optional>
#include <vector>

#include "core/params/parameter_registry.h"
#include "core/signals/signal_layout.h"

namespace cmg::core::ecp750 {

struct LoopRecord {
  int loop = 0;                 ///< 1-based, in the order the run made them
  double a = 0.0;               ///< rectangle width in q1, rad
  double b = 0.0;               ///< rectangle height in q2, rad
  double etaStart = 0.0;        ///< eta when the loop was planned, rad
  double predictedDelta = 0.0;  ///< a F(b), the frictionless change of eta, rad
  double etaEnd = 0.0;          ///< eta once the base has settled after the loop, rad
  double tStart = 0.0;          ///< time the loop's first leg began, s (run time)
  double tEnd = 0.0;            ///< time the base counted as settled, s
  double duration() const { return tEnd - tStart; }
  /// eta after the loop by the geometric-phase formula: etaStart + a F(b), rad.
  double formulaEta() const { return etaStart + predictedDelta; }
};

class LoopTracker {
 public:
  /// Resolves the signals; false (and observe() does nothing) when `layout` lacks any of
  /// gp.leg, gp.loops, gp.a, gp.b, gp.eta_start, gp.predicted_dq4, q4.
  bool bind(const SignalLayout& layout);
  bool bound() const { return bound_; }
  /// Forgets every loop (a new run).
  void reset();
  /// One telemetry frame at run time t (s); `signals` in the bound layout's order.
  void observe(double t, const double* signals);
  /// Completed loops, oldest first.
  const std::vector<LoopRecord>& loops() const { return loops_; }
  /// The loop under way (planned, not yet settled), if any.
  const std::optional<LoopRecord>& open() const { return open_; }

 private:
  bool bound_ = false;
  std::size_t leg_ = 0, count_ = 0, a_ = 0, b_ = 0, etaStart_ = 0, predicted_ = 0, q4_ = 0;
  double lastLeg_ = 0.0, lastCount_ = 0.0;
  bool first_ = true;
  std::optional<LoopRecord> open_;
  std::vector<LoopRecord> loops_;
};

/// `params` with the friction of axes 1, 2 and 4 (Coulomb and viscous) set to zero.
ParameterRegistry idealParameters(const ParameterRegistry& params);

}  // namespace cmg::core::ecp750
