// SPDX-License-Identifier: MIT
#pragma once
// An XY plot of two signals with a trail: the ECP base-space path q1–q2 (with the planned
// geometric-phase rectangle drawn before arming), the gyrobike roll–gimbal phase portrait, the
// picosat gimbal-angle pairs δi–δj.
//
// The trail is the last `trail_s` seconds of the live TelemetryBuffer (zero-copy XySeries);
// the current point is a marker. A reference polygon (SI, in the plot's x/y units) is drawn
// dashed underneath, e.g. the planned loop (0,0)→(a,0)→(a,b)→(0,b)→(0,0). Recorded runs can be
// overlaid (their whole x–y path, each its own colour, legend "q1–q2 — run <id>"). refresh()
// once per frame; it replots only when the trail, the reference, an overlay or the size
// changed. Thread: GUI thread; buffers and layouts outlive the plot or are replaced by
// setSource() / clearOverlays().

#include <cstddef>
#include <vector>

#include <qwt_plot.h>
#include <QPolygonF>
#include <QString>
#include <QStringList>
#include <QVector>

#include "core/signals/signal_layout.h"
#include "widgets/telemetry_buffer.h"

class QwtPlotCurve;
class QwtPlotMarker;

namespace cmg::widgets {

class XySeries;

class XyPlot : public QwtPlot {
  Q_OBJECT
 public:
  XyPlot(const TelemetryBuffer* buffer, const core::SignalLayout* layout,
         QWidget* parent = nullptr);

  void setSource(const TelemetryBuffer* buffer, const core::SignalLayout* layout);
  /// Chooses the axes by signal name; false (and nothing drawn) when either is unknown.
  bool setSignals(const QString& x, const QString& y);
  QString xSignal() const { return xName_; }
  QString ySignal() const { return yName_; }

  /// Trail length in s (<= 0: everything held).
  void setTrail(double seconds) {
    trail_s_ = seconds;
    dirty_ = true;
  }
  double trail() const { return trail_s_; }

  /// A dashed reference path (planned maneuver, region boundary); empty clears it.
  void setReference(const QPolygonF& path, const QString& label);
  QPolygonF reference() const { return reference_; }
  /// Further labelled paths beside the reference (the gyrobike's stabilisable region and its
  /// gimbal-rate saturation boundary), SI, each its own colour and dash, in the legend; an empty
  /// list clears them. Like setReference(), handing over the same guides again does not replot.
  struct Guide {
    QPolygonF path;
    QString label;
    bool operator==(const Guide& o) const { return path == o.path && label == o.label; }
  };
  void setGuides(const QVector<Guide>& guides);
  const QVector<Guide>& guides() const { return guides_; }
  /// Text labels at points (SI), e.g. the predicted eta after each planned loop at its corner;
  /// `at` and `texts` pair up; empty clears.
  void setAnnotations(const QVector<QPointF>& at, const QStringList& texts);
  const QStringList& annotations() const { return annotationTexts_; }
  /// Fixed axis ranges (SI); otherwise both axes autoscale to trail and reference.
  void setFixedRanges(double x0, double x1, double y0, double y1);

  /// Overlays the x–y path of a recorded run (`label` is its id); nothing when it lacks x or y.
  void addOverlay(const TelemetryBuffer* buffer, const core::SignalLayout* layout,
                  const QString& label);
  void clearOverlays();
  /// Legend titles of the overlay paths (tests).
  QStringList overlayTitles() const;

  /// Points in the trail after the last refresh().
  std::size_t trailPoints() const;
  /// Replots done by refresh() since construction (an idle plot does not replot).
  int replotCount() const { return replots_; }

  void refresh();

  bool exportImage(const QString& path, QString* error = nullptr);
  /// The trail as CSV in the run CSV's convention: `t,<x>,<y>`.
  bool exportCsv(const QString& path, QString* error = nullptr);

 private:
  const TelemetryBuffer* buffer_;
  const core::SignalLayout* layout_;
  QString xName_, yName_;
  double trail_s_ = 30.0;
  QPolygonF reference_;
  QwtPlotCurve* trail_;
  QwtPlotCurve* refCurve_;
  QVector<Guide> guides_;
  std::vector<QwtPlotCurve*> guideCurves_;  // owned by the plot
  QVector<QPointF> annotationPoints_;
  QStringList annotationTexts_;
  std::vector<QwtPlotMarker*> annotationMarkers_;  // owned by the plot
  QwtPlotMarker* head_;
  XySeries* series_ = nullptr;  // owned by trail_
  bool fixed_ = false;
  struct Overlay {
    QwtPlotCurve* curve = nullptr;  // owned by the plot
    XySeries* series = nullptr;     // owned by curve
  };
  std::vector<Overlay> overlays_;
  bool dirty_ = true;
  const TelemetryBuffer* shownBuffer_ = nullptr;
  std::size_t shownTotal_ = 0;
  QSize shownSize_;
  int replots_ = 0;
};

}  // namespace cmg::widgets
