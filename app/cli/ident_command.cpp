// SPDX-License-Identifier: MIT
#include "app/cli/ident_command.h"

#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "core/ident/step_test_report.h"

namespace cmg::app {

void addIdentCommand(CLI::App& root, CommandContext& context) {
  struct Options {
    std::string step;
    std::string timeCol = "t", inputCol = "u", outputCol = "y";
    std::string summary;
    bool integrating = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      root.add_subcommand("ident",
                          "Identify a step test: metrics, Broida and least-squares FOPDT fits, "
                          "Chien-Hrones-Reswick tuning (JSON)");
  cmd->add_option("--step", o->step, "Step-test CSV with a header row")->required();
  cmd->add_option("--time-col", o->timeCol, "Time column (s)")->capture_default_str();
  cmd->add_option("--input-col", o->inputCol, "Input column")->capture_default_str();
  cmd->add_option("--output-col", o->outputCol, "Output column")->capture_default_str();
  cmd->add_flag("--integrating", o->integrating,
                "Output is a position driven by a velocity-command step: fit an integrating "
                "model and a SIMC position PI");
  cmd->add_option("--summary", o->summary,
                  "Write the JSON to FILE instead of stdout ('-': stdout)");
  cmd->callback([o, &context]() {
    const core::StepData data = core::readStepCsv(o->step, o->timeCol, o->inputCol, o->outputCol);
    // The same report the GUI's "Identify & tune" panel shows (core/ident/step_test_report.h).
    nlohmann::json out = core::toJson(core::identifyStepTest(data, o->integrating));
    out["source"] = o->step;
    const std::string text = out.dump(2) + "\n";
    if (o->summary.empty() || o->summary == "-") {
      std::cout << text;
    } else {
      std::ofstream f(o->summary);
      if (!(f << text)) throw core::InputError(o->summary + ": cannot write the summary");
    }
    context.exitCode = 0;
  });
}

}  // namespace cmg::app
