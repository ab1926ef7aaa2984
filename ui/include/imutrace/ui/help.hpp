#pragma once
// Help > Mouse and keys (every chart and 3D gesture and key in one table) and Help > User guide
// (the README, bundled with its pictures, so it is there without a network or a source tree).

#include <QString>

class QDialog;
class QWidget;

namespace imutrace::ui {

/// The table of mouse gestures and keys, as HTML.
[[nodiscard]] QString mouseAndKeysHtml();

/// The dialogs, not yet shown (the caller shows them; tests read them).
[[nodiscard]] QDialog* makeMouseAndKeysDialog(QWidget* parent);
[[nodiscard]] QDialog* makeUserGuideDialog(QWidget* parent);

}  // namespace imutrace::ui
