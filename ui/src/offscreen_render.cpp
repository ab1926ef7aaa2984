#include "imutrace/ui/offscreen_render.hpp"

#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPropCollection.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>
#include <QOpenGLContext>

namespace imutrace::ui {

QString renderToPng(vtkRenderer* shown, const QString& path, int width, int height) {
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(shown->GetBackground());
  vtkNew<vtkCamera> camera;
  camera->DeepCopy(shown->GetActiveCamera());
  renderer->SetActiveCamera(camera);
  vtkPropCollection* props = shown->GetViewProps();
  props->InitTraversal();
  while (vtkProp* prop = props->GetNextProp()) renderer->AddViewProp(prop);
  // The view's direction, framed tightly for the export's own aspect.
  renderer->ResetCamera();
  camera->Zoom(1.05);

  vtkNew<vtkRenderWindow> window;
  window->SetShowWindow(false);
  window->SetMultiSamples(0);
  window->SetSize(width, height);
  window->AddRenderer(renderer);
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
