// SPDX-License-Identifier: MIT
// The planning preview (issue 15 §3) in the real main window under xvfb-run, driven like a user:
// a preset picked in the sequence panel's list, the plan model picked in the Plan panel, Start
// clicked. ECP: the loops appear on the base-space plot and in the Plan table before Start, and
// after the run the achieved loops stand beside the planned ones.
#include <cmath>

#include <QAbstractItemView>
#include <QComboBox>
#include <QDebug>
#include <QDir>
#include <QDockWidget>
#include <QPushButton>
#include <QTableWidget>
#include <QtTest>

#include "app/gui/path_preview.h"
#include "app/gui/plan_preview.h"
#include "app/gui/plot_presets.h"
#include "app/gui/region_view.h"
#include "app/gui/rig_views.h"
#include "app/gui/run_controller.h"
#include "core/common/resource_paths.h"
#include "core/session/dry_run.h"
#include "core/session/ecp_loop_plan.h"
#include "core/session/momentum_path_plan.h"
#include "gui_test_support.h"
#include "widgets/envelope_panel.h"
#include "widgets/parameter_panel.h"
#include "widgets/plan_table.h"
#include "widgets/plot_tabs.h"
#include "widgets/sequence_panel.h"
#include "widgets/xy_plot.h"

using namespace cmg;

namespace {

void screenshot(QWidget* w, const QString& name) {
  const QString dir = qEnvironmentVariable("CMGLAB_SCREENSHOT_DIR");
  if (dir.isEmpty()) return;
  QDir().mkpath(dir);
  w->grab().save(dir + "/" + name);
}

// Opens the combo's list and clicks the entry whose text is `text` (what a user does).
bool pick(QComboBox* box, const QString& text) {
  const int i = box->findText(text);
  if (i < 0) return false;
  box->showPopup();
  QAbstractItemView* view = box->view();
  const QModelIndex index = view->model()->index(i, 0);
  view->scrollTo(index);
  QTest::mouseClick(view->viewport(), Qt::LeftButton, {}, view->visualRect(index).center());
  return box->currentIndex() == i;
}

double cell(widgets::PlanTable* t, int row, int col) {
  const QTableWidgetItem* item = t->table()->item(row, col);
  return item ? item->text().toDouble() : NAN;
}

}  // namespace

