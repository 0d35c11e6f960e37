// SPDX-License-Identifier: MIT
#include "widgets/ident_panel.h"

#include <qwt_legend.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QResizeEvent>
#include <QScrollArea>
#include <QStandardItemModel>
#include <QTableWidget>
#include <QVBoxLayout>

#include "widgets/plot_style.h"

namespace cmg::widgets {

namespace {

constexpr double kDeg = 180.0 / M_PI;

QString num(double v, int digits = 4) {
  if (std::isinf(v)) return QStringLiteral("∞");
  if (!std::isfinite(v)) return QStringLiteral("—");
  return QString::number(v, 'g', digits);
}

QwtPlot* makePlot(const QString& title, const QString& yTitle, QWidget* parent) {
  auto* plot = new QwtPlot(parent);
  stylePlot(plot);
  QwtText t(title);
  QFont f = t.font();
  f.setPointSizeF(f.pointSizeF() * 0.9);
  t.setFont(f);
  plot->setTitle(t);
  plot->setAxisTitle(QwtPlot::xBottom, QObject::tr("time after the step (s)"));
  plot->setAxisTitle(QwtPlot::yLeft, yTitle);
  plot->insertLegend(new QwtLegend(plot), QwtPlot::BottomLegend);
  plot->setMinimumHeight(170);
  return plot;
}

void addCurve(QwtPlot* plot, const QString& title, const QVector<QPointF>& points, int colour,
              Qt::PenStyle style, double width = 1.5) {
  auto* c = new QwtPlotCurve(title);
  c->setPen(curveColor(colour), width, style);
  c->setRenderHint(QwtPlotItem::RenderAntialiased);
  c->setSamples(points);
  c->attach(plot);
}

void clearPlot(QwtPlot* plot) {
  plot->detachItems(QwtPlotItem::Rtti_PlotCurve, true);
  plot->replot();
}

QTableWidgetItem* cell(const QString& text, const QString& tip = {}) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  if (!tip.isEmpty()) item->setToolTip(tip);
  return item;
}

}  // namespace

