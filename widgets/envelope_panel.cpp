// SPDX-License-Identifier: MIT
#include "widgets/envelope_panel.h"

#include <cmath>

#include <QLabel>
#include <QStackedLayout>
#include <QVBoxLayout>

#include "widgets/opengl_probe.h"

namespace cmg::widgets {

EnvelopePanel::EnvelopePanel(QWidget* parent) : QWidget(parent) {
  const OpenGlSupport gl = probeOpenGl();
  available_ = gl.usable;
  reason_ = gl.reason;
  offLabel_ = new QLabel(this);
  offLabel_->setObjectName("envelopeOff");
  offLabel_->setWordWrap(true);
  offLabel_->setAlignment(Qt::AlignCenter);
  offLabel_->setText(
      available_
          ? tr("The 3D envelope appears when this panel is shown.")
          : tr("3D envelope view is off: %1\nThe numbers below are still live.").arg(reason_));
  offLabel_->setStyleSheet(available_ ? QString()
                                      : QStringLiteral("color: #804000; font-weight: bold;"));
  caption_ = new QLabel(this);
  caption_->setObjectName("envelopeCaption");
  numbers_ = new QLabel(tr("H: —"), this);
  numbers_->setObjectName("envelopeNumbers");
  numbers_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  // Wrapping labels: a long single line would set the whole plot area's minimum width and
  // squeeze the docks beside it.
  numbers_->setWordWrap(true);
  caption_->setWordWrap(true);
  legend_ = new QLabel(this);
  legend_->setObjectName("envelopeLegend");
  legend_->setWordWrap(true);
  legend_->setTextFormat(Qt::RichText);
  auto swatch = [](const QColor& c, const QString& what) {
    return QStringLiteral("<span style='color:%1; font-size:large'>&#9632;</span>&nbsp;%2")
        .arg(c.name(), what);
  };
  legend_->setText(
      QStringList{swatch(surfaceColor(SurfaceClass::External), tr("external envelope")),
                  swatch(surfaceColor(SurfaceClass::Elliptic), tr("internal, elliptic")),
                  swatch(surfaceColor(SurfaceClass::Hyperbolic), tr("internal, hyperbolic")),
                  swatch(momentumColor(), tr("H (arrow from the origin)")),
                  swatch(trailColor(), tr("H trail (10 s)")),
                  swatch(plannedPathColor(), tr("planned H path (■ closest approach)"))}
          .join(QStringLiteral("&nbsp;&nbsp; ")));
  auto* holder = new QWidget(this);
  stack_ = new QStackedLayout(holder);
  stack_->addWidget(offLabel_);
  auto* box = new QVBoxLayout(this);
  box->setContentsMargins(2, 2, 2, 2);
  box->addWidget(caption_);
  box->addWidget(legend_);
  box->addWidget(holder, 1);
  box->addWidget(numbers_);
  plan_ = new QLabel(this);
  plan_->setObjectName("envelopePlan");
  plan_->setWordWrap(true);
  plan_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  box->addWidget(plan_);
}

void EnvelopePanel::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  if (available_ && !view_) buildView();
}

void EnvelopePanel::buildView() {
  view_ = new EnvelopeView(this);
  stack_->addWidget(view_);
  stack_->setCurrentWidget(view_);
  if (!points_.empty()) view_->setSurfaces(points_, range_);
  view_->setMomentum(h_, trail_);
  view_->setPlannedPath(planned_, closest_);
}

void EnvelopePanel::setSurfaces(const std::vector<EnvelopePoint>& points, float range,
                                double beta_rad, double h) {
  points_ = points;
  range_ = range;
  int counts[3] = {0, 0, 0};
  for (const auto& p : points) ++counts[static_cast<int>(p.cls)];
  caption_->setText(tr("β = %1°, h = %2 N·m·s — %3 envelope, %4 hyperbolic, %5 elliptic points")
                        .arg(beta_rad * 180.0 / M_PI, 0, 'f', 2)
                        .arg(h, 0, 'g', 4)
                        .arg(counts[0])
                        .arg(counts[1])
                        .arg(counts[2]));
  if (view_) view_->setSurfaces(points_, range_);
}

void EnvelopePanel::setMomentum(const QVector3D& h, const std::vector<QVector3D>& trail,
                                double measure, double distance) {
  auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  // The frame timer hands the newest values over every frame: unchanged ones redraw nothing.
  if (h == h_ && trail == trail_ && same(measure, measure_) && same(distance, distance_) &&
      momentumUpdates_ > 0)
    return;
  h_ = h;
  trail_ = trail;
  measure_ = measure;
  distance_ = distance;
  ++momentumUpdates_;
  // Engineering notation (exponent a multiple of 3): 3.6e-4 reads 360e-6, never 0.00.
  // Float noise of a component (1e-21 beside 1e-6) is shown as 0.
  const double floor = 1e-6 * h.length();
  auto num = [floor](double v) {
    if (!std::isfinite(v)) return QStringLiteral("—");
    if (v == 0.0 || std::abs(v) < floor) return QStringLiteral("0");
    const double a = std::abs(v);
    if (a >= 1e-3 && a < 1e4) return QString::number(v, 'g', 4);
    const int e = static_cast<int>(std::floor(std::log10(a) / 3.0)) * 3;
    return QStringLiteral("%1e%2").arg(QString::number(v / std::pow(10.0, e), 'g', 4)).arg(e);
  };
  numbers_->setText(
      tr("H = (%1, %2, %3) N·m·s   |H| = %4 N·m·s\nsingularity measure m = %5   ·   "
         "distance to the nearest singular surface d = %6 N·m·s")
          .arg(num(h.x()), num(h.y()), num(h.z()), num(h.length()), num(measure), num(distance)));
  if (view_) view_->setMomentum(h_, trail_);
}

void EnvelopePanel::setPlannedPath(const std::vector<QVector3D>& path, double minMargin,
                                   const QVector3D& closest, double closestTime,
                                   const QString& text) {
  planned_ = path;
  closest_ = closest;
  if (path.empty()) {
    plan_->setText(text);
  } else {
    plan_->setText(tr("planned path: %1 points, least margin to a singular surface %2 N·m·s at "
                      "t = %3 s, H = (%4, %5, %6) N·m·s")
                       .arg(path.size())
                       .arg(minMargin, 0, 'g', 3)
                       .arg(closestTime, 0, 'f', 2)
                       .arg(closest.x(), 0, 'g', 3)
                       .arg(closest.y(), 0, 'g', 3)
                       .arg(closest.z(), 0, 'g', 3) +
                   (text.isEmpty() ? QString() : QStringLiteral(" — ") + text));
  }
  if (view_) view_->setPlannedPath(planned_, closest_);
}

QString EnvelopePanel::planText() const {
  return plan_->text();
}

QString EnvelopePanel::numbersText() const {
  return numbers_->text();
}

QString EnvelopePanel::legendText() const {
  return legend_->text();
}

bool EnvelopePanel::exportImage(const QString& path, QString* error) {
  if (!view_) {
    if (error)
      *error = available_ ? tr("%1: the 3D view has not been shown yet").arg(path)
                          : tr("%1: the 3D view is off (%2); nothing to export").arg(path, reason_);
    return false;
  }
  if (!path.endsWith(QLatin1String(".png"), Qt::CaseInsensitive)) {
    if (error) *error = tr("%1: the 3D view exports as PNG only").arg(path);
    return false;
  }
  return view_->exportImage(path, error);
}

}  // namespace cmg::widgets
