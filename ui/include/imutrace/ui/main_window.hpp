#pragma once
// The workbench's main window: the panels as docks (Trial, Signals, Phases, Filter, Results, 3D,
// Calibration, Study; their layout remembered between runs) around one TrialDocument, the menus
// (open, import, recent files, save, exports, undo and redo, views), drag and drop of files, and
// the questions before unsaved edits are lost or when an autosave can be recovered.

#include <QMainWindow>
#include <QStringList>
#include <memory>
#include <vector>

class QLabel;
class QToolButton;

namespace imutrace::ui {

class CalibrationPanel;
class FilterPanel;
class PhasePanel;
class ResultsPanel;
class SignalCharts;
class StudyPanel;
class TrialDocument;
class TrialPanel;
class TrajectoryScene;
class VtkView;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Opens what `paths` name (a trial file, MetaBase files or folders, CSV files) in the
  /// background, the window live meanwhile; opened() tells the outcome. On failure the message
  /// ("FILE:LINE: what") is shown in the status bar (and a message box, when interactive) and the
  /// current trial stays.
  void open(const QStringList& paths);

  /// Off for tests and screenshots: no questions asked (unsaved edits, autosaves).
  void setInteractive(bool interactive) { interactive_ = interactive; }

  /// Writes every chart (PNG, SVG, PDF; `chart_pixels` at `dpi`), the 3D view (PNG, with a
  /// display) and the trial's CSV files and summary into `folder` (created if need be), named by
  /// what they hold; the message of what failed, or empty. Of the finished result: while a run
  /// is in progress it refuses (TrialDocument::whenProcessed waits for it).
  QString exportAll(const QString& folder, QSize chart_pixels = {2400, 1000}, int dpi = 300);
  /// The samples of the shown solution within the charts' time range, as trajectory.csv.
  QString exportVisibleCsv(const QString& path);

  [[nodiscard]] TrialDocument& document() { return *document_; }
  [[nodiscard]] SignalCharts& charts() { return *charts_; }
  [[nodiscard]] TrialPanel& trialPanel() { return *trial_panel_; }
  [[nodiscard]] FilterPanel& filterPanel() { return *filter_panel_; }
  [[nodiscard]] PhasePanel& phasePanel() { return *phase_panel_; }
  [[nodiscard]] ResultsPanel& resultsPanel() { return *results_panel_; }
  [[nodiscard]] StudyPanel& studyPanel() { return *study_panel_; }
  /// The 3D view's scene; null where there is no 3D view.
  [[nodiscard]] const TrajectoryScene* trajectoryScene() const { return scene_.get(); }

 signals:
  /// An open() finished: "" when the inputs are shown, else why not (the trial shown stays).
  void opened(const QString& error);

 protected:
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void closeEvent(QCloseEvent* event) override;
  void showEvent(QShowEvent* event) override;

 private:
  void buildDocks();
  /// The first layout: every dock in its place, sized for the window as it is now.
  void resetLayout();
  void buildMenus();
  void openWithDialog(bool folder);
  /// The end of an open(): the status bar, the recent files, an autosave to recover.
  void finishOpening(const QString& error);
  void rememberRecent(const QString& path);
  void fillRecentMenu();
  bool saveAs();
  /// Asks what to do with unsaved edits, or with a recording never saved as a trial file; false
  /// when the user cancels.
  bool settleUnsavedEdits();
  /// Switches to recording `index` of what was opened, once the current one's edits are settled.
  void selectRecording(int index);
  /// The export dialog, then the export it asks for.
  void exportWithDialog();
  /// Says in the status bar what was exported, or what failed (also in a message box).
  void reportExport(const QString& path, const QString& error);
  /// Where file dialogs start: the trial file's folder, else the folder last opened, else home.
  [[nodiscard]] QString trialFolder() const;
  void showResultIn3d();
  void updateTitle();

  TrialDocument* document_ = nullptr;
  TrialPanel* trial_panel_ = nullptr;
  QString shown_processing_error_;  ///< the failure the status bar was given, while it stands
  SignalCharts* charts_ = nullptr;
  PhasePanel* phase_panel_ = nullptr;
  FilterPanel* filter_panel_ = nullptr;
  ResultsPanel* results_panel_ = nullptr;
  CalibrationPanel* calibration_panel_ = nullptr;
  StudyPanel* study_panel_ = nullptr;
  std::unique_ptr<TrajectoryScene> scene_;
  VtkView* view_ = nullptr;  ///< none on Qt's offscreen platform, which cannot show OpenGL widgets
  QMenu* recent_menu_ = nullptr;
  std::vector<QAction*> trial_actions_;  ///< what needs an open trial: saving it and exporting
  QMenu* view_menu_ = nullptr;
  QLabel* busy_ = nullptr;
  QToolButton* cancel_ = nullptr;
  QStringList opening_;          ///< what the open in progress names
  bool open_cancelled_ = false;  ///< the user cancelled the open in progress
  bool interactive_ = true;
  double across_scale_ = 10;  ///< of the 3D view
  bool frame_3d_ = true;      ///< the next result shown in 3D is a new trial's: framed
  bool layout_set_ = false;   ///< the user's saved layout, or the first one made at first show
  QByteArray default_state_;  ///< the docks as built, for View > Reset layout
};

}  // namespace imutrace::ui
