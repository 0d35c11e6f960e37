// SPDX-License-Identifier: MIT
#include "app/gui/main_window.h"

#include <cmath>

#include <QAction>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QFileInfo>
#include <QGuiApplication>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QToolBar>

#include "app/gui/connect_progress.h"
#include "app/gui/envelope_feeder.h"
#include "app/gui/ident_controller.h"
#include "app/gui/path_preview.h"
#include "app/gui/plan_preview.h"
#include "app/gui/region_view.h"
#include "app/gui/rig_views.h"
#include "app/gui/run_controller.h"
#include "app/gui/run_guard.h"
#include "app/gui/run_library.h"
#include "app/gui/serial_port_choices.h"
#include "app/gui/session_settings.h"
#include "app/gui/status_panel.h"
#include "app/gui/window_layout.h"
#include "core/common/resource_paths.h"
#include "core/rigs/rig_catalog.h"
#include "widgets/device_dialog.h"
#include "widgets/envelope_panel.h"
#include "widgets/event_log.h"
#include "widgets/ident_panel.h"
#include "widgets/parameter_panel.h"
#include "widgets/plan_table.h"
#include "widgets/plot_tabs.h"
#include "widgets/runs_panel.h"
#include "widgets/sequence_panel.h"
#include "widgets/signal_list.h"
#include "widgets/stop_panel.h"
#include "widgets/xy_plot.h"

