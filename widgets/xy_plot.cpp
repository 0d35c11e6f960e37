// SPDX-License-Identifier: MIT
#include "widgets/xy_plot.h"

#include <algorithm>
#include <cstdio>

#include <qwt_legend.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_marker.h>
#include <qwt_plot_renderer.h>
#include <qwt_symbol.h>
#include <QFile>
#include <QFileInfo>

#include "widgets/plot_style.h"
#include "widgets/xy_series.h"

namespace cmg::widgets {

XyPlot::XyPlot(const TelemetryBuffer* buffer, const core::SignalLayout* layout, QWidget* parent)
    : QwtPlot(parent), buffer_(buffer), layout_(layout) {
  stylePlot(this);
  setAutoReplot(false);
  refCurve_ = new QwtPlotCurve(tr("planned"));
  refCurve_->setPen(QPen(QColor(213, 94, 0), 2, Qt::DashLine));
  refCurve_->setVisible(false);
  refCurve_->setItemAttribute(QwtPlotItem::Legend, false);  // no "planned" entry without a plan
  refCurve_->attach(this);
  trail_ = new QwtPlotCurve(tr("trail"));
  trail_->setPen(QPen(curveColor(0), 1.5));
  trail_->attach(this);
  head_ = new QwtPlotMarker;
  head_->setSymbol(
      new QwtSymbol(QwtSymbol::Ellipse, QBrush(curveColor(0)), QPen(Qt::black), QSize(9, 9)));
  head_->setVisible(false);
  head_->attach(this);
  insertLegend(new QwtLegend, QwtPlot::TopLegend);
}

void XyPlot::setSource(const TelemetryBuffer* buffer, const core::SignalLayout* layout) {
  buffer_ = buffer;
  layout_ = layout;
  setSignals(xName_, yName_);
}

bool XyPlot::setSignals(const QString& x, const QString& y) {
  xName_ = x;
  yName_ = y;
  dirty_ = true;
  trail_->setData(new QwtPointSeriesData);  // drops the old series
  series_ = nullptr;
  if (!buffer_ || !layout_) return false;
  const auto xi = layout_->find(x.toStdString());
  const auto yi = layout_->find(y.toStdString());
  if (!xi || !yi || *xi >= buffer_->channels() || *yi >= buffer_->channels()) return false;
  series_ = new XySeries(buffer_, *xi, *yi);
  trail_->setData(series_);
  auto title = [this](std::size_t i) {
    const auto& s = layout_->spec(i);
    return s.unit.empty() ? QString::fromStdString(s.name)
                          : QStringLiteral("%1 [%2]").arg(QString::fromStdString(s.name),
                                                          QString::fromStdString(s.unit));
  };
  setAxisTitle(QwtPlot::xBottom, title(*xi));
  setAxisTitle(QwtPlot::yLeft, title(*yi));
  trail_->setTitle(QStringLiteral("%1 – %2").arg(x, y));
  return true;
}

void XyPlot::setReference(const QPolygonF& path, const QString& label) {
  // The window hands the same plan over every frame: only a different one needs a replot.
  if (path == reference_ && label == refCurve_->title().text()) return;
  dirty_ = true;
  reference_ = path;
  refCurve_->setSamples(path);
  refCurve_->setTitle(label);
  refCurve_->setVisible(!path.isEmpty());
  refCurve_->setItemAttribute(QwtPlotItem::Legend, !path.isEmpty());
}

void XyPlot::setGuides(const QVector<Guide>& guides) {
  if (guides == guides_) return;
  for (QwtPlotCurve* c : guideCurves_) {
    c->detach();
    delete c;
  }
  guideCurves_.clear();
  guides_ = guides;
  static const Qt::PenStyle dashes[] = {Qt::DotLine, Qt::DashDotLine, Qt::DashDotDotLine};
  for (int i = 0; i < guides.size(); ++i) {
    auto* c = new QwtPlotCurve(guides[i].label);
    // Colours after the plan's; below the trail so that the live point stays readable.
    c->setPen(QPen(curveColor(5 + i), 2, dashes[i % 3]));
    c->setSamples(guides[i].path);
    c->setZ(trail_->z() - 2);
    c->attach(this);
    guideCurves_.push_back(c);
  }
  dirty_ = true;
}

void XyPlot::setAnnotations(const QVector<QPointF>& at, const QStringList& texts) {
  if (at == annotationPoints_ && texts == annotationTexts_) return;
  for (QwtPlotMarker* m : annotationMarkers_) {
    m->detach();
    delete m;
  }
  annotationMarkers_.clear();
  annotationPoints_ = at;
  annotationTexts_ = texts;
  // Each label below its point, on the side that faces the middle of the points' x extent, so
  // that none runs off the plot's left or right edge (the autoscale ends at the outer points).
  double lo = 0.0, hi = 0.0;
  for (int i = 0; i < at.size(); ++i) {
    lo = i == 0 ? at[i].x() : std::min(lo, at[i].x());
    hi = i == 0 ? at[i].x() : std::max(hi, at[i].x());
  }
  for (int i = 0; i < at.size() && i < texts.size(); ++i) {
    auto* m = new QwtPlotMarker;
    QwtText text(texts[i]);
    text.setColor(QColor(213, 94, 0));  // the plan's colour
    m->setLabel(text);
    m->setLabelAlignment((at[i].x() < 0.5 * (lo + hi) ? Qt::AlignRight : Qt::AlignLeft) |
                         Qt::AlignBottom);
    m->setValue(at[i]);
    m->attach(this);
    annotationMarkers_.push_back(m);
  }
  dirty_ = true;
}

void XyPlot::setFixedRanges(double x0, double x1, double y0, double y1) {
  fixed_ = true;
  dirty_ = true;
  setAxisScale(QwtPlot::xBottom, x0, x1);
  setAxisScale(QwtPlot::yLeft, y0, y1);
}

std::size_t XyPlot::trailPoints() const {
  return series_ ? series_->size() : 0;
}

void XyPlot::addOverlay(const TelemetryBuffer* buffer, const core::SignalLayout* layout,
                        const QString& label) {
  if (!buffer || !layout) return;
  const auto xi = layout->find(xName_.toStdString());
  const auto yi = layout->find(yName_.toStdString());
  if (!xi || !yi || *xi >= buffer->channels() || *yi >= buffer->channels()) return;
  Overlay o;
  o.series = new XySeries(buffer, *xi, *yi);
  o.series->update(0.0);  // the whole recorded path; it does not change
  o.curve = new QwtPlotCurve(QStringLiteral("%1 – %2 — run %3").arg(xName_, yName_, label));
  // Colours after the live trail's (0) and the plan's; a dash pattern per run.
  static const Qt::PenStyle dashes[] = {Qt::DashLine, Qt::DotLine, Qt::DashDotLine,
                                        Qt::DashDotDotLine};
  const int k = static_cast<int>(overlays_.size());
  o.curve->setPen(QPen(curveColor(2 + k), 1.5, dashes[k % 4]));
  o.curve->setData(o.series);
  o.curve->setZ(trail_->z() - 1);  // under the live trail
  o.curve->attach(this);
  overlays_.push_back(o);
  dirty_ = true;
}

void XyPlot::clearOverlays() {
  for (auto& o : overlays_) {
    o.curve->detach();
    delete o.curve;
  }
  overlays_.clear();
  dirty_ = true;
}

QStringList XyPlot::overlayTitles() const {
  QStringList out;
  for (const auto& o : overlays_) out << o.curve->title().text();
  return out;
}

void XyPlot::refresh() {
  const std::size_t total = buffer_ ? buffer_->totalAppended() : 0;
  if (!dirty_ && buffer_ == shownBuffer_ && total == shownTotal_ && size() == shownSize_) return;
  dirty_ = false;
  shownBuffer_ = buffer_;
  shownTotal_ = total;
  shownSize_ = size();
  if (series_) {
    series_->update(trail_s_);
    if (series_->size() > 0) {
      head_->setValue(series_->sample(series_->size() - 1));
      head_->setVisible(true);
    } else {
      head_->setVisible(false);
    }
  }
  if (!fixed_) {
    setAxisAutoScale(QwtPlot::xBottom, true);
    setAxisAutoScale(QwtPlot::yLeft, true);
  }
  replot();
  ++replots_;
}

bool XyPlot::exportImage(const QString& path, QString* error) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (suffix != "png" && suffix != "svg") {
    if (error) *error = tr("%1: export needs a .png or .svg file name").arg(path);
    return false;
  }
  QwtPlotRenderer renderer;
  renderer.renderDocument(this, path, suffix, QSizeF(150, 150), 100);
  if (!QFileInfo::exists(path)) {
    if (error) *error = tr("%1: could not be written").arg(path);
    return false;
  }
  return true;
}

