#include "imutrace/ui/phase_panel.hpp"

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>
#include <cmath>

#include "imutrace/phases/phase_edits.hpp"
#include "imutrace/ui/time_chart_view.hpp"
#include "imutrace/ui/trial_document.hpp"

namespace imutrace::ui {
namespace {

QString kindName(PhaseKind kind) {
  return QString::fromStdString(std::string(phaseKindName(kind)));
}

}  // namespace

PhasePanel::PhasePanel(TrialDocument* document, QWidget* parent) : QWidget(parent), document_(document) {
  auto* layout = new QVBoxLayout(this);
  origin_ = new QLabel(this);
  origin_->setWordWrap(true);
  table_ = new QTableWidget(0, Columns, this);
  table_->setHorizontalHeaderLabels({"Phase", "Start (s)", "End (s)", "Length (s)", "|f| mean (m/s²)", "|f| σ (m/s²)",
                                     "|f| peak (m/s²)", "|ω| mean (rad/s)", "|ω| peak (rad/s)", "From"});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->verticalHeader()->hide();
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  // Short fixed labels (what an undo would undo is in its tooltip): a panel that widens with
  // its text widens the window.
  auto* buttons = new QHBoxLayout;
  QUndoStack* stack = document_->undoStack();
  auto* undo = new QToolButton(this);
  undo->setText("Undo");
  connect(undo, &QToolButton::clicked, stack, &QUndoStack::undo);
  connect(stack, &QUndoStack::canUndoChanged, undo, &QToolButton::setEnabled);
  connect(stack, &QUndoStack::undoTextChanged, undo, [undo](const QString& what) { undo->setToolTip("Undo " + what); });
  auto* redo = new QToolButton(this);
  redo->setText("Redo");
  connect(redo, &QToolButton::clicked, stack, &QUndoStack::redo);
  connect(stack, &QUndoStack::canRedoChanged, redo, &QToolButton::setEnabled);
  connect(stack, &QUndoStack::redoTextChanged, redo, [redo](const QString& what) { redo->setToolTip("Redo " + what); });
  undo->setEnabled(stack->canUndo());
  redo->setEnabled(stack->canRedo());
  auto* split = new QPushButton("Split", this);
  split->setToolTip("Split the phase under the time cursor at the cursor");
  auto* remove = new QPushButton("Remove", this);
  remove->setToolTip("Remove the selected phase (its neighbour takes its time)");
  auto* reset = new QPushButton("Detect", this);
  reset->setToolTip("Back to the detected phases");
  for (QWidget* w : std::initializer_list<QWidget*>{undo, redo, split, remove, reset}) buttons->addWidget(w);
  buttons->addStretch(1);
  layout->addWidget(origin_);
  layout->addWidget(table_, 1);
  layout->addLayout(buttons);

  const auto edit = [this](Expected<std::vector<Phase>> edited, const QString& what) {
    if (!edited) {
      emit statusMessage(QString::fromStdString(edited.error().message));
      return;
    }
    document_->setManualPhases(std::move(*edited), what);
  };
  connect(split, &QPushButton::clicked, this, [this, edit] {
    if (const Trial* t = document_->trial()) edit(splitPhase(*t, document_->phases(), time_cursor_s_), "Split phase");
  });
  connect(remove, &QPushButton::clicked, this, [this, edit] {
    const int row = table_->currentRow();
    if (const Trial* t = document_->trial(); t && row >= 0)
      edit(removePhase(*t, document_->phases(), static_cast<std::size_t>(row)), "Remove phase");
  });
  connect(reset, &QPushButton::clicked, document_, &TrialDocument::resetPhases);
  // Queued: the edit rebuilds the table, which must not happen inside its own signal.
  connect(table_, &QTableWidget::cellChanged, this, &PhasePanel::cellEdited, Qt::QueuedConnection);
  connect(document_, &TrialDocument::phasesChanged, this, &PhasePanel::refresh);
  connect(document_, &TrialDocument::trialChanged, this, &PhasePanel::refresh);
}

void PhasePanel::refresh() {
  // Blocked: cellChanged is queued to cellEdited, which would take the refresh for an edit.
  const QSignalBlocker block(table_);
  const std::vector<Phase>& phases = document_->phases();
  const bool manual = !document_->edits().manual_phases.empty();
  origin_->setText(phases.empty() ? "No phases were found in the recording. To set them by hand, put the time "
                                    "cursor where the first one ends and press Split, then choose each row's kind."
                   : manual       ? "Phases set by hand (saved in the trial file; processing uses them)."
                            : "Phases detected from the recording: drag a boundary on a chart or edit a row to set "
                              "them by hand.");
  const int selected = table_->currentRow();
  table_->setRowCount(static_cast<int>(phases.size()));
  for (int row = 0; row < static_cast<int>(phases.size()); ++row) {
    const Phase& p = phases[static_cast<std::size_t>(row)];
    auto* kind = new QComboBox(table_);
    for (int k = 0; k <= static_cast<int>(PhaseKind::Handling); ++k) kind->addItem(kindName(static_cast<PhaseKind>(k)));
    kind->setCurrentIndex(static_cast<int>(p.kind));
    QPalette palette = kind->palette();
    QColor band = phaseColor(p.kind);
    band.setAlpha(110);
    palette.setColor(QPalette::Button, band);
    kind->setPalette(palette);
    connect(kind, &QComboBox::activated, this, [this, row](int k) {
      const Trial* t = document_->trial();
      if (t == nullptr) return;
      auto edited = setPhaseKind(*t, document_->phases(), static_cast<std::size_t>(row), static_cast<PhaseKind>(k));
      if (edited) document_->setManualPhases(std::move(*edited), "Relabel phase");
    });
    table_->setCellWidget(row, Kind, kind);
    const auto cell = [&](Column c, double v, int decimals, bool editable) {
      auto* item = new QTableWidgetItem(QString::number(v, 'f', decimals));
      if (!editable) item->setFlags(item->flags() & ~Qt::ItemIsEditable);
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(row, c, item);
    };
    cell(Start, p.start_s, 3, true);
    cell(End, p.end_s, 3, true);
    cell(Duration, p.end_s - p.start_s, 3, false);
    cell(AccelMean, p.accel_mean_mps2, 3, false);
    cell(AccelSd, p.accel_std_mps2, 4, false);
    cell(AccelPeak, p.accel_peak_mps2, 2, false);
    cell(GyroMean, p.gyro_mean_radps, 4, false);
    cell(GyroPeak, p.gyro_peak_radps, 3, false);
    auto* source = new QTableWidgetItem(p.manual ? "by hand" : "detected");
    source->setFlags(source->flags() & ~Qt::ItemIsEditable);
    table_->setItem(row, Source, source);
  }
  if (selected >= 0 && selected < table_->rowCount()) table_->selectRow(selected);
}

void PhasePanel::cellEdited(int row, int column) {
  if (column != Start && column != End) return;
  const Trial* t = document_->trial();
  const std::vector<Phase>& phases = document_->phases();
  if (t == nullptr || row < 0 || row >= static_cast<int>(phases.size())) return;
  bool ok = false;
  const double to = table_->item(row, column)->text().toDouble(&ok);
  const Phase& p = phases[static_cast<std::size_t>(row)];
  if (!ok) {
    emit statusMessage("a phase's start and end are times in seconds");
    refresh();
    return;
  }
  auto moved = moveBoundary(*t, phases, column == Start ? p.start_s : p.end_s, to);
  if (!moved) {
    emit statusMessage(QString::fromStdString(moved.error().message));
    refresh();
    return;
  }
  // moveBoundary keeps every phase at least kShortestPhase_s long and within the recording: say
  // where the boundary went when that is not where it was asked to.
  const Phase& now = (*moved)[static_cast<std::size_t>(row)];
  const double placed = column == Start ? now.start_s : now.end_s;
  document_->setManualPhases(std::move(*moved), "Move phase boundary");
  if (std::abs(placed - to) > 1e-9) {
    emit statusMessage(QString("the boundary went to %1 s, not %2 s: a phase is at least %3 s long and within the "
                               "recording, and keeps its neighbours")
                           .arg(placed, 0, 'f', 3)
                           .arg(to, 0, 'f', 3)
                           .arg(kShortestPhase_s));
  }
}

}  // namespace imutrace::ui
