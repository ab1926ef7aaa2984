#pragma once
// The thin Qt 6 host of a VTK scene: a QOpenGLWidget that drives a vtkGenericOpenGLRenderWindow
// in its own context (Debian's VTK Qt module is built for Qt 5), with the mouse, wheel and keys
// forwarded to a trackball-camera interactor (its keys: r resets the camera, w and s switch
// wireframe and surface, f flies to the point under the pointer), and a triad in the lower left
// corner that names the axes as the camera turns. The design of VTK 9.1's QVTKOpenGLNativeWidget:
// VTK renders into its own framebuffer, which paintGL blits into the widget's.

#include <vtkSmartPointer.h>
#include <QOpenGLWidget>

class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkOrientationMarkerWidget;
class vtkRenderer;

namespace imutrace::ui {

/// Makes the default surface format what VTK's OpenGL2 backend needs (a 3.2 core profile with
/// depth and stencil, no multisampling); call it before the QApplication is made.
void setVtkSurfaceFormat();

class VtkView : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit VtkView(QWidget* parent = nullptr);
  ~VtkView() override;

  /// Shows `renderer` (its scene's) instead of the current one, and keeps it while it does: a
  /// scene and its view may be destroyed in either order.
  void setRenderer(vtkRenderer* renderer);

 protected:
  void initializeGL() override;
  void resizeGL(int width, int height) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void keyReleaseEvent(QKeyEvent* event) override;

 private:
  /// Releases VTK's graphics resources while the context still exists.
  void releaseGraphics();
  void forwardMouse(QMouseEvent* event, unsigned long vtk_event);
  void forwardKey(QKeyEvent* event, bool press);

  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  vtkSmartPointer<vtkOrientationMarkerWidget> orientation_;  ///< the corner triad, over renderer_
  vtkSmartPointer<vtkRenderer> renderer_;
};

}  // namespace imutrace::ui