class PlanGuiTest : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(settings_.isValid());
    QVERIFY(runs_.isValid());
    test::isolateSettings(settings_.path());
  }

  void ecpMultiLoopPlanAppearsBeforeStartAndTheRunFillsPlannedVsAchieved() {
    auto w = test::makeWindow(runs_.path(), /*realtime=*/false);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    QVERIFY(pick(w->sequencePanel()->presetBox(), "multi-loop"));
    QTRY_VERIFY(w->run()->sequence() &&
                QString::fromStdString(w->run()->sequence()->file).endsWith("multi-loop.json"));
    widgets::PlanTable* table = w->planTable();
    QTRY_VERIFY_WITH_TIMEOUT(table->plannedCount() > 0, 120000);
    QVERIFY(!w->run()->runLive());  // before Start
    QVERIFY(!w->findChild<QDockWidget*>("planDock")->visibleRegion().isEmpty());
    // The plan is the dry run of the same sequence with the window's parameters.
    const core::EcpLoopPlan expected = core::planEcpLoops(
        *w->run()->parameters(), w->run()->sequence()->file, core::PlanModel::Friction);
    QCOMPARE(table->plannedCount(), static_cast<int>(expected.loops.size()));
    QVERIFY2(table->plannedCount() > 1, "friction must leave a residual for a second loop");
    for (int r = 0; r < table->plannedCount(); ++r) {
      QVERIFY(std::abs(cell(table, r, widgets::PlanTable::kA) - expected.loops[r].a) < 1e-3);
      QVERIFY(std::abs(cell(table, r, widgets::PlanTable::kPredictedEta) -
                       expected.loops[r].etaEnd) < 1e-4);
    }
    // Every planned rectangle on the base-space plot, each labelled with its predicted eta.
    widgets::XyPlot* base = w->plots()->xyPlot(app::PlotTitles::tr(app::kBaseSpaceTab));
    QVERIFY(base);
    QCOMPARE(base->reference().size(), 1 + 4 * table->plannedCount());
    QCOMPARE(base->annotations().size(), table->plannedCount());
    QVERIFY2(base->annotations()[0].startsWith("1: η → "), qPrintable(base->annotations()[0]));
    QCOMPARE(base->reference()[1].x(), expected.loops[0].a);
    for (int i = 0; i < w->plots()->tabs()->count(); ++i)
      if (w->plots()->tabs()->widget(i) == base ||
          w->plots()->tabs()->widget(i)->isAncestorOf(base))
        w->plots()->tabs()->setCurrentIndex(i);
    screenshot(w.get(), "plan-ecp-before-start.png");

    // Start: the run makes the loops; the table gets the achieved ones beside the planned.
    QPushButton* start = w->sequencePanel()->startButton();
    QTRY_VERIFY(start->isEnabled());
    QTest::mouseClick(start, Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(w->run()->runEnded(), 300000);
    QTest::qWait(200);
    QTRY_COMPARE(table->achievedCount(), table->plannedCount());
    for (int r = 0; r < table->plannedCount(); ++r) {
      const double planned = cell(table, r, widgets::PlanTable::kPredictedEta);
      const double achieved = cell(table, r, widgets::PlanTable::kAchievedEta);
      QVERIFY2(
          std::abs(planned - achieved) < 2e-3,
          qPrintable(
              QString("loop %1: planned %2, achieved %3").arg(r + 1).arg(planned).arg(achieved)));
      QVERIFY(cell(table, r, widgets::PlanTable::kAchievedDuration) > 0.5);
    }
    screenshot(w.get(), "plan-ecp-after-run.png");
  }

  void ecpIdealModelPickedInThePlanPanelReplansWithoutFriction() {
    auto w = test::makeWindow(runs_.path(), /*realtime=*/false);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    QVERIFY(pick(w->sequencePanel()->presetBox(), "multi-loop"));
    widgets::PlanTable* table = w->planTable();
    QTRY_VERIFY_WITH_TIMEOUT(table->plannedCount() > 1, 120000);
    auto* model = table->findChild<QComboBox*>("planModel");
    QVERIFY(model);
    QVERIFY(pick(model, model->itemText(widgets::PlanTable::kIdeal)));
    // Without friction the first rectangle removes eta (the formula's a = -eta / F(b)).
    QTRY_VERIFY_WITH_TIMEOUT(!w->planPreview()->computing() && table->plannedCount() == 1, 120000);
    QVERIFY(std::abs(cell(table, 0, widgets::PlanTable::kPredictedEta)) < 0.02);
    QVERIFY(table->summary().contains("ideal"));
    // And a parameter edit between runs replans (friction again, more base friction: more loops).
    QVERIFY(pick(model, model->itemText(widgets::PlanTable::kFriction)));
    QTRY_VERIFY_WITH_TIMEOUT(!w->planPreview()->computing() && table->plannedCount() > 1, 120000);
    const int shipped = table->plannedCount();
    QCOMPARE(w->parameterPanel()->editParameter("plant.friction.axis4.coulomb", "0.012"),
             QString());
    QTRY_VERIFY_WITH_TIMEOUT(!w->planPreview()->computing() && table->plannedCount() > shipped,
                             120000);
  }

  void gyrobikeRegionOnThePhasePortraitFollowsALiveWheelSpeedAndGainEdit() {
    auto w = test::makeWindow(runs_.path(), /*realtime=*/true, false, "gyrobike");
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    app::RegionView* region = w->regionView();
    widgets::XyPlot* portrait = region->plot();
    QVERIFY(portrait);
    QTRY_COMPARE(portrait->guides().size(), 2);
    QVERIFY(portrait->guides()[0].label.contains("stabilisable"));
    QVERIFY(portrait->guides()[1].label.contains("saturation"));
    const QVector<widgets::XyPlot::Guide> before = portrait->guides();
    QVERIFY(before[0].path.size() > 10);
    // The region lies inside the bound no saturated law can beat (h rate_max / mgl).
    const auto& r = region->region();
    const std::size_t mid = r.alpha.size() / 2;
    QVERIFY(r.phiMax[mid] > 0.0 && r.phiMax[mid] <= r.gravityBoundPhi());
    for (int i = 0; i < w->plots()->tabs()->count(); ++i)
      if (w->plots()->tabs()->widget(i) == portrait ||
          w->plots()->tabs()->widget(i)->isAncestorOf(portrait))
        w->plots()->tabs()->setCurrentIndex(i);

    // A run goes (the recovery preset, paced in real time), and the wheel speed is edited live.
    QVERIFY(pick(w->sequencePanel()->presetBox(), "recovery"));
    QPushButton* start = w->sequencePanel()->startButton();
    QTRY_VERIFY(start->isEnabled());
    QTest::mouseClick(start, Qt::LeftButton);
    QTRY_VERIFY(w->run()->runLive());
    const int computed = region->computations();
    QCOMPARE(w->parameterPanel()->editParameter("plant.wheel_speed_rpm", "2300"), QString());
    QTRY_VERIFY_WITH_TIMEOUT(portrait->guides()[0].label.contains("2300 rpm"), 20000);
    QVERIFY(w->run()->runLive());  // it moved during the run
    QVERIFY(region->computations() > computed);
    QVERIFY(portrait->guides()[1].path != before[1].path);  // h = IG33 Omega: the bound moves
    // And the rate gain: the region changes, the saturation boundary (the command from rest,
    // which K_phi_dot does not enter) does not.
    const QVector<widgets::XyPlot::Guide> slower = portrait->guides();
    QCOMPARE(w->parameterPanel()->editParameter("controller.K_phi_dot", "0.5"), QString());
    QTRY_VERIFY_WITH_TIMEOUT(portrait->guides()[0].path != slower[0].path, 20000);
    QCOMPARE(portrait->guides()[1].path, slower[1].path);
    screenshot(w.get(), "plan-gyrobike-region.png");
    w->run()->abort();
  }

  void picosatPlannedMomentumPathIsDrawnInTheEnvelopeTabBeforeTheSlew() {
    auto w = test::makeWindow(runs_.path(), /*realtime=*/false, false, "picosat");
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    QVERIFY(pick(w->sequencePanel()->presetBox(), "yaw-slew-30"));
    widgets::EnvelopePanel* env = w->envelopePanel();
    QTRY_VERIFY_WITH_TIMEOUT(env->plannedPointCount() > 20, 120000);
    QVERIFY(!w->run()->runLive());
    const core::MomentumPathPlan expected =
        core::planMomentumPath(*w->run()->parameters(), w->run()->sequence()->file);
    QCOMPARE(env->plannedPointCount(), expected.samples.size());
    QVERIFY2(env->planText().contains(QString::number(expected.closest.margin, 'g', 3)),
             qPrintable(env->planText()));
    // The Envelope 3D tab, shown: the 3D view (when OpenGL works here) holds the path too.
    QTabWidget* tabs = w->plots()->tabs();
    for (int i = 0; i < tabs->count(); ++i)
      if (tabs->widget(i) == env || tabs->widget(i)->isAncestorOf(env)) tabs->setCurrentIndex(i);
    QTRY_VERIFY(env->isVisible());
    if (env->threeDAvailable()) {
      QTRY_VERIFY(env->view() != nullptr);
      QCOMPARE(env->view()->plannedPointCount(), expected.samples.size());
    } else {
      qInfo() << "3D view off here:" << env->reason();
    }
    QTest::qWait(500);
    screenshot(w.get(), "plan-picosat-envelope.png");
  }

 private:
  QTemporaryDir settings_;
  QTemporaryDir runs_;
};

QTEST_MAIN(PlanGuiTest)
#include "plan_gui_test.moc"
