#include "imutrace/ui/vtk_view.hpp"

#include <vtkAxesActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkOpenGLState.h>
#include <vtkOrientationMarkerWidget.h>
#include <vtkRenderer.h>
#include <QCursor>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QSurfaceFormat>
#include <QWheelEvent>

#include "imutrace/ui/offscreen_render.hpp"

namespace imutrace::ui {
namespace {

/// VTK asks through events whether its context is current, to make it current, and what it
/// supports; the answers come from the widget's context.
void answerWindow(vtkObject*, unsigned long event, void* client, void* call_data) {
  auto* view = static_cast<VtkView*>(client);
  QOpenGLContext* context = view->context();
  switch (event) {
    case vtkCommand::WindowMakeCurrentEvent:
      // The context's own makeCurrent: QOpenGLWidget::makeCurrent would rebind Qt's framebuffer
      // behind VTK's state cache.
      if (context != nullptr && QOpenGLContext::currentContext() != context) context->makeCurrent(context->surface());
      break;
    case vtkCommand::WindowIsCurrentEvent:
      *static_cast<bool*>(call_data) = context != nullptr && QOpenGLContext::currentContext() == context;
      break;
    case vtkCommand::WindowSupportsOpenGLEvent:
    case vtkCommand::WindowIsDirectEvent:
      *static_cast<int*>(call_data) = 1;
      break;
    default:
      break;
  }
}

/// VTK's event for a press or release of a mouse button; 0 for buttons VTK does not know.
unsigned long buttonEvent(Qt::MouseButton button, bool press) {
  switch (button) {
    case Qt::LeftButton:
      return press ? vtkCommand::LeftButtonPressEvent : vtkCommand::LeftButtonReleaseEvent;
    case Qt::MiddleButton:
      return press ? vtkCommand::MiddleButtonPressEvent : vtkCommand::MiddleButtonReleaseEvent;
    case Qt::RightButton:
      return press ? vtkCommand::RightButtonPressEvent : vtkCommand::RightButtonReleaseEvent;
    default:
      return 0;
  }
}

}  // namespace

void setVtkSurfaceFormat() {
  QSurfaceFormat format;
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setSamples(0);
  QSurfaceFormat::setDefaultFormat(format);
}

VtkView::VtkView(QWidget* parent) : QOpenGLWidget(parent) {
  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  window_->SetOwnContext(false);
  window_->SetMultiSamples(0);  // ~4× faster under Mesa's llvmpipe
  window_->SetFrameBlitModeToNoBlit();
  setFocusPolicy(Qt::StrongFocus);  // keys go to the interactor
  window_->SetReadyForRendering(false);
  vtkNew<vtkCallbackCommand> answer;
  answer->SetCallback(answerWindow);
  answer->SetClientData(this);
  for (const unsigned long event : {vtkCommand::WindowMakeCurrentEvent, vtkCommand::WindowIsCurrentEvent,
                                    vtkCommand::WindowSupportsOpenGLEvent, vtkCommand::WindowIsDirectEvent}) {
    window_->AddObserver(event, answer);
  }
  interactor_ = vtkSmartPointer<vtkGenericRenderWindowInteractor>::New();
  interactor_->SetRenderWindow(window_);
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  interactor_->SetInteractorStyle(style);
  interactor_->EnableRenderOff();  // the widget renders, in paintGL
  vtkNew<vtkCallbackCommand> repaint;
  repaint->SetCallback([](vtkObject*, unsigned long, void* client, void*) { static_cast<VtkView*>(client)->update(); });
  repaint->SetClientData(this);
  interactor_->AddObserver(vtkCommand::RenderEvent, repaint);
  interactor_->Initialize();
  orientation_ = vtkSmartPointer<vtkOrientationMarkerWidget>::New();
  orientation_->SetOrientationMarker(makeAxesTriad());
  orientation_->SetInteractor(interactor_);
  orientation_->SetViewport(0, 0, 0.16, 0.16);
  setMouseTracking(false);
  setMinimumSize(200, 150);
}

VtkView::~VtkView() {
  makeCurrent();
  orientation_->SetEnabled(0);  // its renderer's resources go in this context
  releaseGraphics();
  doneCurrent();
  window_->RemoveAllObservers();
  interactor_->RemoveAllObservers();
}

void VtkView::setRenderer(vtkRenderer* renderer) {
  orientation_->SetEnabled(0);
  if (renderer_ != nullptr) window_->RemoveRenderer(renderer_);
  renderer_ = renderer;
  if (renderer_ != nullptr) {
    window_->AddRenderer(renderer_);
    // The triad follows this renderer's camera, in a renderer of its own over it.
    orientation_->SetCurrentRenderer(renderer_);
    orientation_->SetEnabled(1);
    orientation_->InteractiveOff();
  }
  update();
}

void VtkView::releaseGraphics() {
  if (context() == nullptr) return;
  disconnect(context(), &QOpenGLContext::aboutToBeDestroyed, this, nullptr);
  window_->Finalize();
  window_->SetReadyForRendering(false);
}

void VtkView::initializeGL() {
  // Re-parenting a QOpenGLWidget destroys its context and makes a new one: this runs again.
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] {
    makeCurrent();
    releaseGraphics();
    doneCurrent();
  });
  window_->SetReadyForRendering(true);
  window_->OpenGLInitContext();
}

