// SPDX-License-Identifier: MIT
#pragma once
// The cmglab main window. It only lays out and wires: one class per panel (widgets/), the
// RunController bridge to the control thread, RunGuard (asks before a live run is left), the
// status bar. Docks (parameters, signals, sequence, safety/STOP, event log, runs) are saved and
// restored with QSettings — only when the saved window still fits the screen; the first start
// sizes the window from the screen's available geometry (window_layout.h), and View → Reset
// layout goes back to that. The picosat 3D envelope view is a tab of the central plot area.
// Menus: File, Run (Start F5, Pause F6, Single step F10, Abort Shift+F5, Reset fault, Connect,
// Open sequence, STOP Esc), View, Help (shortcuts, About).
//
// Thread: GUI thread.

#include <memory>
#include <string>
#include <vector>

#include <QHash>
#include <QMainWindow>
#include <QString>

#include "app/gui/run_gui.h"

class QAction;
class QCheckBox;
class QComboBox;
class QDockWidget;
class QLabel;
class QPushButton;

namespace cmg::widgets {
class EnvelopePanel;
class EventLog;
class IdentPanel;
class ParameterPanel;
class PlanTable;
class PlotTabs;
class RunsPanel;
class SequencePanel;
class SignalList;
class StopPanel;
}  // namespace cmg::widgets

namespace cmg::app {

class ConnectProgress;
class EnvelopeFeeder;
class PlanPreview;
class RegionView;
class PathPreview;
class IdentController;
struct LoadedRun;
class RunController;
class RunGuard;
class StatusPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(const GuiOptions& options, QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Switches rig (disconnects), re-arms on `device`, loads the rig's default preset.
  QString openRig(const QString& rig, const QString& device = QStringLiteral("sim"));
  /// `keepTuned`: see RunController::loadSequence (the rig's default preset).
  QString openSequence(const QString& path, bool keepTuned = false);

  RunController* run() const { return run_; }
  ConnectProgress* connectProgress() const { return connecting_; }
  widgets::PlotTabs* plots() const { return plots_; }
  widgets::ParameterPanel* parameterPanel() const { return params_; }
  widgets::SequencePanel* sequencePanel() const { return sequence_; }
  widgets::StopPanel* stopPanel() const { return stop_; }
  widgets::EventLog* eventLog() const { return log_; }
  widgets::EnvelopePanel* envelopePanel() const { return envelope_; }
  StatusPanel* statusPanel() const { return status_; }
  widgets::PlanTable* planTable() const { return plan_; }
  PlanPreview* planPreview() const { return preview_; }
  RegionView* regionView() const { return region_.get(); }
  PathPreview* pathPreview() const { return path_; }
  widgets::RunsPanel* runsPanel() const { return runs_; }
  /// The "Identify & tune" tab (rigs with a step test) and its logic.
  widgets::IdentPanel* identPanel() const { return ident_; }
  IdentController* identController() const { return identControl_; }
  /// Adds the recorded run at `dir` to the overlays of the plots (strip charts and XY plots, each
  /// run its own colours); a run of another rig is refused. Returns "" or the error.
  QString overlayRun(const QString& dir);
  void refreshRuns();
  /// View → Reset layout: the first-start size for this screen and the default docks.
  void resetLayout();
  /// The Run menu's actions by name ("start", "pause", "step", "abort", "reset", "connect",
  /// "openSequence", "stop"), nullptr when unknown (tests, and the shortcut list).
  QAction* runAction(const QString& name) const;

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  /// `scrolls`: the panel scrolls inside its dock (false: the dock is never smaller than it).
  QDockWidget* addDock(const QString& title, const QString& name, QWidget* panel,
                       Qt::DockWidgetArea area, bool scrolls = true);
  void buildMenus();  // main_window_menus.cpp
  void applyDefaultLayout();
  /// Asks first when a run is live; switches the rig on yes (or when nothing is live).
  void switchRig(const QString& rig);
  void toggleConnection();
  /// The "Twin" toggle: the lockstep twin from the next arm (re-arms now when idle).
  void setTwin(bool on);
  /// Connects to `url`: the simulated twin at once, a device through ConnectProgress.
  void connectTo(const QString& url);
  void startRun();
  /// Run menu actions enabled like the buttons they mirror.
  void syncRunActions();
  void onArmed();
  void onFrame();
  void onStatus();
  void showError(const QString& title, const QString& text);
  void chooseDevice();
  void warnRecordingStopped(const QString& text);

  RunController* run_;
  widgets::PlotTabs* plots_;
  widgets::SignalList* signals_;
  widgets::ParameterPanel* params_;
  widgets::SequencePanel* sequence_;
  widgets::StopPanel* stop_;
  widgets::EventLog* log_;
  widgets::EnvelopePanel* envelope_;
  widgets::RunsPanel* runs_;
  widgets::PlanTable* plan_;
  PlanPreview* preview_;  // the planning preview (plan_preview.h)
  PathPreview* path_;     // picosat planned momentum path (path_preview.h)
  widgets::IdentPanel* ident_;
  IdentController* identControl_;
  std::vector<std::unique_ptr<LoadedRun>> overlays_;  // each its own colours on the plots
  StatusPanel* status_;
  std::unique_ptr<EnvelopeFeeder> feeder_;
  std::unique_ptr<RegionView> region_;  // gyrobike stabilisable region (region_view.h)
  std::unique_ptr<RunGuard> guard_;
  ConnectProgress* connecting_;
  QDockWidget* safetyDock_;
  QDockWidget* sequenceDock_;
  QDockWidget* paramDock_;
  QDockWidget* signalDock_;
  QDockWidget* logDock_;
  QDockWidget* runsDock_;
  QDockWidget* planDock_;
  QComboBox* rigBox_;
  QPushButton* connect_;
  QCheckBox* twin_;
  QLabel* deviceLabel_;
  QHash<QString, QAction*> actions_;
  bool persist_;
  std::string deviceRoot_;  ///< the device dialog lists serial ports under it (GuiOptions)
};

}  // namespace cmg::app
