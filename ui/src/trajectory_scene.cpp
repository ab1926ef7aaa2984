#include "imutrace/ui/trajectory_scene.hpp"

#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCubeAxesActor.h>
#include <vtkCubeSource.h>
#include <vtkCylinderSource.h>
#include <vtkDoubleArray.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSphereSource.h>
#include <vtkStringArray.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkTubeFilter.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "imutrace/ui/axis_ticks.hpp"
#include "imutrace/ui/offscreen_render.hpp"

namespace imutrace::ui {
namespace {

/// Text sizes on screen (pixels); exports scale them with the picture.
constexpr int kCaptionFont = 16, kBarTitleFont = 14, kLabelFont = 12;
/// The picture size whose text is as large as on screen: larger exports scale it up.
constexpr double kScreenPictureSize = 700;

/// A tube filter is slow past ~10,000 points: the drawn trajectory keeps at most this many.
constexpr std::size_t kTubePoints = 4000;
/// Points closer than this to the last one kept add nothing to the drawing (a rest, say).
constexpr double kDrawnSpacing_m = 2e-4;

/// What a drawn line carries per point.
enum class LineScalars { None, Speed, PositionSigma };

vtkSmartPointer<vtkPolyData> polyline(const nav::Trajectory& t, std::size_t from, std::size_t to, LineScalars scalars) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto values = vtkSmartPointer<vtkDoubleArray>::New();
  const std::size_t step = std::max<std::size_t>(1, (to - from) / kTubePoints);
  vtkNew<vtkCellArray> lines;
  std::vector<vtkIdType> ids;
  Eigen::Vector3d last = t.states[from].p_global_m;
  for (std::size_t k = from; k <= to; k += step) {
    const Eigen::Vector3d& p = t.states[k].p_global_m;
    if (k != from && k + step <= to && (p - last).norm() < kDrawnSpacing_m) continue;
    last = p;
    ids.push_back(points->InsertNextPoint(p.x(), p.y(), p.z()));
    // The σ tube's radius: the largest axis σ (a conservative round tube).
    values->InsertNextValue(scalars == LineScalars::PositionSigma ? t.sigma_position_m[k].maxCoeff()
                                                                  : t.states[k].v_global_mps.norm());
  }
  lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetLines(lines);
  if (scalars != LineScalars::None) data->GetPointData()->SetScalars(values);
  return data;
}

double pipeRadius(const TrialFile& file) {
  return file.path && file.path->inner_diameter_m > 0 ? 0.5 * file.path->inner_diameter_m : 0.01;
}

/// A ball at the origin (placed by its actor's position, so a stretch moves it without
/// deforming it).
vtkSmartPointer<vtkActor> marker(double radius, double r, double g, double b) {
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(24);
  sphere->SetPhiResolution(16);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(sphere->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(r, g, b);
  return actor;
}

}  // namespace

struct TrajectoryScene::Pipeline {
  vtkNew<vtkRenderer> renderer;
  double bounds[6] = {-1, 1, -1, 1, -1, 1};
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  bool has_path = false;
  double across_factor = 1;                                    ///< as asked; applied only with a path
  Eigen::Matrix3d across_scale = Eigen::Matrix3d::Identity();  ///< see setAcrossPathScale
  View view = View::Side;
  nav::Trajectory shown;  ///< for the glyph: the trajectory drawn
  vtkNew<vtkActor> glyph;
  vtkNew<vtkTransform> glyph_pose;
  double glyph_time_s = 0;
  vtkNew<vtkTransform> stretch;  ///< of every drawn thing but the axes and the glyph's shape
  vtkNew<vtkCubeAxesActor> axes;
  vtkNew<vtkTextActor> caption;
  vtkNew<vtkScalarBarActor> bar;  ///< of the speed's colours, with a trajectory
  vtkNew<vtkTextActor> legend;    ///< what each line and ball is, with a trajectory
  bool has_colour_bar = false;
  bool frame_pending = false;  ///< a standard view not yet framed at the size it is drawn at
  vtkNew<vtkCallbackCommand> before_render;
  vtkNew<vtkActor> sigma_tube;
  std::vector<std::pair<vtkSmartPointer<vtkActor>, Eigen::Vector3d>> markers;  ///< and where they are
};

TrajectoryScene::TrajectoryScene() : p_(std::make_unique<Pipeline>()) {
  p_->renderer->SetBackground(1, 1, 1);
  p_->sigma_tube->SetVisibility(false);
  p_->glyph->SetVisibility(false);  // until a time cursor inside the trajectory shows it
  vtkTextProperty* text = p_->caption->GetTextProperty();
  text->SetColor(0.7, 0, 0);
  text->SetFontSize(kCaptionFont);
  text->SetVerticalJustificationToTop();
  p_->caption->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  p_->caption->SetPosition(0.02, 0.97);
  vtkTextProperty* legend = p_->legend->GetTextProperty();
  legend->SetColor(0.25, 0.25, 0.25);
  legend->SetVerticalJustificationToTop();
  p_->legend->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  p_->legend->SetPosition(0.02, 0.97);
  p_->before_render->SetClientData(this);
  p_->before_render->SetCallback([](vtkObject*, unsigned long, void* scene, void*) {
    auto* self = static_cast<TrajectoryScene*>(scene);
    if (std::exchange(self->p_->frame_pending, false)) self->frame();
  });
  p_->renderer->AddObserver(vtkCommand::StartEvent, p_->before_render);
  // Labels as text of one size on screen: drawn in 3D they scale with the scene, and the ticks
  // of a short axis run into each other. Their unit is in each label; VTK places 2D titles over
  // the labels, so there are none (a corner triad names the axes). Set once: it also hides the
  // Z axis, which updateAxisVisibility decides.
  p_->axes->SetUse2DMode(1);
  setTextScale(1);
  p_->axes->SetXTitle("");
  p_->axes->SetYTitle("");
  p_->axes->SetZTitle("");
}

TrajectoryScene::~TrajectoryScene() {
  // The renderer may outlive the scene (a view's window holds it): it must not call back.
  p_->renderer->RemoveObserver(p_->before_render);
  // VTK 9.1's cube axes never release the labels they were given (a leak under the sanitizers).
  for (int axis = 0; axis < 3; ++axis) p_->axes->SetAxisLabels(axis, nullptr);
}

vtkRenderer* TrajectoryScene::renderer() const {
  return p_->renderer;
}

vtkCamera* TrajectoryScene::camera() const {
  return p_->renderer->GetActiveCamera();
}

void TrajectoryScene::clear() {
  p_->renderer->RemoveAllViewProps();
  p_->markers.clear();
  p_->has_path = false;
  p_->shown = {};
  p_->has_colour_bar = false;
  p_->direction = Eigen::Vector3d::UnitX();  // until a path says otherwise
  p_->glyph->SetVisibility(false);
  p_->renderer->AddViewProp(p_->caption);
}

void TrajectoryScene::addLegend(bool with_estimate, bool with_fusion, bool with_exit) {
  // Short lines: the view may be a narrow dock, with the colour bar on its right.
  std::string text = with_estimate ? "estimate: by speed\nbase algorithm: grey" : "base algorithm: by speed";
  if (with_fusion) text += "\nboard's fusion: orange line";
  text += with_exit ? "\nstart: green, exit: orange\nend: black" : "\nstart: green, end: black";
  p_->legend->SetInput(text.c_str());
  p_->legend->SetVisibility(caption().isEmpty());
  p_->renderer->AddViewProp(p_->legend);
}

void TrajectoryScene::addMarker(vtkSmartPointer<vtkActor> actor, const Eigen::Vector3d& at) {
  p_->renderer->AddActor(actor);
  p_->markers.emplace_back(std::move(actor), at);
}

void TrajectoryScene::setCaption(const QString& text) {
  p_->caption->SetInput(text.toStdString().c_str());
  p_->caption->SetVisibility(!text.isEmpty());
  p_->legend->SetVisibility(text.isEmpty());  // the caption is where the legend is
}

QString TrajectoryScene::legend() const {
  const bool shown = p_->legend->GetVisibility() && p_->renderer->HasViewProp(p_->legend);
  return shown ? QString::fromUtf8(p_->legend->GetInput()) : QString();
}

QString TrajectoryScene::caption() const {
  return p_->caption->GetVisibility() ? QString::fromUtf8(p_->caption->GetInput()) : QString();
}

void TrajectoryScene::showPath(const TrialFile& file) {
  clear();
  Eigen::AlignedBox3d box(Eigen::Vector3d::Zero());
  if (file.path) box.extend(file.path->length_m * file.path->direction_global);
  addPath(file);
  finish(box, pipeRadius(file), Camera::Frame);
}

void TrajectoryScene::show(const nav::ProcessResult& result, const TrialFile& file, Camera camera) {
  vtkRenderer* ren = p_->renderer;
  // The IMU shown at the time cursor stays there, on the new result.
  const bool glyph_shown = p_->glyph->GetVisibility() != 0;
  const double glyph_at_s = p_->glyph_time_s;
  clear();
  const nav::Trajectory& shown = result.estimate ? *result.estimate : result.baseline;
  const std::size_t from = result.motion_start_sample > 50 ? result.motion_start_sample - 50 : 0;
  const std::size_t to = result.final_sample;

  // The trajectory, a tube coloured by speed, and its colour bar.
  const auto line = polyline(shown, from, to, LineScalars::Speed);
  vtkNew<vtkTubeFilter> tube;
  tube->SetInputData(line);
  const double pipe_radius = pipeRadius(file);
  // What is drawn around the trajectory keeps to its size: a motion of centimetres without a
  // path is not buried under markers made for metres of pipe.
  Eigen::AlignedBox3d box;
  for (std::size_t k = from; k <= to; ++k) box.extend(shown.states[k].p_global_m);
  if (file.path) {
    box.extend(Eigen::Vector3d::Zero());
    box.extend(file.path->length_m * file.path->direction_global);
  }
  const double extent = std::max(box.diagonal().norm(), 1e-3);
  tube->SetRadius(std::min(0.15 * pipe_radius, 0.004 * extent));
  tube->SetNumberOfSides(12);
  double speed_range[2];
  line->GetPointData()->GetScalars()->GetRange(speed_range);
  vtkNew<vtkLookupTable> colours;
  colours->SetHueRange(0.667, 0.0);  // blue (slow) to red (fast)
  colours->SetTableRange(speed_range);
  colours->Build();
  vtkNew<vtkPolyDataMapper> tube_mapper;
  tube_mapper->SetInputConnection(tube->GetOutputPort());
  tube_mapper->SetLookupTable(colours);
  tube_mapper->SetScalarRange(speed_range);
  vtkNew<vtkActor> trajectory;
  trajectory->SetMapper(tube_mapper);
  ren->AddActor(trajectory);
  vtkScalarBarActor* bar = p_->bar;
  bar->SetLookupTable(colours);
  bar->SetTitle("m/s");
  bar->SetNumberOfLabels(5);
  bar->GetTitleTextProperty()->SetColor(0, 0, 0);
  bar->GetLabelTextProperty()->SetColor(0, 0, 0);
  bar->SetPosition(0.86, 0.15);
  bar->SetWidth(0.1);
  bar->SetHeight(0.7);
  bar->SetLabelFormat("%.2g");
  bar->UnconstrainedFontSizeOn();
  ren->AddViewProp(bar);
  p_->has_colour_bar = true;

  // The estimate's σ: a translucent tube of its radius (hidden until asked for).
  if (!shown.sigma_position_m.empty()) {
    vtkNew<vtkTubeFilter> sigma;
    sigma->SetInputData(polyline(shown, from, to, LineScalars::PositionSigma));
    sigma->SetVaryRadiusToVaryRadiusByAbsoluteScalar();
    sigma->SetNumberOfSides(16);
    vtkNew<vtkPolyDataMapper> sigma_mapper;
    sigma_mapper->SetInputConnection(sigma->GetOutputPort());
    sigma_mapper->ScalarVisibilityOff();
    p_->sigma_tube->SetMapper(sigma_mapper);
    p_->sigma_tube->GetProperty()->SetColor(0.5, 0.2, 0.7);
    p_->sigma_tube->GetProperty()->SetOpacity(0.25);
    // Unlit: where σ grows faster than the path advances (the landing) the tube's normals are
    // meaningless, and shading would paint it black.
    p_->sigma_tube->GetProperty()->SetAmbient(1);
    p_->sigma_tube->GetProperty()->SetDiffuse(0);
    ren->AddActor(p_->sigma_tube);
  }

  // The base algorithm, faint, for comparison.
  if (result.estimate) {
    vtkNew<vtkPolyDataMapper> base_mapper;
    base_mapper->SetInputData(polyline(result.baseline, from, to, LineScalars::None));
    vtkNew<vtkActor> base;
    base->SetMapper(base_mapper);
    base->GetProperty()->SetColor(0.55, 0.55, 0.55);
    base->GetProperty()->SetOpacity(0.5);
    base->UseBoundsOff();  // framing (r) is for the estimate and the pipe, not for a drift
    ren->AddActor(base);
  }
  // The board's own solution (a fusion recording), in orange: no σ, no colour by speed.
  const bool fusion_shown = result.device_fusion && result.device_fusion->trajectory.size() == shown.size();
  if (fusion_shown) {
    vtkNew<vtkPolyDataMapper> fusion_mapper;
    fusion_mapper->SetInputData(polyline(result.device_fusion->trajectory, from, to, LineScalars::None));
    vtkNew<vtkActor> fusion;
    fusion->SetMapper(fusion_mapper);
    fusion->GetProperty()->SetColor(0.95, 0.55, 0.1);
    fusion->GetProperty()->SetLineWidth(2);
    fusion->UseBoundsOff();
    ren->AddActor(fusion);
  }

  addPath(file);
  const double size = std::min(0.25 * pipe_radius + 0.004, 0.015 * extent);
  addMarker(marker(size, 0.1, 0.6, 0.2), shown.states[result.motion_start_sample].p_global_m);
  if (result.exit_sample) addMarker(marker(size, 0.95, 0.55, 0.1), shown.states[*result.exit_sample].p_global_m);
  addMarker(marker(size, 0.1, 0.1, 0.1), shown.states[to].p_global_m);
  addLegend(result.estimate.has_value(), fusion_shown, result.exit_sample.has_value());

  // The IMU at the time cursor.
  p_->shown.time_s.assign(shown.time_s.begin(), shown.time_s.end());
  p_->shown.states.assign(shown.states.begin(), shown.states.end());
  finish(box, pipe_radius, camera);
  if (glyph_shown) setTimeCursor(glyph_at_s);
}

void TrajectoryScene::addPath(const TrialFile& file) {
  // The path: a translucent pipe of its inner diameter, or a thin rod for a rail.
  if (file.path) {
    const double pipe_radius = pipeRadius(file);
    const PathSpec& path = *file.path;
    p_->direction = path.direction_global;
    p_->has_path = true;
    vtkNew<vtkCylinderSource> cylinder;  // along Y, centred on the origin
    cylinder->SetRadius(path.inner_diameter_m > 0 ? pipe_radius : 0.002);
    cylinder->SetHeight(path.length_m);
    cylinder->SetResolution(48);
    cylinder->CappingOff();
    const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitY(), path.direction_global);
    const Eigen::AngleAxisd axis_angle(turn);
    vtkNew<vtkTransform> place;
    const Eigen::Vector3d centre = 0.5 * path.length_m * path.direction_global;
    place->Translate(centre.x(), centre.y(), centre.z());
    place->RotateWXYZ(axis_angle.angle() / kDegree_rad, axis_angle.axis().x(), axis_angle.axis().y(),
                      axis_angle.axis().z());
    vtkNew<vtkTransformPolyDataFilter> placed;
    placed->SetInputConnection(cylinder->GetOutputPort());
    placed->SetTransform(place);
    vtkNew<vtkPolyDataMapper> pipe_mapper;
    pipe_mapper->SetInputConnection(placed->GetOutputPort());
    vtkNew<vtkActor> pipe;
    pipe->SetMapper(pipe_mapper);
    pipe->GetProperty()->SetColor(0.55, 0.75, 0.95);
    pipe->GetProperty()->SetOpacity(path.inner_diameter_m > 0 ? 0.25 : 0.6);
    p_->renderer->AddActor(pipe);
    // Magnets, just below the path.
    for (const double d : file.landmark_distances_m) {
      addMarker(marker(0.003, 0.6, 0.1, 0.1), d * path.direction_global - Eigen::Vector3d(0, 0, pipe_radius + 0.004));
    }
  }
}

