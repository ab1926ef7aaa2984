#pragma once
// The Filter panel: the solution (base algorithm, forward filter, filter and smoother), a switch
// per measurement kind and a slider per numeric setting (logarithmic where the range spans
// decades) with its value and unit beside it, from core's settings table; back to the defaults
// or to the trial's values (its noise file from Allan deviation and its "filter" object).
// Every change is an undoable edit of the document, which recomputes in the background.

#include <QWidget>
#include <map>
#include <string>

class QCheckBox;
class QComboBox;
class QLineEdit;
class QSlider;

namespace imutrace::ui {

class TrialDocument;

class FilterPanel : public QWidget {
  Q_OBJECT
 public:
  explicit FilterPanel(TrialDocument* document, QWidget* parent = nullptr);

  /// The slider of a numeric setting (object name "slider-NAME"); null for a switch.
  [[nodiscard]] QSlider* slider(const std::string& name) const;
  /// The value box of a numeric setting; null for a switch.
  [[nodiscard]] QLineEdit* valueBox(const std::string& name) const;

 signals:
  /// A value typed that cannot be taken, and why (the box shows the value in effect again).
  void statusMessage(const QString& message);

 private:
  struct Row {
    QSlider* slider = nullptr;
    QLineEdit* value = nullptr;
    QCheckBox* toggle = nullptr;
  };
  void refresh();
  void change(const std::string& name, double value);

  TrialDocument* document_;
  QComboBox* solution_ = nullptr;
  std::map<std::string, Row, std::less<>> rows_;
  bool refreshing_ = false;
};

}  // namespace imutrace::ui
