#pragma once
// The Study panel: a study file's trials, or trial files, processed alike in the background on
// every core (progress, cancel), one row per trial (its group, its final-position error against
// its reference, with σ, or why it failed) and the thesis's table beneath: per group and axis the
// mean and standard deviation of the error for the base algorithm and the filter. It exports the
// CLI's study files (not the trials' own outputs); a double-clicked row opens its trial in the
// workbench.

#include <QFutureWatcher>
#include <QStringList>
#include <QWidget>
#include <atomic>
#include <memory>
#include <vector>

#include "imutrace/io/study_outputs.hpp"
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

  /// Starts processing a study file, or the trial files `inputs` name (files, or folders searched
  /// for trial.json); finished() when done or cancelled (the rows not begun then say so).
  void process(const QStringList& inputs);
  void cancel();
  [[nodiscard]] bool isRunning() const { return watcher_.isRunning(); }
  /// Writes the study's outputs into `folder`; the message of what failed, or empty.
  QString exportTo(const QString& folder) const;

  [[nodiscard]] const std::vector<nav::StudyTrial>& trials() const { return trials_; }
  [[nodiscard]] const nav::StudySummary& summary() const { return summary_; }  ///< of all its trials
  [[nodiscard]] const QTableWidget* table() const { return table_; }           ///< the summary
  [[nodiscard]] const QTableWidget* rows() const { return rows_; }             ///< a row a trial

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
  nav::StudyProvenance provenance_;
  std::shared_ptr<std::atomic<bool>> cancelled_;
  QFutureWatcher<std::vector<nav::StudyTrial>> watcher_;
};

}  // namespace imutrace::ui
