// The 3D scene of a processed trial, rendered offscreen (GLX under xvfb-run in CI): the
// trajectory, its pipe and markers are drawn where the camera looks.
#include <vtkActorCollection.h>
#include <vtkCamera.h>
#include <vtkCubeAxesActor.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <QDir>
#include <QImage>
#include <QTest>
#include <functional>

#include "imutrace/calib/calibration.hpp"
#include "imutrace/io/calibration_file.hpp"
#include "imutrace/ui/axis_ticks.hpp"
#include "imutrace/ui/calibration_scene.hpp"
#include "imutrace/ui/trajectory_scene.hpp"

using namespace imutrace;

namespace {

/// The bundled pipe sample, processed as the CLI would.
struct ProcessedSample {
  TrialFile file;
  nav::ProcessResult result;
};

ProcessedSample processedSample() {
  auto file = loadTrialFile(std::string(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/trial.json");
  if (!file) qFatal("%s", file.error().str().c_str());
  const auto trial = importTrial(*file);
  if (!trial) qFatal("%s", trial.error().str().c_str());
  auto result = nav::processTrial(*trial, *file, *nav::settingsForTrial(*file));
  if (!result) qFatal("%s", result.error().str().c_str());
  return {std::move(*file), std::move(*result)};
}

/// The pixels of `image` within its top `fraction` of rows that pass `test`.
int pixelsWhere(const QImage& image, const std::function<bool(const QColor&)>& test, double fraction = 1) {
  int n = 0;
  for (int y = 0; y < static_cast<int>(image.height() * fraction); ++y)
    for (int x = 0; x < image.width(); ++x) n += test(image.pixelColor(x, y)) ? 1 : 0;
  return n;
}

/// The pipe's pale blue, and the caption's dark red.
bool isPipe(const QColor& c) {
  return c.blue() > c.red() + 15 && c.hsvSaturation() < 120;
}
bool isCaption(const QColor& c) {
  return c.red() > 120 && c.green() < 60 && c.blue() < 60;
}

}  // namespace

class TestTrajectoryScene : public QObject {
  Q_OBJECT
 private slots:
  void rendersTheSampleInItsPipe() {
    const ProcessedSample sample = processedSample();
    const auto* file = &sample.file;
    const auto* result = &sample.result;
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

    // Stretched across the path the pipe (pale blue) covers far more of the picture; the IMU's
    // glyph (magenta) appears at the time cursor inside the motion, and not after the trajectory.
    const auto count = [&](const char* name, const std::function<bool(const QColor&)>& test) {
      const QString path = QDir::temp().filePath(QString("imutrace-test-scene-%1.png").arg(name));
      return scene.renderToPng(path, 800, 500).isEmpty() ? pixelsWhere(QImage(path), test) : -1;
    };
    const auto magenta = [](const QColor& c) { return c.red() > 120 && c.blue() > 100 && c.green() < 80; };
    const int pipe_true = count("true", isPipe);
    scene.setAcrossPathScale(10);
    const int pipe_stretched = count("stretched", isPipe);
    qInfo("pipe pixels: %d at true scale, %d stretched ×10", pipe_true, pipe_stretched);
    QVERIFY(pipe_stretched > 3 * pipe_true);
    const int magenta_before = count("no-glyph", magenta);
    scene.setTimeCursor(0.5 * (result->estimate->time_s[result->motion_start_sample] + *result->exit_time_s));
    const int magenta_glyph = count("glyph", magenta);
    scene.setTimeCursor(1e6);
    const int magenta_after = count("glyph-gone", magenta);
    qInfo("magenta pixels: %d, %d with the glyph, %d after", magenta_before, magenta_glyph, magenta_after);
    QVERIFY(magenta_glyph > magenta_before + 20);
    QCOMPARE(magenta_after, magenta_before);
    // A new result of the trial (a slider moved) keeps the IMU at the cursor.
    scene.setTimeCursor(0.5 * (result->estimate->time_s[result->motion_start_sample] + *result->exit_time_s));
    const int magenta_again = count("glyph-again", magenta);
    scene.show(*result, *file, ui::TrajectoryScene::Camera::Keep);
    QCOMPARE(count("glyph-kept", magenta), magenta_again);
    scene.setTimeCursor(1e6);

    // The σ tube covers more of the picture (the landing's σ is centimetres).
    const auto tinted = [](const QColor& c) { return c.lightness() < 250; };
    const int without_tube = count("no-tube", tinted);
    scene.setSigmaTubeShown(true);
    const int with_tube = count("tube", tinted);
    qInfo("drawn pixels: %d without the σ tube, %d with it", without_tube, with_tube);
    QVERIFY(with_tube > without_tube + 500);
  }

  void aNewResultKeepsTheCameraANewTrialFramesIt() {
    const ProcessedSample sample = processedSample();
    const auto* file = &sample.file;
    const auto* result = &sample.result;
    ui::TrajectoryScene scene;
    scene.show(*result, *file);
    const auto position = [&] {
      double p[3];
      scene.camera()->GetPosition(p);
      return Eigen::Vector3d(p[0], p[1], p[2]);
    };
    const Eigen::Vector3d framed = position();
    scene.camera()->Azimuth(40);  // the user turns the view
    const Eigen::Vector3d turned = position();
    QVERIFY((turned - framed).norm() > 0.1);
    scene.show(*result, *file, ui::TrajectoryScene::Camera::Keep);
    QVERIFY((position() - turned).norm() < 1e-9);
    scene.show(*result, *file, ui::TrajectoryScene::Camera::Frame);
    QVERIFY((position() - framed).norm() < 1e-9);
  }

  void axesAreInTheUnitTheirSpanReadsInAndNeverSqueezed() {
    const ProcessedSample sample = processedSample();
    const auto* file = &sample.file;
    const auto* result = &sample.result;
    ui::TrajectoryScene scene;
    scene.show(*result, *file);
    scene.setAcrossPathScale(10);
    vtkCubeAxesActor* axes = nullptr;
    vtkActorCollection* actors = scene.renderer()->GetActors();
    actors->InitTraversal();
    while (vtkActor* a = actors->GetNextActor())
      if (auto* cube = vtkCubeAxesActor::SafeDownCast(a)) axes = cube;
    QVERIFY(axes != nullptr);
    const auto labels = [&](int axis) {
      QStringList out;
      vtkStringArray* a = axes->GetAxisLabels(axis);
      for (vtkIdType k = 0; a != nullptr && k < a->GetNumberOfValues(); ++k)
        out << QString::fromStdString(a->GetValue(k));
      return out;
    };
    for (int axis = 0; axis < 3; ++axis) {
      const QStringList l = labels(axis);
      qInfo() << "axis" << axis << l;
      QVERIFY(l.size() >= 2 && l.size() <= 4);
      QCOMPARE(QSet<QString>(l.begin(), l.end()).size(), l.size());  // no two alike
      for (const QString& text : l) QVERIFY(text.endsWith(" m") || text.endsWith(" mm"));
      // A negative one starts clear of its tick (a space: a minus sign hid under the tick's line).
      for (const QString& text : l) QVERIFY(text.trimmed().startsWith('-') ? text.startsWith(" -") : text.at(0) != ' ');
    }
    // Each axis is at least a quarter of the longest in the scene, so its labels have room.
    const double* b = axes->GetBounds();
    const double spans[3] = {b[1] - b[0], b[3] - b[2], b[5] - b[4]};
    const double longest = std::max({spans[0], spans[1], spans[2]});
    qInfo("axes spans in the scene: %.3f %.3f %.3f", spans[0], spans[1], spans[2]);
    for (const double span : spans) QVERIFY(span >= 0.25 * longest - 1e-9);
    // From the side the Z axis is seen, the X axis (across, end-on) is not; also after a new result
    // of the same trial, which keeps the camera.
    QVERIFY(axes->GetZAxisVisibility() && !axes->GetXAxisVisibility());
    scene.show(*result, *file, ui::TrajectoryScene::Camera::Keep);
    QVERIFY(axes->GetZAxisVisibility() && axes->GetZAxisLabelVisibility() && !axes->GetXAxisVisibility());
    // An axis runs from its first label to its last.
    const double* x_range = axes->GetXAxisRange();
    QVERIFY(std::abs(labels(0).front().trimmed().section(' ', 0, 0).toDouble() - x_range[0]) < 1e-9);
    QVERIFY(std::abs(labels(0).back().trimmed().section(' ', 0, 0).toDouble() - x_range[1]) < 1e-9);
  }

  void axisTicksAreFewRoundAndEncloseTheirRange() {
    using ui::axisTicks;
    // The sample's pipe and landing (0 to 4.09 m along it), its fall (−0.523 to 0.006 m: the
    // 6 mm do not add an axis's length), and a wander of ±7 mm.
    const ui::AxisTicks along = axisTicks(0, 4.087);
    QCOMPARE(along.first, 0.0);
    QCOMPARE(along.step, 2.0);
    QCOMPARE(along.count, 3);
    const ui::AxisTicks fall = axisTicks(-0.523, 0.006);
    QCOMPARE(fall.first, -0.5);
    QCOMPARE(fall.last(), 0.0);
    QCOMPARE(ui::axisTickLabels(fall, "m"), (std::vector<std::string>{"-0.50 m", "-0.25 m", "0.00 m"}));
    const ui::AxisTicks wander = axisTicks(-6.76, 7.01);
    QVERIFY(wander.first <= -6.76 + 0.7 && wander.last() >= 7.01 - 0.7);
    QVERIFY(wander.count >= 2 && wander.count <= 4);
    QCOMPARE(ui::axisTickLabels(wander, "mm").front(),
             QString::number(wander.first, 'f', wander.decimals).toStdString() + " mm");
    // Never "-0".
    QCOMPARE(ui::axisTickLabels(axisTicks(-1e-17, 1), "m")[0], std::string("0.0 m"));
  }

  void theLegendSaysWhatEachLineAndBallIs() {
    // The faint grey line is the base algorithm, which an uncalibrated IMU without a path sends
    // metres out of the frame: unexplained, a figure's reader takes it for a fault.
    const ProcessedSample sample = processedSample();
    ui::TrajectoryScene scene;
    QCOMPARE(scene.legend(), QString());
    scene.show(sample.result, sample.file);
    QCOMPARE(scene.legend(),
             QString("estimate: by speed\nbase algorithm: grey\nstart: green, exit: orange\nend: black"));
    const QString png = QDir::temp().filePath("imutrace-test-scene-legend.png");
    const auto dark_grey = [](const QColor& c) { return c.lightness() < 160 && c.hsvSaturation() < 40; };
    QVERIFY(scene.renderToPng(png, 800, 500).isEmpty());
    const int with_legend = pixelsWhere(QImage(png), dark_grey, 1.0 / 8);
    // A caption (a failure, the processing) takes its corner.
    scene.setCaption("Processing…");
    QCOMPARE(scene.legend(), QString());
    QVERIFY(scene.renderToPng(png, 800, 500).isEmpty());
    const int under_caption = pixelsWhere(QImage(png), dark_grey, 1.0 / 8);
    qInfo("legend pixels in the top eighth: %d, %d under a caption", with_legend, under_caption);
    QVERIFY(with_legend > under_caption + 100);
    scene.setCaption({});
    QVERIFY(!scene.legend().isEmpty());
    // The base algorithm alone (the Filter panel's solution) is the line coloured by speed.
    nav::ProcessResult baseline_only = sample.result;
    baseline_only.estimate.reset();
    scene.show(baseline_only, sample.file);
    QCOMPARE(scene.legend(), QString("base algorithm: by speed\nstart: green, exit: orange\nend: black"));
  }

  void withoutATrajectoryThePathIsShownUnderACaption() {
    const auto file = loadTrialFile(std::string(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/trial.json");
    QVERIFY(file.ok());
    ui::TrajectoryScene scene;
    scene.showPath(*file);
    scene.setAcrossPathScale(10);
    scene.setCaption("No trajectory: processing failed");
    const QString png = QDir::temp().filePath("imutrace-test-scene-path.png");
    QVERIFY(scene.renderToPng(png, 800, 500).isEmpty());
    const QImage image(png);
    const int pipe = pixelsWhere(image, isPipe), caption = pixelsWhere(image, isCaption, 1.0 / 8);
    qInfo("%d pipe pixels, %d caption pixels", pipe, caption);
    QVERIFY(pipe > 2000);
    QVERIFY(caption > 100);
    scene.setCaption({});
    QVERIFY(scene.renderToPng(png, 800, 500).isEmpty());
    QCOMPARE(pixelsWhere(QImage(png), isCaption, 1.0 / 8), 0);
  }

  void rendersACalibrationsPosesOnItsEllipsoid() {
    const auto calibration = loadCalibration(std::string(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/calibration.json");
    QVERIFY(calibration.ok());
    std::vector<Eigen::Vector3d> raw;
    for (const StaticPose& p : calibration->poses) raw.push_back(p.accel_mean);
    QVERIFY(raw.size() >= 14);
    ui::CalibrationScene scene;
    scene.show(raw, calibration->accelerometer, calibration->inputs.gravity_mps2, 1, "m/s²");
    const QString png = QDir::temp().filePath("imutrace-test-calibration.png");
    QVERIFY(scene.renderToPng(png, 600, 600).isEmpty());
    const QImage image(png);
    // The ellipsoid's wireframe (pale blue) and the poses (coloured by misfit, saturated, left of
    // the colour bar) are drawn.
    int wire = 0, points = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        const QColor c = image.pixelColor(x, y);
        if (c.blue() > c.red() + 20 && c.hsvSaturation() < 140 && c.lightness() < 245) ++wire;
        if (c.hsvSaturation() > 150 && c.value() > 80 && x < image.width() * 0.85) ++points;  // not the bar
      }
    }
    qInfo("%d wireframe pixels, %d pose pixels", wire, points);
    QVERIFY(wire > 2000);
    QVERIFY(points > 14 * 20);
  }
};

QTEST_MAIN(TestTrajectoryScene)
#include "test_trajectory_scene.moc"
