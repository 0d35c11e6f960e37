// SPDX-License-Identifier: MIT
#include "app/gui/ident_target.h"

#include <cmath>
#include <fstream>

#include "core/common/errors.h"
#include "core/common/json_locator.h"
#include "core/recorder/run_export.h"
#include "core/recorder/run_store.h"

namespace cmg::app {

std::optional<IdentTarget> identTarget(const QString& rig) {
  if (rig != QLatin1String("picosat")) return std::nullopt;
  IdentTarget t;
  t.rig = rig;
  t.units = 4;
  t.stepTestPreset = QStringLiteral("gimbal-step-test.json");
  t.positionStepPreset = QStringLiteral("gimbal-position-step.json");
  t.inputPattern = QStringLiteral("delta_dot_cmd%1");
  t.outputPattern = QStringLiteral("delta%1");
  t.referencePattern = QStringLiteral("gimbal_ref%1");
  t.integrating = true;
  t.stepUnit = QStringLiteral("rad/s");
  t.positionUnit = QStringLiteral("rad");
  t.stepDefault = 1.0;
  t.positionDefault = 0.2;
  t.stepMaxParameter = QStringLiteral("cmg.gimbal_rate_max");
  t.positionMax = 1.0;
  t.stepScaled = QRegularExpression(QStringLiteral("^delta_dot\\d$"));
  t.positionScaled = QRegularExpression(QStringLiteral("^delta\\d$"));
  t.stepTestSet = {{"plant.gimbal_model", "motor"}};
  t.loopName = QStringLiteral("gimbal PI (gimbal_loop)");
  t.kc = QStringLiteral("gimbal_loop.Kc");
  t.ti = QStringLiteral("gimbal_loop.Ti");
  t.b = QStringLiteral("gimbal_loop.b");
  return t;
}

double writeScaledSequence(const std::string& presetPath, const std::string& outPath,
                           double amplitude, const QString& unitText,
                           const QRegularExpression& scaled, const nlohmann::json& extraSet) {
  if (!(amplitude > 0.0) || !std::isfinite(amplitude))
    throw core::InputError("step amplitude must be positive, got " + std::to_string(amplitude));
  nlohmann::json seq = core::readJsonFile(presetPath);
  if (!seq.is_object() || !seq.contains("steps") || !seq["steps"].is_array())
    throw core::InputError(presetPath + ": field 'steps' is not an array");
  double largest = 0.0;
  for (const auto& step : seq["steps"])
    if (step.contains("setpoints") && step["setpoints"].is_object())
      for (auto it = step["setpoints"].begin(); it != step["setpoints"].end(); ++it)
        if (it->is_number()) largest = std::max(largest, std::fabs(it->get<double>()));
  if (!(largest > 0.0))
    throw core::InputError(presetPath + ": field 'steps': no non-zero set-point to scale");
  const double k = amplitude / largest;
  double duration = 0.0;
  for (auto& step : seq["steps"]) {
    if (step.contains("setpoints") && step["setpoints"].is_object())
      for (auto it = step["setpoints"].begin(); it != step["setpoints"].end(); ++it)
        if (it->is_number()) *it = it->get<double>() * k;
    if (step.contains("duration") && step["duration"].is_number())
      duration += step["duration"].get<double>();
  }
  if (seq.contains("checks") && seq["checks"].is_array()) {
    for (auto& c : seq["checks"]) {
      const std::string signal = c.value("signal", std::string());
      if (!scaled.match(QString::fromStdString(signal)).hasMatch()) continue;
      for (const char* bound : {"above", "below"})
        if (c.contains(bound) && c[bound].is_number()) c[bound] = c[bound].get<double>() * k;
    }
  }
  seq["name"] = seq.value("name", std::string("step")) + " (" +
                QString::number(amplitude, 'g', 4).toStdString() + " " + unitText.toStdString() +
                ")";
  if (!seq.contains("set") && extraSet.is_object() && !extraSet.empty()) seq["set"] = extraSet;
  std::ofstream out(outPath);
  out << seq.dump(2) << '\n';
  if (!out.flush()) throw core::InputError(outPath + ": cannot write");
  return duration;
}

void exportRunCsv(const std::string& runDir, const std::string& csvPath) {
  const core::RunLog run = core::openRun(runDir);
  core::CsvExportOptions options;
  options.sidecar = false;
  const core::FrameReadReport report = core::exportCsv(run, csvPath, options);
  if (!report.ok())
    throw core::InputError(runDir + ": " + report.damaged.front().describe() +
                           " (the step test is not complete)");
}

IdentifiedRun identifyRecordedRun(const std::string& runDir, const std::string& csvPath,
                                  const std::string& input, const std::string& output,
                                  bool integrating) {
  exportRunCsv(runDir, csvPath);
  IdentifiedRun r;
  r.csv = csvPath;
  r.data = core::readStepCsv(csvPath, "t", input, output);
  r.report = core::identifyStepTest(r.data, integrating);
  return r;
}

core::StepMetrics loopStepMetrics(const std::string& csvPath, const std::string& reference,
                                  const std::string& output) {
  return core::computeStepMetrics(core::readStepCsv(csvPath, "t", reference, output));
}

}  // namespace cmg::app