void TrajectoryScene::finish(const Eigen::AlignedBox3d& box, double pipe_radius, Camera camera) {
  vtkRenderer* ren = p_->renderer;
  // Axes in metres around it all.
  const Eigen::Vector3d low = box.min(), high = box.max();
  p_->bounds[0] = low.x(), p_->bounds[1] = high.x(), p_->bounds[2] = low.y(), p_->bounds[3] = high.y();
  p_->bounds[4] = low.z(), p_->bounds[5] = high.z();
  vtkCubeAxesActor* axes = p_->axes;
  axes->SetCamera(ren->GetActiveCamera());
  for (int i = 0; i < 3; ++i) axes->GetLabelTextProperty(i)->SetColor(0, 0, 0);
  axes->GetXAxesLinesProperty()->SetColor(0.3, 0.3, 0.3);
  axes->GetYAxesLinesProperty()->SetColor(0.3, 0.3, 0.3);
  axes->GetZAxesLinesProperty()->SetColor(0.3, 0.3, 0.3);
  axes->SetFlyModeToOuterEdges();
  axes->UseBoundsOff();  // framing is for the scene, not for the axes' padding
  ren->AddActor(axes);
  // The IMU's glyph: a box of the MetaWear's proportions, long side along its X. Not to scale:
  // large enough to show its attitude (6 % of the scene), in a colour no speed has.
  vtkNew<vtkCubeSource> box_source;
  const double length = std::max(1.2 * pipe_radius, 0.06 * (high - low).norm());
  box_source->SetXLength(length);
  box_source->SetYLength(0.6 * length);
  box_source->SetZLength(0.3 * length);
  vtkNew<vtkPolyDataMapper> glyph_mapper;
  glyph_mapper->SetInputConnection(box_source->GetOutputPort());
  p_->glyph->SetMapper(glyph_mapper);
  p_->glyph->GetProperty()->SetColor(0.85, 0.1, 0.75);
  p_->glyph->SetUserTransform(p_->glyph_pose);
  p_->glyph->SetVisibility(false);
  vtkActorCollection* actors = ren->GetActors();
  actors->InitTraversal();
  while (vtkActor* actor = actors->GetNextActor()) {
    const bool placed = std::any_of(p_->markers.begin(), p_->markers.end(),
                                    [&](const auto& m) { return m.first.GetPointer() == actor; });
    if (!placed) actor->SetUserTransform(p_->stretch);
  }
  ren->AddActor(p_->glyph);
  if (camera == Camera::Frame) {
    p_->view = View::Side;
    setAcrossPathScale(p_->across_factor);
  } else {
    applyStretch(p_->across_factor);
  }
}

