#include "imutrace/ui/study_panel.hpp"

#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QMetaObject>
#include <QPushButton>
#include <QTableWidget>
#include <QThread>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>
#include <cmath>

#include "imutrace/io/study_outputs.hpp"

namespace imutrace::ui {
namespace {

QString millimetres(double metres) {
  return std::isfinite(metres) ? QString::number(metres * 1e3, 'f', 1) : "–";
}

void setRow(QTableWidget* t, int row, const QStringList& cells) {
  for (int c = 0; c < cells.size(); ++c) {
    auto* item = new QTableWidgetItem(cells[c]);
    if (c > 1) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    t->setItem(row, c, item);
  }
}

}  // namespace

StudyPanel::StudyPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  auto* add = new QPushButton("Process trials…", this);
  add->setToolTip("A study file (imutrace-study), or trial files");
  cancel_ = new QPushButton("Cancel", this);
  cancel_->setEnabled(false);
  export_ = new QPushButton("Export…", this);
  export_->setEnabled(false);
  status_ = new QLabel("No study yet.", this);
  top->addWidget(add);
  top->addWidget(cancel_);
  top->addWidget(export_);
  top->addWidget(status_, 1);
  layout->addLayout(top);
  rows_ = new QTableWidget(0, 8, this);
  rows_->setHorizontalHeaderLabels(
      {"Trial", "Status", "Error x (mm)", "Error y (mm)", "Error z (mm)", "σ x (mm)", "σ y (mm)", "σ z (mm)"});
  table_ = new QTableWidget(0, 8, this);
  table_->setHorizontalHeaderLabels({"Final-position error", "Trials", "Mean x (mm)", "Mean y (mm)", "Mean z (mm)",
                                     "SD x (mm)", "SD y (mm)", "SD z (mm)"});
  for (QTableWidget* t : {rows_, table_}) {
    t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    t->verticalHeader()->hide();
    t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  }
  // A failure's reason can be a paragraph: the status column takes the width left and elides it
  // (the whole reason in its tooltip), so the dock keeps its width.
  rows_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
  table_->setMaximumHeight(90);
  layout->addWidget(rows_, 1);
  layout->addWidget(table_);
  connect(add, &QPushButton::clicked, this, [this] {
    const QStringList files = QFileDialog::getOpenFileNames(this, "A study file, or the trials of a study", {},
                                                            "Study and trial files (*.json);;All files (*)");
    if (!files.isEmpty()) process(files);
  });
  connect(cancel_, &QPushButton::clicked, this, &StudyPanel::cancel);
  connect(export_, &QPushButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, "Export the study into", folder_);
    if (dir.isEmpty()) return;
    if (const QString e = exportTo(dir); !e.isEmpty()) QMessageBox::warning(this, "Export", e);
  });
  connect(rows_, &QTableWidget::cellDoubleClicked, this, [this](int row, int) {
    if (row >= 0 && row < static_cast<int>(trials_.size()))
      emit openTrialRequested(QString::fromStdString(trials_[static_cast<std::size_t>(row)].trial_file));
  });
  connect(&watcher_, &QFutureWatcher<std::vector<nav::StudyTrial>>::finished, this, [this] {
    trials_ = watcher_.result();  // with the rows a cancel left unprocessed
    cancel_->setEnabled(false);
    export_->setEnabled(!trials_.empty());
    refresh();
    emit finished();
  });
}

StudyPanel::~StudyPanel() {
  cancel();
  watcher_.waitForFinished();
}

