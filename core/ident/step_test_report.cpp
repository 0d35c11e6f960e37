// SPDX-License-Identifier: MIT
#include "core/ident/step_test_report.h"

#include <algorithm>
#include <cmath>

#include "core/common/errors.h"

namespace cmg::core {

namespace {

// JSON has no NaN/inf: a level that was never reached (or Ti = inf for P) is null.
nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json entriesJson(const std::vector<ChrEntry>& entries) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& e : entries) {
    out.push_back({{"objective", toString(e.objective)},
                   {"overshoot_pct", e.overshootPct},
                   {"type", toString(e.type)},
                   {"Kc", e.gains.Kc},
                   {"Ti", number(e.gains.Ti)},
                   {"Td", e.gains.Td}});
  }
  return out;
}

// Metrics, Broida, least squares and CHR of one record (the velocity one for an integrating
// plant), in the order the CLI always computed them: the first InputError ends it.
void identifyRecord(const StepData& data, StepTestReport* r) {
  r->metrics = computeStepMetrics(data);
  r->leastSquares = leastSquaresFopdt(data);
  try {
    const auto table = chrTable(r->leastSquares.model);
    r->chr.assign(table.begin(), table.end());
  } catch (const InputError& e) {
    r->chrError = e.what();
  }
}

}  // namespace

StepData velocityRecord(const StepData& position) {
  return differentiate(position, std::max<std::size_t>(1, position.size() / 200));
}

std::vector<ChrEntry> chrRegulationFromReactionCurve(double R, double lApp) {
  // The regulation rows of chrGains() depend on a = K L / T and L only: an FOPDT with K = R,
  // T = 1 s and L = lApp has the same a = R lApp and the same L, so its rows are the reaction
  // curve's.
  const FopdtModel equivalent{R, 1.0, lApp};
  std::vector<ChrEntry> out;
  for (int os : {0, 20})
    for (ControllerType type : {ControllerType::P, ControllerType::PI, ControllerType::PID})
      out.push_back({ChrObjective::Regulation, os, type,
                     chrGains(equivalent, ChrObjective::Regulation, os, type)});
  return out;
}

StepTestReport identifyStepTest(const StepData& data, bool integrating) {
  StepTestReport r;
  r.integrating = integrating;
  r.samples = data.size();
  if (!integrating) {
    identifyRecord(data, &r);
    return r;
  }
  r.integratingFit = identifyIntegrating(data);
  identifyRecord(velocityRecord(data), &r);
  r.positionPi = simcPositionPi(r.integratingFit.model);
  r.reactionSlope = r.integratingFit.model.Kv;
  r.apparentDelay = r.integratingFit.model.L + r.integratingFit.model.T;
  try {
    r.chrReaction = chrRegulationFromReactionCurve(r.reactionSlope, r.apparentDelay);
  } catch (const InputError& e) {
    r.chrReactionError = e.what();
  }
  return r;
}

nlohmann::json toJson(const StepTestReport& r) {
  nlohmann::json out;
  const StepMetrics& m = r.metrics;
  out["metrics"] = {{"gain", number(m.gain)},
                    {"delay_s", number(m.delay_s)},
                    {"rise_time_s", number(m.rise_time_s)},
                    {"time63_s", number(m.time63_s)},
                    {"response_time_s", number(m.response_time_s)},
                    {"overshoot_pct", number(m.overshoot_pct)},
                    {"max_error", number(m.max_error)},
                    {"static_error", number(m.static_error)},
                    {"step_time_s", m.step.tStep},
                    {"u0", m.step.u0},
                    {"u1", m.step.u1},
                    {"y0", m.step.y0},
                    {"y_final", m.step.yFinal}};
  const FopdtFit& fit = r.leastSquares;
  const BroidaFit& b = fit.start;
  out["broida"] = {{"K", b.model.K}, {"T", b.model.T}, {"L", b.model.L},
                   {"t1", b.t1},     {"t2", b.t2},     {"valid", b.valid}};
  out["least_squares"] = {{"K", fit.model.K},
                          {"T", fit.model.T},
                          {"L", fit.model.L},
                          {"rms", fit.rms},
                          {"iterations", fit.iterations},
                          {"converged", fit.converged}};
  if (r.chrError.empty())
    out["chr"] = {{"model", "least_squares"},
                  {"a", fit.model.K * fit.model.L / fit.model.T},
                  {"entries", entriesJson(r.chr)}};
  else
    out["chr"] = {{"model", "least_squares"}, {"error", r.chrError}};
  if (r.integrating) {
    const IntegratingFit& f = r.integratingFit;
    const PositionPiGains& pi = r.positionPi;
    nlohmann::json chr = {{"model", "reaction_curve"},
                          {"slope", r.reactionSlope},
                          {"apparent_delay_s", r.apparentDelay}};
    if (r.chrReactionError.empty()) {
      chr["a"] = r.reactionSlope * r.apparentDelay;
      chr["entries"] = entriesJson(r.chrReaction);
    } else {
      chr["error"] = r.chrReactionError;
    }
    out["integrating"] = {
        {"Kv", f.model.Kv},
        {"T", f.model.T},
        {"L", f.model.L},
        {"rms", f.rms},
        {"converged", f.converged},
        {"position_pi", {{"Kc", pi.Kc}, {"Ti", pi.Ti}, {"b", pi.b}, {"tau_c", pi.tauC}}},
        {"chr", chr}};
  }
  out["samples"] = r.samples;
  return out;
}

}  // namespace cmg::core
