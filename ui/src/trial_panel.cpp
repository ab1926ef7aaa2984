#include "imutrace/ui/trial_panel.hpp"

#include <QComboBox>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QSplitter>
#include <QTableView>
#include <QVBoxLayout>
#include <cmath>

#include "imutrace/timing/timing_report.hpp"
#include "imutrace/ui/stream_health_model.hpp"
#include "imutrace/ui/trial_document.hpp"

namespace imutrace::ui {

TrialPanel::TrialPanel(TrialDocument* document, QWidget* parent)
    : QWidget(parent), document_(document), health_model_(new StreamHealthModel(this)) {
  auto* layout = new QVBoxLayout(this);
  recordings_ = new QComboBox(this);
  recordings_->setToolTip("The recordings found in what was opened");
  recordings_->setVisible(false);
  summary_ = new QLabel("Open a trial file, or drop MetaBase exports here.", this);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  summary_->setWordWrap(true);
  health_view_ = new QTableView(this);
  health_view_->setModel(health_model_);
  health_view_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  health_view_->verticalHeader()->hide();
  health_view_->setSelectionBehavior(QAbstractItemView::SelectRows);
  warning_list_ = new QListWidget(this);
  warning_list_->setWordWrap(true);
  auto* splitter = new QSplitter(Qt::Vertical, this);
  splitter->addWidget(health_view_);
  splitter->addWidget(warning_list_);
  splitter->setStretchFactor(0, 3);
  splitter->setStretchFactor(1, 1);
  layout->addWidget(recordings_);
  layout->addWidget(summary_);
  layout->addWidget(new QLabel("<b>Timing health</b> (clock model per stream)", this));
  layout->addWidget(splitter, 1);
  connect(recordings_, &QComboBox::activated, this, &TrialPanel::recordingChosen);
  connect(document_, &TrialDocument::trialChanged, this, &TrialPanel::refresh);
}

QStringList TrialPanel::warnings() const {
  QStringList out;
  for (int i = 0; i < warning_list_->count(); ++i) out << warning_list_->item(i)->text();
  return out;
}

void TrialPanel::showCurrentRecording() {
  const QSignalBlocker block(recordings_);
  recordings_->setCurrentIndex(document_->currentRecording());
}

void TrialPanel::refresh() {
  const Trial* trial = document_->trial();
  if (trial == nullptr) return;
  {
    const QSignalBlocker block(recordings_);
    recordings_->clear();
    for (int i = 0; i < document_->recordingCount(); ++i)
      recordings_->addItem(QString::fromStdString(document_->recording(i).name));
    recordings_->setCurrentIndex(document_->currentRecording());
    recordings_->setVisible(document_->recordingCount() > 1);
  }
  const auto health = timingHealth(*trial);
  QString device;
  for (const auto& s : trial->streams) {
    if (!s.provenance.device_address.empty()) {
      device =
          QString(", device %1, firmware %2")
              .arg(QString::fromStdString(s.provenance.device_address), QString::fromStdString(s.provenance.firmware));
      break;
    }
  }
  summary_->setText(QString("<b>%1</b>: %2 streams; time 0 is the first accelerometer row, epoch %3 ms%4%5")
                        .arg(QString::fromStdString(trial->name).toHtmlEscaped())
                        .arg(trial->streams.size())
                        .arg(std::llround(trial->origin_epoch_s * 1e3))
                        .arg(device)
                        .arg(trial->calibration.empty()
                                 ? "; <b>no calibration applied</b>"
                                 : "; calibrated by " + QString::fromStdString(trial->calibration)));
  warning_list_->clear();
  for (const auto& w : trial->warnings) warning_list_->addItem(QString::fromStdString(w.str()));
  for (const auto& h : health) {
    for (const auto& w : h.warnings) warning_list_->addItem(QString::fromStdString(h.sensor + ": " + w));
  }
  if (warning_list_->count() == 0) warning_list_->addItem("No timing problems found.");
  health_model_->setHealth(health);
}

}  // namespace imutrace::ui
