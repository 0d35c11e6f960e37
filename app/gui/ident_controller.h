// SPDX-License-Identifier: MIT
#pragma once
// The logic of the "Identify & tune" panel (widgets/ident_panel.h): runs the rig's step test and
// closed-loop position step as ordinary recorded runs, fits the recorded step exactly as
// `cmglab ident` does (ident_target.h), and applies the chosen gains through the Parameters
// panel — the normal live-parameter path, so every value is validated by the loop, stamped into
// the run's edit log and undoable there (one undo step for the set).
//
// Workflow and the rules a lab user relies on:
//  - Run step test: writes the rig's step-test preset with the chosen amplitude into workDir(),
//    opens it (as File → Open sequence would) and presses Start; the progress bar follows the
//    run time. Refused while another run is live. When the run's recording closes, the chosen
//    unit is fitted from the recording; a run that was aborted or STOPped, or data that cannot
//    be fitted (no step, no ramp), is refused with the reason in the panel — never a crash.
//    Changing the unit or the record (device / twin) fits the same run again.
//  - Apply: the selected suggestion's Kc, Ti (P rows: Ti = 0, no integral action) and b when the
//    design sets it. Refused while this panel's own run is going (it would change the loop in the
//    middle of the data). When no run is live it first opens the closed-loop position step (the
//    rig armed, Idle), so the edits go through the armed loop and are recorded in the edit log of
//    the position-step run that follows; during someone else's live run they apply at the next
//    tick like any live edit.
//  - Run position step: the closed-loop preset with the chosen amplitude; when it ends the seed's
//    Table 4 is filled for the chosen unit: the device's measurement and the lockstep twin's
//    (the Twin toggle; the twin gets the very commands the device got), and their difference.
//
// Thread: GUI thread.

#include <functional>
#include <memory>
#include <optional>

#include <QObject>
#include <QString>
#include <QTemporaryDir>

#include "app/gui/ident_target.h"

namespace cmg::widgets {
class IdentPanel;
class ParameterPanel;
}  // namespace cmg::widgets

namespace cmg::app {

class RunController;

/// Title of the panel's tab in the central plot area (shown for rigs with a step test).
inline const char* kIdentTab = QT_TRANSLATE_NOOP("cmg::app::PlotTitles", "Identify && tune");

class IdentController : public QObject {
  Q_OBJECT
 public:
  /// What the window does for the panel: open a sequence like File → Open ("" or the error),
  /// press Start like the Start button, and the run selected in the Runs panel ("" none).
  struct Hooks {
    std::function<QString(const QString&)> openSequence;
    std::function<void()> start;
    std::function<QString()> selectedRunDir;
  };
  IdentController(RunController* run, widgets::ParameterPanel* params, widgets::IdentPanel* panel,
                  Hooks hooks, QObject* parent = nullptr);

  /// The rig's target (nothing: the rig has no step test).
  const std::optional<IdentTarget>& target() const { return target_; }
  /// Where the generated sequences and the exported CSVs go (removed on exit).
  QString workDir() const { return work_.path(); }

  /// The panel's buttons (return "" or why refused; the panel shows it too).
  QString runStepTest();
  QString runPositionStep();
  QString applySuggestion(int row);
  /// Fits the step test recorded in `dir` (the Runs panel's selection, or the test just run).
  QString identifyRun(const QString& dir);

  /// The last fit (nothing after a refusal).
  const std::optional<IdentifiedRun>& identified() const { return identified_; }
  /// The last step test's and position step's run directories ("" none yet).
  QString stepTestRun() const { return stepRun_; }
  QString positionStepRun() const { return positionRun_; }
  /// The CLI command that prints what the panel shows for the last fit.
  QString cliCommand() const { return cli_; }

 Q_SIGNALS:
  /// A fit or a refusal is shown (tests wait for it).
  void identificationFinished(bool ok);
  /// Table 4 was filled after a position step.
  void loopMetricsFinished();

 private:
  enum class Phase { None, StepTest, PositionStep };
  void onRigChanged();
  void onArmed();
  void onFrame();
  void onRunClosed(const QString& dir, const QString& status);
  void showLoopMetrics(const QString& dir, const QString& status);
  /// Writes the preset scaled to `amplitude` into workDir() and opens it. "" or the error.
  QString openScaled(const QString& preset, double amplitude, const QString& unitText,
                     const QRegularExpression& scaled, const QString& outName, double* duration);
  QString startPrepared(Phase phase, const QString& what);
  /// The position step this panel opened is armed, Idle, with the panel's amplitude.
  bool positionStepArmed() const;
  /// Opens the position step unless positionStepArmed(). "" or the error.
  QString armPositionStep();
  QString refuse(const QString& why);

  RunController* run_;
  widgets::ParameterPanel* params_;
  widgets::IdentPanel* panel_;
  Hooks hooks_;
  std::optional<IdentTarget> target_;
  QTemporaryDir work_;
  Phase phase_ = Phase::None;
  QString phaseRun_;  // the run directory of the panel's live run
  double phaseDuration_ = 0.0;
  QString positionFile_;  // the position step opened by Apply / Run position step
  double positionArmedAmplitude_ = 0.0;
  QString stepRun_, positionRun_;
  std::optional<IdentifiedRun> identified_;
  QString cli_;
};

}  // namespace cmg::app
