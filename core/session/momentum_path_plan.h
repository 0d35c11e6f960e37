// SPDX-License-Identifier: MIT
#pragma once
// The picosat planning preview (issue 15 §3): before a slew, the momentum path the CMG cluster
// will take (H in the body frame) and its margin to the nearest singular surface along it.
//
// The plan is a dry run (dry_run.h) of the sequence on the simulated twin with the current
// parameters. Each sample holds the cluster momentum H the run will follow (Hx, Hy, Hz), the
// commanded momentum H_cmd — H at the start plus the integral of what the outer loop asks of
// the cluster, dH_cmd/dt = -tau_cmd - w x H (the torque on the body is tau = -dH/dt - w x H,
// RIGS.md "Rig 3") — and the margin, the rig's own sing_dist (distance of H to the nearest
// sampled singular point of the envelope and internal surfaces at envelope.resolution). The
// closest approach is the sample of least margin among those with |H| >= kAwayFromOrigin x
// cmg.h: internal singular surfaces of the pyramid pass through H = 0, so the margin is 0 at
// rest before and after every slew and says nothing there. Samples are taken every sample_s of
// simulated time (and at the closest approach); the integral of H_cmd uses every tick.
//
// Thread: the caller's. Throws what dryRun() throws, ConfigError for a rig without the signals.

#include <array>
#include <atomic>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/params/parameter_registry.h"
#include "core/sequence/sequence_runner.h"

namespace cmg::core {

struct MomentumPathSample {
  double t = 0.0;                ///< s
  std::array<double, 3> H{};     ///< N*m*s, body
  std::array<double, 3> Hcmd{};  ///< N*m*s, body
  double margin = 0.0;           ///< sing_dist, N*m*s
};

/// |H| / cmg.h below which a sample does not count for the closest approach.
inline constexpr double kAwayFromOrigin = 0.05;

struct MomentumPathPlan {
  std::vector<MomentumPathSample> samples;
  /// The sample of least margin away from the origin (margin = infinity when the path never
  /// leaves it).
  MomentumPathSample closest;
  double maxCommandError = 0.0;  ///< max |H - H_cmd| over every tick, N*m*s
  double totalTime = 0.0;        ///< s
  SequenceState state = SequenceState::Idle;
  bool faulted = false;
  bool timedOut = false;
  bool cancelled = false;
};

MomentumPathPlan planMomentumPath(const ParameterRegistry& params, const std::string& sequenceFile,
                                  double rateHz = 1000.0, double maxTime_s = 600.0,
                                  double sample_s = 0.05,
                                  const std::atomic<bool>* cancel = nullptr);

/// { "rig", "min_margin", "min_margin_t", "min_margin_H", "max_command_error", "total_time",
///   "sequence_state", "faulted", "timed_out", "path": [ { "t", "H", "H_cmd", "margin" } ] }
nlohmann::json toJson(const MomentumPathPlan& plan);

}  // namespace cmg::core