void StudyPanel::process(const QStringList& inputs) {
  if (isRunning() || inputs.isEmpty()) return;
  std::vector<std::string> paths;
  for (const QString& p : inputs) paths.push_back(p.toStdString());
  StudyFile study;
  if (paths.size() == 1 && isStudyFile(paths.front())) {
    auto loaded = loadStudyFile(paths.front());
    if (!loaded) {
      status_->setText(QString::fromStdString(loaded.error().str()));
      return;
    }
    study = std::move(*loaded);
  } else {
    study = studyOfInputs(paths);
  }
  provenance_ = {.name = study.name, .study_file = study.location.string()};
  const QFileInfo first(inputs.front());
  folder_ = first.isDir() ? first.absoluteFilePath() : first.absolutePath();
  if (provenance_.name.empty()) provenance_.name = QFileInfo(folder_).fileName().toStdString();
  // A row for each trial at once, filled in as the workers finish them.
  trials_.clear();
  for (const StudyGroup& g : study.groups) {
    for (const std::string& f : g.trial_files)
      trials_.push_back({.group = g.name, .trial_file = f, .error = "waiting"});
  }
  cancelled_ = std::make_shared<std::atomic<bool>>(false);
  cancel_->setEnabled(true);
  export_->setEnabled(false);
  status_->setText(QString("Processing %1 trials…").arg(trials_.size()));
  refresh();
  watcher_.setFuture(QtConcurrent::run([this, study = std::move(study), cancelled = cancelled_] {
    nav::ProcessOptions options;
    options.cancelled = [cancelled] { return cancelled->load(); };
    const auto told = [this](std::size_t index, const nav::StudyTrial& row, std::size_t done, std::size_t total) {
      QMetaObject::invokeMethod(
          this,
          [this, index, row, done, total] {
            if (index < trials_.size()) trials_[index] = row;
            status_->setText(QString("Processed %1 of %2 trials…").arg(done).arg(total));
            refresh();
          },
          Qt::QueuedConnection);
    };
    const unsigned jobs = static_cast<unsigned>(std::max(1, QThread::idealThreadCount()));
    return nav::processStudy(study, {}, jobs, {}, told, options);
  }));
}

void StudyPanel::cancel() {
  if (cancelled_) cancelled_->store(true);
}

QString StudyPanel::exportTo(const QString& folder) const {
  if (auto error = nav::writeStudyOutputs(trials_, provenance_, folder.toStdString()))
    return QString::fromStdString(error->str());
  return {};
}

void StudyPanel::refresh() {
  const std::vector<nav::StudySummary> summaries = nav::studySummaries(trials_);
  summary_ = summaries.back();
  rows_->setRowCount(static_cast<int>(trials_.size()));
  for (int r = 0; r < rows_->rowCount(); ++r) {
    const nav::StudyTrial& t = trials_[static_cast<std::size_t>(r)];
    const std::string name = t.name.empty() ? t.trial_file : t.name;
    QStringList cells{QString::fromStdString(t.group.empty() ? name : t.group + " / " + name),
                      t.processed() ? (t.reference_m ? "ok" : "ok, no reference") : QString::fromStdString(t.error)};
    for (int a = 0; a < 3; ++a) {
      cells << (t.final_position_m && t.reference_m ? millimetres(t.final_position_m->value[a] - (*t.reference_m)[a])
                                                    : "–");
    }
    for (int a = 0; a < 3; ++a) cells << (t.final_position_m ? millimetres(t.final_position_m->sigma[a]) : "–");
    setRow(rows_, r, cells);
    rows_->item(r, 0)->setToolTip(QString::fromStdString(t.trial_file));
    rows_->item(r, 1)->setToolTip(cells[1]);
  }
  table_->setRowCount(2 * static_cast<int>(summaries.size()));
  const auto summaryRow = [&](int row, const std::string& name, const nav::AxisStatistics& s) {
    QStringList cells{QString::fromStdString(name), QString::number(s.count)};
    for (int a = 0; a < 3; ++a) cells << (s.count ? millimetres(s.mean[a]) : "–");
    for (int a = 0; a < 3; ++a) cells << (s.count > 1 ? millimetres(s.sd[a]) : "–");
    setRow(table_, row, cells);
  };
  for (std::size_t i = 0; i < summaries.size(); ++i) {
    const std::string group = summaries.size() > 1 ? summaries[i].group + ": " : "";
    summaryRow(2 * static_cast<int>(i), group + "base algorithm (w/o KF)", summaries[i].baseline_error_m);
    summaryRow(2 * static_cast<int>(i) + 1, group + "filter (w/ KF)", summaries[i].estimate_error_m);
  }
  if (!isRunning()) {
    status_->setText(QString("%1 trials, %2 processed, %3 with a reference position")
                         .arg(summary_.trials)
                         .arg(summary_.processed)
                         .arg(summary_.with_reference));
  }
}

}  // namespace imutrace::ui