void TrajectoryScene::setTimeCursor(double t_s) {
  const nav::Trajectory& tr = p_->shown;
  const bool inside = tr.size() > 1 && t_s >= tr.time_s.front() && t_s <= tr.time_s.back();
  p_->glyph->SetVisibility(inside);
  p_->glyph_time_s = t_s;
  if (!inside) return;
  const auto k =
      static_cast<std::size_t>(std::lower_bound(tr.time_s.begin(), tr.time_s.end(), t_s) - tr.time_s.begin());
  const Eigen::Vector3d& p = tr.states[std::min(k, tr.size() - 1)].p_global_m;
  const Eigen::AngleAxisd attitude(nav::attitudeAt(tr, t_s));
  // Placed where the stretched trajectory is, in its own shape.
  const Eigen::Vector3d at = p_->across_scale * p;
  p_->glyph_pose->Identity();
  p_->glyph_pose->Translate(at.x(), at.y(), at.z());
  p_->glyph_pose->RotateWXYZ(attitude.angle() / kDegree_rad, attitude.axis().x(), attitude.axis().y(),
                             attitude.axis().z());
}

void TrajectoryScene::setSigmaTubeShown(bool shown) {
  p_->sigma_tube->SetVisibility(shown);
}

void TrajectoryScene::setAcrossPathScale(double factor) {
  applyStretch(factor);
  setView(p_->view);
}

