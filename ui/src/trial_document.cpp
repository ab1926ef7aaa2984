#include "imutrace/ui/trial_document.hpp"

#include <QFileInfo>
#include <QSettings>
#include <QtConcurrent/QtConcurrentRun>

#include "imutrace/io/atomic_file.hpp"
#include "imutrace/io/recordings.hpp"

namespace imutrace::ui {

/// One undoable edit: the edits before and after it.
class EditCommand : public QUndoCommand {
 public:
  EditCommand(TrialDocument& document, TrialEdits before, TrialEdits after, const QString& what, int merge_id)
      : QUndoCommand(what),
        document_(document),
        before_(std::move(before)),
        after_(std::move(after)),
        merge_id_(merge_id) {}
  void redo() override { document_.apply(after_); }
  void undo() override { document_.apply(before_); }
  [[nodiscard]] int id() const override { return merge_id_; }
  bool mergeWith(const QUndoCommand* other) override {
    after_ = static_cast<const EditCommand*>(other)->after_;
    return true;
  }

 private:
  TrialDocument& document_;
  TrialEdits before_, after_;
  int merge_id_;
};

struct TrialDocument::Outcome {
  unsigned generation = 0;
  std::shared_ptr<const nav::ProcessResult> result;
  std::shared_ptr<const std::vector<Plot>> plots;  ///< made here too: for an hour, ~0.6 s
  QString error;
  bool cancelled = false;
  unsigned load = 0;  ///< the recording's load it belongs to
  /// The trial file's reference-run landmarks, when this run found them.
  std::shared_ptr<const std::vector<double>> reference_landmarks;
};

namespace {

// Long enough to gather a slider's burst of moves, short against the 150 ms an update may take.
constexpr int kDebounceMs = 25;
constexpr int kAutosaveMs = 20'000;

QString message(const Diagnostic& d) {
  return QString::fromStdString(d.str());
}

}  // namespace

TrialDocument::TrialDocument(QObject* parent) : QObject(parent) {
  debounce_.setSingleShot(true);
  debounce_.setInterval(kDebounceMs);
  connect(&debounce_, &QTimer::timeout, this, &TrialDocument::startRun);
  connect(&watcher_, &QFutureWatcher<std::shared_ptr<Outcome>>::finished, this, &TrialDocument::runFinished);
  connect(&undo_, &QUndoStack::cleanChanged, this, [this](bool clean) {
    // Edits undone back to the file leave nothing to recover (a new trial's clear() is not that).
    if (clean && !loading_ && !calibration_changed_) discardAutosave();
    emit modifiedChanged(!clean);
  });
  autosave_timer_.setInterval(kAutosaveMs);
  connect(&autosave_timer_, &QTimer::timeout, this, &TrialDocument::autosave);
  autosave_timer_.start();
}

TrialDocument::~TrialDocument() {
  disconnect(&undo_, nullptr, this, nullptr);  // the stack cleared as it goes is no undo
  if (cancel_) cancel_->store(true);
  watcher_.waitForFinished();
}

/// What an import read, made in any thread and adopted in the GUI thread.
struct TrialDocument::Imported {
  std::vector<Trial> trials;
  std::optional<TrialFile> file;
  QString error;
};

TrialDocument::Imported TrialDocument::importPaths(const QStringList& paths) {
  Imported out;
  if (const auto thrown = failureThrownBy([&] { out = importPathsOf(paths); })) {
    out = Imported{};
    out.error = QString::fromStdString(*thrown);
  }
  return out;
}

TrialDocument::Imported TrialDocument::importPathsOf(const QStringList& paths) {
  Imported out;
  const auto failed = [&out](const Diagnostic& d) {
    out.error = message(d);
    return out;
  };
  std::vector<std::string> inputs;
  for (const QString& p : paths) inputs.push_back(p.toStdString());
  // A folder that holds a trial file is that trial.
  if (inputs.size() == 1 && QFileInfo(paths.front()).isDir() && QFileInfo::exists(paths.front() + "/trial.json"))
    inputs.front() = (paths.front() + "/trial.json").toStdString();
  if (inputs.size() == 1 && QFileInfo(QString::fromStdString(inputs.front())).suffix() == "json") {
    auto loaded = loadTrialFile(inputs.front());
    if (!loaded) return failed(loaded.error());
    // Checked before anything changes, so a bad file keeps the current trial.
    if (auto settings = nav::settingsForTrial(*loaded); !settings) return failed(settings.error());
    out.file = std::move(*loaded);
  }
  // Folders are searched down (a lab's exports sit in session folders); each board gets its
  // calibration from the calibrations folder of the settings.
  ImportOptions options;
  options.calibrations_folder = calibrationsFolder().toStdString();
  auto imported = importInputs(inputs, {}, options, {.recursive = true});
  if (!imported) return failed(imported.error());
  out.trials = std::move(*imported);
  return out;
}

QString TrialDocument::calibrationsFolder() {
  return QSettings().value("import/calibrationsFolder").toString();
}

void TrialDocument::setCalibrationsFolder(const QString& folder) {
  QSettings().setValue("import/calibrationsFolder", folder);
}

QString TrialDocument::adopt(Imported imported) {
  open_note_.clear();
  const std::optional<unsigned> edits_at_open = std::exchange(edits_at_open_, std::nullopt);
  if (!imported.error.isEmpty()) return imported.error;
  // Edited while the import ran, and not saved since (the open settled the edits made before).
  if (edits_at_open && *edits_at_open != edits_applied_ && isModified()) {
    if (autosavePath().isEmpty()) {
      return "not opened: " + QString::fromStdString(trial()->name) +
             " was edited while the import ran and was never saved as a trial file; save it (File ▸ Save "
             "as…) or undo the edits, then open again";
    }
    if (auto error = writeFileAtomically(autosavePath().toStdString(), editedText())) {
      return "not opened: the edits made while the import ran could not be kept: " + message(*error);
    }
    open_note_ = "the edits made to " + filePath() + " while the import ran are kept in " + autosavePath() +
                 ": open it again to recover them";
  }
  recordings_.clear();
  saved_files_.clear();
  for (Trial& t : imported.trials) recordings_.push_back(std::make_shared<const Trial>(std::move(t)));
  loadRecording(0, imported.file ? *imported.file : trialFileOf(*recordings_.front()));
  return {};
}

QString TrialDocument::open(const QStringList& paths) {
  return adopt(importPaths(paths));
}

void TrialDocument::openInBackground(const QStringList& paths) {
  const unsigned serial = ++open_serial_;
  auto* watcher = new QFutureWatcher<std::shared_ptr<Imported>>(this);
  connect(watcher, &QFutureWatcher<std::shared_ptr<Imported>>::finished, this, [this, watcher, serial] {
    watcher->deleteLater();
    if (serial != open_serial_) return;  // cancelled, or a newer open
    opening_ = false;
    emit opened(adopt(std::move(*watcher->result())));
  });
  opening_ = true;
  edits_at_open_ = edits_applied_;
  watcher->setFuture(QtConcurrent::run([paths] { return std::make_shared<Imported>(importPaths(paths)); }));
}

void TrialDocument::cancelOpen() {
  if (!opening_) return;
  ++open_serial_;  // the import runs on; its result is dropped
  opening_ = false;
  edits_at_open_.reset();
  emit opened("import cancelled");
}

void TrialDocument::cancelProcessing() {
  if (!isProcessing()) return;
  debounce_.stop();
  if (cancel_) cancel_->store(true);
  started_ = requested_;  // nothing newer is wanted
  processing_error_ =
      result_ ? "processing cancelled: what is shown belongs to the previous inputs" : "processing cancelled";
  emit resultChanged();
}

void TrialDocument::selectRecording(int index) {
  if (index < 0 || index >= recordingCount() || index == current_) return;
  const auto saved = saved_files_.find(index);
  loadRecording(
      index, saved != saved_files_.end() ? saved->second : trialFileOf(*recordings_[static_cast<std::size_t>(index)]));
}

void TrialDocument::loadRecording(int index, const TrialFile& file) {
  current_ = index;
  ++load_serial_;
  reference_landmarks_.reset();
  opened_file_ = file;
  TrialFile without_filter = file;
  without_filter.document.erase("filter");
  // open() refused a file whose settings do not read; the defaults stand in otherwise.
  const auto settings_of = [](const TrialFile& f) {
    auto s = nav::settingsForTrial(f);
    return s ? *s : nav::FilterSettings{};
  };
  noise_settings_ = settings_of(without_filter);
  trial_settings_ = settings_of(file);
  loading_ = true;
  undo_.clear();
  loading_ = false;
  calibration_changed_ = false;
  edits_ = TrialEdits{file.phases, trial_settings_, false};
  file_ = editedFile();
  auto phases = trialPhases(*trial(), edits_.manual_phases);
  phases_ = phases ? *phases : std::vector<Phase>{};
  result_.reset();
  stale_result_.reset();
  plots_.reset();
  processing_error_ = phases ? QString() : message(phases.error());
  emit trialChanged();
  emit phasesChanged();
  emit settingsChanged();
  emit modifiedChanged(false);
  requestProcessing();
}

const Trial* TrialDocument::trial() const {
  return current_ < 0 ? nullptr : recordings_[static_cast<std::size_t>(current_)].get();
}

QString TrialDocument::filePath() const {
  return file_.location.empty() ? QString() : QString::fromStdString(file_.location.string());
}

void TrialDocument::applyCalibration(const QString& path) {
  if (trial() == nullptr) {
    emit calibrationApplied("no trial to calibrate");
    return;
  }
  TrialFile file = opened_file_;
  file.calibration = std::filesystem::absolute(path.toStdString());
  if (file.sensors.size() < trial()->streams.size()) {
    emit calibrationApplied("the trial has streams from generic CSV files: name the calibration in its trial file");
    return;
  }
  struct Recalibrated {
    std::optional<Trial> trial;
    QString error;
  };
  const unsigned serial = ++calibration_serial_, loaded = load_serial_;
  auto* watcher = new QFutureWatcher<std::shared_ptr<Recalibrated>>(this);
  connect(
      watcher, &QFutureWatcher<std::shared_ptr<Recalibrated>>::finished, this, [this, watcher, serial, loaded, file] {
        watcher->deleteLater();
        if (serial != calibration_serial_) return;  // a newer calibration is on its way
        const std::shared_ptr<Recalibrated> imported = watcher->result();
        if (loaded != load_serial_ || !imported->trial) {
          emit calibrationApplied(loaded != load_serial_ ? "not applied: another recording was loaded meanwhile"
                                                         : imported->error);
          return;
        }
        recordings_[static_cast<std::size_t>(current_)] = std::make_shared<const Trial>(std::move(*imported->trial));
        opened_file_.calibration = file.calibration;
        file_ = editedFile();
        auto phases = trialPhases(*trial(), edits_.manual_phases);
        phases_ = phases ? *phases : std::vector<Phase>{};
        calibration_changed_ = true;
        result_.reset();  // of the old calibration
        plots_.reset();
        emit trialChanged();
        emit phasesChanged();
        emit modifiedChanged(true);
        requestProcessing();
        emit calibrationApplied({});
      });
  watcher->setFuture(QtConcurrent::run([file] {
    auto out = std::make_shared<Recalibrated>();
    if (const auto thrown = failureThrownBy([&] {
          if (auto t = importTrial(file)) {
            out->trial = std::move(*t);
          } else {
            out->error = message(t.error());
          }
        })) {
      out->error = QString::fromStdString(*thrown);
    }
    return out;
  }));
}

void TrialDocument::setManualPhases(std::vector<Phase> phases, const QString& what, int merge_id) {
  TrialEdits after = edits_;
  after.manual_phases = std::move(phases);
  pushEdit(std::move(after), what, merge_id);
}

void TrialDocument::resetPhases() {
  setManualPhases({}, "Reset phases to detection");
}

void TrialDocument::setSettings(const nav::FilterSettings& settings, const QString& what, int merge_id) {
  TrialEdits after = edits_;
  after.settings = settings;
  pushEdit(std::move(after), what, merge_id);
}

void TrialDocument::setSolution(Solution solution) {
  if (solution == edits_.solution()) return;
  TrialEdits after = edits_;
  after.baseline_only = solution == Solution::Baseline;
  if (solution != Solution::Baseline) after.settings.smoother = solution == Solution::Smoothed;
  pushEdit(std::move(after), "Show another solution", -1);
}

void TrialDocument::pushEdit(TrialEdits after, const QString& what, int merge_id) {
  if (trial() == nullptr) return;
  undo_.push(new EditCommand(*this, edits_, std::move(after), what, merge_id));
}

void TrialDocument::apply(const TrialEdits& edits) {
  const bool phases_differ = edits.manual_phases.size() != edits_.manual_phases.size() ||
                             !std::equal(edits.manual_phases.begin(), edits.manual_phases.end(),
                                         edits_.manual_phases.begin(), [](const Phase& a, const Phase& b) {
                                           return a.kind == b.kind && a.start_s == b.start_s && a.end_s == b.end_s;
                                         });
  edits_ = edits;
  ++edits_applied_;
  file_ = editedFile();
  if (phases_differ) {
    auto phases = trialPhases(*trial(), edits_.manual_phases);
    phases_ = phases ? *phases : std::vector<Phase>{};
    emit phasesChanged();
  } else {
    emit settingsChanged();
  }
  requestProcessing();
}

TrialFile TrialDocument::editedFile() const {
  TrialFile file = opened_file_;
  file.phases = edits_.manual_phases;
  nlohmann::json overrides = nlohmann::json::object();
  for (const nav::SettingInfo& info : nav::filterSettingInfos()) {
    const auto value = nav::settingValue(edits_.settings, info.name);
    if (value != nav::settingValue(noise_settings_, info.name)) overrides[std::string(info.name)] = *value;
  }
  if (overrides.empty()) {
    file.document.erase("filter");
  } else {
    file.document["filter"] = overrides;
  }
  return file;
}

void TrialDocument::requestProcessing() {
  ++requested_;
  emit processingStarted();
  // The first change starts at once (it runs while the window repaints); changes that follow
  // within the debounce time gather into one run after it.
  const bool idle = !running_ && !debounce_.isActive();
  debounce_.start();
  if (idle) startRun();
}

void TrialDocument::startRun() {
  if (trial() == nullptr) return;
  if (running_) {
    // The run in progress computes stale inputs: stop it; its end starts the newest.
    if (started_ != requested_) cancel_->store(true);
    return;
  }
  if (started_ == requested_ && (result_ || !processing_error_.isEmpty())) return;  // up to date
  running_ = true;
  started_ = requested_;
  cancel_ = std::make_shared<std::atomic<bool>>(false);
  auto job = [trial = recordings_[static_cast<std::size_t>(current_)], file = file_, edits = edits_, cancel = cancel_,
              generation = started_, load = load_serial_, reference = reference_landmarks_] {
    auto outcome = std::make_shared<Outcome>();
    outcome->generation = generation;
    outcome->load = load;
    // What slips past the engine's own diagnostics is this run's failure, not the program's end
    // (the watcher's result would rethrow it in the GUI thread).
    if (const auto thrown =
            failureThrownBy([&] { computeOutcome(*trial, file, edits, cancel, reference, *outcome); })) {
      outcome->result.reset();
      outcome->error = QString::fromStdString(*thrown);
    }
    return outcome;
  };
  watcher_.setFuture(QtConcurrent::run(job));
}

void TrialDocument::computeOutcome(const Trial& trial, const TrialFile& file, const TrialEdits& edits,
                                   const std::shared_ptr<std::atomic<bool>>& cancel,
                                   const std::shared_ptr<const std::vector<double>>& reference, Outcome& outcome) {
  nav::ProcessOptions options;
  options.baseline_only = edits.baseline_only;
  options.cancelled = [cancel] { return cancel->load(std::memory_order_relaxed); };
  // A reference run's landmarks are found once per trial file and kept: the magnets' places do
  // not change with a slider. The base algorithm alone gives the passes none.
  const std::vector<double> no_landmarks;
  const std::vector<double>* known = edits.baseline_only ? &no_landmarks : reference.get();
  auto setup = nav::trialSetup(file, options.cancelled, known);
  if (setup && known == nullptr && nav::landmarksFromReferenceRun(file))
    outcome.reference_landmarks = std::make_shared<const std::vector<double>>(setup->landmark_distances_m);
  auto result =
      setup ? nav::processTrial(trial, *setup, edits.settings, options) : Expected<nav::ProcessResult>(setup.error());
  if (result) {
    outcome.result = std::make_shared<const nav::ProcessResult>(std::move(*result));
  } else {
    outcome.cancelled = result.error().cancelled;
    outcome.error = message(result.error());
  }
  if (!outcome.cancelled)
    outcome.plots = std::make_shared<const std::vector<Plot>>(plotsOf(trial, outcome.result.get()));
}

void TrialDocument::runFinished() {
  running_ = false;
  const std::shared_ptr<Outcome> outcome = watcher_.result();
  if (outcome->reference_landmarks && outcome->load == load_serial_)
    reference_landmarks_ = outcome->reference_landmarks;
  if (outcome->generation != requested_) {
    // Newer inputs arrived meanwhile: compute them, unless the debounce will.
    if (!debounce_.isActive()) startRun();
    return;
  }
  if (outcome->cancelled) return;
  if (outcome->result) {
    stale_result_.reset();
    plots_ = outcome->plots;
  } else if (result_ || stale_result_) {
    // Failed: the last good result stays in view, marked as not of these inputs.
    if (result_) stale_result_ = result_;
  } else {
    plots_ = outcome->plots;  // the streams alone
  }
  result_ = outcome->result;
  processing_error_ = outcome->error;
  emit resultChanged();
}

void TrialDocument::whenProcessed(QObject* context, std::function<void()> then) {
  if (!isProcessing()) {
    then();
    return;
  }
  auto connection = std::make_shared<QMetaObject::Connection>();
  *connection = connect(this, &TrialDocument::resultChanged, context, [this, connection, then = std::move(then)] {
    if (isProcessing()) return;  // a newer run is on its way
    disconnect(*connection);
    then();
  });
}

QString TrialDocument::save(const QString& path) {
  if (trial() == nullptr) return "nothing to save";
  const QString target = path.isEmpty() ? filePath() : path;
  if (target.isEmpty()) return "choose where to save the trial file";
  TrialFile file = editedFile();
  if (file.sensors.size() < trial()->streams.size()) {
    return target +
           ": the trial has streams from generic CSV files, whose format a trial file must state (see the "
           "README's trial file); write it by hand";
  }
  const QString old_autosave = autosavePath();
  const std::filesystem::path location = std::filesystem::absolute(target.toStdString());
  if (auto error = saveTrialFile(file, location)) return message(*error);
  file.location = location;
  opened_file_ = file;
  saved_files_[current_] = file;
  file_ = editedFile();
  trial_settings_ = edits_.settings;
  calibration_changed_ = false;
  undo_.setClean();
  emit modifiedChanged(false);
  if (!old_autosave.isEmpty()) QFile::remove(old_autosave);
  QFile::remove(autosavePath());
  return {};
}

std::string TrialDocument::editedText() const {
  // A recording never saved has no place of its own: its files are named from the root.
  return serializeTrialFile(editedFile(),
                            file_.location.empty() ? std::filesystem::path("/trial.json") : file_.location);
}

QString TrialDocument::autosavePath() const {
  const QString path = filePath();
  return path.isEmpty() ? QString() : path + ".autosave";
}

void TrialDocument::autosave() {
  const QString side = autosavePath();
  if (!isModified() || side.isEmpty()) return;
  // Best effort: a failed autosave must not interrupt the user; the next tick tries again.
  (void)writeFileAtomically(side.toStdString(), editedText());
}

bool TrialDocument::hasRecoverableAutosave() const {
  const QFileInfo side(autosavePath());
  if (autosavePath().isEmpty() || !side.exists() || side.lastModified() < QFileInfo(filePath()).lastModified())
    return false;
  // An autosave that holds what the trial file holds recovers nothing.
  QFile f(autosavePath());
  if (!f.open(QIODevice::ReadOnly)) return false;
  return f.readAll().toStdString() != editedText();
}

void TrialDocument::discardAutosave() {
  if (const QString side = autosavePath(); !side.isEmpty()) QFile::remove(side);
}

QString TrialDocument::recoverAutosave() {
  auto saved = parseTrialFile(
      [&] {
        QFile f(autosavePath());
        return f.open(QIODevice::ReadOnly) ? f.readAll().toStdString() : std::string();
      }(),
      file_.location);
  if (!saved) return message(saved.error());
  auto settings = nav::settingsForTrial(*saved);
  if (!settings) return message(settings.error());
  TrialEdits recovered = edits_;
  recovered.manual_phases = saved->phases;
  recovered.settings = *settings;
  pushEdit(std::move(recovered), "Recover autosaved edits", -1);
  // A calibration applied since the last save (Calibration ▸ Save and apply) is applied again,
  // in the background as it was (calibrationApplied says when).
  if (saved->calibration && saved->calibration != opened_file_.calibration) {
    applyCalibration(QString::fromStdString(saved->calibration->string()));
  }
  return {};
}

}  // namespace imutrace::ui
