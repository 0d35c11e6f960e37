#pragma once
// The plot area: tabs of strip charts (several per tab, stacked) and XY plots, with one toolbar
// acting on the current tab — time window, pause/freeze, autoscale, decimation, export PNG/SVG
// and CSV of the visible range. refresh() (once per GUI frame) redraws only the visible tab.
//
// Thread: GUI thread. The buffer and layout passed to setSource() outlive the tabs or are
// replaced by the next setSource().

#include <QPolygonF>
#include <QString>
#include <QStringList>
#include <QVector>
#include <QWidget>

#include "core/signals/signal_layout.h"
#include "widgets/telemetry_buffer.h"

class QCheckBox;
class QDoubleSpinBox;
class QTabWidget;

namespace cmg::widgets {

class StripChart;
class XyPlot;

class PlotTabs : public QWidget {
  Q_OBJECT
 public:
  explicit PlotTabs(QWidget* parent = nullptr);

  /// Points every plot at a new live source; plots keep signals whose names still exist.
  void setSource(const TelemetryBuffer* buffer, const core::SignalLayout* layout);
  /// Removes every tab.
  void clearTabs();

  /// A tab of stacked strip charts, one per entry of `charts` (each a list of signal names).
  QVector<StripChart*> addStripTab(const QString& title, const QVector<QStringList>& charts);
  XyPlot* addXyTab(const QString& title, const QString& x, const QString& y, double trail_s);
  /// A tab showing a panel the caller owns (the 3D envelope view): clearTabs() gives it back
  /// (hidden, parented to this widget) instead of deleting it. The toolbar does not act on it.
  /// `index` < 0 appends.
  void addPanelTab(const QString& title, QWidget* panel, int index = -1);

  /// Every strip chart / XY plot in every tab.
  QVector<StripChart*> stripCharts() const;
  QVector<XyPlot*> xyPlots() const;
  /// The XY plot whose tab is `title`, or nullptr.
  XyPlot* xyPlot(const QString& title) const;
  QTabWidget* tabs() const { return tabs_; }

  /// Adds `name` to the first chart of the current strip tab (the signal picker's action).
  void addToCurrent(const QString& name);
  /// Pauses/unpauses every chart (recording continues).
  void setPaused(bool paused);
  bool paused() const;

  /// Redraws the visible tab. Once per frame.
  void refresh();

  /// Overlay of a recorded run on every strip chart (nullptr clears it).
  void setOverlay(const TelemetryBuffer* buffer, const core::SignalLayout* layout, const QString& label);

  /// Asks for a file (PNG, SVG or CSV of the visible range) and exports the current tab; a
  /// failure is shown in a message box. The toolbar's Export… and File → Export call it.
  void exportWithDialog();

  /// Exports the current tab; chart N of a stacked tab goes to "<base>-N.<suffix>".
  bool exportCurrent(const QString& path, QString* error = nullptr);
  bool exportCurrentCsv(const QString& path, QString* error = nullptr);

 private:
  QVector<StripChart*> chartsIn(int tab) const;
  void applyToolbar();

  QTabWidget* tabs_;
  QDoubleSpinBox* window_;
  QCheckBox* pause_;
  QCheckBox* autoscale_;
  QCheckBox* decimate_;
  QVector<QWidget*> borrowed_;  // panels of addPanelTab(), not owned
  const TelemetryBuffer* buffer_ = nullptr;
  const core::SignalLayout* layout_ = nullptr;
};

}  // namespace cmg::widgets
