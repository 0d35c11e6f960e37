// SPDX-License-Identifier: MIT
#pragma once
// `cmglab plan --rig ecp750|picosat --sequence FILE [--model friction|ideal] [--set NAME=VALUE ...]
//              [--rate HZ] [--max-time S] [--sample S] [--out FILE|-]`
// The planning preview of the GUI, as JSON (README "Planning preview"): the sequence is dry-run
// on the rig's simulated twin with the rig file's parameters, the sequence's "set" and --set
// (core/session/dry_run.h), nothing recorded.
//   ecp750   the loops: core/session/ecp_loop_plan.h (toJson) — loop, a, b, eta_start,
//            predicted_delta (a F(b)), eta_formula, eta (predicted after the loop), t_start,
//            duration; --model ideal sets the friction of axes 1, 2, 4 to zero.
//   picosat  the momentum path: core/session/momentum_path_plan.h (toJson) — min_margin (N*m*s,
//            the least sing_dist along the path), min_margin_t, min_margin_H, max_command_error,
//            path [{t, H, H_cmd, margin}] every --sample s.
// Printed to stdout unless --out FILE. Exit status per app/cli/command.h: 0, or 2 for bad input
// (unknown rig, a sequence for another rig, a bad --set or --model). Thread: the CLI thread.

#include "app/cli/command.h"

namespace cmg::app {
void addPlanCommand(CLI::App& root, CommandContext& context);
}