void VtkView::resizeGL(int width, int height) {
  const double ratio = devicePixelRatioF();
  const int w = static_cast<int>(width * ratio), h = static_cast<int>(height * ratio);
  window_->SetSize(w, h);
  interactor_->UpdateSize(w, h);
}

void VtkView::paintGL() {
  vtkOpenGLState* state = window_->GetState();
  state->Reset();  // Qt changed the GL state since VTK last looked
  window_->Render();
  // VTK's image into the widget's framebuffer, then alpha to 1 (else grabs come out transparent).
  const int* size = window_->GetSize();
  state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
  window_->BlitDisplayFramebuffer(0, 0, 0, size[0], size[1], 0, 0, size[0], size[1], GL_COLOR_BUFFER_BIT, GL_NEAREST);
  state->vtkglColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  state->vtkglClearColor(0, 0, 0, 1);
  state->vtkglClear(GL_COLOR_BUFFER_BIT);
  state->vtkglColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  state->Reset();
}

void VtkView::forwardMouse(QMouseEvent* event, unsigned long vtk_event) {
  const double ratio = devicePixelRatioF();
  const QPointF at = event->position();
  interactor_->SetEventInformationFlipY(static_cast<int>(at.x() * ratio), static_cast<int>(at.y() * ratio),
                                        (event->modifiers() & Qt::ControlModifier) ? 1 : 0,
                                        (event->modifiers() & Qt::ShiftModifier) ? 1 : 0);
  interactor_->InvokeEvent(vtk_event, event);
}

void VtkView::mousePressEvent(QMouseEvent* event) {
  if (const unsigned long e = buttonEvent(event->button(), true)) forwardMouse(event, e);
}

void VtkView::mouseReleaseEvent(QMouseEvent* event) {
  if (const unsigned long e = buttonEvent(event->button(), false)) forwardMouse(event, e);
}

void VtkView::mouseMoveEvent(QMouseEvent* event) {
  forwardMouse(event, vtkCommand::MouseMoveEvent);
}

void VtkView::keyPressEvent(QKeyEvent* event) {
  forwardKey(event, true);
}

void VtkView::keyReleaseEvent(QKeyEvent* event) {
  forwardKey(event, false);
}

void VtkView::forwardKey(QKeyEvent* event, bool press) {
  // Printable keys only: they are what VTK's interactor styles act on (as characters).
  const QString text = event->text();
  if (text.size() != 1 || !text.front().isPrint()) {
    if (press) {
      QOpenGLWidget::keyPressEvent(event);
    } else {
      QOpenGLWidget::keyReleaseEvent(event);
    }
    return;
  }
  const char key = text.front().toLatin1();
  const char keysym[2] = {key, '\0'};
  const QPoint at = mapFromGlobal(QCursor::pos());
  interactor_->SetEventInformationFlipY(at.x(), at.y(), (event->modifiers() & Qt::ControlModifier) ? 1 : 0,
                                        (event->modifiers() & Qt::ShiftModifier) ? 1 : 0, key,
                                        event->isAutoRepeat() ? 1 : 0, keysym);
  interactor_->InvokeEvent(press ? vtkCommand::KeyPressEvent : vtkCommand::KeyReleaseEvent, event);
  if (press) interactor_->InvokeEvent(vtkCommand::CharEvent, event);
  update();
}

void VtkView::wheelEvent(QWheelEvent* event) {
  const double ratio = devicePixelRatioF();
  const QPointF at = event->position();
  interactor_->SetEventInformationFlipY(static_cast<int>(at.x() * ratio), static_cast<int>(at.y() * ratio));
  interactor_->InvokeEvent(
      event->angleDelta().y() > 0 ? vtkCommand::MouseWheelForwardEvent : vtkCommand::MouseWheelBackwardEvent, event);
}

}  // namespace imutrace::ui
