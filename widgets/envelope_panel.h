// SPDX-License-Identifier: MIT
#pragma once
// The envelope viewer panel: hosts the 3D EnvelopeView when OpenGL is usable (checked with
// probeOpenGl() before anything 3D is built; the view itself is created the first time the
// panel is shown), otherwise a plain message saying why the 3D view is off. Either way it shows
// the numbers: |H|, the singularity measure m = sqrt(det(A Aᵀ)) with the distance from H to the
// nearest singular surface beside it, plus the cluster's β and rotor momentum h, and a colour
// legend of the point classes (external envelope, internal elliptic, internal hyperbolic) and of
// H (arrow from the origin) and its trail. setMomentum() with the values shown already does
// nothing (no 3D redraw while idle).
//
// The panel is fed by the app (which computes the surfaces with the picosat rig's envelope code
// whenever β or h change, and the momentum from telemetry each frame). Units: N*m*s, rad.
// Thread: GUI thread.

#include <cmath>
#include <cstddef>
#include <vector>

#include <QString>
#include <QVector3D>
#include <QWidget>

#include "widgets/envelope_view.h"

class QLabel;
class QStackedLayout;

namespace cmg::widgets {

class EnvelopePanel : public QWidget {
  Q_OBJECT
 public:
  explicit EnvelopePanel(QWidget* parent = nullptr);

  /// True when the 3D view can be (or has been) built; otherwise reason() says why not.
  bool threeDAvailable() const { return available_; }
  QString reason() const { return reason_; }
  /// The 3D view, or nullptr (no OpenGL, or not shown yet).
  EnvelopeView* view() const { return view_; }

  /// New surfaces for skew angle beta_rad and rotor momentum h (N*m*s); range = axis half-range.
  void setSurfaces(const std::vector<EnvelopePoint>& points, float range, double beta_rad,
                   double h);
  /// Current momentum, its trail, singularity measure and distance to the nearest singular
  /// surface (N*m*s; NaN when unknown).
  void setMomentum(const QVector3D& h, const std::vector<QVector3D>& trail, double measure,
                   double distance);
  /// The planned momentum path of the loaded slew (N*m*s, oldest first), its least margin to a
  /// singular surface (N*m*s) and where and when (s) that is; a line under the numbers says
  /// it. An empty path clears it (`text` then says why, e.g. "computing…").
  void setPlannedPath(const std::vector<QVector3D>& path, double minMargin,
                      const QVector3D& closest, double closestTime, const QString& text = {});
  std::size_t plannedPointCount() const { return planned_.size(); }
  QString planText() const;
  std::size_t surfacePointCount() const { return points_.size(); }
  QString numbersText() const;
  QString legendText() const;
  /// Momentum updates that reached the 3D view (tests: none while nothing changes).
  int momentumUpdates() const { return momentumUpdates_; }
  /// PNG of the 3D view; false (and *error says why) without a 3D view or for another format.
  bool exportImage(const QString& path, QString* error = nullptr);

 protected:
  void showEvent(QShowEvent* event) override;

 private:
  void buildView();

  bool available_ = false;
  QString reason_;
  EnvelopeView* view_ = nullptr;
  QStackedLayout* stack_;
  QLabel* offLabel_;
  QLabel* numbers_;
  QLabel* caption_;
  QLabel* legend_;
  QLabel* plan_;
  double measure_ = NAN, distance_ = NAN;
  int momentumUpdates_ = 0;
  std::vector<EnvelopePoint> points_;
  float range_ = 1.0f;
  QVector3D h_;
  std::vector<QVector3D> trail_;
  std::vector<QVector3D> planned_;
  QVector3D closest_;
};

}  // namespace cmg::widgets
