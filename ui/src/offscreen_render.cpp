#include "imutrace/ui/offscreen_render.hpp"

#include <vtkAxesActor.h>
#include <vtkCamera.h>
#include <vtkCaptionActor2D.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPropCollection.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>
#include <QOpenGLContext>

namespace imutrace::ui {

vtkSmartPointer<vtkAxesActor> makeAxesTriad() {
  auto triad = vtkSmartPointer<vtkAxesActor>::New();
  for (vtkCaptionActor2D* caption :
       {triad->GetXAxisCaptionActor2D(), triad->GetYAxisCaptionActor2D(), triad->GetZAxisCaptionActor2D()}) {
    caption->GetCaptionTextProperty()->SetColor(0, 0, 0);
    caption->GetCaptionTextProperty()->ShadowOff();
    caption->GetCaptionTextProperty()->ItalicOff();
  }
  return triad;
}

QString renderToPng(vtkRenderer* shown, const QString& path, int width, int height, const ExportFraming& framing) {
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(shown->GetBackground());
  vtkNew<vtkCamera> camera;
  camera->DeepCopy(shown->GetActiveCamera());
  renderer->SetActiveCamera(camera);
  vtkPropCollection* props = shown->GetViewProps();
  props->InitTraversal();
  while (vtkProp* prop = props->GetNextProp()) renderer->AddViewProp(prop);
  // The view's direction, framed tightly for the export's own aspect.
  if (framing.bounds) {
    std::array<double, 6> bounds = *framing.bounds;
    renderer->ResetCamera(bounds.data());
  } else {
    renderer->ResetCamera();
  }
  camera->Zoom(1.05);

  vtkNew<vtkRenderWindow> window;
  window->SetShowWindow(false);
  window->SetMultiSamples(0);
  window->SetSize(width, height);
  window->AddRenderer(renderer);
  vtkNew<vtkRenderer> corner;  // the triad, turned as the scene is
  if (framing.axes_triad) {
    window->SetNumberOfLayers(2);
    corner->SetLayer(1);
    corner->SetViewport(0, 0, 0.12, 0.12 * width / height);
    corner->AddViewProp(makeAxesTriad());
    corner->GetActiveCamera()->DeepCopy(camera);
    corner->ResetCamera();
    window->AddRenderer(corner);
  }
  window->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(path.toLocal8Bit().constData());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  // The props' graphics resources move between contexts (VTK releases them in the context they
  // were made in); the window's own context is current now, whatever Qt believes: Qt is told
  // none is, so that its next paint makes the view's context current again.
  window->Finalize();
  if (QOpenGLContext* current = QOpenGLContext::currentContext()) current->doneCurrent();
  return writer->GetErrorCode() == 0 ? QString() : QString("cannot write %1").arg(path);
}

}  // namespace imutrace::ui
