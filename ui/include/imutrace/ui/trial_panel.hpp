#pragma once
// The Trial panel: the recordings found in what was opened (a folder may hold several), the
// trial's device and time origin, the timing-health report per stream and its warnings.

#include <QStringList>
#include <QWidget>

class QComboBox;
class QLabel;
class QListWidget;
class QTableView;

namespace imutrace::ui {

class StreamHealthModel;
class TrialDocument;

class TrialPanel : public QWidget {
  Q_OBJECT
 public:
  explicit TrialPanel(TrialDocument* document, QWidget* parent = nullptr);

  [[nodiscard]] const StreamHealthModel& healthModel() const { return *health_model_; }
  [[nodiscard]] QStringList warnings() const;
  /// Shows the document's current recording in the list again (a switch that was cancelled).
  void showCurrentRecording();

 signals:
  /// The user chose recording `index` of what was opened; the window settles the current one's
  /// edits before the document switches.
  void recordingChosen(int index);

 private:
  void refresh();

  TrialDocument* document_;
  QComboBox* recordings_ = nullptr;
  QLabel* summary_ = nullptr;
  QTableView* health_view_ = nullptr;
  StreamHealthModel* health_model_ = nullptr;
  QListWidget* warning_list_ = nullptr;
};

}  // namespace imutrace::ui