bool XyPlot::exportCsv(const QString& path, QString* error) {
  if (!series_ || !buffer_ || !layout_) {
    if (error) *error = tr("%1: the plot shows no signals").arg(path);
    return false;
  }
  const auto xi = layout_->find(xName_.toStdString());
  const auto yi = layout_->find(yName_.toStdString());
  QFile file(path);
  if (!xi || !yi || !file.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
    if (error) *error = tr("%1: %2").arg(path, file.errorString());
    return false;
  }
  // The run CSV's convention (core/recorder/run_export.h): `t,<signal>,...`, SI units.
  QByteArray text = "t," + xName_.toUtf8() + ',' + yName_.toUtf8() + '\n';
  const std::size_t first =
      buffer_->empty() ? 0
                       : (trail_s_ > 0 ? buffer_->lowerBound(buffer_->lastTime() - trail_s_) : 0);
  char cell[100];
  for (std::size_t i = first; i < buffer_->size(); ++i) {
    std::snprintf(cell, sizeof cell, "%.17g,%.10g,%.10g\n", buffer_->time(i),
                  buffer_->value(*xi, i), buffer_->value(*yi, i));
    text += cell;
  }
  file.write(text);
  file.close();
  if (file.error() != QFileDevice::NoError) {
    if (error) *error = tr("%1: %2").arg(path, file.errorString());
    return false;
  }
  return true;
}

}  // namespace cmg::widgets
