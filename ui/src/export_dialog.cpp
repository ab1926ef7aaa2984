#include "imutrace/ui/export_dialog.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardItemModel>

namespace imutrace::ui {
namespace {

// A chart at 2400 × 1000 pixels and 300 DPI is 203 × 85 mm: a page's width.
constexpr int kDefaultWidth = 2400, kDefaultHeight = 1000, kDefaultDpi = 300;
constexpr int kDefault3dHeight = 1500;

QSpinBox* spinBox(int low, int high, int value, int step, const QString& suffix, QWidget* parent) {
  auto* box = new QSpinBox(parent);
  box->setRange(low, high);
  box->setValue(value);
  box->setSingleStep(step);
  box->setSuffix(suffix);
  return box;
}

}  // namespace

ExportDialog::ExportDialog(Mode mode, const std::vector<std::pair<QString, QString>>& targets, const QString& folder,
                           QWidget* parent)
    : QDialog(parent), mode_(mode), folder_(mode == Mode::OneFile ? folder : QFileInfo(folder).path()) {
  setWindowTitle(mode == Mode::OneFile ? "Export" : "Export all plots and CSV files");
  auto* form = new QFormLayout(this);
  if (mode == Mode::OneFile) {
    target_ = new QComboBox(this);
    for (const auto& [id, title] : targets) target_->addItem(title, id);
    format_ = new QComboBox(this);
    format_->addItem("PNG (pixels)", "png");
    format_->addItem("SVG (vector)", "svg");
    format_->addItem("PDF (vector)", "pdf");
    form->addRow("Export", target_);
    form->addRow("Format", format_);
  }
  width_ = spinBox(200, 20000, kDefaultWidth, 100, " px", this);
  height_ = spinBox(100, 20000, kDefaultHeight, 100, " px", this);
  dpi_ = spinBox(30, 1200, kDefaultDpi, 50, " DPI", this);
  auto* size = new QHBoxLayout;
  size->addWidget(width_);
  size->addWidget(new QLabel("×", this));
  size->addWidget(height_);
  size->addWidget(dpi_);
  form->addRow("Size", size);
  physical_ = new QLabel(this);
  form->addRow("", physical_);
  if (mode == Mode::OneFile) {
    cursors_ = new QCheckBox("Draw the A/B and time cursors", this);
    form->addRow("", cursors_);
  }
  path_ = new QLineEdit(this);
  path_->setMinimumWidth(360);
  auto* browse = new QPushButton("Browse…", this);
  auto* where = new QHBoxLayout;
  where->addWidget(path_, 1);
  where->addWidget(browse);
  form->addRow(mode == Mode::OneFile ? "File" : "Folder", where);
  if (mode == Mode::AllIntoFolder) {
    form->addRow("", new QLabel("Every chart as PNG, SVG and PDF, the 3D view, the CSV files and the summary; "
                                "the folder is created if it does not exist.",
                                this));
    path_->setText(folder);
  } else {
    path_->setText(QDir(folder).filePath("plot.png"));
  }
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  buttons->button(QDialogButtonBox::Ok)->setText("Export");
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(browse, &QPushButton::clicked, this, &ExportDialog::browse);
  for (QSpinBox* box : {width_, height_, dpi_})
    connect(box, &QSpinBox::valueChanged, this, &ExportDialog::updatePhysicalSize);
  if (mode == Mode::OneFile) {
    connect(target_, &QComboBox::currentIndexChanged, this, [this] {
      // The 3D view is a picture of pixels: PNG only, and a taller default.
      const bool three_d = target_->currentData().toString() == kExport3dView;
      auto* formats = static_cast<QStandardItemModel*>(format_->model());
      for (int row = 1; row < format_->count(); ++row) formats->item(row)->setEnabled(!three_d);
      if (three_d) format_->setCurrentIndex(0);
      // A height left at the other kind's default follows the kind; one typed stays.
      if (height_->value() == (three_d ? kDefaultHeight : kDefault3dHeight))
        height_->setValue(three_d ? kDefault3dHeight : kDefaultHeight);
      cursors_->setEnabled(!three_d);
      dpi_->setEnabled(!three_d);  // pixels only
      physical_->setVisible(!three_d);
      updatePath();
    });
    connect(format_, &QComboBox::currentIndexChanged, this, &ExportDialog::updatePath);
    updatePath();
  }
  updatePhysicalSize();
}

void ExportDialog::setTarget(const QString& id) {
  if (const int i = target_ ? target_->findData(id) : -1; i >= 0) target_->setCurrentIndex(i);
}

void ExportDialog::setFormat(const QString& suffix) {
  if (const int i = format_ ? format_->findData(suffix) : -1; i >= 0) format_->setCurrentIndex(i);
}

void ExportDialog::updatePath() {
  QString file = path_->text().trimmed();
  if (QFileInfo(file).isRelative()) file = QDir(folder_).filePath(file);
  const QString folder = QFileInfo(file).absolutePath();
  const QString id = target_->currentData().toString();
  path_->setText(QDir(folder).filePath(id + "." + format_->currentData().toString()));
}

void ExportDialog::updatePhysicalSize() {
  const double mm_per_pixel = 25.4 / dpi_->value();
  physical_->setText(QString("%1 × %2 mm on paper")
                         .arg(width_->value() * mm_per_pixel, 0, 'f', 0)
                         .arg(height_->value() * mm_per_pixel, 0, 'f', 0));
}

void ExportDialog::browse() {
  QString chosen;
  if (mode_ == Mode::AllIntoFolder) {
    chosen = QFileDialog::getExistingDirectory(this, "Export into", QFileInfo(path_->text()).absolutePath());
  } else {
    const QString suffix = format_->currentData().toString();
    chosen = QFileDialog::getSaveFileName(this, "Export to", path_->text(),
                                          QString("%1 (*.%2)").arg(suffix.toUpper(), suffix));
  }
  if (!chosen.isEmpty()) path_->setText(chosen);
}

ExportRequest ExportDialog::request() const {
  ExportRequest r;
  r.path = path_->text().trimmed();
  if (QFileInfo(r.path).isRelative()) r.path = QDir(folder_).filePath(r.path);  // in the folder proposed
  r.pixels = QSize(width_->value(), height_->value());
  r.dpi = dpi_->value();
  if (mode_ == Mode::OneFile) {
    r.target = target_->currentData().toString();
    r.with_cursors = cursors_->isChecked();
    // The file has the format chosen: a name typed without it, or with another, gets its suffix.
    const QString suffix = format_->currentData().toString();
    const QFileInfo file(r.path);
    if (file.suffix().toLower() != suffix) r.path = QDir(file.path()).filePath(file.completeBaseName() + "." + suffix);
  }
  return r;
}

}  // namespace imutrace::ui
