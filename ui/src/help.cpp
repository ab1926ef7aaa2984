#include "imutrace/ui/help.hpp"

#include <QDialog>
#include <QDialogButtonBox>
#include <QTextBrowser>
#include <QUrl>
#include <QVBoxLayout>

namespace imutrace::ui {
namespace {

QDialog* textDialog(const QString& title, QWidget* parent, QSize size, QTextBrowser** browser) {
  auto* dialog = new QDialog(parent);
  dialog->setWindowTitle(title);
  dialog->setAttribute(Qt::WA_DeleteOnClose);
  auto* layout = new QVBoxLayout(dialog);
  *browser = new QTextBrowser(dialog);
  (*browser)->setOpenExternalLinks(true);
  layout->addWidget(*browser);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
  QObject::connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::reject);
  layout->addWidget(buttons);
  dialog->resize(size);
  return dialog;
}

}  // namespace

QString mouseAndKeysHtml() {
  const auto row = [](const char* what, const char* does) {
    return QString("<tr><td><b>%1</b></td><td>%2</td></tr>").arg(what, does);
  };
  QString html = "<h3>Charts (every chart of the stack shares one time axis)</h3><table cellpadding='3'>";
  html += row("Wheel", "zoom in time about the pointer");
  html += row("Left drag", "zoom to the dragged time range");
  html += row("Click", "the time cursor (the IMU's place and attitude in 3D, the phase it is in)");
  html += row("Left drag on a phase boundary", "move the boundary (the pointer becomes ↔ over it); one undo step");
  html += row("Middle drag, or Shift + left drag", "pan in time");
  html += row("Right click", "cursors A and B, split, remove or relabel the phase there, hide the chart");
  html += row("Click on a legend entry", "hide or show that line");
  html += row("Home", "the whole trial (View > Reset zoom)");
  html += "</table><h3>3D view</h3><table cellpadding='3'>";
  html += row("Left drag", "turn the scene");
  html += row("Shift + left drag, or middle drag", "move the scene");
  html += row("Ctrl + left drag", "spin about the view direction");
  html += row("Wheel, or right drag", "zoom");
  html += row("r", "frame the estimate and the pipe (the base algorithm's drift is left out)");
  html += row("w / s", "wireframe / surfaces");
  html += row("f", "fly to the point under the pointer");
  html += "</table><h3>Keys</h3><table cellpadding='3'>";
  html += row("Ctrl+O / Ctrl+S / Ctrl+Shift+S", "open, save, save as");
  html += row("Ctrl+Z / Ctrl+Shift+Z", "undo, redo (phase edits, filter settings)");
  html += row("Tab, then arrows or wheel", "move a filter slider (the wheel moves a slider only once it has focus)");
  html += "</table>";
  return html;
}

QDialog* makeMouseAndKeysDialog(QWidget* parent) {
  QTextBrowser* browser = nullptr;
  QDialog* dialog = textDialog("Mouse and keys", parent, QSize(620, 600), &browser);
  browser->setHtml(mouseAndKeysHtml());
  return dialog;
}

QDialog* makeUserGuideDialog(QWidget* parent) {
  QTextBrowser* browser = nullptr;
  QDialog* dialog = textDialog("imutrace user guide", parent, QSize(900, 700), &browser);
  // Relative links and pictures (docs/…) resolve against the bundled README's own address.
  browser->setSource(QUrl("qrc:/guide/README.md"), QTextDocument::MarkdownResource);
  return dialog;
}

}  // namespace imutrace::ui
