#include "imutrace/ui/offscreen_render.hpp"

#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>

namespace imutrace::ui {

QString renderToPng(vtkRenderer* renderer, const QString& path, int width, int height) {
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
  window->RemoveRenderer(renderer);
  return writer->GetErrorCode() == 0 ? QString() : QString("cannot write %1").arg(path);
}

}  // namespace imutrace::ui