namespace cmg::app {

MainWindow::MainWindow(const GuiOptions& options, QWidget* parent)
    : QMainWindow(parent), persist_(options.restoreLayout), deviceRoot_(options.deviceRoot) {
  setWindowTitle(tr("cmglab — CMG laboratory"));
  run_ = new RunController(this);
  run_->setRealtime(options.realtime);
  run_->setRtPriority(options.rtPriority);
  if (!options.runsDir.empty()) run_->setRunsDir(QString::fromStdString(options.runsDir));
  run_->setRecordErrorPolicy(
      core::parseRecordErrorPolicy(options.onRecordError, "--on-record-error"));
  plots_ = new widgets::PlotTabs(this);
  setCentralWidget(plots_);
  signals_ = new widgets::SignalList(this);
  params_ = new widgets::ParameterPanel(this);
  sequence_ = new widgets::SequencePanel(this);
  stop_ = new widgets::StopPanel(this);
  log_ = new widgets::EventLog(this);
  envelope_ = new widgets::EnvelopePanel(this);
  runs_ = new widgets::RunsPanel(this);
  plan_ = new widgets::PlanTable(this);
  preview_ = new PlanPreview(run_, plots_, plan_, this);
  path_ = new PathPreview(run_, envelope_, this);
  runs_->setRunsDir(run_->runsDir());
  feeder_ = std::make_unique<EnvelopeFeeder>(envelope_);
  region_ = std::make_unique<RegionView>(run_, plots_);

  guard_ = std::make_unique<RunGuard>(run_, this);
  connecting_ = new ConnectProgress(run_, this);
  safetyDock_ = addDock(tr("Safety — STOP"), "safetyDock", stop_, Qt::RightDockWidgetArea, false);
  sequenceDock_ = addDock(tr("Sequence"), "sequenceDock", sequence_, Qt::RightDockWidgetArea);
  paramDock_ = addDock(tr("Parameters"), "parameterDock", params_, Qt::LeftDockWidgetArea);
  signalDock_ = addDock(tr("Signals"), "signalDock", signals_, Qt::LeftDockWidgetArea);
  logDock_ = addDock(tr("Event log"), "eventLogDock", log_, Qt::BottomDockWidgetArea);
  runsDock_ = addDock(tr("Runs"), "runsDock", runs_, Qt::BottomDockWidgetArea);
  planDock_ = addDock(tr("Plan"), "planDock", plan_, Qt::BottomDockWidgetArea);
  envelope_->hide();  // shown as a plot tab for the picosat rig (openRig)
  ident_ = new widgets::IdentPanel(this);
  ident_->hide();  // a plot tab for rigs with a step test (openRig)
  identControl_ =
      new IdentController(run_, params_, ident_,
                          {[this](const QString& path) { return openSequence(path); },
                           [this] { startRun(); }, [this] { return runs_->selectedDir(); }},
                          this);

  // Toolbar: rig selector and device connection.
  QToolBar* bar = addToolBar(tr("Rig"));
  bar->setObjectName("rigToolbar");
  bar->addWidget(new QLabel(tr(" Rig: "), this));
  rigBox_ = new QComboBox(this);
  rigBox_->setObjectName("rigBox");
  rigBox_->setAccessibleName(tr("Rig"));
  for (const auto& r : core::rigNames()) rigBox_->addItem(QString::fromStdString(r));
  bar->addWidget(rigBox_);
  bar->addSeparator();
  deviceLabel_ = new QLabel(this);
  bar->addWidget(deviceLabel_);
  auto* deviceButton = new QPushButton(tr("Device…"), this);
  deviceButton->setAutoDefault(false);
  bar->addWidget(deviceButton);
  connect_ = new QPushButton(tr("Disconnect"), this);
  connect_->setObjectName("connectButton");
  connect_->setAutoDefault(false);
  bar->addWidget(connect_);
  twin_ = new QCheckBox(tr("Twin"), this);
  twin_->setObjectName("twinToggle");
  twin_->setToolTip(
      tr("Run the rig's simulation in lockstep beside the device, fed the same commands: the "
         "strip charts show it dashed, the Residual tab measurement − twin (next arm)"));
  bar->addWidget(twin_);

  status_ = new StatusPanel(this);
  statusBar()->addPermanentWidget(status_, 1);
  buildMenus();

  // ---- wiring ----
  connect(rigBox_, qOverload<int>(&QComboBox::activated), this,
          [this](int) { switchRig(rigBox_->currentText()); });
  connect(deviceButton, &QPushButton::clicked, this, &MainWindow::chooseDevice);
  connect(connect_, &QPushButton::clicked, this, &MainWindow::toggleConnection);
  connect(twin_, &QCheckBox::toggled, this, &MainWindow::setTwin);
  connect(run_, &RunController::runClosed, this, &MainWindow::refreshRuns);
  connect(run_, &RunController::recordingStopped, this, &MainWindow::warnRecordingStopped);
  connect(connecting_, &ConnectProgress::finished, this, [this](const QString& error) {
    if (!error.isEmpty() && error != tr("cancelled")) showError(tr("Device not connected"), error);
    onStatus();
  });
  connect(signals_, &widgets::SignalList::signalActivated, plots_,
          &widgets::PlotTabs::addToCurrent);
  params_->setApplier(
      [this](std::size_t index, double value) { return run_->requestParameter(index, value); });
  connect(params_, &widgets::ParameterPanel::parameterApplied, this, [this] {
    if (run_->rig() == QLatin1String("picosat")) feeder_->update(*run_->parameters());
    preview_->refresh();
    path_->refresh();
    region_->update();
  });
  connect(run_, &RunController::parametersReplaced, this,
          [this] { params_->setRegistry(run_->parameters()); });
  connect(run_, &RunController::armed, this, &MainWindow::onArmed);
  connect(run_, &RunController::frame, this, &MainWindow::onFrame);
  connect(run_, &RunController::statusChanged, this, &MainWindow::onStatus);
  connect(run_, &RunController::logLine, this, [this](double t, int level, const QString& text) {
    log_->append(t, static_cast<widgets::EventLog::Level>(level), text);
  });
  connect(run_, &RunController::logLineKeyed, this,
          [this](double t, int level, const QString& key, const QString& text) {
            log_->append(t, static_cast<widgets::EventLog::Level>(level), text, key);
          });
  connect(run_, &RunController::stepStarted, sequence_, &widgets::SequencePanel::setCurrentStep);
  connect(run_, &RunController::stepFinished, sequence_, &widgets::SequencePanel::setStepStatus);
  connect(run_, &RunController::checkResult, sequence_, &widgets::SequencePanel::setCheckResult);
  connect(run_, &RunController::parameterApplied, this, [this](int, double) {
    params_->refreshValues();
    if (run_->rig() == QLatin1String("picosat")) feeder_->update(*run_->parameters());
    region_->update();  // a live gain or wheel-speed edit moves the stabilisable region
  });
  connect(sequence_, &widgets::SequencePanel::openRequested, this, [this](const QString& path) {
    const QString error = openSequence(path);
    if (!error.isEmpty()) showError(tr("Sequence not loaded"), error);
  });
  connect(sequence_, &widgets::SequencePanel::startRequested, this, &MainWindow::startRun);
  connect(sequence_, &widgets::SequencePanel::pauseRequested, this,
          [this](bool p) { run_->pause(p); });
  connect(sequence_, &widgets::SequencePanel::stepRequested, this, [this] { run_->step(); });
  connect(sequence_, &widgets::SequencePanel::abortRequested, this, [this] { run_->abort(); });
  connect(stop_, &widgets::StopPanel::stopRequested, this, [this] { run_->stop(); });
  connect(runs_, &widgets::RunsPanel::refreshRequested, this, &MainWindow::refreshRuns);
  connect(runs_, &widgets::RunsPanel::overlayRequested, this, [this](const QString& dir) {
    const QString error = overlayRun(dir);
    if (!error.isEmpty()) showError(tr("Run not opened"), error);
  });
  connect(runs_, &widgets::RunsPanel::clearOverlayRequested, this, [this] {
    plots_->clearOverlays();
    overlays_.clear();
    runs_->setOverlayLabel(QString());
  });
  connect(runs_, &widgets::RunsPanel::exportRequested, this,
          [this](const QString& dir, const QString& path) {
            const QString error = exportRun(dir, path);
            if (!error.isEmpty())
              showError(tr("Export failed"), error);
            else
              log_->append(-1, widgets::EventLog::Level::Info, tr("exported %1").arg(path));
          });
  connect(runs_, &widgets::RunsPanel::reportRequested, this,
          [this](const QString& dir, const QString& path) {
            const QString error = reportRun(dir, path);
            if (!error.isEmpty())
              showError(tr("Report not written"), error);
            else
              log_->append(-1, widgets::EventLog::Level::Info, tr("report written: %1").arg(path));
          });
  connect(stop_, &widgets::StopPanel::resetRequested, this, [this] {
    // Re-armed: the next Start runs the sequence afresh, so its steps and checks start over.
    if (run_->reset().isEmpty()) sequence_->resetProgress();
  });

  resetLayout();
  if (persist_) {
    // A layout saved on a bigger screen (or a disconnected monitor) is not restored: the window
    // would hang off this one, with STOP or the status bar out of sight.
    QSettings settings;
    const QRect fallback = geometry();
    if (restoreGeometry(settings.value("window/geometry").toByteArray())) {
      const QScreen* screen = QGuiApplication::screenAt(geometry().center());
      if (screen && fitsInside(geometry(), screen->availableGeometry())) {
        restoreState(settings.value("window/state").toByteArray());
      } else {
        setWindowState(Qt::WindowNoState);
        setGeometry(fallback);
        log_->append(-1, widgets::EventLog::Level::Info,
                     tr("saved window layout does not fit this screen: default layout"));
      }
    }
  }
  const QString error =
      openRig(QString::fromStdString(options.rig), QString::fromStdString(options.device));
  if (!error.isEmpty()) log_->append(-1, widgets::EventLog::Level::Fault, error);
  refreshRuns();
  if (!options.sequence.empty()) {
    const QString seqError = openSequence(QString::fromStdString(options.sequence));
    if (!seqError.isEmpty()) log_->append(-1, widgets::EventLog::Level::Fault, seqError);
  }
}

MainWindow::~MainWindow() {
  // The controller is destroyed after this window's members (it is a child): what it says while
  // closing the last run must not reach them.
  QObject::disconnect(run_, nullptr, this, nullptr);
}

void MainWindow::resetLayout() {
  const QScreen* screen = this->screen() ? this->screen() : QGuiApplication::primaryScreen();
  if (isMaximized() || isFullScreen()) showNormal();
  if (!screen) return;
  // Size first (the dock proportions follow the window size), then the docks, then the size
  // again: re-docking a floating panel can have grown the window past the screen meanwhile.
  setGeometry(initialGeometry(screen->availableGeometry()));
  applyDefaultLayout();
  setGeometry(initialGeometry(screen->availableGeometry()));
}

void MainWindow::applyDefaultLayout() {
  // Every dock back in its place, shown, docked; then the proportions for this window size:
  // the sequence panel wide enough for its buttons, the STOP panel only as tall as it needs.
  const QList<QPair<QDockWidget*, Qt::DockWidgetArea>> places = {
      {safetyDock_, Qt::RightDockWidgetArea}, {sequenceDock_, Qt::RightDockWidgetArea},
      {paramDock_, Qt::LeftDockWidgetArea},   {signalDock_, Qt::LeftDockWidgetArea},
      {logDock_, Qt::BottomDockWidgetArea},   {runsDock_, Qt::BottomDockWidgetArea}};
  for (const auto& [dock, area] : places) {
    dock->setFloating(false);
    addDockWidget(area, dock, Qt::Vertical);
    dock->show();
  }
  tabifyDockWidget(paramDock_, signalDock_);
  paramDock_->raise();
  tabifyDockWidget(logDock_, runsDock_);
  // The plan goes straight into the log's tab group (taken out of the area first): re-added as a
  // third stacked bottom dock it kept a tab bar of its own after a reset, 26 px more than a
  // 1280×720 or 1366×768 screen has room for (gui_window_fits_a_*_screen_and_resets_its_layout).
  planDock_->setFloating(false);
  removeDockWidget(planDock_);
  tabifyDockWidget(logDock_, planDock_);
  planDock_->show();
  logDock_->raise();
  const DockSizes d = defaultDockSizes(size());
  resizeDocks({safetyDock_, sequenceDock_, paramDock_}, {d.rightWidth, d.rightWidth, d.leftWidth},
              Qt::Horizontal);
  resizeDocks({safetyDock_, sequenceDock_}, {stop_->sizeHint().height(), height()}, Qt::Vertical);
  resizeDocks({logDock_}, {d.bottomHeight}, Qt::Vertical);
}

QAction* MainWindow::runAction(const QString& name) const {
  return actions_.value(name, nullptr);
}

void MainWindow::switchRig(const QString& rig) {
  if (rig == run_->rig() && run_->connected()) return;
  if (!guard_->confirmLeave(tr("Abort the running maneuver and switch to %1?").arg(rig),
                            tr("rig switch to %1").arg(rig))) {
    rigBox_->setCurrentText(run_->rig());  // the combo shows the rig that is still running
    return;
  }
  const QString error = openRig(rig, run_->deviceUrl());
  if (!error.isEmpty()) showError(tr("Rig not opened"), error);
}

void MainWindow::toggleConnection() {
  if (run_->connected()) {
    if (!guard_->confirmLeave(
            tr("Abort the running maneuver and disconnect %1?").arg(run_->deviceUrl()),
            tr("disconnect from %1").arg(run_->deviceUrl())))
      return;
    run_->disconnectDevice();
  } else {
    connectTo(run_->deviceUrl());
  }
  onStatus();
}

void MainWindow::setTwin(bool on) {
  run_->setTwin(on);
  log_->append(-1, widgets::EventLog::Level::Info,
               on ? tr("twin on: the simulation runs beside the device from the next arm")
                  : tr("twin off from the next arm"));
  // Armed and not moving: re-arm now, so that the plots show it at once.
  if (run_->connected() && !run_->runLive() && !run_->connecting()) connectTo(run_->deviceUrl());
}

void MainWindow::connectTo(const QString& url) {
  if (url.trimmed().isEmpty() || url.trimmed() == QLatin1String("sim")) {
    const QString error = run_->connectDevice(url);
    if (!error.isEmpty()) showError(tr("Device not connected"), error);
    onStatus();
    return;
  }
  connecting_->begin(url);
  onStatus();
}

void MainWindow::startRun() {
  sequence_->resetProgress();
  params_->clearMessage();  // an old refusal is not about this run
  const QString error = run_->start();
  if (!error.isEmpty()) showError(tr("Run not started"), error);
}

QDockWidget* MainWindow::addDock(const QString& title, const QString& name, QWidget* panel,
                                 Qt::DockWidgetArea area, bool scrolls) {
  auto* dock = new QDockWidget(title, this);
  dock->setObjectName(name);
  if (!scrolls) {
    // The STOP panel: never partly scrolled out of sight; its dock is at least as tall as it.
    dock->setWidget(panel);
    addDockWidget(area, dock);
    return dock;
  }
  // Each panel scrolls inside its dock, so that the docks' minimum sizes never add up to more than
  // a laptop screen (stacked panels otherwise push the window past the screen's bottom edge).
  auto* scroll = new QScrollArea(dock);
  scroll->setWidget(panel);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  // A low floor (the default layout gives each dock more): on a 1280×720 screen the window's
  // minimum height must leave room for the charts' and the window frame's.
  scroll->setMinimumHeight(48);
  dock->setWidget(scroll);
  addDockWidget(area, dock);
  return dock;
}

QString MainWindow::openRig(const QString& rig, const QString& device) {
  QString error = run_->setRig(rig);
  if (!error.isEmpty()) return error;
  rigBox_->setCurrentText(rig);
  setupRigPlots(plots_, rig);
  // The shipped presets, then the user's and the site's own (XDG data directories).
  QStringList presets;
  for (const auto& f : core::availablePresetFiles(rig.toStdString()))
    presets << QString::fromStdString(f);
  sequence_->setPresets(presets);
  sequence_->setSequence(nullptr);
  if (rig == QLatin1String("picosat")) {
    // The 3D view needs room to be read: a tab of the central plot area, next to the attitude
    // plots, rather than a dock squeezed between the safety and sequence panels.
    plots_->addPanelTab(PlotTitles::tr(kEnvelopeTab), envelope_, 1);
    feeder_->update(*run_->parameters(), true);
  }
  if (identControl_->target()) plots_->addPanelTab(PlotTitles::tr(kIdentTab), ident_);
  error = run_->connectDevice(device);
  // Open the paper's maneuver ready to start (a lab user should not need the docs for it); what
  // the user tuned for this rig earlier in the session stays.
  for (const QString& p : presets) {
    if (QFileInfo(p).completeBaseName().contains("single-loop")) {
      sequence_->showPreset(QFileInfo(p).fileName());
      const QString seqError = openSequence(p, true);
      if (!seqError.isEmpty()) log_->append(-1, widgets::EventLog::Level::Fault, seqError);
      break;
    }
  }
  onStatus();
  return error;
}

QString MainWindow::openSequence(const QString& path, bool keepTuned) {
  const QString error = run_->loadSequence(path, keepTuned);
  if (!error.isEmpty()) {
    log_->append(-1, widgets::EventLog::Level::Fault, error);
    return error;
  }
  sequence_->setSequence(run_->sequence());
  params_->refreshValues();
  preview_->refresh();
  path_->refresh();
  if (run_->rig() == QLatin1String("ecp750")) planDock_->raise();  // the loops it will make
  onStatus();
  return {};
}

void MainWindow::refreshRuns() {
  runs_->setRuns(listRunRows(run_->runsDir()));
}

QString MainWindow::overlayRun(const QString& dir) {
  QString error;
  auto loaded = loadRun(dir, &error);
  if (!loaded) return error;
  // Added to the overlays shown (each run its own colours); a run of another rig is refused.
  if (!plots_->addOverlay(loaded->buffer.get(), &loaded->layout, loaded->id, loaded->rig, &error))
    return error;
  if (plots_->overlayCount() == 1) overlays_.clear();  // the plots dropped older ones (rig switch)
  overlays_.push_back(std::move(loaded));
  QStringList ids;
  for (const auto& o : overlays_) ids << o->id;
  runs_->setOverlayLabel(tr("overlay: %1 (dashed)").arg(ids.join(", ")));
  log_->append(-1, widgets::EventLog::Level::Info, tr("overlay: run %1").arg(overlays_.back()->id));
  return {};
}

void MainWindow::onArmed() {
  plots_->setSource(run_->buffer(), &run_->layout());
  signals_->setSignals(run_->layout());
  showTwinViews(plots_, run_->layout());
  sequence_->resetProgress();
  if (run_->rig() == QLatin1String("picosat")) feeder_->update(*run_->parameters());
  preview_->armed();
  path_->refresh();
  region_->update();
}

void MainWindow::onFrame() {
  plots_->refresh();
  status_->update(*run_);
  preview_->frame();
  if (envelope_->isVisible() && run_->buffer()) feeder_->frame(run_->layout(), *run_->buffer());
}

void MainWindow::onStatus() {
  const core::LoopState st = run_->state();
  const bool live = run_->connected() && !run_->runEnded();
  const bool running = live && (st == core::LoopState::Running || st == core::LoopState::Stopping);
  const bool paused = live && st == core::LoopState::Paused;
  // After a run has ended, Start arms a fresh run from the initial state (still a deliberate
  // press); a latched fault in a live loop needs Reset first.
  const bool armed = run_->connected() && (run_->runEnded() || st == core::LoopState::Idle);
  // A run that has ended (Abort, or a STOP closed by Reset) has no latched fault to show: Start
  // works, and a banner saying otherwise would contradict it.
  stop_->setSafety(run_->stateName(), run_->faultLatched() && live ? run_->faultText() : QString(),
                   live && st == core::LoopState::Faulted);
  QString text = tr("%1 — %2").arg(run_->stateName(),
                                   run_->connected() ? run_->deviceUrl() : tr("not connected"));
  sequence_->setRunState(armed, running, paused, text);
  if (run_->faultLatched() || st == core::LoopState::Aborted)
    sequence_->markChecksNotJudged(
        tr("the run stopped before the sequence ended (%1)")
            .arg(!run_->endCause().isEmpty() ? run_->endCause() : run_->stateName()));
  if (!run_->interruption().isEmpty() && st != core::LoopState::Running &&
      st != core::LoopState::Paused)
    sequence_->markCurrentStepEnded(run_->interruption());
  params_->setRunning(running || paused);
  connect_->setText(run_->connected() ? tr("Disconnect") : tr("Connect"));
  syncRunActions();
  deviceLabel_->setText(tr(" Device: %1 ").arg(run_->deviceUrl()));
  status_->update(*run_);
}

void MainWindow::chooseDevice() {
  const std::string root = deviceRoot_;
  widgets::DeviceDialog dialog(
      run_->deviceUrl(), [root] { return serialPortChoices(root); }, this);
  if (dialog.exec() != QDialog::Accepted) return;
  if (!guard_->confirmLeave(tr("Abort the running maneuver and connect to %1?").arg(dialog.url()),
                            tr("device change to %1").arg(dialog.url())))
    return;
  connectTo(dialog.url());
}

void MainWindow::showError(const QString& title, const QString& text) {
  log_->append(-1, widgets::EventLog::Level::Fault, text);
  // Window-modal but not blocking: the frame timer (and STOP) keep working behind it.
  auto* box = new QMessageBox(QMessageBox::Warning, title, text, QMessageBox::Ok, this);
  box->setObjectName("errorBox");
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

void MainWindow::warnRecordingStopped(const QString& text) {
  // The log line came from RunController; this box makes sure nobody misses it mid-run.
  // Window-modal but not blocking, like showError(): STOP keeps working behind it.
  auto* box =
      new QMessageBox(QMessageBox::Warning, tr("Recording stopped"), text, QMessageBox::Ok, this);
  box->setObjectName("recordingStoppedBox");
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!guard_->confirmLeave(tr("Abort the running maneuver and close cmglab?"),
                            tr("window closed"))) {
    event->ignore();
    return;
  }
  if (persist_) {
    QSettings settings;
    settings.setValue("window/geometry", saveGeometry());
    settings.setValue("window/state", saveState());
    // The next `cmglab` without options opens this rig, device and sequence again.
    const core::Sequence* seq = run_->sequence();
    saveSession(run_->rig(), run_->deviceUrl(),
                seq ? QString::fromStdString(seq->file) : QString());
  }
  QMainWindow::closeEvent(event);
}

}  // namespace cmg::app
