// SPDX-License-Identifier: MIT
#include "core/session/dry_run.h"

#include <memory>
#include <utility>

#include "core/common/errors.h"
#include "core/rig/device_factory.h"
#include "core/rigs/rig_catalog.h"
#include "core/runtime/control_session.h"

namespace cmg::core {

DryRunResult dryRun(const DryRunOptions& options, const DryRunObserver& observer) {
  auto rig = makeRig(options.rig);
  auto device = makeDevice("sim", *rig);
  auto sequence = std::make_shared<Sequence>(parseSequenceFile(options.sequenceFile));
  if (sequence->rig != options.rig)
    throw InputError(options.sequenceFile + ": sequence is for rig '" + sequence->rig + "', not '" +
                     options.rig + "'");
  ControlSession session(std::move(rig), std::move(device), options.params, options.rateHz);
  session.configure();
  for (const auto& iv : sequence->initial) {
    try {
      session.setInitial(iv.name, iv.value.get<double>());
    } catch (const InputError& e) {
      throw InputError(sequence->file + ": " + e.what());
    }
  }
  session.loadSequence(sequence, true);
  session.activate();

  DryRunResult result;
  result.layout = session.signals();
  if (observer.begin) observer.begin(result.layout);
  bool started = false;
  while (true) {
    session.tick();
    session.clearEvents();  // nobody reads them; the buffer would otherwise count drops
    ++result.ticks;
    const double t = session.time() - session.dt();  // the time of the tick just made
    if (observer.frame) observer.frame(t, session.signalValues());
    const SequenceRunner& runner = session.sequenceRunner();
    started = started || runner.running();
    if (session.safety().latched()) {
      result.faulted = true;
      if (session.safetyState() == SafetyState::Safe) break;
    } else if (started && !runner.running()) {
      break;
    }
    if (options.cancel && (result.ticks & 1023u) == 0 &&
        options.cancel->load(std::memory_order_relaxed)) {
      result.cancelled = true;
      break;
    }
    if (session.time() >= options.maxTime_s) {
      result.timedOut = true;
      break;
    }
  }
  result.state = session.sequenceRunner().state();
  result.endTime = session.time();
  session.deactivate();
  return result;
}

ParameterRegistry applySequenceSettings(const std::string& rig, const std::string& sequenceFile) {
  ParameterRegistry params = loadRigParameters(rig);
  const Sequence sequence = parseSequenceFile(sequenceFile);
  if (sequence.rig != rig)
    throw InputError(sequenceFile + ": sequence is for rig '" + sequence.rig + "', not '" + rig +
                     "'");
  for (const auto& [index, value] : sequenceParameterValues(sequence, params))
    params.set(index, value);
  return params;
}

}  // namespace cmg::core
