#include "imutrace/ui/calibration_scene.hpp"

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCubeAxesActor.h>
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
#include <vtkTextProperty.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>

#include <Eigen/LU>
#include <algorithm>

#include "imutrace/ui/offscreen_render.hpp"

namespace imutrace::ui {

namespace {

/// The axes' tick labels only where they fit: in a laptop's docked panel (140 px high) the
/// labels of ten ticks overlapped into one smudge; the titles keep the units.
void labelTicksWhereTheyFit(vtkObject* caller, unsigned long, void* axes, void*) {
  if (axes == nullptr) return;
  const int* size = static_cast<vtkRenderer*>(caller)->GetSize();
  constexpr int kRoomForLabels_px = 240;
  const bool room = std::min(size[0], size[1]) >= kRoomForLabels_px;
  auto* a = static_cast<vtkCubeAxesActor*>(axes);
  a->SetXAxisLabelVisibility(room);
  a->SetYAxisLabelVisibility(room);
  a->SetZAxisLabelVisibility(room);
}

}  // namespace

struct CalibrationScene::Pipeline {
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkCallbackCommand> label_ticks;  ///< its client data: the scene's axes, or none
};

CalibrationScene::CalibrationScene() : p_(std::make_unique<Pipeline>()) {
  p_->renderer->SetBackground(1, 1, 1);
  p_->label_ticks->SetCallback(labelTicksWhereTheyFit);
  p_->renderer->AddObserver(vtkCommand::StartEvent, p_->label_ticks);
}

CalibrationScene::~CalibrationScene() = default;

vtkRenderer* CalibrationScene::renderer() const {
  return p_->renderer;
}

void CalibrationScene::show(const std::vector<Eigen::Vector3d>& raw, const SensorCalibration& fit, double magnitude_si,
                            double scale, const QString& unit) {
  vtkRenderer* ren = p_->renderer;
  p_->label_ticks->SetClientData(nullptr);  // the axes go with the props
  ren->RemoveAllViewProps();
  if (raw.empty()) return;
  // The points, coloured by how far the calibrated value's magnitude is from the expected one.
  vtkNew<vtkPoints> points;
  vtkNew<vtkDoubleArray> misfit;
  const Eigen::Matrix3d M_inverse = fit.matrix.inverse();
  double worst = 0;
  for (const Eigen::Vector3d& r : raw) {
    const Eigen::Vector3d shown = scale * r;
    points->InsertNextPoint(shown.x(), shown.y(), shown.z());
    const double off =
        fit.fitted ? 100 * std::abs((M_inverse * r - fit.bias).norm() - magnitude_si) / magnitude_si : 0.0;
    misfit->InsertNextValue(off);
    worst = std::max(worst, off);
  }
  vtkNew<vtkCellArray> vertices;
  for (vtkIdType id = 0; id < points->GetNumberOfPoints(); ++id) vertices->InsertNextCell(1, &id);
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(points);
  cloud->SetVerts(vertices);
  cloud->GetPointData()->SetScalars(misfit);
  vtkNew<vtkPolyDataMapper> cloud_mapper;
  cloud_mapper->SetInputData(cloud);
  vtkNew<vtkLookupTable> colours;
  colours->SetHueRange(0.667, 0.0);  // blue (on the ellipsoid) to red (the worst)
  colours->SetTableRange(0, std::max(worst, 1e-3));
  colours->Build();
  cloud_mapper->SetLookupTable(colours);
  cloud_mapper->SetScalarRange(0, std::max(worst, 1e-3));
  if (fit.fitted) {
    vtkNew<vtkScalarBarActor> bar;
    bar->SetLookupTable(colours);
    bar->SetTitle("misfit %");
    bar->SetNumberOfLabels(4);
    bar->SetLabelFormat("%.2g");
    bar->GetTitleTextProperty()->SetColor(0, 0, 0);
    bar->GetLabelTextProperty()->SetColor(0, 0, 0);
    bar->SetPosition(0.88, 0.15);
    bar->SetWidth(0.1);
    bar->SetHeight(0.7);
    ren->AddViewProp(bar);
  }
  vtkNew<vtkActor> cloud_actor;
  cloud_actor->SetMapper(cloud_mapper);
  cloud_actor->GetProperty()->SetPointSize(raw.size() < 200 ? 9 : 3);
  ren->AddActor(cloud_actor);

  // The fitted ellipsoid: raw = M (true + bias) with |true| the expected magnitude, i.e. the
  // sphere of that radius centred on the bias, mapped by M.
  if (fit.fitted) {
    vtkNew<vtkSphereSource> sphere;
    sphere->SetRadius(magnitude_si);
    sphere->SetCenter(fit.bias.x(), fit.bias.y(), fit.bias.z());
    sphere->SetThetaResolution(36);
    sphere->SetPhiResolution(18);
    vtkNew<vtkMatrix4x4> m;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m->SetElement(r, c, scale * fit.matrix(r, c));
    vtkNew<vtkTransform> map;
    map->SetMatrix(m);
    vtkNew<vtkTransformPolyDataFilter> ellipsoid;
    ellipsoid->SetInputConnection(sphere->GetOutputPort());
    ellipsoid->SetTransform(map);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(ellipsoid->GetOutputPort());
    vtkNew<vtkActor> surface;
    surface->SetMapper(mapper);
    surface->GetProperty()->SetRepresentationToWireframe();
    surface->GetProperty()->SetColor(0.4, 0.55, 0.8);
    surface->GetProperty()->SetOpacity(0.35);
    ren->AddActor(surface);
  }
  vtkNew<vtkCubeAxesActor> axes;
  double bounds[6];
  ren->ComputeVisiblePropBounds(bounds);
  axes->SetBounds(bounds);
  axes->SetCamera(ren->GetActiveCamera());
  const QByteArray u = unit.toUtf8();
  axes->SetXTitle(("x (" + u + ")").constData());
  axes->SetYTitle(("y (" + u + ")").constData());
  axes->SetZTitle(("z (" + u + ")").constData());
  for (int i = 0; i < 3; ++i) {
    axes->GetTitleTextProperty(i)->SetColor(0, 0, 0);
    axes->GetLabelTextProperty(i)->SetColor(0, 0, 0);
  }
  axes->SetFlyModeToOuterEdges();
  ren->AddActor(axes);
  p_->label_ticks->SetClientData(axes.GetPointer());
  ren->ResetCamera();
}

QString CalibrationScene::renderToPng(const QString& path, int width, int height) const {
  return ui::renderToPng(p_->renderer, path, width, height);
}

}  // namespace imutrace::ui
