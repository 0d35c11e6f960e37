// SPDX-License-Identifier: MIT
#include "app/gui/ident_controller.h"

#include <cmath>

#include <QDir>
#include <QFileInfo>

#include "app/gui/run_controller.h"
#include "core/common/resource_paths.h"
#include "widgets/ident_panel.h"
#include "widgets/parameter_panel.h"

namespace cmg::app {

IdentController::IdentController(RunController* run, widgets::ParameterPanel* params,
                                 widgets::IdentPanel* panel, Hooks hooks, QObject* parent)
    : QObject(parent), run_(run), params_(params), panel_(panel), hooks_(std::move(hooks)) {
  connect(run_, &RunController::parametersReplaced, this, &IdentController::onRigChanged);
  connect(run_, &RunController::armed, this, &IdentController::onArmed);
  connect(run_, &RunController::frame, this, &IdentController::onFrame);
  connect(run_, &RunController::runClosed, this, &IdentController::onRunClosed);
  connect(panel_, &widgets::IdentPanel::stepTestRequested, this, [this] { runStepTest(); });
  connect(panel_, &widgets::IdentPanel::positionStepRequested, this, [this] { runPositionStep(); });
  connect(panel_, &widgets::IdentPanel::applyRequested, this,
          [this](int row) { applySuggestion(row); });
  connect(panel_, &widgets::IdentPanel::fitRunRequested, this, [this] {
    const QString dir = hooks_.selectedRunDir ? hooks_.selectedRunDir() : QString();
    if (dir.isEmpty()) {
      refuse(tr("select a step-test run in the Runs panel first"));
      return;
    }
    identifyRun(dir);
  });
  connect(panel_, &widgets::IdentPanel::refitRequested, this, [this] {
    if (!stepRun_.isEmpty()) identifyRun(stepRun_);
  });
  onRigChanged();
}

void IdentController::onRigChanged() {
  target_ = identTarget(run_->rig());
  phase_ = Phase::None;
  identified_.reset();
  stepRun_.clear();
  positionRun_.clear();
  positionFile_.clear();
  if (!target_) {
    panel_->setUnavailable(
        run_->rig().isEmpty()
            ? tr("no rig loaded")
            : tr("The %1 rig has no step test: identification and tuning are for the picosat "
                 "gimbal drives (docs/picosat-drive-and-ambs.md).")
                  .arg(run_->rig()));
    return;
  }
  widgets::IdentPanel::Setup s;
  s.units = target_->units;
  s.stepUnit = target_->stepUnit;
  s.positionUnit = target_->positionUnit;
  s.stepDefault = target_->stepDefault;
  s.stepMax = 10.0;
  if (const auto i = run_->parameters()->find(target_->stepMaxParameter.toStdString()))
    s.stepMax = run_->parameters()->value(*i);
  s.positionDefault = target_->positionDefault;
  s.positionMax = target_->positionMax;
  s.loopName = target_->loopName;
  s.hasIntegral = !target_->ti.isEmpty();
  s.hasDerivative = !target_->td.isEmpty();
  panel_->setup(s);
  onArmed();
}

void IdentController::onArmed() {
  if (!target_) return;
  panel_->setTwinAvailable(
      static_cast<bool>(run_->layout().find("twin." + target_->output(1).toStdString())));
}

void IdentController::onFrame() {
  if (phase_ == Phase::None || !run_->runLive()) return;
  const double t = run_->runTime();
  panel_->setBusy(
      tr("%1 running on %2: %3 of %4 s")
          .arg(phase_ == Phase::StepTest ? tr("step test") : tr("position step"), run_->deviceUrl())
          .arg(t, 0, 'f', 2)
          .arg(phaseDuration_, 0, 'f', 2),
      phaseDuration_ > 0 ? t / phaseDuration_ : 0.0);
}

QString IdentController::refuse(const QString& why) {
  if (phase_ != Phase::None && run_->runLive())
    panel_->setApplied(why, true);  // the panel's run goes on: its progress line stays
  else
    panel_->setIdle(why, true);
  return why;
}

QString IdentController::openScaled(const QString& preset, double amplitude,
                                    const QString& unitText, const QRegularExpression& scaled,
                                    const QString& outName, double* duration) {
  QString presetPath;
  for (const auto& f : core::availablePresetFiles(target_->rig.toStdString()))
    if (QFileInfo(QString::fromStdString(f)).fileName() == preset)
      presetPath = QString::fromStdString(f);
  if (presetPath.isEmpty()) return tr("preset %1 not found for rig %2").arg(preset, target_->rig);
  const QString out = QDir(work_.path()).filePath(outName);
  try {
    *duration = writeScaledSequence(
        presetPath.toStdString(), out.toStdString(), amplitude, unitText, scaled,
        outName.startsWith(QLatin1String("step")) ? target_->stepTestSet : nlohmann::json());
  } catch (const std::exception& e) {
    return QString::fromUtf8(e.what());
  }
  return hooks_.openSequence(out);
}

QString IdentController::startPrepared(Phase phase, const QString& what) {
  hooks_.start();
  if (!run_->runLive()) return refuse(tr("the %1 did not start (see the event log)").arg(what));
  phase_ = phase;
  phaseRun_ = run_->lastRunDir();
  panel_->setApplied(QString(), false);
  onFrame();
  return {};
}

QString IdentController::runStepTest() {
  if (!target_) return refuse(tr("this rig has no step test"));
  if (run_->runLive()) return refuse(tr("a run is going: let it end or abort it first"));
  if (!run_->connected() || run_->connecting())
    return refuse(tr("not connected: connect a device (or the simulation) first"));
  double duration = 0.0;
  const QString error =
      openScaled(target_->stepTestPreset, panel_->stepAmplitude(), target_->stepUnit,
                 target_->stepScaled, QStringLiteral("step-test.json"), &duration);
  if (!error.isEmpty()) return refuse(error);
  positionFile_.clear();
  phaseDuration_ = duration;
  return startPrepared(Phase::StepTest, tr("step test"));
}

QString IdentController::runPositionStep() {
  if (!target_) return refuse(tr("this rig has no position step"));
  if (run_->runLive()) return refuse(tr("a run is going: let it end or abort it first"));
  if (!run_->connected() || run_->connecting())
    return refuse(tr("not connected: connect a device (or the simulation) first"));
  // Already armed by Apply: started as it is, so the applied gains stay in this run's edit log.
  const QString error = armPositionStep();
  if (!error.isEmpty()) return refuse(error);
  return startPrepared(Phase::PositionStep, tr("position step"));
}

bool IdentController::positionStepArmed() const {
  const core::Sequence* seq = run_->sequence();
  return seq && !positionFile_.isEmpty() && QString::fromStdString(seq->file) == positionFile_ &&
         positionArmedAmplitude_ == panel_->positionAmplitude() && !run_->runEnded() &&
         !run_->runLive() && run_->state() == core::LoopState::Idle;
}

QString IdentController::armPositionStep() {
  if (positionStepArmed()) return {};
  const QString error =
      openScaled(target_->positionStepPreset, panel_->positionAmplitude(), target_->positionUnit,
                 target_->positionScaled, QStringLiteral("position-step.json"), &phaseDuration_);
  if (!error.isEmpty()) return error;
  positionFile_ = QDir(work_.path()).filePath(QStringLiteral("position-step.json"));
  positionArmedAmplitude_ = panel_->positionAmplitude();
  return {};
}

QString IdentController::applySuggestion(int row) {
  auto fail = [this](const QString& why) {
    panel_->setApplied(why, true);
    return why;
  };
  if (!target_) return fail(tr("this rig has no loop to tune"));
  if (!identified_) return fail(tr("fit a step test first"));
  if (phase_ != Phase::None && run_->runLive())
    return fail(tr("the panel's %1 is running: apply the gains when it has ended")
                    .arg(phase_ == Phase::StepTest ? tr("step test") : tr("position step")));
  if (row < 0 || row >= panel_->suggestions().size()) return fail(tr("select a suggestion first"));
  const widgets::IdentSuggestion s = panel_->suggestions()[row];
  if (!s.applicable) return fail(tr("not applicable: %1").arg(s.why));
  QVector<QPair<QString, double>> values;
  values.push_back({target_->kc, s.Kc});
  // Ti = inf (a P row) is the loop's "no integral action", Ti = 0.
  if (!target_->ti.isEmpty()) values.push_back({target_->ti, std::isinf(s.Ti) ? 0.0 : s.Ti});
  if (!target_->td.isEmpty()) values.push_back({target_->td, s.Td});
  if (s.b && !target_->b.isEmpty()) values.push_back({target_->b, *s.b});
  // Nothing live: arm the position step first, so the edits go through the armed loop and into
  // the edit log of the run that follows.
  bool armedPosition = false;
  if (run_->connected() && !run_->connecting() && !run_->runLive())
    armedPosition = armPositionStep().isEmpty();
  const QString design = s.overshootPct < 0 ? QStringLiteral("%1 %2").arg(s.design, s.type)
                                            : QStringLiteral("%1 %2 %3 % %4")
                                                  .arg(s.design, s.objective)
                                                  .arg(s.overshootPct)
                                                  .arg(s.type);
  const QString reason =
      params_->applyValues(values, tr("apply %1 to %2").arg(design, target_->loopName));
  if (!reason.isEmpty()) return fail(tr("not applied: %1").arg(reason));
  QStringList parts;
  for (const auto& [name, value] : values)
    parts << QStringLiteral("%1 = %2").arg(name).arg(value, 0, 'g', 6);
  panel_->setApplied(
      tr("Applied %1: %2. Undo: Parameters panel (Ctrl+Z).%3")
          .arg(design, parts.join(QStringLiteral(", ")),
               armedPosition ? tr(" The position step is armed: Run position step.") : QString()),
      false);
  return {};
}

QString IdentController::identifyRun(const QString& dir) {
  if (!target_) return refuse(tr("this rig has no step test"));
  if (phase_ != Phase::None && run_->runLive())
    return refuse(tr("wait for the panel's run to end"));
  const int unit = panel_->unit();
  const std::string input = target_->input(unit).toStdString();
  const std::string output =
      (panel_->fitTwin() ? "twin." : "") + target_->output(unit).toStdString();
  const QString csv =
      QDir(work_.path()).filePath(QStringLiteral("step-%1.csv").arg(QFileInfo(dir).fileName()));
  try {
    identified_ = identifyRecordedRun(dir.toStdString(), csv.toStdString(), input, output,
                                      target_->integrating);
  } catch (const std::exception& e) {
    identified_.reset();
    cli_.clear();
    panel_->showRefusal(QString::fromUtf8(e.what()));
    Q_EMIT identificationFinished(false);
    return QString::fromUtf8(e.what());
  }
  stepRun_ = dir;
  cli_ = QStringLiteral("cmglab ident --step %1 --input-col %2 --output-col %3%4")
             .arg(csv, QString::fromStdString(input), QString::fromStdString(output),
                  target_->integrating ? QStringLiteral(" --integrating") : QString());
  panel_->showIdentification(identified_->report, identified_->data, cli_);
  panel_->setIdle(
      tr("Fitted %1 of run %2.").arg(QString::fromStdString(output), QFileInfo(dir).fileName()));
  Q_EMIT identificationFinished(true);
  return {};
}

void IdentController::onRunClosed(const QString& dir, const QString& status) {
  if (phase_ == Phase::None || dir != phaseRun_) return;
  const Phase done = phase_;
  phase_ = Phase::None;
  if (done == Phase::PositionStep) {
    positionRun_ = dir;
    showLoopMetrics(dir, status);
    return;
  }
  stepRun_ = dir;
  if (status == QLatin1String("aborted")) {
    identified_.reset();
    panel_->showRefusal(tr("the step test was aborted (%1): nothing fitted")
                            .arg(run_->endCause().isEmpty() ? status : run_->endCause()));
    Q_EMIT identificationFinished(false);
    return;
  }
  identifyRun(dir);
}

void IdentController::showLoopMetrics(const QString& dir, const QString& status) {
  const int unit = panel_->unit();
  const std::string ref = target_->reference(unit).toStdString();
  const std::string out = target_->output(unit).toStdString();
  widgets::LoopMetricsColumn twin{tr("Twin (simulation)"), std::nullopt, {}};
  widgets::LoopMetricsColumn device{tr("Device (%1)").arg(run_->deviceUrl()), std::nullopt, {}};
  const QString csv =
      QDir(work_.path()).filePath(QStringLiteral("position-%1.csv").arg(QFileInfo(dir).fileName()));
  if (status == QLatin1String("aborted")) {
    twin.note = device.note = tr("the run was aborted: not judged");
  } else {
    try {
      exportRunCsv(dir.toStdString(), csv.toStdString());
      try {
        device.metrics = loopStepMetrics(csv.toStdString(), ref, out);
      } catch (const std::exception& e) {
        device.note = QString::fromUtf8(e.what());
      }
      if (run_->layout().find("twin." + out)) {
        try {
          twin.metrics = loopStepMetrics(csv.toStdString(), ref, "twin." + out);
        } catch (const std::exception& e) {
          twin.note = QString::fromUtf8(e.what());
        }
      } else {
        twin.note = tr("no twin in this run (turn Twin on in the toolbar and run again)");
      }
    } catch (const std::exception& e) {
      twin.note = device.note = QString::fromUtf8(e.what());
    }
  }
  panel_->showLoopMetrics(twin, device);
  panel_->setIdle(tr("Position step of gimbal %1 recorded as %2 (%3).")
                      .arg(unit)
                      .arg(status, QFileInfo(dir).fileName()),
                  status == QLatin1String("aborted"));
  Q_EMIT loopMetricsFinished();
}

}  // namespace cmg::app
