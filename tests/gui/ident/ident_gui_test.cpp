// SPDX-License-Identifier: MIT
// The "Identify & tune" panel in the real main window, driven like a user (clicks, typed
// amplitudes) on the simulated picosat rig, and checked against the real `cmglab` binary on the
// run the GUI recorded: `cmglab runs export` of that run, then `cmglab ident --integrating` —
// the gains the panel applies must be the CLI's suggestions, to the last bit.
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QTabWidget>
#include <QTableWidget>
#include <QUndoStack>
#include <QtTest>

#include <nlohmann/json.hpp>

#include "app/gui/ident_controller.h"
#include "app/gui/run_controller.h"
#include "core/recorder/run_store.h"
#include "gui_test_support.h"
#include "widgets/event_log.h"
#include "widgets/ident_panel.h"
#include "widgets/parameter_panel.h"
#include "widgets/plot_tabs.h"
#include "widgets/runs_panel.h"

using namespace cmg;

namespace {

void screenshot(QWidget* w, const QString& name) {
  const QString dir = qEnvironmentVariable("CMGLAB_SCREENSHOT_DIR");
  if (dir.isEmpty()) return;
  QDir().mkpath(dir);
  w->grab().save(dir + "/" + name);
}

/// Runs the real CLI; returns its stdout (the test fails on a non-zero exit).
QByteArray cli(const QStringList& args) {
  QProcess p;
  p.start(qEnvironmentVariable("CMGLAB_BIN"), args);
  if (!p.waitForFinished(60000)) return {};
  if (p.exitCode() != 0) qWarning() << "cmglab" << args << p.readAllStandardError();
  return p.exitCode() == 0 ? p.readAllStandardOutput() : QByteArray();
}

void typeAmplitude(QDoubleSpinBox* box, const QString& text) {
  box->setFocus();
  box->selectAll();  // the number, not the unit suffix
  QTest::keyClicks(box, text);
  QTest::keyClick(box, Qt::Key_Tab);
}

void clickRow(QTableWidget* table, int row) {
  table->scrollToItem(table->item(row, 0));
  QTest::mouseClick(table->viewport(), Qt::LeftButton, {},
                    table->visualItemRect(table->item(row, 0)).center());
}

double param(app::MainWindow* w, const char* name) {
  const auto* p = w->run()->parameters();
  return p->value(*p->find(name));
}

/// The JSON number as the double the CLI printed (nlohmann writes round-trip digits).
bool same(double a, const nlohmann::json& j) {
  return j.is_number() && a == j.get<double>();
}

int identTab(app::MainWindow* w) {
  return w->plots()->tabs()->indexOf(w->identPanel());
}

}  // namespace

