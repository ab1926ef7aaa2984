#pragma once
// The 3D scene of a processed trial, without any widget: the trajectory as a line coloured by
// speed with its colour bar, the base algorithm's trajectory as a faint line (and the board's own
// solution in orange, for a fusion recording), the path as a
// translucent pipe of its inner diameter (a thin rod for a rail), the magnets, start, exit and
// end markers, axes in metres (millimetres for a short span), and a box glyph of the IMU at the
// time cursor; without a trajectory (a failed run), the path alone under a caption saying why.
// Shown by the 3D view of the workbench and rendered offscreen for exports and tests.

#include <vtkSmartPointer.h>

#include <Eigen/Geometry>
#include <QString>
#include <memory>

#include "imutrace/io/trial_file.hpp"
#include "imutrace/nav/process.hpp"

class vtkActor;
class vtkCamera;
class vtkRenderer;

namespace imutrace::ui {

class TrajectoryScene {
 public:
  TrajectoryScene();
  ~TrajectoryScene();
  TrajectoryScene(const TrajectoryScene&) = delete;
  TrajectoryScene& operator=(const TrajectoryScene&) = delete;

  enum class Camera {
    Frame,  ///< the side view of the whole (a new trial)
    Keep,   ///< where the user left it (a new result of the same trial)
  };
  /// Replaces what the scene shows.
  void show(const nav::ProcessResult& result, const TrialFile& file, Camera camera = Camera::Frame);
  /// The path, its magnets and axes without a trajectory (a trial whose processing failed), framed.
  void showPath(const TrialFile& file);
  /// A line of text over the scene's top left corner (why there is no trajectory, or that the one
  /// shown is of earlier inputs); empty: none.
  void setCaption(const QString& text);
  [[nodiscard]] QString caption() const;
  /// The legend of what is drawn, as shown (empty: none, or hidden under a caption).
  [[nodiscard]] QString legend() const;

  enum class View {
    Side,       ///< perpendicular to the path, horizontal, a little from above
    Top,        ///< down the Z axis, the path left to right
    AlongPath,  ///< from behind the start, down the path
  };
  /// Looks at the whole trajectory and path from a standard direction.
  void setView(View view);

  /// Stretches what lies across the path by `factor` (1: true scale): a 2 cm pipe over 3 m shows
  /// the IMU's wander within it at 10× or more. The axes keep their true labels. Without a path
  /// in the trial file nothing is stretched.
  void setAcrossPathScale(double factor);

  /// A translucent tube around the estimate of radius its position σ (the largest axis's);
  /// hidden at first.
  void setSigmaTubeShown(bool shown);

  /// Moves the IMU's box glyph to the shown trajectory's position and attitude at `t_s` (the
  /// time cursor the charts share); hidden outside the trajectory.
  void setTimeCursor(double t_s);

  [[nodiscard]] vtkRenderer* renderer() const;
  /// The camera (tests).
  [[nodiscard]] vtkCamera* camera() const;

  /// Renders offscreen to a PNG of the given size; the message of what failed, or empty.
  [[nodiscard]] QString renderToPng(const QString& path, int width, int height) const;

 private:
  /// The across-path stretch of every drawn thing, the camera left where it is.
  void applyStretch(double factor);
  /// The axes' box and labels for the bounds and the stretch.
  void placeAxes();
  /// The camera at the standard view, framing the stretched scene for the renderer's aspect.
  void frame();
  /// Hides the axes the camera sees end-on.
  void updateAxisVisibility();
  /// Every text of the scene at `scale` times its size on screen (exports).
  void setTextScale(double scale) const;
  /// Nothing shown but the caption.
  void clear();
  void addMarker(vtkSmartPointer<vtkActor> actor, const Eigen::Vector3d& at);
  /// What each line and ball of a trajectory is, in the top left corner (where a caption, when
  /// there is one, goes instead).
  void addLegend(bool with_estimate, bool with_fusion, bool with_exit);
  /// The pipe (or rail) and the magnets along it, if the trial file has a path.
  void addPath(const TrialFile& file);
  /// The axes around `box`, the glyph (hidden), the stretch on everything, the camera.
  void finish(const Eigen::AlignedBox3d& box, double pipe_radius, Camera camera);

  struct Pipeline;
  std::unique_ptr<Pipeline> p_;
};

}  // namespace imutrace::ui
