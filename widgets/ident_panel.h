// SPDX-License-Identifier: MIT
#pragma once
// The "Identify & tune" panel: a view of the step-test workflow (the logic lives in
// app/gui/ident_controller.h, which drives the run and fills this panel).
//
//  1. Step test — unit, step amplitude, which record to fit (the device's measurement or the
//     lockstep twin's), "Run step test" (and "Fit selected run" for a step test recorded
//     earlier), a progress bar and a status line (red when the data could not be fitted, with
//     the reason).
//  2. Fit — the identified model(s) in numbers (integrating model; Broida and least-squares
//     FOPDT), the CLI command that prints the same, and two plots: the measurement with the
//     fitted model over it (for an integrating plant: the position with the integrating model,
//     and the velocity record with Broida's and the least-squares FOPDT).
//  3. Suggestions — SIMC (integrating plants) and Chien–Hrones–Reswick rows (P/PI/PID, 0/20 %
//     overshoot, regulation/tracking where the plant has them) with Kc, Ti, Td, b; rows the
//     target loop cannot take (a PID row for a PI loop) are greyed with the reason; "Apply" asks
//     for the selected row (applyRequested()).
//  4. Closed loop — position-step amplitude, "Run position step", and the seed's Table 4: max
//     error, static error, response time and delay of the twin and of the device, and their
//     difference.
//
// Units: gains as the report gives them (Kc in u per y, Ti and Td in s; Ti = +inf: no integral
// action); Table 4 shows the errors in degrees (as the seed) and keeps rad in Qt::UserRole.
// Thread: GUI thread. Uses core/ident types and pure functions only.

#include <optional>

#include <QString>
#include <QVector>
#include <QWidget>

#include "core/ident/step_test_report.h"

class QBoxLayout;
class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTableWidget;
class QwtPlot;

namespace cmg::widgets {

/// One tuning the panel offers (a row of the suggestions table).
struct IdentSuggestion {
  QString design;           ///< "SIMC", "CHR reaction curve", "CHR"
  QString objective;        ///< "regulation", "tracking", or "set-point" (SIMC)
  int overshootPct = -1;    ///< 0 or 20; -1: not a CHR row
  QString type;             ///< "P", "PI", "PID"
  double Kc = 0.0;          ///< u per y
  double Ti = 0.0;          ///< s, +inf: no integral action
  double Td = 0.0;          ///< s
  std::optional<double> b;  ///< set-point weight the design prescribes (SIMC: 0)
  bool applicable = true;
  QString why;  ///< why not applicable
};

/// The seed's Table 4 for one record: nullopt with `note` when it could not be computed.
struct LoopMetricsColumn {
  QString label;  ///< "Twin (simulation)", "Device (tcp://...)"
  std::optional<core::StepMetrics> metrics;
  QString note;
};

class IdentPanel : public QWidget {
  Q_OBJECT
 public:
  explicit IdentPanel(QWidget* parent = nullptr);

  struct Setup {
    int units = 1;
    QString stepUnit, positionUnit;
    double stepDefault = 1.0, stepMax = 10.0;
    double positionDefault = 0.2, positionMax = 1.0;
    QString loopName;  ///< "gimbal PI (gimbal_loop)"
    bool hasIntegral = true, hasDerivative = false;
  };
  /// A rig with a step test: enables everything, clears old results.
  void setup(const Setup& s);
  /// A rig without one: everything disabled, `why` shown.
  void setUnavailable(const QString& why);
  /// Whether the armed run has a lockstep twin (the "twin" record can be fitted).
  void setTwinAvailable(bool available);

  int unit() const;
  bool fitTwin() const;
  double stepAmplitude() const;
  double positionAmplitude() const;
  void setStepAmplitude(double v);
  void setPositionAmplitude(double v);
  void setUnit(int unit);

  /// A run of the panel is going: buttons that would start another are disabled.
  void setBusy(const QString& text, double fraction);
  void setIdle(const QString& text, bool error = false);
  QString statusText() const;
  bool statusIsError() const;

  /// Shows a fitted step test. `record` is the data the report was computed from (the position
  /// record for an integrating plant); `cli` the command line that prints the same JSON.
  void showIdentification(const core::StepTestReport& report, const core::StepData& record,
                          const QString& cli);
  /// The data could not be fitted: results cleared, the reason shown in red.
  void showRefusal(const QString& reason);
  bool hasIdentification() const { return has_; }

  const QVector<IdentSuggestion>& suggestions() const { return suggestions_; }
  int selectedSuggestion() const;
  void selectSuggestion(int row);
  /// The last Apply's outcome (a refusal in red).
  void setApplied(const QString& text, bool error);
  QString appliedText() const;

  void showLoopMetrics(const LoopMetricsColumn& twin, const LoopMetricsColumn& device);

  // For tests and screenshots.
  QPushButton* stepTestButton() const { return stepButton_; }
  QPushButton* fitRunButton() const { return fitRunButton_; }
  QPushButton* applyButton() const { return applyButton_; }
  QPushButton* positionStepButton() const { return positionButton_; }
  QTableWidget* suggestionTable() const { return suggestionTable_; }
  QTableWidget* loopMetricsTable() const { return metricsTable_; }
  QComboBox* unitBox() const { return unitBox_; }
  QComboBox* sourceBox() const { return sourceBox_; }
  QDoubleSpinBox* stepAmplitudeBox() const { return stepAmp_; }
  QProgressBar* progress() const { return progress_; }
  QwtPlot* outputPlot() const { return outputPlot_; }
  QwtPlot* velocityPlot() const { return velocityPlot_; }

 Q_SIGNALS:
  void stepTestRequested();
  void fitRunRequested();
  /// Unit or record changed: the last step test should be fitted again.
  void refitRequested();
  void applyRequested(int row);
  void positionStepRequested();

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  void clearResults();
  void fillSuggestions(const core::StepTestReport& report);
  void updateApplyButton();
  void plotFits(const core::StepTestReport& report, const core::StepData& record);

  Setup setup_;
  bool available_ = false;
  bool busy_ = false;
  bool has_ = false;
  bool statusError_ = false;
  QVector<IdentSuggestion> suggestions_;
  QComboBox* unitBox_;
  QComboBox* sourceBox_;
  QDoubleSpinBox* stepAmp_;
  QDoubleSpinBox* positionAmp_;
  QPushButton* stepButton_;
  QPushButton* fitRunButton_;
  QPushButton* applyButton_;
  QPushButton* positionButton_;
  QProgressBar* progress_;
  QLabel* status_;
  QLabel* fitText_;
  QLabel* applied_;
  QLabel* metricsNote_;
  QTableWidget* suggestionTable_;
  QTableWidget* metricsTable_;
  QwtPlot* outputPlot_;
  QwtPlot* velocityPlot_;
  QBoxLayout* columns_;  // controls | plots and Table 4, or one above the other when narrow
  QBoxLayout* plotRow_;
};

}  // namespace cmg::widgets
