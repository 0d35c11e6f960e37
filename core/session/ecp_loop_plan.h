// SPDX-License-Identifier: MIT
#pragma once
// The ECP 750 planning preview (issue 15 §3, FEATURES.md "Beyond every peer" 2): the loops a
// geometric-phase sequence will make, with the eta predicted after each and each loop's
// duration, before the run is armed.
//
// The plan is a dry run (dry_run.h) of the sequence on the simulated twin with the current
// parameters, its loops read by ecp750::LoopTracker. Two models:
//   Friction  the shipped plant as configured (friction of Table I, torque limits): the loops the
//             controller re-plans from the eta each one leaves, so their number and sizes follow
//             the friction. This is what the run on the simulated rig will do.
//   Ideal     the same with the friction of axes 1, 2, 4 set to zero (ecp750::idealParameters):
//             the geometric-phase formula's world, Delta eta = a F(b) (RIGS.md "Rig 1").
// The predicted duration of a loop is from its first leg to the settled base (Step 0 homing is
// not part of it); `totalTime` is the whole sequence.
//
// Thread: the caller's. Throws what dryRun() throws.

#include <atomic>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/params/parameter_registry.h"
#include "core/rigs/ecp750/loop_plan.h"
#include "core/sequence/sequence_runner.h"

namespace cmg::core {

enum class PlanModel { Friction, Ideal };
const char* toString(PlanModel model);
/// "friction" | "ideal"; throws InputError naming `what` and the text otherwise.
PlanModel parsePlanModel(const std::string& text, const std::string& what);

struct EcpLoopPlan {
  PlanModel model = PlanModel::Friction;
  double eta0 = 0.0;                      ///< eta at the start of the sequence, rad
  std::vector<ecp750::LoopRecord> loops;  ///< settled loops, in order
  double etaFinal = 0.0;                  ///< eta at the end of the dry run, rad
  double totalTime = 0.0;                 ///< s
  SequenceState state = SequenceState::Idle;
  bool faulted = false;
  bool timedOut = false;
  bool cancelled = false;
};

EcpLoopPlan planEcpLoops(const ParameterRegistry& params, const std::string& sequenceFile,
                         PlanModel model, double rateHz = 1000.0, double maxTime_s = 600.0,
                         const std::atomic<bool>* cancel = nullptr);

/// { "model", "eta0", "eta_final", "total_time", "sequence_state", "faulted", "timed_out",
///   "loops": [ { "loop", "a", "b", "eta_start", "predicted_delta", "eta_formula", "eta",
///   "t_start", "duration" } ] } — SI units (rad, s).
nlohmann::json toJson(const EcpLoopPlan& plan);

}  // namespace cmg::core