IdentPanel::IdentPanel(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("identPanel"));
  // ---- 1. step test ----
  auto* testBox = new QGroupBox(tr("1. Step test"), this);
  unitBox_ = new QComboBox(testBox);
  unitBox_->setObjectName(QStringLiteral("identUnit"));
  unitBox_->setAccessibleName(tr("Unit"));
  stepAmp_ = new QDoubleSpinBox(testBox);
  stepAmp_->setObjectName(QStringLiteral("identStepAmplitude"));
  stepAmp_->setAccessibleName(tr("Step amplitude"));
  stepAmp_->setDecimals(3);
  stepAmp_->setSingleStep(0.1);
  sourceBox_ = new QComboBox(testBox);
  sourceBox_->setObjectName(QStringLiteral("identSource"));
  sourceBox_->setAccessibleName(tr("Record to fit"));
  sourceBox_->addItem(tr("device measurement"));
  sourceBox_->addItem(tr("twin (simulation)"));
  sourceBox_->setToolTip(
      tr("Which record the model is fitted to: what the device measured, or what the lockstep "
         "twin predicted for the same commands (turn Twin on in the toolbar)"));
  stepButton_ = new QPushButton(tr("Run step test"), testBox);
  stepButton_->setObjectName(QStringLiteral("identRunStepTest"));
  stepButton_->setAutoDefault(false);
  stepButton_->setToolTip(
      tr("Loads the rig's step-test sequence with this amplitude and starts it on the connected "
         "device (recorded like any run); fits the unit when it ends"));
  fitRunButton_ = new QPushButton(tr("Fit selected run"), testBox);
  fitRunButton_->setObjectName(QStringLiteral("identFitRun"));
  fitRunButton_->setAutoDefault(false);
  fitRunButton_->setToolTip(tr("Fits the step test selected in the Runs panel"));
  progress_ = new QProgressBar(testBox);
  progress_->setObjectName(QStringLiteral("identProgress"));
  progress_->setRange(0, 1000);
  progress_->setTextVisible(false);
  progress_->setMaximumHeight(10);
  status_ = new QLabel(testBox);
  status_->setObjectName(QStringLiteral("identStatus"));
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* form = new QFormLayout;
  form->addRow(tr("Unit"), unitBox_);
  form->addRow(tr("Step"), stepAmp_);
  form->addRow(tr("Fit"), sourceBox_);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(stepButton_);
  buttons->addWidget(fitRunButton_);
  auto* testLayout = new QVBoxLayout(testBox);
  testLayout->addLayout(form);
  testLayout->addLayout(buttons);
  testLayout->addWidget(progress_);
  testLayout->addWidget(status_);

  // ---- 2. fit (numbers; the plots are on the right) ----
  auto* fitBox = new QGroupBox(tr("2. Fit"), this);
  fitText_ = new QLabel(fitBox);
  fitText_->setObjectName(QStringLiteral("identFitText"));
  fitText_->setWordWrap(true);
  fitText_->setTextFormat(Qt::RichText);
  fitText_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  (new QVBoxLayout(fitBox))->addWidget(fitText_);

  // ---- 3. suggestions ----
  auto* tuneBox = new QGroupBox(tr("3. Tuning suggestions"), this);
  suggestionTable_ = new QTableWidget(0, 8, tuneBox);
  suggestionTable_->setObjectName(QStringLiteral("identSuggestions"));
  suggestionTable_->setAccessibleName(tr("Tuning suggestions"));
  suggestionTable_->setHorizontalHeaderLabels({tr("Design"), tr("Objective"), tr("OS"), tr("Type"),
                                               tr("Kc"), tr("Ti (s)"), tr("Td (s)"), tr("b")});
  suggestionTable_->setSelectionBehavior(QAbstractItemView::SelectRows);
  suggestionTable_->setSelectionMode(QAbstractItemView::SingleSelection);
  suggestionTable_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  suggestionTable_->verticalHeader()->hide();
  suggestionTable_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  suggestionTable_->setMinimumHeight(150);
  applyButton_ = new QPushButton(tr("Apply"), tuneBox);
  applyButton_->setObjectName(QStringLiteral("identApply"));
  applyButton_->setAutoDefault(false);
  applied_ = new QLabel(tuneBox);
  applied_->setObjectName(QStringLiteral("identApplied"));
  applied_->setWordWrap(true);
  auto* tuneLayout = new QVBoxLayout(tuneBox);
  tuneLayout->addWidget(suggestionTable_, 1);
  tuneLayout->addWidget(applyButton_);
  tuneLayout->addWidget(applied_);

  // ---- plots ----
  outputPlot_ = makePlot(tr("Measurement and fitted model"), tr("output"), this);
  outputPlot_->setObjectName(QStringLiteral("identOutputPlot"));
  velocityPlot_ = makePlot(tr("Velocity record: Broida and least-squares FOPDT"), tr("rate"), this);
  velocityPlot_->setObjectName(QStringLiteral("identVelocityPlot"));

  // ---- 4. closed loop ----
  auto* loopBox = new QGroupBox(tr("4. Closed-loop position step (seed Table 4)"), this);
  positionAmp_ = new QDoubleSpinBox(loopBox);
  positionAmp_->setObjectName(QStringLiteral("identPositionAmplitude"));
  positionAmp_->setAccessibleName(tr("Position step"));
  positionAmp_->setDecimals(3);
  positionAmp_->setSingleStep(0.05);
  positionButton_ = new QPushButton(tr("Run position step"), loopBox);
  positionButton_->setObjectName(QStringLiteral("identRunPositionStep"));
  positionButton_->setAutoDefault(false);
  positionButton_->setToolTip(
      tr("Runs the rig's closed-loop position step with the current gains (recorded like any "
         "run); the table compares the device with the lockstep twin"));
  metricsTable_ = new QTableWidget(3, 4, loopBox);
  metricsTable_->setObjectName(QStringLiteral("identLoopMetrics"));
  metricsTable_->setAccessibleName(tr("Closed-loop step metrics"));
  metricsTable_->setHorizontalHeaderLabels(
      {tr("Max error (°)"), tr("Static error (°)"), tr("Response (s)"), tr("Delay (s)")});
  metricsTable_->setVerticalHeaderLabels({tr("Twin"), tr("Device"), tr("Difference")});
  metricsTable_->horizontalHeaderItem(0)->setToolTip(tr("max |reference − output| after the step"));
  metricsTable_->horizontalHeaderItem(1)->setToolTip(tr("reference − final output"));
  metricsTable_->horizontalHeaderItem(2)->setToolTip(
      tr("response time: from the step until the output stays within 5 % of its change"));
  metricsTable_->horizontalHeaderItem(3)->setToolTip(
      tr("delay: from the step until the output has moved 2 % of its change"));
  metricsTable_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  metricsTable_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  metricsTable_->verticalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  metricsTable_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  metricsNote_ = new QLabel(loopBox);
  metricsNote_->setObjectName(QStringLiteral("identLoopNote"));
  metricsNote_->setWordWrap(true);
  auto* loopRow = new QHBoxLayout;
  loopRow->addWidget(new QLabel(tr("Step"), loopBox));
  loopRow->addWidget(positionAmp_);
  loopRow->addWidget(positionButton_);
  loopRow->addStretch(1);
  auto* loopLayout = new QVBoxLayout(loopBox);
  loopLayout->addLayout(loopRow);
  loopLayout->addWidget(metricsTable_);
  loopLayout->addWidget(metricsNote_);

  auto* left = new QVBoxLayout;
  left->addWidget(testBox);
  left->addWidget(fitBox);
  left->addWidget(tuneBox, 1);
  plotRow_ = new QBoxLayout(QBoxLayout::LeftToRight);
  plotRow_->addWidget(outputPlot_);
  plotRow_->addWidget(velocityPlot_);
  auto* right = new QVBoxLayout;
  right->addLayout(plotRow_, 1);
  right->addWidget(loopBox);
  // The panel scrolls as a whole: on a 1366x768 screen the central area is smaller than it.
  auto* content = new QWidget;
  columns_ = new QBoxLayout(QBoxLayout::LeftToRight, content);
  columns_->addLayout(left, 2);
  columns_->addLayout(right, 3);
  auto* scroll = new QScrollArea(this);
  scroll->setWidget(content);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(0, 0, 0, 0);
  outer->addWidget(scroll);

  connect(stepButton_, &QPushButton::clicked, this, &IdentPanel::stepTestRequested);
  connect(fitRunButton_, &QPushButton::clicked, this, &IdentPanel::fitRunRequested);
  connect(positionButton_, &QPushButton::clicked, this, &IdentPanel::positionStepRequested);
  connect(applyButton_, &QPushButton::clicked, this, [this] {
    if (selectedSuggestion() >= 0) Q_EMIT applyRequested(selectedSuggestion());
  });
  connect(unitBox_, qOverload<int>(&QComboBox::activated), this, [this] {
    if (has_) Q_EMIT refitRequested();
  });
  connect(sourceBox_, qOverload<int>(&QComboBox::activated), this, [this] {
    if (has_) Q_EMIT refitRequested();
  });
  connect(suggestionTable_, &QTableWidget::itemSelectionChanged, this,
          &IdentPanel::updateApplyButton);
  setUnavailable(tr("no rig loaded"));
}

