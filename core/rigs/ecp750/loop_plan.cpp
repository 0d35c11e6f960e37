// SPDX-License-Identifier: MIT
#include "core/rigs/ecp750/loop_plan.h"

#include <cmath>
#include <string>

namespace cmg::core::ecp750 {

bool LoopTracker::bind(const SignalLayout& layout) {
  const auto leg = layout.find("gp.leg"), count = layout.find("gp.loops"), a = layout.find("gp.a"),
             b = layout.find("gp.b"), e0 = layout.find("gp.eta_start"),
             p = layout.find("gp.predicted_dq4"), q4 = layout.find("q4");
  bound_ = leg && count && a && b && e0 && p && q4;
  if (bound_) {
    leg_ = *leg;
    count_ = *count;
    a_ = *a;
    b_ = *b;
    etaStart_ = *e0;
    predicted_ = *p;
    q4_ = *q4;
  }
  reset();
  return bound_;
}

void LoopTracker::reset() {
  first_ = true;
  lastLeg_ = lastCount_ = 0.0;
  open_.reset();
  loops_.clear();
}

void LoopTracker::observe(double t, const double* s) {
  if (!bound_) return;
  const double leg = s[leg_], count = s[count_];
  if (first_) {
    // A stream that starts mid-run (the GUI's buffer after a wrap) counts loops from here on.
    lastCount_ = count;
    first_ = false;
  }
  if (count > lastCount_ && open_) {
    LoopRecord r = *open_;
    r.etaEnd = s[q4_];
    r.tEnd = t;
    r.loop = static_cast<int>(loops_.size()) + 1;
    loops_.push_back(r);
    open_.reset();
  }
  // gp.leg is 1..4 on a leg, else 0: a new loop starts whenever leg 1 begins (a loop that is
  // aborted before it settles is replaced by the next one; only settled loops are reported).
  if (std::lround(leg) == 1 && std::lround(lastLeg_) != 1) {
    LoopRecord r;
    r.a = s[a_];
    r.b = s[b_];
    r.etaStart = s[etaStart_];
    r.predictedDelta = s[predicted_];
    r.tStart = t;
    open_ = r;
  }
  lastLeg_ = leg;
  lastCount_ = count;
}

ParameterRegistry idealParameters(const ParameterRegistry& params) {
  ParameterRegistry ideal = params;
  for (const char* axis : {"axis1", "axis2", "axis4"})
    for (const char* kind : {"coulomb", "viscous"}) {
      const std::string name = std::string("plant.friction.") + axis + "." + kind;
      if (const auto i = ideal.find(name)) ideal.set(*i, 0.0);
    }
  return ideal;
}

}  // namespace cmg::core::ecp750
