// SPDX-License-Identifier: MIT
#include "app/gui/path_preview.h"

#include <atomic>
#include <chrono>

#include <QVector3D>

#include "app/gui/run_controller.h"
#include "widgets/envelope_panel.h"

namespace cmg::app {
namespace {
std::atomic<bool> gCancel{false};  // set by a closing window: the worker ends at its next check
}  // namespace

PathPreview::PathPreview(RunController* run, widgets::EnvelopePanel* panel, QObject* parent)
    : QObject(parent), run_(run), panel_(panel) {
  poll_.setInterval(40);
  connect(&poll_, &QTimer::timeout, this, &PathPreview::poll);
}

PathPreview::~PathPreview() {
  if (pending_.valid()) {
    gCancel = true;
    pending_.wait();
    gCancel = false;
  }
}

std::optional<PathPreview::Key> PathPreview::wantedKey() const {
  if (run_->rig() != QLatin1String("picosat") || !run_->sequence()) return std::nullopt;
  return Key{run_->sequence()->file, run_->parameters()->values(), run_->rateHz()};
}

void PathPreview::refresh() {
  const std::optional<Key> key = wantedKey();
  if (!key) {
    plan_.reset();
    shownKey_.reset();
    if (run_->rig() == QLatin1String("picosat"))
      panel_->setPlannedPath({}, 0.0, {}, 0.0, tr("planned path: load a sequence to see it"));
    return;
  }
  if (run_->runLive() || pending_.valid()) return;  // poll() picks up a change made meanwhile
  if (shownKey_ && *shownKey_ == *key) return;
  start(*key);
}

void PathPreview::start(const Key& key) {
  startedKey_ = key;
  const core::ParameterRegistry params = *run_->parameters();
  const std::string file = key.sequence;
  const double rate = key.rateHz;
  pending_ = std::async(std::launch::async, [params, file, rate] {
    return core::planMomentumPath(params, file, rate, 600.0, 0.05, &gCancel);
  });
  panel_->setPlannedPath({}, 0.0, {}, 0.0,
                         tr("planned path: computing (dry run on the simulated rig)…"));
  poll_.start();
}

void PathPreview::poll() {
  if (!pending_.valid() || pending_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
    return;
  poll_.stop();
  QString error;
  std::optional<core::MomentumPathPlan> result;
  try {
    result = pending_.get();
  } catch (const std::exception& e) {
    error = QString::fromUtf8(e.what());
  }
  const std::optional<Key> key = wantedKey();
  if (key && !(*key == startedKey_) && !run_->runLive()) {
    start(*key);
    return;
  }
  plan_ = result;
  shownKey_ = startedKey_;
  if (!plan_) {
    panel_->setPlannedPath({}, 0.0, {}, 0.0, tr("planned path: none (%1)").arg(error));
  } else {
    std::vector<QVector3D> path;
    path.reserve(plan_->samples.size());
    for (const auto& s : plan_->samples)
      path.emplace_back(static_cast<float>(s.H[0]), static_cast<float>(s.H[1]),
                        static_cast<float>(s.H[2]));
    const auto& c = plan_->closest;
    QString note;
    if (plan_->faulted) note = tr("the dry run tripped a limit");
    if (plan_->timedOut) note = tr("the dry run gave up after 600 s");
    panel_->setPlannedPath(path, c.margin,
                           QVector3D(static_cast<float>(c.H[0]), static_cast<float>(c.H[1]),
                                     static_cast<float>(c.H[2])),
                           c.t, note);
  }
  Q_EMIT planned();
}

}  // namespace cmg::app
