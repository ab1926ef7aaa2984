#pragma once
// The trial under review in the workbench: the recording, its trial file (phases, filter
// settings, path, landmarks), the edits made to it and the latest processing of it. Every edit
// of the phases or the filter settings is an undoable command; each one asks for processing,
// which runs in the background (debounced; a stale run is cancelled and its result dropped).
// The panels read the document and ask it for changes. It holds no algorithm: processing is
// core's processTrial, as for the CLI.

#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <QStringList>
#include <QTimer>
#include <QUndoStack>
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "imutrace/io/trial_file.hpp"
#include "imutrace/nav/process.hpp"
#include "imutrace/trial.hpp"
#include "imutrace/ui/chart_data.hpp"

namespace imutrace::ui {

/// Which solution processing computes and the panels show.
enum class Solution { Smoothed, Filtered, Baseline };

/// What the user edits (and undoes): the phases set by hand and the processing settings.
struct TrialEdits {
  std::vector<Phase> manual_phases;  ///< empty: the detected phases are used
  nav::FilterSettings settings;      ///< its `smoother` switch tells smoothed from filtered
  bool baseline_only = false;

  [[nodiscard]] Solution solution() const {
    return baseline_only ? Solution::Baseline : settings.smoother ? Solution::Smoothed : Solution::Filtered;
  }
};

class TrialDocument : public QObject {
  Q_OBJECT
 public:
  explicit TrialDocument(QObject* parent = nullptr);
  ~TrialDocument() override;

  /// Imports what `paths` name (core's importInputs; a trial file brings its phases, settings,
  /// path and landmarks). On failure returns "FILE:LINE: what" and keeps the current trial.
  QString open(const QStringList& paths);
  /// The folder of calibration files each imported board's calibration is found in (settings;
  /// empty: none).
  [[nodiscard]] static QString calibrationsFolder();
  static void setCalibrationsFolder(const QString& folder);
  /// The same in a background thread: opened() tells the outcome. A newer open, or
  /// cancelOpen(), drops a running import's result (the import itself runs to its end). The
  /// current trial stays editable meanwhile; its phases and settings edited then, and not saved
  /// since, are written to its autosave as it is replaced (openNote() says so), or, for a
  /// recording never saved as a trial file, keep it: the import's result is then dropped and
  /// opened() says why. (A calibration applied meanwhile is not kept.)
  void openInBackground(const QStringList& paths);
  /// What the last open adds to its outcome (edits kept in an autosave), or empty.
  [[nodiscard]] const QString& openNote() const { return open_note_; }
  void cancelOpen();
  [[nodiscard]] bool isOpening() const { return opening_; }
  [[nodiscard]] int recordingCount() const { return static_cast<int>(recordings_.size()); }
  [[nodiscard]] const Trial& recording(int index) const { return *recordings_[static_cast<std::size_t>(index)]; }
  [[nodiscard]] int currentRecording() const { return current_; }
  /// Shows another recording of what was opened (a folder of sessions); its edits start afresh.
  void selectRecording(int index);

  [[nodiscard]] const Trial* trial() const;
  [[nodiscard]] const TrialFile& file() const { return file_; }
  [[nodiscard]] QString filePath() const;  ///< empty while it was never saved as a trial file
  [[nodiscard]] bool isModified() const { return !undo_.isClean() || calibration_changed_; }
  [[nodiscard]] QUndoStack* undoStack() { return &undo_; }

  /// Imports the trial again, in the background, with the calibration file `path` applied and
  /// named in the trial file (an unsaved change; the edits stay); calibrationApplied() tells the
  /// outcome. Another recording loaded meanwhile, or a newer call, drops it.
  void applyCalibration(const QString& path);

  /// The phases in use (by hand or detected), measured.
  [[nodiscard]] const std::vector<Phase>& phases() const { return phases_; }
  [[nodiscard]] const TrialEdits& edits() const { return edits_; }
  /// Replaces the phases by hand (an undoable edit named `what`). Consecutive edits with the
  /// same merge_id (≥ 0) are one step of the undo history, as a boundary dragged in many moves.
  void setManualPhases(std::vector<Phase> phases, const QString& what, int merge_id = -1);
  /// Back to the detected phases (undoable).
  void resetPhases();
  /// The settings the trial file gives (defaults, its noise file, its "filter" object).
  [[nodiscard]] const nav::FilterSettings& trialSettings() const { return trial_settings_; }
  void setSettings(const nav::FilterSettings& settings, const QString& what, int merge_id = -1);
  /// Undoable too: the base algorithm alone, the forward filter, or the filter and smoother.
  void setSolution(Solution solution);

