// SPDX-License-Identifier: MIT
#include "app/gui/region_view.h"

#include <cmath>

#include <QObject>
#include <QPolygonF>

#include "app/gui/run_controller.h"
#include "widgets/plot_tabs.h"
#include "widgets/xy_plot.h"

namespace cmg::app {

widgets::XyPlot* RegionView::plot() const {
  for (widgets::XyPlot* p : plots_->xyPlots())
    if (p->xSignal() == QLatin1String("phi") && p->ySignal() == QLatin1String("alpha")) return p;
  return nullptr;
}

void RegionView::update() {
  if (run_->rig() != QLatin1String("gyrobike")) {
    key_.clear();
    shownOn_ = nullptr;
    return;
  }
  widgets::XyPlot* xy = plot();
  if (!xy) return;
  const std::vector<double>& values = run_->parameters()->values();
  if (values == key_ && xy == shownOn_) return;  // nothing the region depends on changed
  core::gyrobike::GyrobikeParams p;
  try {
    p = core::gyrobike::gyrobikeParams(*run_->parameters());
  } catch (const std::exception&) {
    return;  // not a gyrobike registry (a rig switch under way)
  }
  region_ = core::gyrobike::stabilisableRegion(p, core::gyrobike::activeGainsFor(p), p.wheel_speed);
  ++computations_;
  key_ = values;
  shownOn_ = xy;
  // The region: right edge up the gimbal angles, left edge back down (x = phi, y = alpha).
  QPolygonF region;
  const auto& r = region_;
  for (std::size_t i = 0; i < r.alpha.size(); ++i)
    if (r.phiMax[i] >= 0.0) region << QPointF(r.phiMax[i], r.alpha[i]);
  for (std::size_t i = r.alpha.size(); i-- > 0;)
    if (r.phiMin[i] <= 0.0) region << QPointF(r.phiMin[i], r.alpha[i]);
  if (!region.isEmpty()) region << region.front();
  // The band where the command from rest is unsaturated: its +rate edge up, its -rate edge
  // down, closed along the gimbal stops (no edge without a roll gain).
  QPolygonF saturation;
  if (r.gains.K_phi != 0.0) {
    for (double a : r.alpha) saturation << QPointF(r.saturationPhi(a, +1), a);
    for (std::size_t i = r.alpha.size(); i-- > 0;)
      saturation << QPointF(r.saturationPhi(r.alpha[i], -1), r.alpha[i]);
    saturation << saturation.front();
  }
  const double rpm = p.wheel_speed * 60.0 / (2.0 * M_PI);
  xy->setGuides({{region, QObject::tr("stabilisable from rest (K_φ %1, K_α %2, K_φ̇ %3; Ω %4 rpm)")
                              .arg(r.gains.K_phi, 0, 'g', 3)
                              .arg(r.gains.K_alpha, 0, 'g', 3)
                              .arg(r.gains.K_phi_dot, 0, 'g', 3)
                              .arg(rpm, 0, 'f', 0)},
                 {saturation, QObject::tr("gimbal-rate saturation: |α̇_cmd| = %1 rad/s from rest")
                                  .arg(r.rateMax, 0, 'g', 3)}});
}

}  // namespace cmg::app