void IdentPanel::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  // The central area of a 1366x768 window is about 600 px wide: one column there (scrolling
  // down), the controls beside the plots on a wider one.
  const int w = event->size().width();
  columns_->setDirection(w < 1100 ? QBoxLayout::TopToBottom : QBoxLayout::LeftToRight);
  plotRow_->setDirection(w < 760 ? QBoxLayout::TopToBottom : QBoxLayout::LeftToRight);
}

void IdentPanel::setup(const Setup& s) {
  setup_ = s;
  available_ = true;
  unitBox_->clear();
  for (int u = 1; u <= s.units; ++u) unitBox_->addItem(tr("gimbal %1").arg(u), u);
  stepAmp_->setSuffix(' ' + s.stepUnit);
  stepAmp_->setRange(0.01, s.stepMax);
  stepAmp_->setValue(std::min(s.stepDefault, s.stepMax));
  positionAmp_->setSuffix(' ' + s.positionUnit);
  positionAmp_->setRange(0.005, s.positionMax);
  positionAmp_->setValue(s.positionDefault);
  applyButton_->setText(tr("Apply to %1").arg(s.loopName));
  clearResults();
  showLoopMetrics({tr("Twin"), std::nullopt, tr("not run yet")},
                  {tr("Device"), std::nullopt, tr("not run yet")});
  setIdle(tr("Pick a unit and a step, then Run step test."));
}

void IdentPanel::setUnavailable(const QString& why) {
  available_ = false;
  clearResults();
  for (QWidget* w : std::initializer_list<QWidget*>{unitBox_, sourceBox_, stepAmp_, positionAmp_,
                                                    stepButton_, fitRunButton_, positionButton_})
    w->setEnabled(false);
  progress_->setValue(0);
  status_->setText(why);
  statusError_ = false;
  status_->setStyleSheet(QString());
}

void IdentPanel::setTwinAvailable(bool available) {
  // Item 1 is the twin record.
  if (auto* model = qobject_cast<QStandardItemModel*>(sourceBox_->model()))
    if (QStandardItem* item = model->item(1)) item->setEnabled(available);
  if (!available && sourceBox_->currentIndex() == 1) sourceBox_->setCurrentIndex(0);
}

