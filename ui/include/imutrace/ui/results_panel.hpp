#pragma once
// The Results panel: what processing found, with σ: the final and exit positions (and their
// error against the trial's reference, when it gives one), the estimated biases and gyroscope
// scale, the magnet passes used, the measurements' count, and the notes on how it was done. A
// failed run is said first, in red; the last good result then stays, greyed and marked.

#include <QWidget>

#include "imutrace/nav/process.hpp"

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
  /// The tables and notes of one result.
  [[nodiscard]] QString resultHtml(const nav::ProcessResult& result) const;

  TrialDocument* document_;
  QTextBrowser* view_ = nullptr;
};

}  // namespace imutrace::ui
