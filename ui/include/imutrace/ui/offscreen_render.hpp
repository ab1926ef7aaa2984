#pragma once
// A VTK scene drawn once into an offscreen window and written to PNG (exports and tests of the 3D
// scenes, without a widget).

#include <QString>

class vtkRenderer;

namespace imutrace::ui {

/// Draws what `shown` shows, through a copy of its camera reframed to the picture, in a window and renderer of the
/// export's own: a renderer belongs to one window, and `shown` stays with the view that shows it.
/// The message of what failed, or empty.
[[nodiscard]] QString renderToPng(vtkRenderer* shown, const QString& path, int width, int height);

}  // namespace imutrace::ui
