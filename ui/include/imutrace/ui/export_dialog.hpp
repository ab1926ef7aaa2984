#pragma once
// The one dialog of an export: what (a chart or the 3D view), the format, the size in pixels and
// the DPI (with the physical size they make), the cursors or not, and the file; or, for *Export
// all*, the size, the DPI and a folder (created when it does not exist yet). It starts in the
// folder it is given (the trial's; for Export all, the folder proposed).

#include <QDialog>
#include <QSize>
#include <QString>
#include <utility>
#include <vector>

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QSpinBox;

namespace imutrace::ui {

/// The target id that stands for the 3D view (PNG only).
inline const QString kExport3dView = "3d";

struct ExportRequest {
  QString target;  ///< a chart's id, or kExport3dView; empty for Export all
  QString path;    ///< the file, or Export all's folder
  QSize pixels;    ///< of the PNG; with `dpi`, the physical size of SVG and PDF
  int dpi = 300;
  bool with_cursors = false;
};

class ExportDialog : public QDialog {
  Q_OBJECT
 public:
  enum class Mode { OneFile, AllIntoFolder };
  /// `targets`: (id, title) of what may be exported in OneFile mode.
  ExportDialog(Mode mode, const std::vector<std::pair<QString, QString>>& targets, const QString& folder,
               QWidget* parent = nullptr);

  [[nodiscard]] ExportRequest request() const;

  /// The target and format chosen (tests drive the dialog through them).
  void setTarget(const QString& id);
  void setFormat(const QString& suffix);

 private:
  /// The file name follows the target and the format; the folder stays the one chosen.
  void updatePath();
  void updatePhysicalSize();
  void browse();

  Mode mode_;
  QString folder_;  ///< where a relative name typed goes
  QComboBox* target_ = nullptr;
  QComboBox* format_ = nullptr;
  QSpinBox* width_ = nullptr;
  QSpinBox* height_ = nullptr;
  QSpinBox* dpi_ = nullptr;
  QLabel* physical_ = nullptr;
  QCheckBox* cursors_ = nullptr;
  QLineEdit* path_ = nullptr;
};

}  // namespace imutrace::ui
