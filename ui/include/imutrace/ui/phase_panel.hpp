#pragma once
// The Phases panel: the phases in use with their statistics (updated as boundaries move), the
// kind chosen per row, start and end edited as numbers, split at the time cursor, remove, back
// to detection, undo and redo. Every change is an undoable edit of the document.

#include <QWidget>

class QTableWidget;
class QLabel;

namespace imutrace::ui {

class TrialDocument;

class PhasePanel : public QWidget {
  Q_OBJECT
 public:
  explicit PhasePanel(TrialDocument* document, QWidget* parent = nullptr);

  /// Where "Split at the time cursor" splits.
  void setTimeCursor(double t_s) { time_cursor_s_ = t_s; }
  [[nodiscard]] const QTableWidget* table() const { return table_; }

 signals:
  void statusMessage(const QString& message);

 private:
  enum Column { Kind, Start, End, Duration, AccelMean, AccelSd, AccelPeak, GyroMean, GyroPeak, Source, Columns };
  void refresh();
  void cellEdited(int row, int column);

  TrialDocument* document_;
  QTableWidget* table_ = nullptr;
  QLabel* origin_ = nullptr;
  double time_cursor_s_ = 0;
};

}  // namespace imutrace::ui
