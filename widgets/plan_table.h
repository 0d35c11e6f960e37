// SPDX-License-Identifier: MIT
#pragma once
// The "Plan" panel of the planning preview (issue 15 §3): before Start, one row per planned ECP
// geometric-phase loop — loop, a, b (rad), the eta predicted after it (rad) and its predicted
// duration (s) — from the model chosen in the panel (the shipped friction model or the ideal,
// frictionless plant); after the run the achieved eta and duration beside each planned loop
// (and rows for loops the run made beyond the plan). A summary line says what the plan is of,
// or why there is none. The panel only shows and asks: the app computes the plan
// (app/gui/plan_preview.h, core/session/ecp_loop_plan.h).
//
// Thread: GUI thread.

#include <cmath>
#include <limits>

#include <QString>
#include <QVector>
#include <QWidget>

class QComboBox;
class QLabel;
class QTableWidget;

namespace cmg::widgets {

/// One loop (SI): what was planned, or what the run achieved.
struct PlanLoopRow {
  int loop = 0;
  double a = 0.0;         ///< rad
  double b = 0.0;         ///< rad
  double eta = 0.0;       ///< eta after the loop, rad
  double duration = 0.0;  ///< s
};

class PlanTable : public QWidget {
  Q_OBJECT
 public:
  /// Column order of table().
  enum Column : int {
    kLoop = 0,
    kA,
    kB,
    kPredictedEta,
    kPredictedDuration,
    kAchievedEta,
    kAchievedDuration,
    kColumns
  };
  /// Order of the model selector (0: shipped friction model, 1: ideal).
  enum Model : int { kFriction = 0, kIdeal = 1 };

  explicit PlanTable(QWidget* parent = nullptr);

  /// The planned loops (replaces the rows; the achieved columns are cleared) and the summary.
  void setPlan(const QVector<PlanLoopRow>& planned, const QString& summary);
  /// The loops the run achieved so far, beside the planned ones (row by loop number).
  void setAchieved(const QVector<PlanLoopRow>& achieved);
  /// No plan: rows cleared, `text` as the summary ("computing…", "no loops in this sequence").
  void setMessage(const QString& text);

  int model() const;
  void setModel(int model);
  QString summary() const;
  QTableWidget* table() const { return table_; }
  int plannedCount() const { return planned_.size(); }
  int achievedCount() const { return achieved_.size(); }

 Q_SIGNALS:
  /// The user picked another model: the plan must be recomputed.
  void modelChanged(int model);

 private:
  void rebuild();

  QComboBox* model_;
  QLabel* summary_;
  QTableWidget* table_;
  QVector<PlanLoopRow> planned_, achieved_;
};

}  // namespace cmg::widgets
