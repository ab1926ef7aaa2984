// The 3D scene of a processed trial, rendered offscreen (GLX under xvfb-run in CI): the
// trajectory, its pipe and markers are drawn where the camera looks.
#include <QDir>
#include <QImage>
#include <QTest>

#include "imutrace/ui/trajectory_scene.hpp"

using namespace imutrace;

class TestTrajectoryScene : public QObject {
  Q_OBJECT
 private slots:
  void rendersTheSampleInItsPipe() {
    const auto file = loadTrialFile(std::string(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/trial.json");
    QVERIFY(file.ok());
    const auto trial = importTrial(*file);
    QVERIFY(trial.ok());
    const auto result = nav::processTrial(*trial, *file, *nav::settingsForTrial(*file));
    QVERIFY(result.ok());
    ui::TrajectoryScene scene;
    scene.show(*result, *file);
    const QString png = QDir::temp().filePath("imutrace-test-scene.png");
    QVERIFY(scene.renderToPng(png, 800, 500).isEmpty());
    const QImage image(png);
    QCOMPARE(image.size(), QSize(800, 500));
    // Drawn, not blank: enough non-white pixels, and the speed colours (saturated hues) among them.
    int drawn = 0, coloured = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        const QColor c = image.pixelColor(x, y);
        if (c.lightness() < 245) ++drawn;
        if (c.hsvSaturation() > 150 && c.value() > 80) ++coloured;
      }
    }
    qInfo("%d drawn pixels, %d in the speed colours", drawn, coloured);
    QVERIFY(drawn > 800 * 500 / 50);
    QVERIFY(coloured > 500);
  }
};

QTEST_MAIN(TestTrajectoryScene)
#include "test_trajectory_scene.moc"
