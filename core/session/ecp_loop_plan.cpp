// SPDX-License-Identifier: MIT
#include "core/session/ecp_loop_plan.h"

#include "core/common/errors.h"
#include "core/session/dry_run.h"

namespace cmg::core {

const char* toString(PlanModel model) {
  return model == PlanModel::Ideal ? "ideal" : "friction";
}

PlanModel parsePlanModel(const std::string& text, const std::string& what) {
  if (text == "friction") return PlanModel::Friction;
  if (text == "ideal") return PlanModel::Ideal;
  throw InputError(what + " '" + text + "': expected friction or ideal");
}

EcpLoopPlan planEcpLoops(const ParameterRegistry& params, const std::string& sequenceFile,
                         PlanModel model, double rateHz, double maxTime_s,
                         const std::atomic<bool>* cancel) {
  DryRunOptions o;
  o.rig = "ecp750";
  o.params = model == PlanModel::Ideal ? ecp750::idealParameters(params) : params;
  o.sequenceFile = sequenceFile;
  o.rateHz = rateHz;
  o.maxTime_s = maxTime_s;
  o.cancel = cancel;
  EcpLoopPlan plan;
  plan.model = model;
  ecp750::LoopTracker tracker;
  std::size_t q4 = 0;
  bool first = true;
  double lastQ4 = 0.0;
  DryRunObserver observer;
  observer.begin = [&](const SignalLayout& layout) {
    if (!tracker.bind(layout)) throw ConfigError("ecp750 plan: the rig lacks the gp.* signals");
    q4 = layout.indexOf("q4");
  };
  observer.frame = [&](double t, const double* s) {
    if (first) plan.eta0 = s[q4];
    first = false;
    tracker.observe(t, s);
    lastQ4 = s[q4];
  };
  const DryRunResult r = dryRun(o, observer);
  plan.loops = tracker.loops();
  plan.etaFinal = lastQ4;
  plan.totalTime = r.endTime;
  plan.state = r.state;
  plan.faulted = r.faulted;
  plan.timedOut = r.timedOut;
  plan.cancelled = r.cancelled;
  return plan;
}

nlohmann::json toJson(const EcpLoopPlan& plan) {
  nlohmann::json loops = nlohmann::json::array();
  for (const auto& l : plan.loops)
    loops.push_back({{"loop", l.loop},
                     {"a", l.a},
                     {"b", l.b},
                     {"eta_start", l.etaStart},
                     {"predicted_delta", l.predictedDelta},
                     {"eta_formula", l.formulaEta()},
                     {"eta", l.etaEnd},
                     {"t_start", l.tStart},
                     {"duration", l.duration()}});
  return {{"rig", "ecp750"},
          {"model", toString(plan.model)},
          {"eta0", plan.eta0},
          {"eta_final", plan.etaFinal},
          {"total_time", plan.totalTime},
          {"sequence_state", toString(plan.state)},
          {"faulted", plan.faulted},
          {"timed_out", plan.timedOut},
          {"loops", loops}};
}

}  // namespace cmg::core
