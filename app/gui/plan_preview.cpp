// SPDX-License-Identifier: MIT
#include "app/gui/plan_preview.h"

#include <atomic>
#include <chrono>
#include <cmath>

#include <QPolygonF>
#include <QStringList>

#include "app/gui/rig_views.h"
#include "app/gui/run_controller.h"
#include "widgets/plan_table.h"
#include "widgets/plot_tabs.h"
#include "widgets/xy_plot.h"

namespace cmg::app {
namespace {

// One flag per process: set by the last preview's destructor so that its worker (if any) ends
// at its next check instead of finishing a dry run nobody will read.
std::atomic<bool> gCancel{false};

widgets::PlanLoopRow rowOf(const core::ecp750::LoopRecord& l) {
  return {l.loop, l.a, l.b, l.etaEnd, l.duration()};
}

const char* kTrackedSignals[] = {"gp.leg",       "gp.loops",         "gp.a", "gp.b",
                                 "gp.eta_start", "gp.predicted_dq4", "q4"};

}  // namespace

PlanPreview::PlanPreview(RunController* run, widgets::PlotTabs* plots, widgets::PlanTable* table,
                         QObject* parent)
    : QObject(parent), run_(run), plots_(plots), table_(table) {
  poll_.setInterval(40);
  connect(&poll_, &QTimer::timeout, this, &PlanPreview::poll);
  connect(table_, &widgets::PlanTable::modelChanged, this, [this](int) { refresh(); });
}

PlanPreview::~PlanPreview() {
  if (pending_.valid()) {
    gCancel = true;
    pending_.wait();
    gCancel = false;
  }
}

std::optional<PlanPreview::Key> PlanPreview::wantedKey() const {
  if (run_->rig() != QLatin1String("ecp750") || !run_->sequence()) return std::nullopt;
  Key k;
  k.sequence = run_->sequence()->file;
  k.values = run_->parameters()->values();
  k.model = table_->model();
  k.rateHz = run_->rateHz();
  return k;
}

void PlanPreview::refresh() {
  const std::optional<Key> key = wantedKey();
  if (!key) {
    plan_.reset();
    shownKey_.reset();
    table_->setMessage(run_->rig() == QLatin1String("ecp750")
                           ? tr("Load a phase-loop sequence to see its plan.")
                           : tr("The loop plan is for the ECP 750 rig."));
    updateBaseSpace();
    return;
  }
  // The plan is of what Start will do: while a run goes it stays as it was at Start.
  if (run_->runLive()) return;
  if (pending_.valid()) return;  // poll() restarts it if the request has changed meanwhile
  if (shownKey_ && *shownKey_ == *key) return;
  start(*key);
}

void PlanPreview::start(const Key& key) {
  const core::ParameterRegistry params = *run_->parameters();
  const core::PlanModel model =
      key.model == widgets::PlanTable::kIdeal ? core::PlanModel::Ideal : core::PlanModel::Friction;
  const std::string file = key.sequence;
  const double rate = key.rateHz;
  pending_ = std::async(std::launch::async, [params, file, model, rate] {
    return core::planEcpLoops(params, file, model, rate, 600.0, &gCancel);
  });
  startedKey_ = key;
  table_->setMessage(tr("computing the plan (dry run on the simulated rig)…"));
  poll_.start();
}

void PlanPreview::poll() {
  if (!pending_.valid() || pending_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
    return;
  poll_.stop();
  error_.clear();
  std::optional<core::EcpLoopPlan> result;
  try {
    result = pending_.get();
  } catch (const std::exception& e) {
    error_ = QString::fromUtf8(e.what());
  }
  // A newer request came in meanwhile (another edit, another model): that one is what counts.
  const std::optional<Key> key = wantedKey();
  if (key && !(*key == startedKey_) && !run_->runLive()) {
    start(*key);
    return;
  }
  plan_ = result;
  shownKey_ = startedKey_;
  show();
}

void PlanPreview::show() {
  if (!plan_) {
    table_->setMessage(tr("no plan: %1").arg(error_));
  } else if (plan_->loops.empty()) {
    table_->setMessage(
        tr("This sequence makes no phase loop (η stays %1 rad).").arg(plan_->etaFinal, 0, 'f', 3));
  } else {
    QVector<widgets::PlanLoopRow> rows;
    for (const auto& l : plan_->loops) rows << rowOf(l);
    QString summary = tr("%n loop(s), η %1 → %2 rad in %3 s (%4)", "", rows.size())
                          .arg(plan_->eta0, 0, 'f', 3)
                          .arg(plan_->etaFinal, 0, 'f', 4)
                          .arg(plan_->totalTime, 0, 'f', 1)
                          .arg(plan_->model == core::PlanModel::Ideal ? tr("ideal, no friction")
                                                                      : tr("shipped friction"));
    if (plan_->faulted) summary += tr("; the dry run tripped a limit");
    if (plan_->timedOut) summary += tr("; the dry run gave up after 600 s");
    table_->setPlan(rows, summary);
    feedAchieved();
  }
  updateBaseSpace();
  Q_EMIT planned();
}

void PlanPreview::armed() {
  channels_.clear();
  core::SignalLayout small;
  for (const char* name : kTrackedSignals) {
    const auto i = run_->layout().find(name);
    if (!i) {
      channels_.clear();
      break;
    }
    channels_.push_back(*i);
    small.add(name, "", "");
  }
  tracker_.bind(small);  // false (tracks nothing) on another rig
  row_.assign(channels_.size(), 0.0);
  seen_ = run_->buffer() ? run_->buffer()->totalAppended() : 0;
  if (plan_) show();  // the achieved columns start over
  refresh();
}

void PlanPreview::feedAchieved() {
  const widgets::TelemetryBuffer* buffer = run_->buffer();
  if (!buffer || channels_.empty()) return;
  const std::size_t total = buffer->totalAppended();
  if (total < seen_) seen_ = 0;  // a new buffer
  const std::size_t fresh = total - seen_;
  const std::size_t first = fresh >= buffer->size() ? 0 : buffer->size() - fresh;
  for (std::size_t i = first; i < buffer->size(); ++i) {
    for (std::size_t c = 0; c < channels_.size(); ++c) row_[c] = buffer->value(channels_[c], i);
    tracker_.observe(buffer->time(i), row_.data());
  }
  seen_ = total;
  QVector<widgets::PlanLoopRow> rows;
  for (const auto& l : tracker_.loops()) rows << rowOf(l);
  if (plan_ && !rows.isEmpty()) table_->setAchieved(rows);
}

void PlanPreview::frame() {
  if (run_->rig() != QLatin1String("ecp750")) return;
  feedAchieved();
  updateBaseSpace();
}

void PlanPreview::updateBaseSpace() {
  widgets::XyPlot* base = plots_->xyPlot(PlotTitles::tr(kBaseSpaceTab));
  if (!base) return;
  QVector<QPointF> at;
  QStringList texts;
  QPolygonF loops;
  if (plan_ && !plan_->loops.empty()) {
    // Every rectangle starts and ends at the origin: one path holds them all.
    loops << QPointF(0, 0);
    for (const auto& l : plan_->loops) {
      loops << QPointF(l.a, 0) << QPointF(l.a, l.b) << QPointF(0, l.b) << QPointF(0, 0);
      // Staggered down the rectangles' common top edge: small late loops would overprint.
      at << QPointF(l.a, l.b * (1.0 - 0.09 * (l.loop - 1)));
      texts << tr("%1: η → %2").arg(l.loop).arg(l.etaEnd, 0, 'f', 3);
    }
  }
  base->setAnnotations(at, texts);
  if (run_->runLive() && run_->buffer()) {
    const QPolygonF live = ecpLivePlan(run_->layout(), *run_->buffer());
    if (!live.isEmpty()) {
      base->setReference(live, tr("plan (controller)"));
      return;
    }
  }
  if (!loops.isEmpty()) {
    base->setReference(
        loops,
        tr("planned loops (%1)")
            .arg(plan_->model == core::PlanModel::Ideal ? tr("ideal") : tr("friction model")));
    return;
  }
  // Until the dry run is done: the rectangle that removes the η the run starts from.
  double eta = NAN;
  if (const core::Sequence* s = run_->sequence())
    for (const auto& iv : s->initial)
      if (iv.name == "q4" && iv.value.is_number()) eta = iv.value.get<double>();
  const auto q4 = run_->layout().find("q4");
  if (std::isnan(eta) && q4 && run_->buffer() && !run_->buffer()->empty())
    eta = run_->buffer()->value(*q4, run_->buffer()->size() - 1);
  if (std::isnan(eta)) eta = M_PI;
  base->setReference(ecpPlannedLoop(*run_->parameters(), eta),
                     tr("planned loop (η = %1 rad)").arg(eta, 0, 'f', 3));
}

}  // namespace cmg::app
