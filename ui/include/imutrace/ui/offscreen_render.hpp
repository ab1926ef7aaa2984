#pragma once
// A VTK scene drawn once into an offscreen window and written to PNG (exports and tests of the 3D
// scenes, without a widget).

#include <vtkSmartPointer.h>

#include <QString>
#include <array>
#include <optional>

class vtkAxesActor;
class vtkRenderer;

namespace imutrace::ui {

/// The X/Y/Z triad drawn in a corner of the 3D views (black labels, no shadow).
[[nodiscard]] vtkSmartPointer<vtkAxesActor> makeAxesTriad();

struct ExportFraming {
  std::optional<std::array<double, 6>> bounds;  ///< what the picture frames; every prop when none
  bool axes_triad = false;                      ///< the triad in the lower left corner
};

/// Draws what `shown` shows, through a copy of its camera reframed to the picture, in a window and renderer of the
/// export's own: a renderer belongs to one window, and `shown` stays with the view that shows it.
/// The message of what failed, or empty.
[[nodiscard]] QString renderToPng(vtkRenderer* shown, const QString& path, int width, int height,
                                  const ExportFraming& framing = {});

}  // namespace imutrace::ui
