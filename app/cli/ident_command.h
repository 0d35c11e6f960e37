// SPDX-License-Identifier: MIT
#pragma once
// `cmglab ident --step FILE.csv [--time-col NAME] [--input-col NAME] [--output-col NAME]
//               [--integrating] [--summary FILE|-]`
// Identifies a step test (core/ident): prints one JSON object with
//   metrics        step-response metrics (gain, delay_s, rise_time_s, time63_s, response_time_s,
//                  overshoot_pct, max_error, static_error, step levels)
//   broida         {K, T, L, t1, t2, valid}         (gain, time constant s, dead time s)
//   least_squares  {K, T, L, rms, iterations, converged}
//   chr            Chien–Hrones–Reswick table from the least-squares model ({a, entries: [...]},
//                  or {error} when the model has no dead time)
//   integrating    with --integrating (a position record from a velocity-command step): the
//                  integrating model {Kv, T, L, rms}, the SIMC position PI {Kc, Ti, b, tau_c}
//                  and `chr` {model "reaction_curve", slope, apparent_delay_s, a, entries: the
//                  six CHR regulation rows} for the position loop (core/ident/step_test_report.h);
//                  metrics/broida/least_squares/chr then describe the differentiated (velocity)
//                  record.
// Default columns t, u, y. Bad CSV → InputError "FILE:LINE: column 'NAME': ..." (exit 2).
// --summary FILE writes the JSON there instead of stdout ("-": stdout).

#include "app/cli/command.h"

namespace cmg::app {
void addIdentCommand(CLI::App& root, CommandContext& context);
}
