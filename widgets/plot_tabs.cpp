#include "widgets/plot_tabs.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSplitter>
#include <QTabWidget>
#include <QVBoxLayout>

#include "widgets/strip_chart.h"
#include "widgets/xy_plot.h"

namespace cmg::widgets {

PlotTabs::PlotTabs(QWidget* parent) : QWidget(parent) {
  tabs_ = new QTabWidget(this);
  tabs_->setObjectName("plotTabs");
  window_ = new QDoubleSpinBox(this);
  window_->setObjectName("timeWindow");
  window_->setRange(0.5, 600.0);
  window_->setValue(20.0);
  window_->setSuffix(tr(" s"));
  window_->setToolTip(tr("Time window of the strip charts"));
  pause_ = new QCheckBox(tr("Freeze"), this);
  pause_->setObjectName("freeze");
  pause_->setToolTip(tr("Freeze the plots; recording continues"));
  autoscale_ = new QCheckBox(tr("Autoscale"), this);
  autoscale_->setChecked(true);
  decimate_ = new QCheckBox(tr("Decimate"), this);
  decimate_->setChecked(true);
  decimate_->setToolTip(tr("Min/max per pixel (every spike stays visible); off draws every sample"));
  auto* exportButton = new QPushButton(tr("Export…"), this);
  exportButton->setToolTip(tr("Export the current tab as PNG/SVG, or its visible range as CSV"));

  auto* bar = new QHBoxLayout;
  bar->addWidget(new QLabel(tr("Window"), this));
  bar->addWidget(window_);
  bar->addWidget(pause_);
  bar->addWidget(autoscale_);
  bar->addWidget(decimate_);
  bar->addStretch(1);
  bar->addWidget(exportButton);
  auto* box = new QVBoxLayout(this);
  box->setContentsMargins(0, 0, 0, 0);
  box->addLayout(bar);
  box->addWidget(tabs_, 1);

  connect(window_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &PlotTabs::applyToolbar);
  connect(pause_, &QCheckBox::toggled, this, &PlotTabs::applyToolbar);
  connect(autoscale_, &QCheckBox::toggled, this, &PlotTabs::applyToolbar);
  connect(decimate_, &QCheckBox::toggled, this, &PlotTabs::applyToolbar);
  connect(tabs_, &QTabWidget::currentChanged, this, &PlotTabs::refresh);
  connect(exportButton, &QPushButton::clicked, this, &PlotTabs::exportWithDialog);
}

void PlotTabs::setSource(const TelemetryBuffer* buffer, const core::SignalLayout* layout) {
  buffer_ = buffer;
  layout_ = layout;
  for (StripChart* c : stripCharts()) c->setSource(buffer, layout);
  for (XyPlot* p : xyPlots()) p->setSource(buffer, layout);
}

void PlotTabs::clearTabs() {
  while (tabs_->count() > 0) {
    QWidget* w = tabs_->widget(0);
    tabs_->removeTab(0);
    if (borrowed_.contains(w)) {
      w->hide();
      w->setParent(this);
    } else {
      delete w;
    }
  }
  borrowed_.clear();
}

void PlotTabs::addPanelTab(const QString& title, QWidget* panel, int index) {
  borrowed_.push_back(panel);
  tabs_->insertTab(index < 0 ? tabs_->count() : index, panel, title);
}

QVector<StripChart*> PlotTabs::addStripTab(const QString& title, const QVector<QStringList>& charts) {
  auto* splitter = new QSplitter(Qt::Vertical);
  QVector<StripChart*> made;
  for (const QStringList& names : charts) {
    auto* chart = new StripChart(buffer_, layout_, splitter);
    for (const QString& n : names) chart->addSignal(n);
    // An explicit minimum overrides the plots' size hints, so that a tab of several charts fits
    // a laptop screen; the splitter gives them the room there is.
    chart->setMinimumHeight(140);
    splitter->addWidget(chart);
    made << chart;
  }
  tabs_->addTab(splitter, title);
  applyToolbar();
  return made;
}

XyPlot* PlotTabs::addXyTab(const QString& title, const QString& x, const QString& y, double trail_s) {
  auto* plot = new XyPlot(buffer_, layout_);
  plot->setMinimumSize(240, 200);
  plot->setSignals(x, y);
  plot->setTrail(trail_s);
  tabs_->addTab(plot, title);
  return plot;
}

QVector<StripChart*> PlotTabs::chartsIn(int tab) const {
  QVector<StripChart*> out;
  if (QWidget* w = tabs_->widget(tab)) {
    if (auto* c = qobject_cast<StripChart*>(w)) out << c;
    for (StripChart* c : w->findChildren<StripChart*>()) out << c;
  }
  return out;
}

QVector<StripChart*> PlotTabs::stripCharts() const {
  QVector<StripChart*> out;
  for (int i = 0; i < tabs_->count(); ++i) out += chartsIn(i);
  return out;
}

QVector<XyPlot*> PlotTabs::xyPlots() const {
  QVector<XyPlot*> out;
  for (int i = 0; i < tabs_->count(); ++i)
    if (auto* p = qobject_cast<XyPlot*>(tabs_->widget(i))) out << p;
  return out;
}

XyPlot* PlotTabs::xyPlot(const QString& title) const {
  for (int i = 0; i < tabs_->count(); ++i)
    if (tabs_->tabText(i) == title) return qobject_cast<XyPlot*>(tabs_->widget(i));
  return nullptr;
}

void PlotTabs::addToCurrent(const QString& name) {
  const auto charts = chartsIn(tabs_->currentIndex());
  if (!charts.isEmpty()) charts.first()->addSignal(name);
}

void PlotTabs::setPaused(bool paused) { pause_->setChecked(paused); }
bool PlotTabs::paused() const { return pause_->isChecked(); }

void PlotTabs::applyToolbar() {
  for (StripChart* c : stripCharts()) {
    c->setTimeWindow(window_->value());
    c->setPaused(pause_->isChecked());
    if (c->autoscale() != autoscale_->isChecked()) c->setAutoscale(autoscale_->isChecked());
    c->setDecimation(decimate_->isChecked() ? DecimatedSeries::Mode::MinMax : DecimatedSeries::Mode::Full);
  }
}

void PlotTabs::refresh() {
  const int current = tabs_->currentIndex();
  for (StripChart* c : chartsIn(current)) c->refresh();
  if (auto* p = qobject_cast<XyPlot*>(tabs_->widget(current))) p->refresh();
}

void PlotTabs::setOverlay(const TelemetryBuffer* buffer, const core::SignalLayout* layout,
                          const QString& label) {
  for (StripChart* c : stripCharts()) {
    if (buffer) c->setOverlay(buffer, layout, label);
    else c->clearOverlay();
  }
}

bool PlotTabs::exportCurrent(const QString& path, QString* error) {
  const int current = tabs_->currentIndex();
  if (auto* p = qobject_cast<XyPlot*>(tabs_->widget(current))) return p->exportImage(path, error);
  const auto charts = chartsIn(current);
  if (charts.isEmpty()) {
    if (error) *error = tr("the current tab '%1' has no plot to export").arg(tabs_->tabText(current));
    return false;
  }
  if (charts.size() == 1) return charts.first()->exportImage(path, error);
  const QFileInfo info(path);
  for (int i = 0; i < charts.size(); ++i) {
    const QString part = info.path() + '/' + info.completeBaseName() + QStringLiteral("-%1.").arg(i + 1) + info.suffix();
    if (!charts[i]->exportImage(part, error)) return false;
  }
  return true;
}

bool PlotTabs::exportCurrentCsv(const QString& path, QString* error) {
  const auto charts = chartsIn(tabs_->currentIndex());
  if (charts.isEmpty()) {
    if (error) *error = tr("the current tab has no strip chart");
    return false;
  }
  if (charts.size() == 1) return charts.first()->exportCsv(path, error);
  const QFileInfo info(path);
  for (int i = 0; i < charts.size(); ++i) {
    const QString part = info.path() + '/' + info.completeBaseName() + QStringLiteral("-%1.csv").arg(i + 1);
    if (!charts[i]->exportCsv(part, error)) return false;
  }
  return true;
}

void PlotTabs::exportWithDialog() {
  const QString path = QFileDialog::getSaveFileName(this, tr("Export plot"), QString(),
                                                    tr("PNG image (*.png);;SVG image (*.svg);;CSV of visible range (*.csv)"));
  if (path.isEmpty()) return;
  QString error;
  const bool ok = path.endsWith(".csv", Qt::CaseInsensitive) ? exportCurrentCsv(path, &error)
                                                              : exportCurrent(path, &error);
  if (!ok) QMessageBox::warning(this, tr("Export failed"), error);
}

}  // namespace cmg::widgets
