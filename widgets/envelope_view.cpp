// SPDX-License-Identifier: MIT
#include "widgets/envelope_view.h"

#include <algorithm>
#include <cmath>

#include <QQuaternion>
#include <QVBoxLayout>
#include <QtDataVisualization/Q3DScatter>
#include <QtDataVisualization/Q3DTheme>
#include <QtDataVisualization/QScatter3DSeries>
#include <QtDataVisualization/QScatterDataProxy>
#include <QtDataVisualization/QValue3DAxis>
#include <QtDataVisualization/QValue3DAxisFormatter>

using namespace QtDataVisualization;

namespace cmg::widgets {

MomentumUnit momentumUnit(double range) {
  range = std::abs(range);
  if (range >= 1.0 || !(range > 0.0)) return {};
  if (range >= 1e-3) return {1e-3, QStringLiteral("mN·m·s")};
  return {1e-6, QStringLiteral("µN·m·s")};
}

namespace {
// Axis labels in the view's scaled unit (the value divided by the unit's factor). The item
// label of "H now" (@xLabel...) goes through the same formatter.
class ScaledFormatter : public QValue3DAxisFormatter {
 public:
  ScaledFormatter(double factor, int decimals) : factor_(factor), decimals_(decimals) {}

 protected:
  QValue3DAxisFormatter* createNewInstance() const override {
    return new ScaledFormatter(factor_, decimals_);
  }
  void populateCopy(QValue3DAxisFormatter& copy) const override {
    QValue3DAxisFormatter::populateCopy(copy);
    auto& c = static_cast<ScaledFormatter&>(copy);
    c.factor_ = factor_;
    c.decimals_ = decimals_;
  }
  QString stringForValue(qreal value, const QString&) const override {
    const double v = value / factor_;
    return QString::number(std::abs(v) < 1e-9 ? 0.0 : v, 'f', decimals_);
  }

 private:
  double factor_;
  int decimals_;
};

// The smallest 1, 2, 2.5 or 5 × 10^k at or above x (x > 0).
double niceCeil(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= x * (1.0 - 1e-9)) return m * p;
  return 10.0 * p;
}

QScatter3DSeries* makeSeries(const QString& name, const QColor& color, float size,
                             QAbstract3DSeries::Mesh mesh) {
  auto* s = new QScatter3DSeries;
  s->setName(name);
  s->setBaseColor(color);
  s->setItemSize(size);
  s->setMesh(mesh);
  s->setMeshSmooth(false);
  return s;
}

// Q3DScatter's y axis is vertical: show body z up (x, z, y) so the pyramid stands upright.
QVector3D toGraph(const QVector3D& p) {
  return QVector3D(p.x(), p.z(), p.y());
}

QScatterDataArray* toArray(const std::vector<QVector3D>& points) {
  auto* array = new QScatterDataArray;
  array->reserve(static_cast<int>(points.size()));
  for (const auto& p : points) array->append(QScatterDataItem(toGraph(p)));
  return array;
}

constexpr int kShaftPoints = 24;
}  // namespace

EnvelopeView::EnvelopeView(QWidget* parent) : QWidget(parent) {
  graph_ = new Q3DScatter;
  graph_->activeTheme()->setType(Q3DTheme::ThemeQt);
  graph_->setShadowQuality(QAbstract3DGraph::ShadowQualityNone);
  graph_->scene()->activeCamera()->setCameraPreset(Q3DCamera::CameraPresetIsometricRight);
  for (auto* axis : {graph_->axisX(), graph_->axisY(), graph_->axisZ()})
    axis->setTitleVisible(true);
  series_[0] = makeSeries(tr("external envelope"), surfaceColor(SurfaceClass::External), 0.04f,
                          QAbstract3DSeries::MeshPoint);
  series_[1] = makeSeries(tr("internal, hyperbolic"), surfaceColor(SurfaceClass::Hyperbolic), 0.04f,
                          QAbstract3DSeries::MeshPoint);
  series_[2] = makeSeries(tr("internal, elliptic"), surfaceColor(SurfaceClass::Elliptic), 0.05f,
                          QAbstract3DSeries::MeshPoint);
  trail_ = makeSeries(tr("H trail"), trailColor(), 0.05f, QAbstract3DSeries::MeshSphere);
  // H as an arrow from the origin: a shaft of small spheres and an arrow head at H.
  shaft_ = makeSeries(tr("H"), momentumColor(), 0.04f, QAbstract3DSeries::MeshSphere);
  head_ = makeSeries(tr("H now"), momentumColor(), 0.18f, QAbstract3DSeries::MeshArrow);
  // The planned path: a dotted line of the plan's colour (as on the ECP base-space plot).
  planned_ =
      makeSeries(tr("planned H path"), QColor(213, 94, 0), 0.035f, QAbstract3DSeries::MeshSphere);
  closest_ = makeSeries(tr("planned: closest to a singular surface"), QColor(213, 94, 0), 0.14f,
                        QAbstract3DSeries::MeshCube);
  for (auto* s : series_) graph_->addSeries(s);
  graph_->addSeries(planned_);
  graph_->addSeries(closest_);
  graph_->addSeries(trail_);
  graph_->addSeries(shaft_);
  graph_->addSeries(head_);
  setSurfaces({}, 1.0f);
  QWidget* container = QWidget::createWindowContainer(graph_, this);
  container->setMinimumSize(320, 280);
  container->setFocusPolicy(Qt::StrongFocus);
  auto* box = new QVBoxLayout(this);
  box->setContentsMargins(0, 0, 0, 0);
  box->addWidget(container);
}

