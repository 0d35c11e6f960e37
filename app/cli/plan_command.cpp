// SPDX-License-Identifier: MIT
#include "app/cli/plan_command.h"

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "core/common/errors.h"
#include "core/common/resource_paths.h"
#include "core/recorder/run_export.h"
#include "core/session/dry_run.h"
#include "core/session/ecp_loop_plan.h"
#include "core/session/headless_run.h"
#include "core/session/momentum_path_plan.h"

namespace cmg::app {
namespace {

struct PlanOptions {
  std::string rig;
  std::string sequence;
  std::string model = "friction";
  std::vector<std::string> sets;
  double rateHz = 1000.0;
  double maxTime_s = 600.0;
  double sample_s = 0.05;
  std::string out = "-";
};

nlohmann::json plan(const PlanOptions& o) {
  const std::string file = core::resolveSequenceArgument(o.rig, o.sequence);
  core::ParameterRegistry params = core::applySequenceSettings(o.rig, file);
  for (const auto& assignment : o.sets) {
    const auto [name, value] = core::splitAssignment(assignment, "--set");
    params.setFromText(name, value);
  }
  if (!(o.maxTime_s > 0.0))
    throw core::InputError("--max-time " + std::to_string(o.maxTime_s) + ": must be positive");
  if (o.rig == "ecp750") {
    const core::PlanModel model = core::parsePlanModel(o.model, "--model");
    return core::toJson(core::planEcpLoops(params, file, model, o.rateHz, o.maxTime_s));
  }
  if (o.rig == "picosat") {
    if (!(o.sample_s > 0.0))
      throw core::InputError("--sample " + std::to_string(o.sample_s) + ": must be positive");
    return core::toJson(core::planMomentumPath(params, file, o.rateHz, o.maxTime_s, o.sample_s));
  }
  throw core::InputError("cmglab plan --rig " + o.rig +
                         ": no planning preview for this rig (ecp750, picosat)");
}

}  // namespace

void addPlanCommand(CLI::App& root, CommandContext& context) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* cmd = root.add_subcommand(
      "plan",
      "Planning preview of a sequence (dry run on the simulated twin) as JSON: the ECP loops with "
      "the predicted eta after each and their durations; the picosat momentum path with its "
      "margin to the nearest singular surface");
  cmd->add_option("--rig", options->rig, "Rig: ecp750 | picosat")->required();
  cmd->add_option("--sequence", options->sequence, "Sequence file or a preset's name")->required();
  cmd->add_option("--model", options->model,
                  "ecp750: friction (the shipped plant) | ideal (no friction)")
      ->capture_default_str();
  cmd->add_option("--set", options->sets, "Parameter override NAME=VALUE (dotted name)")
      ->take_all();
  cmd->add_option("--rate", options->rateHz, "Control rate, Hz")->capture_default_str();
  cmd->add_option("--max-time", options->maxTime_s, "Give up after this much simulated time, s")
      ->capture_default_str();
  cmd->add_option("--sample", options->sample_s, "picosat: path sample interval, s")
      ->capture_default_str();
  cmd->add_option("--out", options->out, "Write the JSON to FILE, or - for stdout")
      ->capture_default_str();
  cmd->callback([options, &context]() {
    const std::string text = plan(*options).dump(2);
    if (options->out == "-") {
      std::cout << text << "\n";
      std::cout.flush();
      if (!std::cout) throw core::InputError("stdout: cannot write the plan");
    } else {
      const std::string error = core::writeTextFile(options->out, text + "\n");
      if (!error.empty()) throw core::InputError(error);
    }
    context.exitCode = 0;
  });
}

}  // namespace cmg::app
