// SPDX-License-Identifier: MIT
#include "widgets/parameter_panel.h"

#include <cmath>
#include <fstream>
#include <functional>

#include <QAction>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QTreeWidget>
#include <QUndoStack>
#include <QVBoxLayout>

#include "core/common/errors.h"
#include "core/common/json_locator.h"
#include "widgets/parameter_diff_dialog.h"

namespace cmg::widgets {

namespace {
enum Column { Name, Value, Unit, Range, Default, Description, ColumnCount };
constexpr int kIndexRole = Qt::UserRole + 1;
constexpr int kFullNameRole = Qt::UserRole + 2;

QString rangeText(const core::ParamSpec& s) {
  if (s.type == core::ParamType::Bool) return QStringLiteral("true / false");
  if (s.type == core::ParamType::Enum) {
    QStringList c;
    for (const auto& x : s.choices) c << QString::fromStdString(x);
    return c.join(" | ");
  }
  auto bound = [](double v) {
    return std::isfinite(v) ? QString::number(v, 'g', 6) : QStringLiteral("∞");
  };
  return QStringLiteral("%1 … %2").arg(std::isfinite(s.min) ? bound(s.min) : QStringLiteral("−∞"),
                                       bound(s.max));
}
}  // namespace

QString ParameterPanel::tooltipFor(const core::ParameterRegistry& registry, std::size_t index) {
  const core::ParamSpec& spec = registry.spec(index);
  const QString unit = spec.unit.empty() ? tr("— (dimensionless)")
                                         : QString::fromStdString(spec.unit).toHtmlEscaped();
  QString tip = QStringLiteral("<b>%1</b>").arg(QString::fromStdString(spec.name).toHtmlEscaped());
  if (!spec.description.empty())
    tip += QStringLiteral("<br>%1").arg(QString::fromStdString(spec.description).toHtmlEscaped());
  tip +=
      tr("<br>Unit: %1<br>Range: %2<br>Default: %3")
          .arg(unit, rangeText(spec).toHtmlEscaped(),
               QString::fromStdString(registry.format(index, spec.defaultValue)).toHtmlEscaped());
  tip += spec.assumed ? tr("<br><i>Assumed value</i> (not from the source paper; see RIGS.md)")
                      : tr("<br>Value from the source (not an assumption)");
  if (!spec.live) tip += tr("<br>Not live: set it before a run");
  return tip;
}

ParameterPanel::ParameterPanel(QWidget* parent) : QWidget(parent) {
  filter_ = new QLineEdit(this);
  filter_->setAccessibleName(tr("Search parameters"));
  filter_->setObjectName("parameterFilter");
  filter_->setPlaceholderText(tr("Search parameters (name or description)…"));
  filter_->setClearButtonEnabled(true);
  tree_ = new QTreeWidget(this);
  tree_->setAccessibleName(tr("Parameters"));
  tree_->setObjectName("parameterTree");
  tree_->setColumnCount(ColumnCount);
  tree_->setHeaderLabels(
      {tr("Parameter"), tr("Value"), tr("Unit"), tr("Range"), tr("Default"), tr("Description")});
  tree_->setAlternatingRowColors(true);
  tree_->setEditTriggers(QAbstractItemView::NoEditTriggers);  // only the value column, below
  tree_->header()->setSectionResizeMode(Name, QHeaderView::ResizeToContents);
  message_ = new QLabel(this);
  message_->setObjectName("parameterMessage");
  message_->setWordWrap(true);
  undo_ = new QUndoStack(this);

  auto* undoButton = new QPushButton(tr("Undo"), this);
  auto* redoButton = new QPushButton(tr("Redo"), this);
  auto* saveButton = new QPushButton(tr("Save set…"), this);
  auto* loadButton = new QPushButton(tr("Load set…"), this);
  undoButton->setEnabled(false);
  redoButton->setEnabled(false);
  connect(undo_, &QUndoStack::canUndoChanged, undoButton, &QPushButton::setEnabled);
  connect(undo_, &QUndoStack::canRedoChanged, redoButton, &QPushButton::setEnabled);
  connect(undoButton, &QPushButton::clicked, undo_, &QUndoStack::undo);
  connect(redoButton, &QPushButton::clicked, undo_, &QUndoStack::redo);
  connect(saveButton, &QPushButton::clicked, this, &ParameterPanel::saveDialog);
  connect(loadButton, &QPushButton::clicked, this, &ParameterPanel::loadDialog);
  QAction* undoAction = undo_->createUndoAction(this);
  undoAction->setShortcut(QKeySequence::Undo);
  undoAction->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  QAction* redoAction = undo_->createRedoAction(this);
  redoAction->setShortcut(QKeySequence::Redo);
  redoAction->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  addAction(undoAction);
  addAction(redoAction);

  auto* buttons = new QHBoxLayout;
  buttons->addWidget(undoButton);
  buttons->addWidget(redoButton);
  buttons->addStretch(1);
  buttons->addWidget(loadButton);
  buttons->addWidget(saveButton);
  auto* box = new QVBoxLayout(this);
  box->setContentsMargins(2, 2, 2, 2);
  box->addWidget(filter_);
  box->addWidget(tree_, 1);
  box->addWidget(message_);
  box->addLayout(buttons);

  connect(filter_, &QLineEdit::textChanged, this, &ParameterPanel::applyFilter);
  connect(tree_, &QTreeWidget::itemChanged, this, &ParameterPanel::onItemChanged);
  connect(tree_, &QTreeWidget::itemDoubleClicked, this, [this](QTreeWidgetItem* item, int) {
    if (item->flags() & Qt::ItemIsEditable) tree_->editItem(item, Value);
  });

  setApplier({});
}

void ParameterPanel::setApplier(ParameterApplier applier) {
  applier_ =
      applier ? std::move(applier) : ParameterApplier([this](std::size_t index, double value) {
        if (!registry_) return tr("no rig loaded");
        const std::string reason = registry_->validate(index, value);
        if (!reason.empty()) return QString::fromStdString(reason);
        registry_->set(index, value);
        return QString();
      });
  // Undo/redo go through here so the row and the highlight follow.
  trackedApplier_ = [this](std::size_t index, double value) {
    const QString reason = applier_(index, value);
    if (reason.isEmpty()) {
      updateRow(index);
      Q_EMIT parameterApplied(QString::fromStdString(registry_->spec(index).name),
                              QString::fromStdString(registry_->format(index, value)));
    } else {
      showMessage(reason, true);
    }
    return reason;
  };
}

void ParameterPanel::setRegistry(core::ParameterRegistry* registry) {
  registry_ = registry;
  undo_->clear();
  message_->clear();  // the last edit belonged to the previous registry
  rebuild();
}

void ParameterPanel::rebuild() {
  updating_ = true;
  tree_->clear();
  items_.clear();
  if (registry_) {
    QHash<QString, QTreeWidgetItem*> groups;
    for (std::size_t i = 0; i < registry_->size(); ++i) {
      const auto& spec = registry_->spec(i);
      const QStringList parts = QString::fromStdString(spec.name).split('.');
      QTreeWidgetItem* parent = nullptr;
      QString path;
      for (int p = 0; p + 1 < parts.size(); ++p) {
        path += (p ? "." : "") + parts[p];
        auto it = groups.find(path);
        if (it == groups.end()) {
          auto* g = parent ? new QTreeWidgetItem(parent) : new QTreeWidgetItem(tree_);
          g->setText(Name, parts[p]);
          g->setFlags(Qt::ItemIsEnabled);
          g->setExpanded(true);
          it = groups.insert(path, g);
        }
        parent = *it;
      }
      auto* item = parent ? new QTreeWidgetItem(parent) : new QTreeWidgetItem(tree_);
      item->setText(Name, parts.last());
      item->setData(Name, kIndexRole, static_cast<qulonglong>(i));
      item->setText(Unit, QString::fromStdString(spec.unit));
      item->setText(Range, rangeText(spec));
      item->setText(Default, QString::fromStdString(registry_->format(i, spec.defaultValue)));
      QString description = QString::fromStdString(spec.description);
      if (spec.assumed) description += tr(" (assumed value)");
      if (!spec.live) description += tr(" (not live: set before a run)");
      item->setText(Description, description);
      item->setData(Name, kFullNameRole, QString::fromStdString(spec.name));
      // Every column says what the parameter is: unit, range, default, description, assumption.
      const QString tip = tooltipFor(*registry_, i);
      for (int c = 0; c < ColumnCount; ++c) item->setToolTip(c, tip);
      items_.push_back(item);
    }
    tree_->expandAll();
    for (std::size_t i = 0; i < registry_->size(); ++i) updateRow(i);
  }
  updating_ = false;
  setRunning(running_);
  applyFilter(filter_->text());
}

void ParameterPanel::setRunning(bool running) {
  running_ = running;
  if (!registry_) return;
  updating_ = true;
  for (std::size_t i = 0; i < items_.size() && i < registry_->size(); ++i) {
    const bool editable = registry_->spec(i).live || !running;
    Qt::ItemFlags flags = Qt::ItemIsEnabled | Qt::ItemIsSelectable;
    if (editable) flags |= Qt::ItemIsEditable;
    items_[i]->setFlags(flags);
    items_[i]->setForeground(Name, editable ? palette().text() : palette().mid());
  }
  updating_ = false;
}

void ParameterPanel::updateRow(std::size_t index) {
  if (!registry_ || index >= items_.size()) return;
  const bool wasUpdating = updating_;
  updating_ = true;
  QTreeWidgetItem* item = items_[index];
  const auto& spec = registry_->spec(index);
  const double v = registry_->value(index);
  item->setText(Value, QString::fromStdString(registry_->format(index, v)));
  const bool changed = v != spec.defaultValue;
  QFont f = item->font(Value);
  f.setBold(changed);
  item->setFont(Value, f);
  item->setFont(Name, f);
  item->setBackground(Value, changed ? QBrush(QColor(255, 240, 200)) : QBrush());
  const QString tip = tooltipFor(*registry_, index);
  item->setToolTip(Value, changed ? tip + tr("<br><b>Changed</b> from the default %1")
                                              .arg(item->text(Default).toHtmlEscaped())
                                  : tip);
  updating_ = wasUpdating;
}

void ParameterPanel::refreshValues() {
  if (!registry_) return;
  for (std::size_t i = 0; i < registry_->size(); ++i) updateRow(i);
}

void ParameterPanel::applyFilter(const QString& text) {
  // A leaf shows when its full name or description matches; a group when any child shows.
  std::function<bool(QTreeWidgetItem*)> visit = [&](QTreeWidgetItem* item) {
    bool any = false;
    for (int i = 0; i < item->childCount(); ++i) any |= visit(item->child(i));
    bool self = false;
    if (item->childCount() == 0) {
      self = text.isEmpty() ||
             item->data(Name, kFullNameRole).toString().contains(text, Qt::CaseInsensitive) ||
             item->text(Description).contains(text, Qt::CaseInsensitive);
    }
    const bool show = self || any;
    item->setHidden(!show);
    return show;
  };
  for (int i = 0; i < tree_->topLevelItemCount(); ++i) visit(tree_->topLevelItem(i));
}

void ParameterPanel::onItemChanged(QTreeWidgetItem* item, int column) {
  if (updating_ || column != Value || !registry_) return;
  const QVariant idx = item->data(Name, kIndexRole);
  if (!idx.isValid()) return;
  const std::size_t index = idx.toULongLong();
  double value = 0;
  try {
    value = registry_->parse(index, item->text(Value).trimmed().toStdString());
  } catch (const core::InputError& e) {
    showMessage(QString::fromUtf8(e.what()), true);
    Q_EMIT editRefused(QString::fromStdString(registry_->spec(index).name),
                       QString::fromUtf8(e.what()));
    updateRow(index);
    return;
  }
  applyEdit(index, value, true);
}

QString ParameterPanel::applyEdit(std::size_t index, double value, bool undoable) {
  const auto& spec = registry_->spec(index);
  const QString name = QString::fromStdString(spec.name);
  if (running_ && !spec.live) {
    const QString reason = tr("parameter %1 cannot change during a run").arg(name);
    showMessage(reason, true);
    Q_EMIT editRefused(name, reason);
    updateRow(index);
    return reason;
  }
  const double before = registry_->value(index);
  const QString reason = applier_(index, value);
  updateRow(index);
  if (!reason.isEmpty()) {
    showMessage(tr("%1 refused: %2").arg(name, reason), true);
    Q_EMIT editRefused(name, reason);
    return reason;
  }
  const QString text = QString::fromStdString(registry_->format(index, value));
  showMessage(tr("%1 = %2 %3").arg(name, text, QString::fromStdString(spec.unit)), false);
  if (undoable && before != value) {
    undo_->push(new ParameterEditCommand(&trackedApplier_, index, before, value,
                                         tr("%1 = %2").arg(name, text)));
  }
  Q_EMIT parameterApplied(name, text);
  return {};
}

QString ParameterPanel::editParameter(const QString& name, const QString& text) {
  if (!registry_) return tr("no rig loaded");
  const auto index = registry_->find(name.toStdString());
  if (!index) {
    const QString reason = tr("unknown parameter '%1'").arg(name);
    showMessage(reason, true);
    return reason;
  }
  try {
    return applyEdit(*index, registry_->parse(*index, text.toStdString()), true);
  } catch (const core::InputError& e) {
    showMessage(QString::fromUtf8(e.what()), true);
    Q_EMIT editRefused(name, QString::fromUtf8(e.what()));
    return QString::fromUtf8(e.what());
  }
}

QString ParameterPanel::applyValues(const QVector<QPair<QString, double>>& values,
                                    const QString& label) {
  if (!registry_) return tr("no rig loaded");
  for (const auto& [name, value] : values)
    if (!registry_->find(name.toStdString())) return tr("unknown parameter '%1'").arg(name);
  bool changes = false;
  for (const auto& [name, value] : values)
    changes = changes || registry_->value(*registry_->find(name.toStdString())) != value;
  if (!changes) return {};  // nothing to do, and no empty step in the undo history
  undo_->beginMacro(label);
  QString reason;
  for (const auto& [name, value] : values) {
    reason = applyEdit(*registry_->find(name.toStdString()), value, true);
    if (!reason.isEmpty()) break;
  }
  undo_->endMacro();
  return reason;
}

bool ParameterPanel::saveSet(const QString& path, QString* error) {
  if (!registry_) {
    if (error) *error = tr("no rig loaded");
    return false;
  }
  nlohmann::json doc = {{"rig", registry_->rigName()}, {"parameters", registry_->valuesJson()}};
  std::ofstream out(path.toStdString());
  out << doc.dump(2) << '\n';
  if (!out) {
    if (error) *error = tr("%1: cannot write").arg(path);
    return false;
  }
  showMessage(tr("saved %1").arg(path), false);
  return true;
}

bool ParameterPanel::loadSet(const QString& path, bool confirm, QString* error) {
  if (error) error->clear();
  if (!registry_) {
    if (error) *error = tr("no rig loaded");
    return false;
  }
  std::vector<ParameterChange> changes;
  try {
    const nlohmann::json doc = core::readJsonFile(path.toStdString());
    // Accept both our own { "rig", "parameters": {...} } and a bare { name: value } object.
    const nlohmann::json& values =
        doc.is_object() && doc.contains("parameters") ? doc.at("parameters") : doc;
    if (!values.is_object())
      throw core::InputError(path.toStdString() +
                             ": a parameter set is a JSON object { name: value }");
    if (doc.contains("rig") && doc.at("rig").is_string() &&
        doc.at("rig").get<std::string>() != registry_->rigName())
      throw core::InputError(path.toStdString() + ": field 'rig' is '" +
                             doc.at("rig").get<std::string>() + "', the loaded rig is '" +
                             registry_->rigName() + "'");
    core::ParameterRegistry check = *registry_;  // all-or-nothing validation on a copy
    check.applyValuesJson(values, path.toStdString());
    for (std::size_t i = 0; i < check.size(); ++i)
      if (check.value(i) != registry_->value(i))
        changes.push_back({i, registry_->value(i), check.value(i)});
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    showMessage(QString::fromUtf8(e.what()), true);
    return false;
  }
  if (confirm) {
    ParameterDiffDialog dialog(*registry_, changes, path, this);
    if (dialog.exec() != QDialog::Accepted) return false;
  }
  undo_->beginMacro(tr("load %1").arg(path));
  for (const auto& c : changes) {
    const QString reason = applyEdit(c.index, c.after, true);
    if (!reason.isEmpty()) {
      undo_->endMacro();
      if (error) *error = reason;
      return false;
    }
  }
  undo_->endMacro();
  showMessage(tr("loaded %1 (%n change(s))", nullptr, static_cast<int>(changes.size())).arg(path),
              false);
  return true;
}

QTreeWidgetItem* ParameterPanel::itemFor(const QString& name) const {
  if (!registry_) return nullptr;
  const auto index = registry_->find(name.toStdString());
  return index ? items_[*index] : nullptr;
}

QString ParameterPanel::message() const {
  return message_->text();
}

void ParameterPanel::showMessage(const QString& text, bool error) {
  message_->setText(text);
  message_->setStyleSheet(error ? "color: #b00000; font-weight: bold;" : "color: #205020;");
}

void ParameterPanel::clearMessage() {
  message_->clear();
  message_->setStyleSheet(QString());
}

bool ParameterPanel::messageIsError() const {
  return !message_->text().isEmpty() && message_->styleSheet().contains("#b00000");
}

void ParameterPanel::saveDialog() {
  QSettings settings;
  QString path = QFileDialog::getSaveFileName(this, tr("Save parameter set"),
                                              settings.value(lastFolderKey()).toString(),
                                              tr("Parameter set (*.json)"));
  if (!path.isEmpty()) settings.setValue(lastFolderKey(), QFileInfo(path).absolutePath());
  QString error;
  if (!path.isEmpty() && !saveSet(path, &error))
    QMessageBox::warning(this, tr("Save failed"), error);
}

void ParameterPanel::loadDialog() {
  QSettings settings;
  const QString path = QFileDialog::getOpenFileName(this, tr("Load parameter set"),
                                                    settings.value(lastFolderKey()).toString(),
                                                    tr("Parameter set (*.json)"));
  if (!path.isEmpty()) settings.setValue(lastFolderKey(), QFileInfo(path).absolutePath());
  QString error;
  if (!path.isEmpty() && !loadSet(path, true, &error) && !error.isEmpty())
    QMessageBox::warning(this, tr("Parameter set not loaded"), error);
}

}  // namespace cmg::widgets