void EnvelopeView::setSurfaces(const std::vector<EnvelopePoint>& points, float range) {
  std::vector<QVector3D> byClass[3];
  for (const auto& p : points) byClass[static_cast<int>(p.cls)].push_back(p.h);
  for (int c = 0; c < 3; ++c) series_[c]->dataProxy()->resetArray(toArray(byClass[c]));
  // Round ticks in a unit that suits the range: ±R over 4 segments, R = 1, 2, 2.5 or 5 × 10^k.
  const double r = niceCeil(range > 0.0f ? range : 1.0);
  unit_ = momentumUnit(r);
  const double step = r / 2.0 / unit_.factor;
  decimals_ = 0;
  while (decimals_ < 6 && std::abs(step * std::pow(10.0, decimals_) -
                                   std::round(step * std::pow(10.0, decimals_))) > 1e-6)
    ++decimals_;
  const QString titles[3] = {QStringLiteral("Hx"), QStringLiteral("Hz"), QStringLiteral("Hy")};
  QValue3DAxis* axes[3] = {graph_->axisX(), graph_->axisY(), graph_->axisZ()};
  for (int i = 0; i < 3; ++i) {
    axes[i]->setFormatter(new ScaledFormatter(unit_.factor, decimals_));
    axes[i]->setRange(static_cast<float>(-r), static_cast<float>(r));
    axes[i]->setSegmentCount(4);
    axes[i]->setSubSegmentCount(1);
    axes[i]->setTitle(QStringLiteral("%1 [%2]").arg(titles[i], unit_.text));
  }
  const QString format =
      QStringLiteral("@seriesName: (@xLabel, @zLabel, @yLabel) %1").arg(unit_.text);
  for (auto* s : series_) s->setItemLabelFormat(format);
  for (auto* s : {trail_, shaft_, head_, planned_, closest_}) s->setItemLabelFormat(format);
}

QString EnvelopeView::axisText(double value) const {
  const double v = value / unit_.factor;
  return QString::number(std::abs(v) < 1e-9 ? 0.0 : v, 'f', decimals_);
}

void EnvelopeView::setMomentum(const QVector3D& h, const std::vector<QVector3D>& trail) {
  trail_->dataProxy()->resetArray(toArray(trail));
  std::vector<QVector3D> shaft;
  shaft.reserve(kShaftPoints);
  for (int i = 0; i < kShaftPoints; ++i)
    shaft.push_back(h * (static_cast<float>(i) / kShaftPoints));
  shaft_->dataProxy()->resetArray(toArray(shaft));
  auto* head = new QScatterDataArray;
  QScatterDataItem item(toGraph(h));
  // The arrow mesh points along +y: turn it along H (in the graph's axes).
  if (h.lengthSquared() > 0.0f)
    item.setRotation(QQuaternion::rotationTo(QVector3D(0, 1, 0), toGraph(h).normalized()));
  head->append(item);
  head_->dataProxy()->resetArray(head);
}

void EnvelopeView::setPlannedPath(const std::vector<QVector3D>& path, const QVector3D& closest) {
  planned_->dataProxy()->resetArray(toArray(path));
  closest_->dataProxy()->resetArray(
      toArray(path.empty() ? std::vector<QVector3D>{} : std::vector<QVector3D>{closest}));
}

std::size_t EnvelopeView::plannedPointCount() const {
  return static_cast<std::size_t>(planned_->dataProxy()->itemCount());
}

std::size_t EnvelopeView::surfacePointCount() const {
  std::size_t n = 0;
  for (auto* s : series_) n += static_cast<std::size_t>(s->dataProxy()->itemCount());
  return n;
}

std::size_t EnvelopeView::trailPointCount() const {
  return static_cast<std::size_t>(trail_->dataProxy()->itemCount());
}

std::size_t EnvelopeView::arrowPointCount() const {
  return static_cast<std::size_t>(shaft_->dataProxy()->itemCount() +
                                  head_->dataProxy()->itemCount());
}

bool EnvelopeView::exportImage(const QString& path, QString* error) {
  const QImage image = graph_->renderToImage(4, graph_->size() * 2);
  if (image.isNull() || !image.save(path, "PNG")) {
    if (error) *error = tr("%1: the 3D view could not be rendered or written").arg(path);
    return false;
  }
  return true;
}

}  // namespace cmg::widgets