  /// The newest finished processing of the current inputs; null before the first one or when it
  /// failed (processingError() says why).
  [[nodiscard]] std::shared_ptr<const nav::ProcessResult> result() const { return result_; }
  [[nodiscard]] QString processingError() const { return processing_error_; }
  /// While the newest run failed: the last good result of this trial, of other inputs (shown,
  /// marked as such); null otherwise.
  [[nodiscard]] std::shared_ptr<const nav::ProcessResult> staleResult() const { return stale_result_; }
  /// What the charts show, made in the background with each result (after a failure those of
  /// the stale result, or the raw streams alone); null until the first run ends.
  [[nodiscard]] std::shared_ptr<const std::vector<Plot>> plots() const { return plots_; }
  /// A run is wanted or in progress (a cancelled run winding down in the background is not).
  [[nodiscard]] bool isProcessing() const {
    return started_ != requested_ || (running_ && !cancel_->load(std::memory_order_relaxed));
  }
  /// Calls `then` once no run is wanted or in progress: at once when none is, else when the
  /// newest run's result (or failure) is there. Nothing is called after `context` is gone.
  void whenProcessed(QObject* context, std::function<void()> then);
  /// Stops the run in progress; the result shown stays that of the previous inputs, and
  /// processingError() says so. The next edit processes again.
  void cancelProcessing();

  /// Saves the trial file atomically to `path` (or where it came from) and forgets the autosave;
  /// the message of what failed, or empty. Raw sensor files are never written.
  QString save(const QString& path = {});
  /// The side file that autosave writes while there are unsaved edits.
  [[nodiscard]] QString autosavePath() const;
  /// Writes the side file now, when there are unsaved edits (a timer does it every 20 s).
  void autosave();
  /// True when the trial file has an autosave newer than itself that holds other edits than
  /// those shown (a crash left them behind: a normal close saves or discards them).
  [[nodiscard]] bool hasRecoverableAutosave() const;
  /// Removes the autosave (the user discarded its edits).
  void discardAutosave();
  /// Takes the autosave's phases and settings as unsaved edits.
  QString recoverAutosave();

 signals:
  void opened(const QString& error);              ///< an openInBackground finished ("" on success)
  void calibrationApplied(const QString& error);  ///< an applyCalibration finished ("" on success)
  void trialChanged();                            ///< a new recording: everything changed
  void phasesChanged();
  void settingsChanged();
  void processingStarted();
  void resultChanged();  ///< result() or processingError() changed
  void modifiedChanged(bool modified);

 private:
  friend class EditCommand;
  struct Imported;
  struct Outcome;
  /// Reads the inputs; anything thrown becomes the import's error.
  [[nodiscard]] static Imported importPaths(const QStringList& paths);
  [[nodiscard]] static Imported importPathsOf(const QStringList& paths);
  /// One run's work, in the worker: the reference run's landmarks when needed, the processing
  /// and the charts' data.
  static void computeOutcome(const Trial& trial, const TrialFile& file, const TrialEdits& edits,
                             const std::shared_ptr<std::atomic<bool>>& cancel,
                             const std::shared_ptr<const std::vector<double>>& reference, Outcome& outcome);
  QString adopt(Imported imported);
  /// Applies edits (from a command's redo or undo).
  void apply(const TrialEdits& edits);
  void pushEdit(TrialEdits after, const QString& what, int merge_id);
  void loadRecording(int index, const TrialFile& file);
  void requestProcessing();
  void startRun();
  void runFinished();
  /// The trial file with the edits: phases by hand and the settings that differ from the trial's.
  [[nodiscard]] TrialFile editedFile() const;
  /// editedFile() as its JSON text (what an autosave holds).
  [[nodiscard]] std::string editedText() const;

  std::vector<std::shared_ptr<const Trial>> recordings_;
  /// The trial files recordings of what was opened were saved as, by index: chosen again, a
  /// recording opens as its file (its edits), not as read.
  std::map<int, TrialFile> saved_files_;
  int current_ = -1;
  TrialFile opened_file_;  ///< as opened (for a session: naming its files)
  TrialFile file_;         ///< with the edits applied
  nav::FilterSettings trial_settings_;
  nav::FilterSettings noise_settings_;  ///< the defaults and the noise file: what "filter" overrides
  TrialEdits edits_;
  std::vector<Phase> phases_;
  QUndoStack undo_;

  QTimer debounce_;
  QTimer autosave_timer_;
  QFutureWatcher<std::shared_ptr<Outcome>> watcher_;
  std::shared_ptr<std::atomic<bool>> cancel_;  ///< of the run in progress
  bool running_ = false;
  bool opening_ = false;
  bool calibration_changed_ = false;  ///< since the trial file was opened or saved
  bool loading_ = false;              ///< a recording being loaded: its undo stack cleared, not undone
  unsigned open_serial_ = 0;
  unsigned edits_applied_ = 0;             ///< edits applied (made, undone, redone), to tell those made during an open
  std::optional<unsigned> edits_at_open_;  ///< edits_applied_ when a background open began
  QString open_note_;
  unsigned load_serial_ = 0;         ///< recordings loaded: a run's outcome names the one it belongs to
  unsigned calibration_serial_ = 0;  ///< applyCalibration calls: the newest one's import is used
  /// The trial file's reference-run landmarks, once a run found them (a reference run is a whole
  /// trial to process: not again at every slider move).
  std::shared_ptr<const std::vector<double>> reference_landmarks_;
  unsigned requested_ = 0, started_ = 0;  ///< generations of the inputs
  std::shared_ptr<const nav::ProcessResult> result_, stale_result_;
  std::shared_ptr<const std::vector<Plot>> plots_;
  QString processing_error_;
};

}  // namespace imutrace::ui
