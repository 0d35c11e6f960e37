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
  offLabel_->setText(available_ ? tr("The 3D envelope appears when this panel is shown.")
                                : tr("3D envelope view is off: %1\nThe numbers below are still live.").arg(reason_));
  offLabel_->setStyleSheet(available_ ? QString() : QStringLiteral("color: #804000; font-weight: bold;"));
  caption_ = new QLabel(this);
  caption_->setObjectName("envelopeCaption");
  numbers_ = new QLabel(tr("H: —"), this);
  numbers_->setObjectName("envelopeNumbers");
  numbers_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  // Wrapping labels: a long single line would set the whole plot area's minimum width and
  // squeeze the docks beside it.
  numbers_->setWordWrap(true);
  caption_->setWordWrap(true);
  auto* holder = new QWidget(this);
  stack_ = new QStackedLayout(holder);
  stack_->addWidget(offLabel_);
  auto* box = new QVBoxLayout(this);
  box->setContentsMargins(2, 2, 2, 2);
  box->addWidget(caption_);
  box->addWidget(holder, 1);
  box->addWidget(numbers_);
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
}

void EnvelopePanel::setSurfaces(const std::vector<EnvelopePoint>& points, float range, double beta_rad, double h) {
  points_ = points;
  range_ = range;
  int counts[3] = {0, 0, 0};
  for (const auto& p : points) ++counts[static_cast<int>(p.cls)];
  caption_->setText(tr("β = %1°, h = %2 N·m·s — %3 envelope, %4 hyperbolic, %5 elliptic points")
                        .arg(beta_rad * 180.0 / M_PI, 0, 'f', 2).arg(h, 0, 'g', 4)
                        .arg(counts[0]).arg(counts[1]).arg(counts[2]));
  if (view_) view_->setSurfaces(points_, range_);
}

void EnvelopePanel::setMomentum(const QVector3D& h, const std::vector<QVector3D>& trail, double measure,
                                double distance) {
  h_ = h;
  trail_ = trail;
  auto num = [](double v) { return std::isfinite(v) ? QString::number(v, 'g', 4) : QStringLiteral("—"); };
  numbers_->setText(tr("H = (%1, %2, %3) N·m·s   |H| = %4 N·m·s\nsingularity measure m = %5   "
                       "distance to nearest singular surface = %6 N·m·s")
                        .arg(num(h.x()), num(h.y()), num(h.z()), num(h.length()), num(measure), num(distance)));
  if (view_) view_->setMomentum(h_, trail_);
}

QString EnvelopePanel::numbersText() const { return numbers_->text(); }

}  // namespace cmg::widgets
