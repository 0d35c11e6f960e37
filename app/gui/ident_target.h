// SPDX-License-Identifier: MIT
#pragma once
// What the "Identify & tune" panel (ident_controller.h) needs to know about a rig, and the
// Qt-free work behind it: which step-test and closed-loop presets it runs, with which signals per
// unit, which loop the gains go to; writing those presets with the step amplitude the user picked;
// and identifying a recorded run exactly as `cmglab ident` would.
//
// Same data as the CLI, by construction: a recorded run is exported to CSV with the code
// `cmglab runs export --format csv` uses (core::exportCsv: signals with 10 significant digits),
// read back with the CLI's reader (core::readStepCsv) and identified with the CLI's call
// (core::identifyStepTest). `cmglab ident --step <that CSV> --input-col <input> --output-col
// <output> [--integrating]` therefore prints the very numbers the panel shows.
//
// Rigs: picosat (the four gimbal drives, an integrating plant: gimbal rate command -> encoder
// angle; gains to gimbal_loop.Kc/.Ti/.b, docs/picosat-drive-and-ambs.md). Other rigs have no step
// test: identTarget() returns nothing and the panel says so.
//
// Thread: GUI thread (plain file work, a sub-second run takes milliseconds). Errors: InputError
// naming the file, the field and the value.

#include <optional>
#include <string>

#include <QRegularExpression>
#include <QString>

#include "core/ident/step_test_report.h"

namespace cmg::app {

struct IdentTarget {
  QString rig;
  int units = 1;                   ///< units 1..units
  QString stepTestPreset;          ///< resources/sequences/<rig>/<file>: the open-loop step test
  QString positionStepPreset;      ///< the closed-loop position step
  QString inputPattern;            ///< "%1" = unit: the step test's input (a command)
  QString outputPattern;           ///< the measured output
  QString referencePattern;        ///< the closed loop's reference signal
  bool integrating = false;        ///< output integrates the input (position from a rate command)
  QString stepUnit, positionUnit;  ///< units of the two amplitudes ("rad/s", "rad")
  double stepDefault = 1.0, positionDefault = 0.2;
  QString stepMaxParameter;  ///< the amplitude's upper bound ("" none)
  double positionMax = 1.0;
  /// Preset checks on these signals scale with the amplitude (the others are absolute: counts).
  QRegularExpression stepScaled, positionScaled;
  /// Parameters the step test sets when its preset sets none (the drive model the closed-loop
  /// preset uses, so that both runs see the same plant on the simulation and the twin).
  nlohmann::json stepTestSet = nlohmann::json::object();
  /// Parameters the gains go to ("" when the loop has no such term).
  QString loopName, kc, ti, td, b;

  QString input(int unit) const { return inputPattern.arg(unit); }
  QString output(int unit) const { return outputPattern.arg(unit); }
  QString reference(int unit) const { return referencePattern.arg(unit); }
};

/// The rig's target, or nothing when the rig has no step test.
std::optional<IdentTarget> identTarget(const QString& rig);

/// Writes `presetPath` to `outPath` with its set-points scaled so that the largest is
/// `amplitude` (signs kept), the bounds of the checks whose signal matches `scaled` scaled the
/// same way, the name suffixed with the amplitude, and `set` entries of `extraSet` added when the
/// preset has none of its own. Returns the sequence's planned duration (s, sum of the steps).
/// Throws InputError (unreadable preset, no set-point, amplitude <= 0).
double writeScaledSequence(const std::string& presetPath, const std::string& outPath,
                           double amplitude, const QString& unitText,
                           const QRegularExpression& scaled, const nlohmann::json& extraSet);

/// A step test identified from a recorded run.
struct IdentifiedRun {
  core::StepData data;  ///< the record identified (t, input, output), as read from the CSV
  core::StepTestReport report;
  std::string csv;  ///< the CSV it was read from
};

/// Exports `runDir` to `csvPath` (no sidecar) and identifies the columns `input` -> `output`.
/// Throws InputError ("<csv>: no column 'twin.delta1' ..." when the run has no twin, the fits'
/// refusals).
IdentifiedRun identifyRecordedRun(const std::string& runDir, const std::string& csvPath,
                                  const std::string& input, const std::string& output,
                                  bool integrating);

/// Closed-loop step metrics of `output` following `reference` in the CSV written by
/// identifyRecordedRun() or exportRunCsv(). Throws InputError.
core::StepMetrics loopStepMetrics(const std::string& csvPath, const std::string& reference,
                                  const std::string& output);

/// Exports `runDir` to `csvPath` (no sidecar), as `cmglab runs export --format csv` does.
void exportRunCsv(const std::string& runDir, const std::string& csvPath);

}  // namespace cmg::app