void TrajectoryScene::applyStretch(double factor) {
  // In path coordinates (along, across, across) the scale is diag(1, f, f): I + (f − 1)(I − ddᵀ).
  const Eigen::Vector3d& d = p_->direction;
  const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - d * d.transpose();
  p_->across_factor = factor;
  if (!p_->has_path) factor = 1;  // nothing lies across a path the trial does not have
  p_->across_scale = Eigen::Matrix3d::Identity() + (factor - 1) * across;
  vtkNew<vtkMatrix4x4> matrix;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) matrix->SetElement(r, c, p_->across_scale(r, c));
  p_->stretch->SetMatrix(matrix);
  placeAxes();
  updateAxisVisibility();
  for (const auto& [actor, at] : p_->markers) {
    const Eigen::Vector3d moved = p_->across_scale * at;
    actor->SetPosition(moved.x(), moved.y(), moved.z());
  }
  if (p_->glyph->GetVisibility()) setTimeCursor(p_->glyph_time_s);
}

void TrajectoryScene::placeAxes() {
  // The axes frame the stretched scene and label it in true units (exact for a path along an
  // axis). An axis is never shorter on screen than a quarter of the longest, so its labels have
  // room (a pipe's width, a rest's few millimetres); one spanning less than 0.2 m is in mm.
  const double* b = p_->bounds;
  Eigen::Vector3d low(b[0], b[2], b[4]), high(b[1], b[3], b[5]);
  const Eigen::Vector3d scale = p_->across_scale.diagonal().cwiseAbs().cwiseMax(1e-9);
  // The labels are ours (VTK's formats and tick choice give 0.00 five times over a few mm; see
  // axis_ticks.hpp), the axis set to run from the first of them to the last.
  // Twice: an axis the ticks lengthen may make another too short.
  vtkCubeAxesActor* axes = p_->axes;
  std::array<AxisTicks, 3> ticks;
  std::array<bool, 3> mm{};
  for (int pass = 0; pass < 2; ++pass) {
    const double longest = (high - low).cwiseProduct(scale).maxCoeff();
    for (int i = 0; i < 3; ++i) {
      // 0.3: the ticks may then shorten it by up to a tenth.
      const double least = std::max(0.3 * longest, 1e-3) / scale[i];  // true length
      const double grow = std::max(0.0, least - (high[i] - low[i]));
      low[i] -= 0.5 * grow, high[i] += 0.5 * grow;
      const auto k = static_cast<std::size_t>(i);
      mm[k] = high[i] - low[i] < 0.2;
      const double unit = mm[k] ? 1000 : 1;
      ticks[k] = axisTicks(low[i] * unit, high[i] * unit);
      low[i] = ticks[k].first / unit, high[i] = ticks[k].last() / unit;
    }
  }
  using SetRange = void (vtkCubeAxesActor::*)(double, double);
  const std::array<SetRange, 3> ranges{&vtkCubeAxesActor::SetXAxisRange, &vtkCubeAxesActor::SetYAxisRange,
                                       &vtkCubeAxesActor::SetZAxisRange};
  for (std::size_t i = 0; i < 3; ++i) {
    const AxisTicks& t = ticks[i];
    (axes->*ranges[i])(t.first, t.last());
    vtkNew<vtkStringArray> labels;
    // VTK starts a label beside an upright axis at its tick, whose line hid a minus sign: a space
    // before a negative label keeps it clear (before every label, the labels of an axis across
    // a narrow view ran into each other).
    for (const std::string& text : axisTickLabels(t, mm[i] ? "mm" : "m"))
      labels->InsertNextValue(text.starts_with('-') ? " " + text : text);
    axes->SetAxisLabels(static_cast<int>(i), labels);
  }
  const Eigen::Vector3d a = p_->across_scale * low, c = p_->across_scale * high;
  const Eigen::Vector3d lo = a.cwiseMin(c), hi = a.cwiseMax(c);
  double stretched[6] = {lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z()};
  axes->SetBounds(stretched);
}

