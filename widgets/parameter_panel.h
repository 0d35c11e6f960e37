// SPDX-License-Identifier: MIT
#pragma once
// The parameter registry as a searchable tree (dotted names become branches) with value, unit,
// range, default and description; double-click a value to edit it.
//
// An edit is parsed in the parameter's type, then handed to the applier (the app's bridge sends
// it to the runtime, which validates it and applies it at the next control tick, stamping it
// into the run log). A refused edit shows the reason in red under the tree and the old value
// stays. Values that differ from the default are bold on a tinted background. Edits are
// undoable (Ctrl+Z / Ctrl+Shift+Z). Parameter sets are saved as { name: value } JSON; loading
// one validates every entry first (all-or-nothing), then shows a diff against the current values
// before anything is applied. Non-live parameters are greyed out while a run is going. Each row's
// tooltip gives unit, range, default, description and whether the value is an assumption; the
// red refusal line clears on the next accepted edit or when a run starts (clearMessage()). The
// save/load dialogs open in the folder used last (QSettings).
//
// Contract for the applier: on success it has updated the registry passed to setRegistry().
// Thread: GUI thread. The registry is owned by the caller and outlives the panel (or is replaced).

#include <cstddef>
#include <vector>

#include <QHash>
#include <QPair>
#include <QString>
#include <QVector>
#include <QWidget>

#include "core/params/parameter_registry.h"
#include "widgets/parameter_edit_command.h"

class QLabel;
class QLineEdit;
class QTreeWidget;
class QTreeWidgetItem;
class QUndoStack;

namespace cmg::widgets {

class ParameterPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ParameterPanel(QWidget* parent = nullptr);

  /// Shows `registry` (nullptr clears). Clears the undo history.
  void setRegistry(core::ParameterRegistry* registry);
  core::ParameterRegistry* registry() const { return registry_; }
  /// Replaces the default applier (validate + set on the registry).
  void setApplier(ParameterApplier applier);
  /// While running, parameters with live = false cannot be edited.
  void setRunning(bool running);

  /// Edits `name` from text as if typed by the user. Returns the refusal reason, empty when
  /// applied.
  QString editParameter(const QString& name, const QString& text);
  /// Saves the current values as a parameter-set file.
  bool saveSet(const QString& path, QString* error);
  /// Loads a parameter set: validates it, shows the diff dialog when `confirm`, applies on accept
  /// (one undo step). Returns false with *error on a malformed file, a bad entry or a refusal;
  /// *error is empty when the user cancelled.
  bool loadSet(const QString& path, bool confirm, QString* error);

  /// Applies several values by name as one undo step (`label` names it in the undo history), each
  /// through the applier like a typed edit (the run log stamps each one). Stops at the first
  /// refusal (what went through stays, and is undone with the rest) and returns its reason;
  /// "" when all were applied. The "Identify & tune" panel applies gains through this.
  QString applyValues(const QVector<QPair<QString, double>>& values, const QString& label);
  /// Re-reads every value from the registry (after changes made elsewhere, e.g. a sequence).
  void refreshValues();
  QUndoStack* undoStack() const { return undo_; }
  /// The tree item of a parameter (tests), or nullptr.
  QTreeWidgetItem* itemFor(const QString& name) const;
  /// The message line under the tree (last refusal or confirmation).
  QString message() const;
  /// True while the message line shows a refusal (red).
  bool messageIsError() const;
  /// Clears the message line (a new run starts: an old refusal is not about it).
  void clearMessage();
  /// The tooltip of a parameter's row: name, description, unit, range, default, and whether the
  /// value is an assumption (rich text).
  static QString tooltipFor(const core::ParameterRegistry& registry, std::size_t index);
  /// QSettings key of the folder the parameter-set dialogs opened last.
  static QString lastFolderKey() { return QStringLiteral("dialogs/parameterSetFolder"); }

 Q_SIGNALS:
  /// A change went through (user edit, undo/redo or loaded set).
  void parameterApplied(const QString& name, const QString& value);
  void editRefused(const QString& name, const QString& reason);

 private:
  QString applyEdit(std::size_t index, double value, bool undoable);
  void rebuild();
  void updateRow(std::size_t index);
  void applyFilter(const QString& text);
  void onItemChanged(QTreeWidgetItem* item, int column);
  void showMessage(const QString& text, bool error);
  void saveDialog();
  void loadDialog();

  core::ParameterRegistry* registry_ = nullptr;
  ParameterApplier applier_;
  ParameterApplier trackedApplier_;  // applier_ plus row refresh; what undo commands call
  bool running_ = false;
  bool updating_ = false;
  QLineEdit* filter_;
  QTreeWidget* tree_;
  QLabel* message_;
  QUndoStack* undo_;
  std::vector<QTreeWidgetItem*> items_;  // by registry index
};

}  // namespace cmg::widgets
