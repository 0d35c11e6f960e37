// SPDX-License-Identifier: MIT
#include "core/session/momentum_path_plan.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "core/common/errors.h"
#include "core/session/dry_run.h"

namespace cmg::core {

MomentumPathPlan planMomentumPath(const ParameterRegistry& params, const std::string& sequenceFile,
                                  double rateHz, double maxTime_s, double sample_s,
                                  const std::atomic<bool>* cancel) {
  DryRunOptions o;
  o.rig = "picosat";
  o.params = params;
  o.sequenceFile = sequenceFile;
  o.rateHz = rateHz;
  o.maxTime_s = maxTime_s;
  o.cancel = cancel;
  MomentumPathPlan plan;
  plan.closest.margin = std::numeric_limits<double>::infinity();
  std::array<std::size_t, 3> h{}, tau{}, w{};
  std::size_t dist = 0;
  std::array<double, 3> hcmd{};
  bool first = true;
  double nextSample = 0.0;
  const double dt = 1.0 / rateHz;
  const double away = kAwayFromOrigin * params.value("cmg.h");
  DryRunObserver observer;
  observer.begin = [&](const SignalLayout& layout) {
    const char* names[] = {"Hx",        "Hy", "Hz", "tau_cmd_x", "tau_cmd_y",
                           "tau_cmd_z", "wx", "wy", "wz",        "sing_dist"};
    for (const char* n : names)
      if (!layout.find(n))
        throw ConfigError(std::string("momentum path plan: the rig has no signal ") + n);
    for (int i = 0; i < 3; ++i) {
      h[i] = layout.indexOf(names[i]);
      tau[i] = layout.indexOf(names[3 + i]);
      w[i] = layout.indexOf(names[6 + i]);
    }
    dist = layout.indexOf("sing_dist");
  };
  observer.frame = [&](double t, const double* s) {
    const std::array<double, 3> H = {s[h[0]], s[h[1]], s[h[2]]};
    if (first) {
      hcmd = H;
      first = false;
    } else {
      // dH_cmd/dt = -tau_cmd - w x H (explicit Euler over one tick, as the controller commands
      // it: tau_cmd is held for the tick).
      const double wx = s[w[0]], wy = s[w[1]], wz = s[w[2]];
      const std::array<double, 3> wxH = {wy * H[2] - wz * H[1], wz * H[0] - wx * H[2],
                                         wx * H[1] - wy * H[0]};
      for (int i = 0; i < 3; ++i) hcmd[i] += dt * (-s[tau[i]] - wxH[i]);
    }
    double err = 0.0;
    for (int i = 0; i < 3; ++i) err += (H[i] - hcmd[i]) * (H[i] - hcmd[i]);
    plan.maxCommandError = std::max(plan.maxCommandError, std::sqrt(err));
    MomentumPathSample sample{t, H, hcmd, s[dist]};
    const bool closer = sample.margin < plan.closest.margin &&
                        std::sqrt(H[0] * H[0] + H[1] * H[1] + H[2] * H[2]) >= away;
    if (closer) plan.closest = sample;
    if (t >= nextSample || closer) {
      if (t >= nextSample) nextSample = t + sample_s;
      plan.samples.push_back(sample);
    }
  };
  const DryRunResult r = dryRun(o, observer);
  plan.totalTime = r.endTime;
  plan.state = r.state;
  plan.faulted = r.faulted;
  plan.timedOut = r.timedOut;
  plan.cancelled = r.cancelled;
  return plan;
}

nlohmann::json toJson(const MomentumPathPlan& plan) {
  nlohmann::json path = nlohmann::json::array();
  for (const auto& s : plan.samples)
    path.push_back({{"t", s.t}, {"H", s.H}, {"H_cmd", s.Hcmd}, {"margin", s.margin}});
  const bool any = std::isfinite(plan.closest.margin);
  return {{"rig", "picosat"},
          {"min_margin", any ? nlohmann::json(plan.closest.margin) : nlohmann::json(nullptr)},
          {"min_margin_t", plan.closest.t},
          {"min_margin_H", plan.closest.H},
          {"max_command_error", plan.maxCommandError},
          {"total_time", plan.totalTime},
          {"sequence_state", toString(plan.state)},
          {"faulted", plan.faulted},
          {"timed_out", plan.timedOut},
          {"path", path}};
}

}  // namespace cmg::core
