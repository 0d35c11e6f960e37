// SPDX-License-Identifier: MIT
#pragma once
// The gyrobike's stabilisable region on the roll–gimbal phase portrait (issue 15 §3): the region
// of starts from rest that the current gains and wheel speed bring upright, and the gimbal-rate
// saturation boundary (core/rigs/gyrobike/stabilisable_region.h), drawn as the φ–α plot's guides.
// update() recomputes them when a parameter they depend on differs from the last computation —
// between runs and live (the window calls it on every applied edit) — and does nothing otherwise.
// The plot is the XY plot of phi against alpha (the rig's "Phase portrait φ–α" preset).
//
// Thread: GUI thread. One computation is some 10^3 short simulations of a 3-state model (a few
// tens of milliseconds); it runs only when a gain, a limit or the wheel speed changes.

#include <vector>

#include <QString>

#include "core/rigs/gyrobike/stabilisable_region.h"

namespace cmg::widgets {
class PlotTabs;
class XyPlot;
}  // namespace cmg::widgets

namespace cmg::app {

class RunController;

class RegionView {
 public:
  RegionView(RunController* run, widgets::PlotTabs* plots) : run_(run), plots_(plots) {}

  /// Recomputes and redraws when needed (gyrobike only; clears nothing on other rigs).
  void update();
  /// The region shown (valid after update() on the gyrobike), for tests and the summary.
  const core::gyrobike::StabilisableRegion& region() const { return region_; }
  /// Computations done so far (a call that changed nothing does not count).
  int computations() const { return computations_; }
  /// The phase-portrait plot, or nullptr.
  widgets::XyPlot* plot() const;

 private:
  RunController* run_;
  widgets::PlotTabs* plots_;
  std::vector<double> key_;  // the parameter values the region was computed for
  widgets::XyPlot* shownOn_ = nullptr;
  core::gyrobike::StabilisableRegion region_;
  int computations_ = 0;
};

}  // namespace cmg::app
