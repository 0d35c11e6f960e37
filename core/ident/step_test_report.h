// SPDX-License-Identifier: MIT
#pragma once
// Everything `cmglab ident` reports on one step test, as one value: the step-response metrics,
// Broida's and the least-squares FOPDT fit, the Chien–Hrones–Reswick table, and — for an
// integrating (position) plant — the integrating model, its SIMC position PI and the CHR
// regulation rows of its reaction curve. The CLI prints toJson() of it; the GUI's "Identify &
// tune" panel shows the same value, so the two cannot disagree on the same data.
//
// Integrating plants (`integrating = true`: a position recorded while its velocity command
// steps): metrics, Broida, the least-squares FOPDT and `chr` describe the velocity record
// (differentiate() over ±max(1, n/200) samples), as they always did in the CLI; the position
// loop is designed from the integrating model:
//  - SIMC PI (integrating_fit.h), and
//  - CHR from the reaction curve: CHR (1952) state their regulation rows through the slope R of
//    the step response and its apparent dead time only (a = R·L_app, Ti and Td multiples of
//    L_app), which is why they apply to integrating plants as well; for the position response
//    of a velocity step R = Kv (per unit of the step) and L_app = L + T (where the late ramp's
//    asymptote crosses the initial level). The tracking rows need the time constant of a
//    self-regulating plant, which an integrating plant does not have: there are none.
//
// Units as in the functions used (s for times; gains in u per y). Thread: any; pure functions.
// Errors: InputError from the fits (no step, no ramp, never reaches 40 %, ...) — nothing
// partial is returned; a CHR table that cannot be formed (no dead time) is reported in
// `chrError` instead.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/ident/chr_tuning.h"
#include "core/ident/fopdt_fit.h"
#include "core/ident/integrating_fit.h"
#include "core/ident/step_metrics.h"

namespace cmg::core {

struct StepTestReport {
  bool integrating = false;
  std::size_t samples = 0;    ///< samples of the record identified (the position record)
  StepMetrics metrics;        ///< of the record, or of the velocity record when integrating
  FopdtFit leastSquares;      ///< .start is Broida's fit
  std::vector<ChrEntry> chr;  ///< the 12 CHR entries from the least-squares model
  std::string chrError;       ///< why there are none ("" when there are)

  // ---- integrating plants only ----
  IntegratingFit integratingFit;
  PositionPiGains positionPi;         ///< SIMC, τc = θ = L + T
  double reactionSlope = 0.0;         ///< R = Kv, y/s per unit u
  double apparentDelay = 0.0;         ///< L_app = L + T, s
  std::vector<ChrEntry> chrReaction;  ///< the 6 regulation rows (P/PI/PID × 0/20 %)
  std::string chrReactionError;
};

/// The velocity record the CLI identifies for an integrating plant (window max(1, n/200)).
StepData velocityRecord(const StepData& position);

/// CHR regulation rows (0/20 % × P/PI/PID, in that order) from a reaction curve: slope R of the
/// output per unit of input step and apparent dead time lApp > 0. Throws InputError like
/// chrGains() for R == 0 or lApp <= 0.
std::vector<ChrEntry> chrRegulationFromReactionCurve(double R, double lApp);

/// Identifies `data` (its source names it in errors). Throws InputError (see above).
StepTestReport identifyStepTest(const StepData& data, bool integrating);

/// The CLI's JSON (app/cli/ident_command.h documents the keys; `source` is not included).
nlohmann::json toJson(const StepTestReport& report);

}  // namespace cmg::core