void TrajectoryScene::setView(View view) {
  p_->view = view;
  frame();
  // Framed again at the first render: the view's size (its aspect) may not be final yet.
  p_->frame_pending = true;
}

void TrajectoryScene::frame() {
  const View view = p_->view;
  vtkCamera* camera = p_->renderer->GetActiveCamera();
  // The axes' box, in the stretched scene: it holds the scene, and its labels are to be seen.
  double seen_bounds[6];
  std::copy_n(p_->axes->GetBounds(), 6, seen_bounds);
  const Eigen::Vector3d centre = 0.5 * Eigen::Vector3d(seen_bounds[0] + seen_bounds[1], seen_bounds[2] + seen_bounds[3],
                                                       seen_bounds[4] + seen_bounds[5]);
  Eigen::Vector3d side = p_->direction.cross(Eigen::Vector3d::UnitZ());
  if (side.norm() < 1e-6) side = Eigen::Vector3d::UnitX();
  side.normalize();
  // Side: the path runs left to right.
  Eigen::Vector3d eye = centre + side + Eigen::Vector3d(0, 0, 0.5), up = Eigen::Vector3d::UnitZ();
  switch (view) {
    case View::Side:
      break;
    case View::Top:
      eye = centre + Eigen::Vector3d::UnitZ();
      up = -side;  // the path runs left to right, seen from above
      break;
    case View::AlongPath:
      eye = centre - p_->direction;
      break;
  }
  camera->SetFocalPoint(centre.x(), centre.y(), centre.z());
  camera->SetPosition(eye.x(), eye.y(), eye.z());
  camera->SetViewUp(up.x(), up.y(), up.z());
  updateAxisVisibility();
  p_->renderer->ResetCamera(seen_bounds);
  // The colour bar takes the right edge: the scene is framed in what it leaves, with room for
  // the axes' labels.
  camera->SetWindowCenter(p_->has_colour_bar ? 0.12 : 0, 0);
  camera->Zoom(0.9);
}

