// SPDX-License-Identifier: MIT
#pragma once
// A dry run: a sequence executed on the rig's simulated twin ("sim"), synchronously on the
// caller's thread, tick by tick through the same ControlSession a real run uses (device.read ->
// rig.update -> sequence -> device.write), with an observer that sees every telemetry frame.
// The planning previews (ecp_loop_plan.h, picosat_path_plan.h) are built on it: what the run will
// do with the current parameters, before it is armed.
//
// The parameters are taken as given (the GUI's registry already holds the sequence's "set"
// values and the user's edits; the CLI applies them first: applySequenceSettings). The initial
// state is the sequence's "initial". The run ends when the sequence has ended, when a fault has
// latched (the observer sees the frames of the stop up to the safe state, and `faulted` says so)
// or at maxTime_s of simulated time.
//
// Thread: the caller's (owner thread). Throws InputError / ConfigError for a sequence or
// parameters the session refuses (the same messages as `cmglab run`).

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "core/params/parameter_registry.h"
#include "core/sequence/sequence.h"
#include "core/sequence/sequence_runner.h"
#include "core/signals/signal_layout.h"

namespace cmg::core {

struct DryRunOptions {
  std::string rig;
  ParameterRegistry params;  ///< values used as they are
  std::string sequenceFile;
  double rateHz = 1000.0;
  double maxTime_s = 600.0;  ///< simulated time after which the dry run gives up
  /// Optional: set (from any thread) to end the dry run early (`cancelled` in the result).
  const std::atomic<bool>* cancel = nullptr;
};

struct DryRunResult {
  SignalLayout layout;
  SequenceState state = SequenceState::Idle;  ///< how the sequence ended
  bool faulted = false;                       ///< a fault latched (limit, step limit, ...)
  bool timedOut = false;                      ///< maxTime_s reached first
  bool cancelled = false;                     ///< DryRunOptions::cancel was set
  double endTime = 0.0;                       ///< s
  std::uint64_t ticks = 0;
};

/// Called once with the layout before the first tick, then with each frame (time in s).
struct DryRunObserver {
  std::function<void(const SignalLayout&)> begin;
  std::function<void(double t, const double* signals)> frame;
};

DryRunResult dryRun(const DryRunOptions& options, const DryRunObserver& observer);

/// The rig file's parameters with a sequence file's top-level "set" values applied (what
/// `cmglab run --sequence FILE` starts from). Throws InputError naming the file.
ParameterRegistry applySequenceSettings(const std::string& rig, const std::string& sequenceFile);

}  // namespace cmg::core
