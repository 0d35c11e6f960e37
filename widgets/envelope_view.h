// SPDX-License-Identifier: MIT
#pragma once
// The 3D momentum-envelope view (Qt DataVisualization Q3DScatter) of the picosat CMG cluster:
// surface points coloured by class (external envelope, internal hyperbolic and elliptic singular
// surfaces), the current momentum vector H drawn as an arrow from the origin, and its trail.
// Rotate with the right mouse button, zoom with the wheel (Q3DScatter's default input handler).
// The axes are in scaled units chosen from the range (N·m·s, mN·m·s, µN·m·s) with round ticks,
// so that a 3.6e-4 N·m·s cluster reads 360 µN·m·s, not 0.00.
//
// NEVER construct this without a usable OpenGL context (probeOpenGl()): EnvelopePanel does the
// check and builds the view lazily. Units: angular momentum in N*m*s, body frame.
// Thread: GUI thread.

#include <cstddef>
#include <vector>

#include <QColor>
#include <QString>
#include <QVector3D>
#include <QWidget>

namespace QtDataVisualization {
class Q3DScatter;
class QScatter3DSeries;
}  // namespace QtDataVisualization

namespace cmg::widgets {

/// Which surface a point belongs to.
enum class SurfaceClass { External = 0, Hyperbolic = 1, Elliptic = 2 };

/// The colour of a class in the view and in the panel's legend.
inline QColor surfaceColor(SurfaceClass c) {
  switch (c) {
    case SurfaceClass::External:
      return QColor(0, 114, 178);
    case SurfaceClass::Hyperbolic:
      return QColor(0, 158, 115);
    case SurfaceClass::Elliptic:
      return QColor(213, 94, 0);
  }
  return Qt::black;
}
inline QColor momentumColor() {
  return QColor(200, 0, 0);
}
inline QColor trailColor() {
  return QColor(90, 90, 90);
}

/// The unit prefix for a momentum range: factor and unit text, e.g. (1e-6, "µN·m·s") for a
/// half-range of 4.2e-4 N·m·s; values shown divided by the factor.
struct MomentumUnit {
  double factor = 1.0;
  QString text = QStringLiteral("N·m·s");
};
MomentumUnit momentumUnit(double range);

/// Colour of the planned momentum path (magenta: no surface class, H or its trail uses it).
inline QColor plannedPathColor() {
  return QColor(190, 0, 190);
}

struct EnvelopePoint {
  QVector3D h;  ///< N*m*s
  SurfaceClass cls = SurfaceClass::External;
};

class EnvelopeView : public QWidget {
  Q_OBJECT
 public:
  explicit EnvelopeView(QWidget* parent = nullptr);

  /// Replaces the surfaces (after β or h changed). `range` is the axis half-range (N*m*s).
  void setSurfaces(const std::vector<EnvelopePoint>& points, float range);
  /// The current momentum vector and its trail (oldest first, newest last).
  void setMomentum(const QVector3D& h, const std::vector<QVector3D>& trail);
  /// The planned momentum path of the next slew (oldest first) and its closest approach to a
  /// singular surface (drawn larger); an empty path clears both.
  void setPlannedPath(const std::vector<QVector3D>& path, const QVector3D& closest);
  std::size_t plannedPointCount() const;
  /// Points currently in the surface series (tests).
  std::size_t surfacePointCount() const;
  std::size_t trailPointCount() const;
  /// Points of the arrow's shaft (origin to H) and the head's direction in the graph's axes.
  std::size_t arrowPointCount() const;
  /// The axes' unit ("µN·m·s") and a value as an axis label shows it.
  QString unitText() const { return unit_.text; }
  QString axisText(double value) const;
  /// The 3D view as a PNG (renderToImage); false and *error on failure.
  bool exportImage(const QString& path, QString* error = nullptr);
  QtDataVisualization::Q3DScatter* graph() const { return graph_; }

 private:
  QtDataVisualization::Q3DScatter* graph_;
  QtDataVisualization::QScatter3DSeries* series_[3];
  QtDataVisualization::QScatter3DSeries* trail_;
  QtDataVisualization::QScatter3DSeries* head_;
  QtDataVisualization::QScatter3DSeries* shaft_;
  QtDataVisualization::QScatter3DSeries* planned_;
  QtDataVisualization::QScatter3DSeries* closest_;
  MomentumUnit unit_;
  int decimals_ = 0;
};

}  // namespace cmg::widgets
