// SPDX-License-Identifier: MIT
#pragma once
// Answering the plot area's dialogs the way a user does, for the plots' Qt Tests: a timer polls
// for the dialog while the code under test blocks in exec(), then types / clicks into it.

#include <functional>
#include <memory>

#include <QAbstractButton>
#include <QApplication>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QLineEdit>
#include <QMessageBox>
#include <QTest>
#include <QTimer>

namespace plots_test {

/// Calls `act` on the first visible top-level widget `find` accepts (within 10 s); `*seen` is
/// set when it did.
inline void whenVisible(std::function<bool(QWidget*)> find, std::function<void(QWidget*)> act,
                        bool* seen) {
  // Owned by the application, so a poll still running when the test ends (the widget never
  // showed) is deleted with it rather than leaked.
  auto* poll = new QTimer(qApp);
  auto clock = std::make_shared<QElapsedTimer>();
  clock->start();
  QObject::connect(poll, &QTimer::timeout, [=] {
    for (QWidget* w : QApplication::topLevelWidgets()) {
      if (!w->isVisible() || !find(w)) continue;
      *seen = true;
      poll->stop();
      act(w);
      break;
    }
    if (*seen || clock->elapsed() > 10000) {
      poll->stop();
      poll->deleteLater();
    }
  });
  poll->start(50);
}

/// The next file dialog: picks the name filter containing `filter`, types `name` into the file
/// name field and presses Enter. `*filters` gets the filters it offered.
inline void answerFileDialog(const QString& filter, const QString& name, bool* seen,
                             QStringList* filters = nullptr) {
  whenVisible([](QWidget* w) { return qobject_cast<QFileDialog*>(w) != nullptr; },
              [=](QWidget* w) {
                auto* dialog = qobject_cast<QFileDialog*>(w);
                if (filters) *filters = dialog->nameFilters();
                for (const QString& f : dialog->nameFilters())
                  if (f.contains(filter)) dialog->selectNameFilter(f);
                auto* edit = dialog->findChild<QLineEdit*>("fileNameEdit");
                edit->setFocus();
                edit->setText(name);
                QTest::keyClick(edit, Qt::Key_Return);
              },
              seen);
}

/// The next message box named `objectName`: clicks `button`; `*text` gets its text.
inline void answerMessageBox(const QString& objectName, QMessageBox::StandardButton button,
                             bool* seen, QString* text = nullptr) {
  whenVisible(
      [=](QWidget* w) { return qobject_cast<QMessageBox*>(w) && w->objectName() == objectName; },
      [=](QWidget* w) {
        auto* box = qobject_cast<QMessageBox*>(w);
        if (text) *text = box->text();
        QTest::mouseClick(box->button(button), Qt::LeftButton);
      },
      seen);
}

}  // namespace plots_test