int IdentPanel::unit() const {
  return unitBox_->currentData().isValid() ? unitBox_->currentData().toInt() : 1;
}
bool IdentPanel::fitTwin() const {
  return sourceBox_->currentIndex() == 1;
}
double IdentPanel::stepAmplitude() const {
  return stepAmp_->value();
}
double IdentPanel::positionAmplitude() const {
  return positionAmp_->value();
}
void IdentPanel::setStepAmplitude(double v) {
  stepAmp_->setValue(v);
}
void IdentPanel::setPositionAmplitude(double v) {
  positionAmp_->setValue(v);
}
void IdentPanel::setUnit(int unit) {
  const int i = unitBox_->findData(unit);
  if (i >= 0) unitBox_->setCurrentIndex(i);
}

void IdentPanel::setBusy(const QString& text, double fraction) {
  busy_ = true;
  for (QWidget* w : std::initializer_list<QWidget*>{stepButton_, fitRunButton_, positionButton_,
                                                    unitBox_, stepAmp_, positionAmp_})
    w->setEnabled(false);
  progress_->setValue(static_cast<int>(std::lround(1000.0 * std::clamp(fraction, 0.0, 1.0))));
  status_->setText(text);
  statusError_ = false;
  status_->setStyleSheet(QString());
  updateApplyButton();
}

void IdentPanel::setIdle(const QString& text, bool error) {
  busy_ = false;
  for (QWidget* w : std::initializer_list<QWidget*>{stepButton_, fitRunButton_, positionButton_,
                                                    unitBox_, sourceBox_, stepAmp_, positionAmp_})
    w->setEnabled(available_);
  progress_->setValue(error ? 0 : (has_ ? 1000 : 0));
  status_->setText(text);
  statusError_ = error;
  status_->setStyleSheet(error ? QStringLiteral("color: #b00020;") : QString());
  updateApplyButton();
}

QString IdentPanel::statusText() const {
  return status_->text();
}
bool IdentPanel::statusIsError() const {
  return statusError_;
}

void IdentPanel::clearResults() {
  has_ = false;
  suggestions_.clear();
  suggestionTable_->setRowCount(0);
  fitText_->setText(tr("<i>No step test fitted yet.</i>"));
  applied_->clear();
  clearPlot(outputPlot_);
  clearPlot(velocityPlot_);
  updateApplyButton();
}

void IdentPanel::showRefusal(const QString& reason) {
  clearResults();
  fitText_->setText(tr("<i>Nothing fitted: the data cannot be identified.</i>"));
  setIdle(tr("Not fitted: %1").arg(reason), true);
}

void IdentPanel::showIdentification(const core::StepTestReport& r, const core::StepData& record,
                                    const QString& cli) {
  clearResults();
  has_ = true;
  const auto& ls = r.leastSquares.model;
  const auto& br = r.leastSquares.start;
  QString text;
  if (r.integrating) {
    const auto& m = r.integratingFit.model;
    text += tr("<b>Integrating model</b> Kv e<sup>−Ls</sup>/(s(1+Ts)): Kv = %1, T = %2 ms, "
               "L = %3 ms, rms %4%5<br>")
                .arg(num(m.Kv), num(1e3 * m.T), num(1e3 * m.L), num(r.integratingFit.rms, 3),
                     r.integratingFit.converged ? QString() : tr(" (not converged)"));
    text += tr("<b>Velocity record</b> (differentiated): ");
  }
  text += tr("Broida K = %1, T = %2 s, L = %3 s (t1 %4 s, t2 %5 s%6); least squares K = %7, "
             "T = %8 s, L = %9 s, rms %10")
              .arg(num(br.model.K), num(br.model.T), num(br.model.L), num(br.t1), num(br.t2),
                   br.valid ? QString() : tr(", outside Broida's 0 ≤ L/T < 0.25"), num(ls.K),
                   num(ls.T), num(ls.L))
              .arg(num(r.leastSquares.rms, 3));
  text += tr("<br><small>%1 samples · the same numbers: <tt>%2</tt></small>")
              .arg(r.samples)
              .arg(cli.toHtmlEscaped());
  fitText_->setText(text);
  fillSuggestions(r);
  plotFits(r, record);
}

