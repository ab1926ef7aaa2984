#pragma once
// The Study panel: many trial files processed alike in the background (progress, cancel), one
// row per trial (its final-position error against its reference, with σ, or why it failed) and
// the thesis's table beneath: per axis the mean and standard deviation of the error for the
// base algorithm and the filter. The rows and the table export as the CLI's trials.csv and
// table.csv; a double-clicked row opens its trial in the workbench.

#include <QFutureWatcher>
#include <QStringList>
#include <QWidget>
#include <atomic>
#include <memory>
#include <vector>

#include "imutrace/nav/study.hpp"

class QLabel;
class QPushButton;
class QTableWidget;

namespace imutrace::ui {

class StudyPanel : public QWidget {
  Q_OBJECT
 public:
  explicit StudyPanel(QWidget* parent = nullptr);
  ~StudyPanel() override;

  /// Starts processing the trial files `inputs` name (files, or folders searched for trial.json);
  /// finished() when done or cancelled.
  void process(const QStringList& inputs);
  void cancel();
  [[nodiscard]] bool isRunning() const { return watcher_.isRunning(); }
  /// Writes trials.csv and table.csv into `folder`; the message of what failed, or empty.
  QString exportTo(const QString& folder) const;

  [[nodiscard]] const std::vector<nav::StudyTrial>& trials() const { return trials_; }
  [[nodiscard]] const nav::StudySummary& summary() const { return summary_; }
  [[nodiscard]] const QTableWidget* table() const { return table_; }  ///< the summary
  [[nodiscard]] const QTableWidget* rows() const { return rows_; }    ///< a row a trial

 signals:
  void finished();
  void openTrialRequested(const QString& trial_file);

 private:
  void refresh();

  QLabel* status_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QPushButton* export_ = nullptr;  ///< enabled once a study has trials
  QString folder_;                 ///< of the study's first input: where its export is offered
  QTableWidget* rows_ = nullptr;
  QTableWidget* table_ = nullptr;
  std::vector<nav::StudyTrial> trials_;
  nav::StudySummary summary_;
  std::shared_ptr<std::atomic<bool>> cancelled_;
  QFutureWatcher<void> watcher_;
};

}  // namespace imutrace::ui