void TrajectoryScene::updateAxisVisibility() {
  // An axis seen end-on piles its tick labels into one spot: hidden (its 2D labels too, which
  // the axis's own visibility leaves drawn).
  vtkCamera* camera = p_->renderer->GetActiveCamera();
  double focal[3], eye[3];
  camera->GetFocalPoint(focal);
  camera->GetPosition(eye);
  const Eigen::Vector3d looking =
      (Eigen::Vector3d(focal[0], focal[1], focal[2]) - Eigen::Vector3d(eye[0], eye[1], eye[2])).normalized();
  vtkCubeAxesActor* axes = p_->axes;
  axes->SetXAxisVisibility(std::abs(looking.x()) < 0.8);
  axes->SetXAxisLabelVisibility(std::abs(looking.x()) < 0.8);
  axes->SetYAxisVisibility(std::abs(looking.y()) < 0.8);
  axes->SetYAxisLabelVisibility(std::abs(looking.y()) < 0.8);
  axes->SetZAxisVisibility(std::abs(looking.z()) < 0.8);
  axes->SetZAxisLabelVisibility(std::abs(looking.z()) < 0.8);
}

void TrajectoryScene::setTextScale(double scale) const {
  const auto size = [scale](int pixels) { return static_cast<int>(std::lround(pixels * scale)); };
  p_->caption->GetTextProperty()->SetFontSize(size(kCaptionFont));
  p_->legend->GetTextProperty()->SetFontSize(size(kLabelFont));
  p_->bar->GetTitleTextProperty()->SetFontSize(size(kBarTitleFont));
  p_->bar->GetLabelTextProperty()->SetFontSize(size(kLabelFont));
  p_->bar->SetMaximumWidthInPixels(size(80));
  for (int i = 0; i < 3; ++i) p_->axes->GetLabelTextProperty(i)->SetFontSize(size(kLabelFont));
}

QString TrajectoryScene::renderToPng(const QString& path, int width, int height) const {
  // Framed on the axes' box as the view is, with the triad that names the axes, and text as
  // large against the picture as on a screen's view.
  ExportFraming framing;
  framing.bounds.emplace();
  std::copy_n(p_->axes->GetBounds(), 6, framing.bounds->begin());
  framing.axes_triad = true;
  setTextScale(std::max(1.0, std::min(width, height) / kScreenPictureSize));
  const QString error = ui::renderToPng(p_->renderer, path, width, height, framing);
  setTextScale(1);
  return error;
}

}  // namespace imutrace::ui