void IdentPanel::fillSuggestions(const core::StepTestReport& r) {
  suggestions_.clear();
  auto fromChr = [this](const core::ChrEntry& e, const QString& design) {
    IdentSuggestion s;
    s.design = design;
    s.objective = QString::fromLatin1(core::toString(e.objective));
    s.overshootPct = e.overshootPct;
    s.type = QString::fromLatin1(core::toString(e.type));
    s.Kc = e.gains.Kc;
    s.Ti = e.gains.Ti;
    s.Td = e.gains.Td;
    if (e.type == core::ControllerType::PID && !setup_.hasDerivative) {
      s.applicable = false;
      s.why = tr("the %1 has no derivative term").arg(setup_.loopName);
    }
    suggestions_.push_back(s);
  };
  if (r.integrating) {
    IdentSuggestion s;
    s.design = tr("SIMC");
    s.objective = tr("set-point");
    s.type = QStringLiteral("PI");
    s.Kc = r.positionPi.Kc;
    s.Ti = r.positionPi.Ti;
    s.b = r.positionPi.b;
    suggestions_.push_back(s);
    for (const auto& e : r.chrReaction) fromChr(e, tr("CHR reaction curve"));
  } else {
    for (const auto& e : r.chr) fromChr(e, tr("CHR"));
  }
  suggestionTable_->setRowCount(suggestions_.size());
  for (int i = 0; i < suggestions_.size(); ++i) {
    const IdentSuggestion& s = suggestions_[i];
    const QString tip = s.applicable ? QString() : tr("not applicable: %1").arg(s.why);
    QList<QTableWidgetItem*> row = {
        cell(s.design, tip),
        cell(s.objective, tip),
        cell(s.overshootPct < 0 ? QStringLiteral("—") : QStringLiteral("%1 %").arg(s.overshootPct),
             tip),
        cell(s.type, tip),
        cell(num(s.Kc), tip),
        cell(std::isinf(s.Ti) ? tr("∞ (none)") : num(s.Ti), tip),
        cell(s.Td == 0.0 ? QStringLiteral("—") : num(s.Td), tip),
        cell(s.b ? num(*s.b) : tr("kept"), s.b ? tip : tr("this design leaves b as it is"))};
    for (int c = 0; c < row.size(); ++c) {
      if (!s.applicable) row[c]->setForeground(palette().color(QPalette::Disabled, QPalette::Text));
      suggestionTable_->setItem(i, c, row[c]);
    }
  }
  // The design the rig's presets use (SIMC) or CHR's 0 % regulation PI.
  int initial = 0;
  for (int i = 0; i < suggestions_.size(); ++i)
    if (!r.integrating && suggestions_[i].objective == QLatin1String("regulation") &&
        suggestions_[i].overshootPct == 0 && suggestions_[i].type == QLatin1String("PI"))
      initial = i;
  selectSuggestion(suggestions_.isEmpty() ? -1 : initial);
  if (!r.chrReactionError.empty() || (!r.integrating && !r.chrError.empty()))
    applied_->setText(
        tr("CHR: %1").arg(QString::fromStdString(r.integrating ? r.chrReactionError : r.chrError)));
}

void IdentPanel::plotFits(const core::StepTestReport& r, const core::StepData& record) {
  const core::StepInfo info = core::locateStep(record);
  QVector<QPointF> measured, model;
  for (std::size_t k = 0; k < record.size(); ++k) {
    const double tau = record.t[k] - info.tStep;
    measured.push_back({tau, record.y[k]});
    double y = info.y0;
    if (r.integrating)
      y += tau > 0 ? r.integratingFit.model.stepResponse(tau, info.du()) : 0.0;
    else
      y += tau > 0 ? r.leastSquares.model.stepResponse(tau, info.du()) : 0.0;
    model.push_back({tau, y});
  }
  addCurve(outputPlot_, tr("measured"), measured, 0, Qt::SolidLine, 2.0);
  addCurve(outputPlot_, r.integrating ? tr("integrating model") : tr("least-squares FOPDT"), model,
           1, Qt::DashLine);
  if (!r.integrating) {
    QVector<QPointF> broida;
    for (std::size_t k = 0; k < record.size(); ++k) {
      const double tau = record.t[k] - info.tStep;
      broida.push_back(
          {tau, info.y0 + (tau > 0 ? r.leastSquares.start.model.stepResponse(tau, info.du()) : 0)});
    }
    addCurve(outputPlot_, tr("Broida"), broida, 2, Qt::DotLine);
  }
  outputPlot_->replot();
  velocityPlot_->setVisible(r.integrating);
  if (!r.integrating) return;
  const core::StepData vel = core::velocityRecord(record);
  const core::StepInfo& vi = r.metrics.step;
  QVector<QPointF> v, ls, br;
  for (std::size_t k = 0; k < vel.size(); ++k) {
    const double tau = vel.t[k] - vi.tStep;
    v.push_back({tau, vel.y[k]});
    ls.push_back({tau, vi.y0 + (tau > 0 ? r.leastSquares.model.stepResponse(tau, vi.du()) : 0)});
    br.push_back(
        {tau, vi.y0 + (tau > 0 ? r.leastSquares.start.model.stepResponse(tau, vi.du()) : 0)});
  }
  addCurve(velocityPlot_, tr("velocity (differentiated)"), v, 0, Qt::SolidLine, 2.0);
  addCurve(velocityPlot_, tr("least-squares FOPDT"), ls, 1, Qt::DashLine);
  addCurve(velocityPlot_, tr("Broida"), br, 2, Qt::DotLine);
  velocityPlot_->replot();
}

