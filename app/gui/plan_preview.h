// SPDX-License-Identifier: MIT
#pragma once
// The ECP planning preview in the window (issue 15 §3): with a phase-loop sequence loaded, the
// loops the run will make — computed by a dry run on the simulated twin (core/session/
// ecp_loop_plan.h, on a worker thread: a multi-loop plan is ~10^5 simulated ticks) — drawn on the
// base-space plot (every rectangle, dashed, each labelled with the eta predicted after it) and
// listed in the Plan panel (widgets/plan_table.h) before Start; during and after the run the
// loops the run achieved (ecp750::LoopTracker over the telemetry) beside the planned ones.
//
// The plan is recomputed when the sequence, a parameter (between runs) or the panel's model
// changes; a request while one is computing restarts it once that one is done. While a run is
// live the base-space plot shows the controller's current rectangle (gp.a, gp.b), as before.
//
// Thread: GUI thread; the worker only runs the dry run on copies (registry, file name).

#include <cstddef>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <QObject>
#include <QString>
#include <QTimer>

#include "core/rigs/ecp750/loop_plan.h"
#include "core/session/ecp_loop_plan.h"

namespace cmg::widgets {
class PlanTable;
class PlotTabs;
}  // namespace cmg::widgets

namespace cmg::app {

class RunController;

class PlanPreview : public QObject {
  Q_OBJECT
 public:
  PlanPreview(RunController* run, widgets::PlotTabs* plots, widgets::PlanTable* table,
              QObject* parent = nullptr);
  ~PlanPreview() override;

  /// Recomputes the plan if the rig, sequence, parameters or model differ from the shown plan's
  /// (and no run is live). Cheap when nothing changed.
  void refresh();
  /// A new run was armed: the achieved loops start over; then refresh().
  void armed();
  /// Once per GUI frame: achieved loops from the new telemetry, the base-space plot.
  void frame();
  /// The base-space plot's reference and labels (also before any frame).
  void updateBaseSpace();

  /// The plan shown, or nullptr (none yet, computing, or not an ECP sequence).
  const core::EcpLoopPlan* plan() const { return plan_ ? &*plan_ : nullptr; }
  bool computing() const { return pending_.valid(); }
  const std::vector<core::ecp750::LoopRecord>& achieved() const { return tracker_.loops(); }

 Q_SIGNALS:
  /// A plan (or the reason there is none) is shown.
  void planned();

 private:
  struct Key {
    std::string sequence;
    std::vector<double> values;
    int model = 0;
    double rateHz = 0.0;
    bool operator==(const Key& o) const {
      return sequence == o.sequence && values == o.values && model == o.model && rateHz == o.rateHz;
    }
  };
  std::optional<Key> wantedKey() const;
  void start(const Key& key);
  void poll();
  void show();
  void feedAchieved();

  RunController* run_;
  widgets::PlotTabs* plots_;
  widgets::PlanTable* table_;
  QTimer poll_;
  std::future<core::EcpLoopPlan> pending_;
  Key startedKey_;  // what the running (or last) dry run plans
  std::optional<Key> shownKey_;
  std::optional<core::EcpLoopPlan> plan_;
  QString error_;
  // Achieved loops: the tracker reads a small frame of the seven signals it needs.
  core::ecp750::LoopTracker tracker_;
  std::vector<std::size_t> channels_;  // buffer channel of each tracker signal
  std::vector<double> row_;
  std::size_t seen_ = 0;  // buffer totalAppended() already fed to the tracker
};

}  // namespace cmg::app
