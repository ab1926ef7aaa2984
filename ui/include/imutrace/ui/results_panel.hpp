#pragma once
// The Results panel: what processing found, with σ: the final and exit positions (and their
// error against the trial's reference, when it gives one), the estimated biases and gyroscope
// scale, the magnet passes used, the measurements' count, and the notes on how it was done.

#include <QWidget>

class QTextBrowser;

namespace imutrace::ui {

class TrialDocument;

class ResultsPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ResultsPanel(TrialDocument* document, QWidget* parent = nullptr);
  [[nodiscard]] QString text() const;

 private:
  void refresh();

  TrialDocument* document_;
  QTextBrowser* view_ = nullptr;
};

}  // namespace imutrace::ui