int IdentPanel::selectedSuggestion() const {
  const auto rows = suggestionTable_->selectionModel()->selectedRows();
  return rows.isEmpty() ? -1 : rows.first().row();
}

void IdentPanel::selectSuggestion(int row) {
  if (row < 0 || row >= suggestionTable_->rowCount()) {
    suggestionTable_->clearSelection();
  } else {
    suggestionTable_->selectRow(row);
  }
  updateApplyButton();
}

void IdentPanel::updateApplyButton() {
  const int row = selectedSuggestion();
  const bool ok = !busy_ && row >= 0 && row < suggestions_.size() && suggestions_[row].applicable;
  applyButton_->setEnabled(ok);
  applyButton_->setToolTip(row >= 0 && row < suggestions_.size() && !suggestions_[row].applicable
                               ? tr("not applicable: %1").arg(suggestions_[row].why)
                               : tr("Applies Kc and Ti (and b when the design sets it) through "
                                    "the Parameters panel: logged, undoable with Ctrl+Z there"));
}

void IdentPanel::setApplied(const QString& text, bool error) {
  applied_->setText(text);
  applied_->setStyleSheet(error ? QStringLiteral("color: #b00020;") : QString());
}

QString IdentPanel::appliedText() const {
  return applied_->text();
}

void IdentPanel::showLoopMetrics(const LoopMetricsColumn& twin, const LoopMetricsColumn& device) {
  metricsTable_->setVerticalHeaderLabels({twin.label, device.label, tr("Difference")});
  auto values = [](const core::StepMetrics& m) {
    return std::array<double, 4>{m.max_error, m.static_error, m.response_time_s, m.delay_s};
  };
  QStringList notes;
  const LoopMetricsColumn* cols[2] = {&twin, &device};
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 4; ++c) {
      QTableWidgetItem* item;
      if (cols[r]->metrics) {
        const double v = values(*cols[r]->metrics)[static_cast<std::size_t>(c)];
        item = cell(num(c < 2 ? v * kDeg : v, 4));
        item->setData(Qt::UserRole, v);
      } else {
        item = cell(QStringLiteral("—"), cols[r]->note);
      }
      metricsTable_->setItem(r, c, item);
    }
    if (!cols[r]->metrics && !cols[r]->note.isEmpty())
      notes << QStringLiteral("%1: %2").arg(cols[r]->label, cols[r]->note);
  }
  for (int c = 0; c < 4; ++c) {
    QTableWidgetItem* item = nullptr;
    if (twin.metrics && device.metrics) {
      // As the seed: simulation minus hardware.
      const double d = values(*twin.metrics)[static_cast<std::size_t>(c)] -
                       values(*device.metrics)[static_cast<std::size_t>(c)];
      item = cell(num(c < 2 ? d * kDeg : d, 3));
      item->setData(Qt::UserRole, d);
    } else {
      item = cell(QStringLiteral("—"));  // one item either way: the table owns what it is given
    }
    metricsTable_->setItem(2, c, item);
  }
  metricsNote_->setText(notes.join(QStringLiteral("; ")));
  // Exactly three rows tall: no empty band under them, no scroll bar.
  metricsTable_->resizeRowsToContents();
  int h = metricsTable_->horizontalHeader()->sizeHint().height() + 2 * metricsTable_->frameWidth();
  for (int r = 0; r < 3; ++r) h += metricsTable_->rowHeight(r);
  metricsTable_->setFixedHeight(h);
}

}  // namespace cmg::widgets
