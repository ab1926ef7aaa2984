// The Qt 6 host of a VTK scene, on a real X server (xvfb-run in CI; Qt's offscreen platform cannot
// show OpenGL widgets): it draws the scene into the widget, turns the camera with the mouse,
// survives being re-parented (a new context) and being destroyed, before or after its scene.
#include <QApplication>
#include <QDir>
#include <QImage>
#include <QMainWindow>
#include <QMouseEvent>
#include <QTest>

#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include <memory>
#include <set>

#include "imutrace/ui/trajectory_scene.hpp"
#include "imutrace/ui/vtk_view.hpp"

using namespace imutrace;

namespace {

int drawnPixels(const QImage& image) {
  int drawn = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) drawn += image.pixelColor(x, y).lightness() < 245 ? 1 : 0;
  }
  return drawn;
}

}  // namespace

class TestVtkView : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    const auto file = loadTrialFile(std::string(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/trial.json");
    const auto trial = importTrial(*file);
    const auto result = nav::processTrial(*trial, *file, *nav::settingsForTrial(*file));
    QVERIFY(result.ok());
    scene_.show(*result, *file);
  }

  void drawsTurnsAndSurvivesANewContext() {
    auto* view = new ui::VtkView;
    view->setRenderer(scene_.renderer());
    view->resize(640, 400);
    view->show();
    QVERIFY(QTest::qWaitForWindowExposed(view));
    const QImage first = view->grabFramebuffer();
    QVERIFY2(drawnPixels(first) > 640 * 400 / 100, "the scene is not in the widget");
    QCOMPARE(first.pixelColor(5, 5).alpha(), 255);  // alpha cleared to opaque
    // A drag with the left button turns the camera: the picture changes.
    QTest::mousePress(view, Qt::LeftButton, {}, QPoint(320, 200));
    for (int x = 330; x <= 420; x += 10) {
      QMouseEvent move(QEvent::MouseMove, QPointF(x, 230), view->mapToGlobal(QPointF(x, 230)), Qt::NoButton,
                       Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(view, &move);
    }
    QTest::mouseRelease(view, Qt::LeftButton, {}, QPoint(420, 230));
    const QImage turned = view->grabFramebuffer();
    QVERIFY(turned != first);
    // Keys reach the interactor's style: w draws every actor as wireframe, s as surfaces again.
    const auto representations = [&] {
      std::set<int> kinds;
      vtkActorCollection* actors = scene_.renderer()->GetActors();
      actors->InitTraversal();
      while (vtkActor* a = actors->GetNextActor()) kinds.insert(a->GetProperty()->GetRepresentation());
      return kinds;
    };
    QVERIFY(representations().count(VTK_SURFACE) == 1);
    QTest::keyClick(view, Qt::Key_W);
    QCOMPARE(representations(), std::set<int>{VTK_WIREFRAME});
    QTest::keyClick(view, Qt::Key_S);
    QCOMPARE(representations(), std::set<int>{VTK_SURFACE});
    // Re-parenting destroys the context and makes a new one.
    QMainWindow host;
    host.setCentralWidget(view);
    host.resize(700, 450);
    host.show();
    QVERIFY(QTest::qWaitForWindowExposed(&host));
    QVERIFY(drawnPixels(view->grabFramebuffer()) > 640 * 400 / 100);
  }  // host and view destroyed here, the view's VTK resources released with its context

  void drawsAgainAfterAnExport() {
    // An export renders the scene in a window of its own; the view's renderer is not lent to it
    // (lending it left the view's renderer without a window: a fault in the next paint).
    ui::VtkView view;
    view.setRenderer(scene_.renderer());
    view.resize(640, 400);
    view.show();
    QVERIFY(QTest::qWaitForWindowExposed(&view));
    const QImage before = view.grabFramebuffer();
    const QString png = QDir::temp().filePath("imutrace-test-vtk-view-export.png");
    QVERIFY(scene_.renderToPng(png, 800, 500).isEmpty());
    QCOMPARE(QImage(png).size(), QSize(800, 500));
    QVERIFY(drawnPixels(QImage(png)) > 800 * 500 / 100);
    view.update();
    const QImage after = view.grabFramebuffer();
    QVERIFY(drawnPixels(after) > 640 * 400 / 100);
    QCOMPARE(after, before);
  }

  void aSceneAndItsViewGoInEitherOrder() {
    // The view keeps the renderer it shows: no window or panel has to delete its view before
    // its scene (under the sanitizers a wrong order is a use after free).
    const auto file = loadTrialFile(std::string(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/trial.json");
    const auto result = nav::processTrial(*importTrial(*file), *file, *nav::settingsForTrial(*file));
    QVERIFY(result.ok());
    for (const bool scene_first : {true, false}) {
      auto scene = std::make_unique<ui::TrajectoryScene>();
      scene->show(*result, *file);
      auto view = std::make_unique<ui::VtkView>();
      view->setRenderer(scene->renderer());
      view->resize(320, 200);
      view->show();
      QVERIFY(QTest::qWaitForWindowExposed(view.get()));
      QVERIFY(drawnPixels(view->grabFramebuffer()) > 320 * 200 / 100);
      if (scene_first) {
        scene.reset();
        // Still drawn from the renderer it keeps, then released with its context.
        QVERIFY(drawnPixels(view->grabFramebuffer()) > 320 * 200 / 100);
      }
      view.reset();
    }
  }

 private:
  ui::TrajectoryScene scene_;
};

int main(int argc, char** argv) {
  imutrace::ui::setVtkSurfaceFormat();
  QApplication app(argc, argv);
  TestVtkView test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_vtk_view.moc"
