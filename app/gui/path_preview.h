// SPDX-License-Identifier: MIT
#pragma once
// The picosat planning preview in the window (issue 15 §3): with a sequence loaded, the momentum
// path the cluster will take (a dry run on the simulated twin, core/session/
// momentum_path_plan.h, on a worker thread) drawn in the Envelope 3D tab with its least margin
// to a singular surface (EnvelopePanel::setPlannedPath). Recomputed when the sequence or a
// parameter changes between runs; kept as planned while a run goes.
//
// Thread: GUI thread; the worker only runs the dry run on copies (registry, file name).

#include <future>
#include <optional>
#include <string>
#include <vector>

#include <QObject>
#include <QString>
#include <QTimer>

#include "core/session/momentum_path_plan.h"

namespace cmg::widgets {
class EnvelopePanel;
}

namespace cmg::app {

class RunController;

class PathPreview : public QObject {
  Q_OBJECT
 public:
  PathPreview(RunController* run, widgets::EnvelopePanel* panel, QObject* parent = nullptr);
  ~PathPreview() override;

  /// Recomputes when the rig is the picosat and the sequence or parameters changed (no run live).
  void refresh();
  const core::MomentumPathPlan* plan() const { return plan_ ? &*plan_ : nullptr; }
  bool computing() const { return pending_.valid(); }

 Q_SIGNALS:
  void planned();

 private:
  struct Key {
    std::string sequence;
    std::vector<double> values;
    double rateHz = 0.0;
    bool operator==(const Key& o) const {
      return sequence == o.sequence && values == o.values && rateHz == o.rateHz;
    }
  };
  std::optional<Key> wantedKey() const;
  void start(const Key& key);
  void poll();

  RunController* run_;
  widgets::EnvelopePanel* panel_;
  QTimer poll_;
  std::future<core::MomentumPathPlan> pending_;
  Key startedKey_;
  std::optional<Key> shownKey_;
  std::optional<core::MomentumPathPlan> plan_;
};

}  // namespace cmg::app
