#pragma once
// The workbench's main window. For now: open a trial (a trial file, MetaBase files or folders,
// CSV files; from the menu or dropped on the window), review its streams and timing health, and
// for a trial file see its processed trajectory in 3D.

#include <QMainWindow>
#include <QStringList>
#include <memory>
#include <vector>

#include "imutrace/trial.hpp"

class QComboBox;
class QLabel;
class QListWidget;
class QTableView;

namespace imutrace::ui {

class StreamHealthModel;
class TrajectoryScene;
class VtkView;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Imports what `paths` name (see core's importInputs) and shows it. On failure the message
  /// ("FILE:LINE: what") is returned and shown in the status bar; the current trial stays.
  QString openInputs(const QStringList& paths);

  [[nodiscard]] const std::vector<Trial>& trials() const { return trials_; }
  [[nodiscard]] int currentTrial() const;
  [[nodiscard]] const StreamHealthModel& healthModel() const { return *health_model_; }
  [[nodiscard]] QStringList warnings() const;

 protected:
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void closeEvent(QCloseEvent* event) override;

 private:
  void buildMenus();
  void showTrial(int index);
  void openWithDialog(bool folder);
  /// Processes a trial file's trial and shows its trajectory in the 3D view.
  void showTrajectory(const QString& trial_file);

  std::vector<Trial> trials_;
  QComboBox* trial_choice_ = nullptr;
  QLabel* trial_summary_ = nullptr;
  QTableView* health_view_ = nullptr;
  StreamHealthModel* health_model_ = nullptr;
  QListWidget* warning_list_ = nullptr;
  std::unique_ptr<TrajectoryScene> scene_;
  VtkView* view_ = nullptr;  ///< none on Qt's offscreen platform, which cannot show OpenGL widgets
};

}  // namespace imutrace::ui
