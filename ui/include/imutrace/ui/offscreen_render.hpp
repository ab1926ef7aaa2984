#pragma once
// A VTK renderer drawn once into an offscreen window and written to PNG (exports and tests of
// the 3D scenes, without a widget).

#include <QString>

class vtkRenderer;

namespace imutrace::ui {

/// The message of what failed, or empty.
[[nodiscard]] QString renderToPng(vtkRenderer* renderer, const QString& path, int width, int height);

}  // namespace imutrace::ui
