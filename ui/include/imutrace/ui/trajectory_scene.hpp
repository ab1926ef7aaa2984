#pragma once
// The 3D scene of a processed trial, without any widget: the trajectory as a line coloured by
// speed with its colour bar, the base algorithm's trajectory as a faint line, the path as a
// translucent pipe of its inner diameter (a thin rod for a rail), the magnets, start, exit and
// end markers, metre axes. Shown by the 3D view of the workbench and rendered offscreen for
// exports and tests.

#include <QString>
#include <memory>

#include "imutrace/nav/process.hpp"
#include "imutrace/trial_file.hpp"

class vtkRenderer;

namespace imutrace::ui {

class TrajectoryScene {
 public:
  TrajectoryScene();
  ~TrajectoryScene();
  TrajectoryScene(const TrajectoryScene&) = delete;
  TrajectoryScene& operator=(const TrajectoryScene&) = delete;

  /// Replaces what the scene shows.
  void show(const nav::ProcessResult& result, const TrialFile& file);

  /// Looks from the side of the path (perpendicular to it, horizontal), all of it in view.
  void viewFromSide();

  [[nodiscard]] vtkRenderer* renderer() const;

  /// Renders offscreen to a PNG of the given size; the message of what failed, or empty.
  [[nodiscard]] QString renderToPng(const QString& path, int width, int height) const;

 private:
  struct Pipeline;
  std::unique_ptr<Pipeline> p_;
};

}  // namespace imutrace::ui