class IdentGuiTest : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(settings_.isValid());
    QVERIFY(runs_.isValid());
    test::isolateSettings(settings_.path());
    QVERIFY2(QFile::exists(qEnvironmentVariable("CMGLAB_BIN")), "CMGLAB_BIN: the cmglab binary");
  }

  void stepTestFitApplyAndPositionStepMatchTheCli() {
    auto w = test::makeWindow(runs_.path() + "/main", false, false, "picosat");
    w->resize(1366, 768);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    // The lockstep twin on: the closed-loop table compares it with the device.
    auto* twin = w->findChild<QCheckBox*>("twinToggle");
    QVERIFY(twin);
    QTest::mouseClick(twin, Qt::LeftButton);
    QTRY_VERIFY(w->run()->layout().find("twin.delta2"));

    widgets::IdentPanel* panel = w->identPanel();
    app::IdentController* control = w->identController();
    QVERIFY(identTab(w.get()) >= 0);
    w->plots()->tabs()->setCurrentIndex(identTab(w.get()));
    QTRY_VERIFY(panel->isVisible());
    QVERIFY(!panel->applyButton()->isEnabled());  // nothing fitted yet

    // Gimbal 2 (stepped in reverse by the null motion), 0.8 rad/s.
    panel->unitBox()->setFocus();
    QTest::keyClick(panel->unitBox(), Qt::Key_Down);
    QCOMPARE(panel->unit(), 2);
    typeAmplitude(panel->stepAmplitudeBox(), "0.8");
    QCOMPARE(panel->stepAmplitude(), 0.8);
    QSignalSpy fitted(control, &app::IdentController::identificationFinished);
    QTest::mouseClick(panel->stepTestButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(fitted.count() == 1, 60000);
    QVERIFY2(fitted.first().first().toBool(), qPrintable(panel->statusText()));
    QVERIFY(panel->hasIdentification());
    QVERIFY(!panel->statusIsError());
    QCOMPARE(panel->progress()->value(), panel->progress()->maximum());
    const QString stepRun = control->stepTestRun();
    QVERIFY(!stepRun.isEmpty());
    // The run is an ordinary recorded run, with the amplitude the panel was given.
    const core::RunLog stepLog = core::openRun(stepRun.toStdString());
    QCOMPARE(QString::fromStdString(stepLog.meta.value("sequence", std::string())),
             QStringLiteral("Picosat gimbal velocity step test (0.8 rad/s)"));

    // The real CLI on the run the GUI recorded: export it, identify gimbal 2.
    const QString csv = runs_.path() + "/cli-step.csv";
    cli({"runs", "export", stepRun, "--format", "csv", "--out", csv});
    QVERIFY(QFile::exists(csv));
    const QByteArray out = cli({"ident", "--step", csv, "--input-col", "delta_dot_cmd2",
                                "--output-col", "delta2", "--integrating"});
    QVERIFY(!out.isEmpty());
    const nlohmann::json j = nlohmann::json::parse(out.toStdString());
    const nlohmann::json& pi = j["integrating"]["position_pi"];
    const nlohmann::json& chr = j["integrating"]["chr"]["entries"];
    QCOMPARE(static_cast<int>(chr.size()), 6);
    const auto& s = panel->suggestions();
    QCOMPARE(s.size(), 7);  // SIMC + the six CHR regulation rows
    QVERIFY(same(s[0].Kc, pi["Kc"]) && same(s[0].Ti, pi["Ti"]) && s[0].b && same(*s[0].b, pi["b"]));
    for (int i = 0; i < 6; ++i) {
      QVERIFY2(same(s[i + 1].Kc, chr[i]["Kc"]), qPrintable(QString::number(i)));
      QCOMPARE(s[i + 1].type, QString::fromStdString(chr[i]["type"].get<std::string>()));
      QCOMPARE(s[i + 1].overshootPct, chr[i]["overshoot_pct"].get<int>());
      QCOMPARE(s[i + 1].applicable, s[i + 1].type != QLatin1String("PID"));
    }
    // The fit is the drive's: Kv about 1 (the rate command is the SC1801 set-point).
    QVERIFY(std::fabs(j["integrating"]["Kv"].get<double>() - 1.0) < 0.1);

    // The closed-loop step's amplitude, 0.15 rad, chosen before Apply arms it.
    typeAmplitude(w->identPanel()->findChild<QDoubleSpinBox*>("identPositionAmplitude"), "0.15");
    QCOMPARE(panel->positionAmplitude(), 0.15);
    // Apply SIMC (selected by default) with one click: through the Parameters panel.
    QUndoStack* undo = w->parameterPanel()->undoStack();
    const int undoBefore = undo->count();
    clickRow(panel->suggestionTable(), 0);
    QVERIFY(panel->applyButton()->isEnabled());
    QTest::mouseClick(panel->applyButton(), Qt::LeftButton);
    QVERIFY2(param(w.get(), "gimbal_loop.Kc") == pi["Kc"].get<double>(),
             qPrintable(panel->appliedText()));
    QVERIFY(param(w.get(), "gimbal_loop.Ti") == pi["Ti"].get<double>());
    QVERIFY(param(w.get(), "gimbal_loop.b") == pi["b"].get<double>());
    QCOMPARE(undo->count(), undoBefore + 1);  // one undo step for the set
    QVERIFY(panel->appliedText().startsWith("Applied SIMC PI"));
    // The position step was armed for it: Idle, its sequence loaded.
    QVERIFY(w->run()->sequence());
    QVERIFY(
        QString::fromStdString(w->run()->sequence()->name).startsWith("Picosat gimbal position"));

    // A PID row is greyed and cannot be applied to the PI loop.
    clickRow(panel->suggestionTable(), 3);
    QCOMPARE(s[3].type, QStringLiteral("PID"));
    QVERIFY(!panel->applyButton()->isEnabled());
    // CHR 0 % regulation PI, then Undo in the Parameters panel: back to SIMC.
    clickRow(panel->suggestionTable(), 2);
    QTest::mouseClick(panel->applyButton(), Qt::LeftButton);
    QVERIFY(param(w.get(), "gimbal_loop.Kc") == chr[1]["Kc"].get<double>());
    QVERIFY(param(w.get(), "gimbal_loop.Ti") == chr[1]["Ti"].get<double>());
    QVERIFY(param(w.get(), "gimbal_loop.b") == pi["b"].get<double>());  // CHR keeps b
    QPushButton* undoButton = nullptr;
    for (auto* b : w->parameterPanel()->findChildren<QPushButton*>())
      if (b->text() == QLatin1String("Undo")) undoButton = b;
    QVERIFY(undoButton && undoButton->isEnabled());
    QTest::mouseClick(undoButton, Qt::LeftButton);
    QVERIFY(param(w.get(), "gimbal_loop.Kc") == pi["Kc"].get<double>());
    QVERIFY(param(w.get(), "gimbal_loop.Ti") == pi["Ti"].get<double>());
    QTRY_VERIFY(w->eventLog()->contains("gimbal_loop.Kc"));  // at the next frame's drain

    // The closed-loop position step and the seed's Table 4.
    QSignalSpy loop(control, &app::IdentController::loopMetricsFinished);
    QTest::mouseClick(panel->positionStepButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(loop.count() == 1, 60000);
    QTableWidget* table = panel->loopMetricsTable();
    for (int row = 0; row < 3; ++row)
      for (int c = 0; c < 4; ++c)
        QVERIFY2(table->item(row, c)->data(Qt::UserRole).isValid(),
                 qPrintable(QStringLiteral("row %1 col %2: %3")
                                .arg(row)
                                .arg(c)
                                .arg(table->item(row, c)->toolTip())));
    for (int row = 0; row < 2; ++row) {
      const double maxErr = table->item(row, 0)->data(Qt::UserRole).toDouble();
      const double stat = table->item(row, 1)->data(Qt::UserRole).toDouble();
      const double resp = table->item(row, 2)->data(Qt::UserRole).toDouble();
      QVERIFY2(std::fabs(maxErr - 0.15) < 0.01, qPrintable(QString::number(maxErr)));
      QVERIFY2(std::fabs(stat) < 0.01, qPrintable(QString::number(stat)));
      QVERIFY2(resp > 0.0 && resp < 1.5, qPrintable(QString::number(resp)));
    }
    // The device here is the simulation itself: the twin agrees with it closely.
    QVERIFY(std::fabs(table->item(2, 1)->data(Qt::UserRole).toDouble()) < 0.005);

    // The applied gains are in the position-step run's edit log, as the loop applied them.
    const core::RunLog posLog = core::openRun(control->positionStepRun().toStdString());
    const nlohmann::json events = core::readEvents(posLog);
    std::vector<double> kc;
    for (const auto& e : events)
      if (e.value("type", "") == "parameter_changed" && e.value("name", "") == "gimbal_loop.Kc")
        kc.push_back(e["new"].get<double>());
    QVERIFY2(kc.size() == 3, qPrintable(QString::fromStdString(events.dump())));
    QVERIFY(kc[0] == pi["Kc"].get<double>());      // SIMC applied,
    QVERIFY(kc[1] == chr[1]["Kc"].get<double>());  // CHR applied,
    QVERIFY(kc[2] == pi["Kc"].get<double>());      // undone to SIMC

    clickRow(panel->suggestionTable(), 0);
    panel->stepTestButton()->setFocus();
    QTest::qWait(100);
    screenshot(w.get(), "ident-tune.png");
    w.reset();
  }

  void dataThatCannotBeFittedIsRefusedAndApplyWaitsForThePanelsRun() {
    auto w = test::makeWindow(runs_.path() + "/refuse", true, false, "picosat");
    w->resize(1366, 768);
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    widgets::IdentPanel* panel = w->identPanel();
    app::IdentController* control = w->identController();
    w->plots()->tabs()->setCurrentIndex(identTab(w.get()));
    // Apply before any fit: refused, nothing changed.
    const double kc = param(w.get(), "gimbal_loop.Kc");
    QCOMPARE(control->applySuggestion(0), QStringLiteral("fit a step test first"));
    QVERIFY(param(w.get(), "gimbal_loop.Kc") == kc);

    // A closed-loop run is no velocity step test: its rate command pulses and returns to zero.
    QSignalSpy loop(control, &app::IdentController::loopMetricsFinished);
    QTest::mouseClick(panel->positionStepButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(loop.count() == 1, 30000);
    w->refreshRuns();
    w->runsPanel()->table()->setCurrentCell(0, 0);
    QCOMPARE(QFileInfo(w->runsPanel()->selectedDir()).fileName(),
             QFileInfo(control->positionStepRun()).fileName());
    QSignalSpy fitted(control, &app::IdentController::identificationFinished);
    QTest::mouseClick(panel->fitRunButton(), Qt::LeftButton);
    QCOMPARE(fitted.count(), 1);
    QVERIFY(!fitted.first().first().toBool());
    QVERIFY(panel->statusIsError());
    QVERIFY2(panel->statusText().startsWith("Not fitted: "), qPrintable(panel->statusText()));
    QVERIFY(!panel->hasIdentification());
    QVERIFY(!panel->applyButton()->isEnabled());
    screenshot(w.get(), "ident-refused.png");

    // A real step test (real time), then a second one: Apply waits until it has ended.
    fitted.clear();
    QTest::mouseClick(panel->stepTestButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(fitted.count() == 1, 30000);
    QVERIFY2(fitted.first().first().toBool(), qPrintable(panel->statusText()));
    fitted.clear();
    QTest::mouseClick(panel->stepTestButton(), Qt::LeftButton);
    QVERIFY(w->run()->runLive());
    QVERIFY(!panel->stepTestButton()->isEnabled());
    QTRY_VERIFY(panel->progress()->value() > 0);
    const double before = param(w.get(), "gimbal_loop.Kc");
    QVERIFY(control->applySuggestion(0).contains("running"));
    QVERIFY(param(w.get(), "gimbal_loop.Kc") == before);
    // Aborted half-way: refused, with the cause.
    QVERIFY(w->run()->abort().isEmpty());
    QTRY_VERIFY_WITH_TIMEOUT(fitted.count() == 1, 30000);
    QVERIFY(!fitted.first().first().toBool());
    QVERIFY2(panel->statusText().contains("aborted"), qPrintable(panel->statusText()));
    QVERIFY(panel->stepTestButton()->isEnabled());
  }

  void rigsWithoutAStepTestHaveNoIdentifyTab() {
    auto w = test::makeWindow(runs_.path() + "/ecp", false, false, "ecp750");
    w->show();
    QVERIFY(QTest::qWaitForWindowExposed(w.get()));
    QCOMPARE(identTab(w.get()), -1);
    QVERIFY(!w->identController()->target());
    QVERIFY(w->identController()->runStepTest().contains("no step test"));
    // Back on the picosat the tab is there again, ready.
    QCOMPARE(w->openRig("picosat"), QString());
    QVERIFY(identTab(w.get()) >= 0);
    QVERIFY(w->identPanel()->stepTestButton()->isEnabled());
  }

 private:
  QTemporaryDir settings_;
  QTemporaryDir runs_;
};

int main(int argc, char** argv) {
  app::setApplicationAttributes();
  QApplication a(argc, argv);
  IdentGuiTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "ident_gui_test.moc"
