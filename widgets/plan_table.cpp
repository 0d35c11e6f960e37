// SPDX-License-Identifier: MIT
#include "widgets/plan_table.h"

#include <algorithm>

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

namespace cmg::widgets {

PlanTable::PlanTable(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* top = new QHBoxLayout;
  auto* label = new QLabel(tr("Predict with:"), this);
  model_ = new QComboBox(this);
  model_->setObjectName("planModel");
  model_->setAccessibleName(tr("Plan model"));
  model_->addItem(tr("shipped friction model"));
  model_->addItem(tr("ideal (no friction)"));
  model_->setToolTip(
      tr("Friction: a dry run of the sequence on the simulated rig with the current parameters "
         "(the loops are re-planned from the η each one leaves). Ideal: the same without "
         "friction — the geometric-phase formula Δη = a·F(b)."));
  label->setBuddy(model_);
  top->addWidget(label);
  top->addWidget(model_);
  summary_ = new QLabel(this);
  summary_->setObjectName("planSummary");
  summary_->setWordWrap(true);
  top->addWidget(summary_, 1);
  layout->addLayout(top);
  table_ = new QTableWidget(0, kColumns, this);
  table_->setObjectName("planTable");
  table_->setAccessibleName(tr("Planned loops"));
  table_->setHorizontalHeaderLabels({tr("Loop"), tr("a [rad]"), tr("b [rad]"),
                                     tr("predicted η [rad]"), tr("predicted duration [s]"),
                                     tr("achieved η [rad]"), tr("achieved duration [s]")});
  table_->verticalHeader()->setVisible(false);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  layout->addWidget(table_, 1);
  connect(model_, qOverload<int>(&QComboBox::activated), this, &PlanTable::modelChanged);
}

void PlanTable::setPlan(const QVector<PlanLoopRow>& planned, const QString& summary) {
  planned_ = planned;
  achieved_.clear();
  summary_->setText(summary);
  rebuild();
}

void PlanTable::setAchieved(const QVector<PlanLoopRow>& achieved) {
  if (achieved.size() == achieved_.size()) return;  // nothing new (called every frame)
  achieved_ = achieved;
  rebuild();
}

void PlanTable::setMessage(const QString& text) {
  planned_.clear();
  achieved_.clear();
  summary_->setText(text);
  rebuild();
}

int PlanTable::model() const {
  return model_->currentIndex();
}

void PlanTable::setModel(int model) {
  if (model == model_->currentIndex()) return;
  model_->setCurrentIndex(model);
  Q_EMIT modelChanged(model);
}

QString PlanTable::summary() const {
  return summary_->text();
}

void PlanTable::rebuild() {
  const int rows = std::max(planned_.size(), achieved_.size());
  table_->setRowCount(rows);
  auto put = [this](int row, int col, const QString& text) {
    auto* item = new QTableWidgetItem(text);
    item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    table_->setItem(row, col, item);
  };
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < kColumns; ++c) put(r, c, QStringLiteral("—"));
    const PlanLoopRow* p = r < planned_.size() ? &planned_[r] : nullptr;
    const PlanLoopRow* a = r < achieved_.size() ? &achieved_[r] : nullptr;
    const PlanLoopRow* any = p ? p : a;
    put(r, kLoop, QString::number(any->loop));
    // a and b as planned; a loop beyond the plan shows the controller's own choice.
    put(r, kA, QString::number(any->a, 'f', 3));
    put(r, kB, QString::number(any->b, 'f', 3));
    if (p) {
      put(r, kPredictedEta, QString::number(p->eta, 'f', 4));
      put(r, kPredictedDuration, QString::number(p->duration, 'f', 2));
    }
    if (a) {
      put(r, kAchievedEta, QString::number(a->eta, 'f', 4));
      put(r, kAchievedDuration, QString::number(a->duration, 'f', 2));
    }
  }
}

}  // namespace cmg::widgets
