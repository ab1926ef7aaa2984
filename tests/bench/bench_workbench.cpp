// Workbench figures (a small harness; it needs Qt's event loop):
//   slider → update: a 60-second simulated pipe trial open in the workbench (offscreen); a
//   filter slider moves, and the time runs until the new result is in, the charts are rebuilt
//   and the window is painted (target 150 ms);
//   3D frame: the scene of a 100,000-point trajectory in its pipe, rendered under the session's
//   GL (llvmpipe under xvfb-run) while the camera turns (target 30 frames per second, 33 ms).
#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <QApplication>
#include <QElapsedTimer>
#include <QSlider>
#include <QTemporaryDir>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "imutrace/io/simulation_files.hpp"
#include "imutrace/sim/simulator.hpp"
#include "imutrace/ui/filter_panel.hpp"
#include "imutrace/ui/main_window.hpp"
#include "imutrace/ui/trajectory_scene.hpp"
#include "imutrace/ui/trial_document.hpp"
#include "imutrace/ui/vtk_view.hpp"
#include "workbench_support.hpp"

using namespace imutrace;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int sliderToUpdate() {
  QTemporaryDir dir;
  const auto fail = [](const std::string& message) {
    std::fprintf(stderr, "%s\n", message.c_str());
    return 1;
  };
  auto simulation = sim::simulate("pipe", 5, {{"prior_static_s", 25}, {"posterior_static_s", 33}});
  if (!simulation) return fail(simulation.error().str());
  if (auto error = sim::writeSimulation(*simulation, dir.path().toStdString())) return fail(error->str());
  ui::MainWindow window;
  window.setInteractive(false);
  window.resize(1600, 1000);
  window.show();
  if (const QString e = test::openAndWait(window, {dir.filePath("trial.json")}); !e.isEmpty())
    return fail(e.toStdString());
  ui::TrialDocument& doc = window.document();
  test::waitForProcessing(doc);
  const double duration = doc.trial()->streams.front().duration_s();
  QSlider* slider = window.filterPanel().slider("magnet_sigma_m");
  std::vector<double> latencies_ms, processing_ms;
  bool updated = false;
  QObject::connect(&doc, &ui::TrialDocument::resultChanged, [&] { updated = true; });
  for (int i = 0; i < 20; ++i) {
    updated = false;
    QElapsedTimer clock;
    clock.start();
    slider->setValue(slider->value() + (i % 2 == 0 ? 40 : -40));
    while (!updated) QCoreApplication::processEvents(QEventLoop::AllEvents, 1);
    const double in_ms = static_cast<double>(clock.nsecsElapsed()) * 1e-6;
    window.grab();  // painted: what the user sees
    latencies_ms.push_back(static_cast<double>(clock.nsecsElapsed()) * 1e-6);
    processing_ms.push_back(in_ms);
  }
  std::printf(
      "slider -> update, %.0f s trial (%zu samples), 20 moves: median %.1f ms, worst %.1f ms "
      "(result in, charts and 3D scene rebuilt: median %.1f ms); target 150 ms\n",
      duration, doc.trial()->streams.front().size(), median(latencies_ms),
      *std::max_element(latencies_ms.begin(), latencies_ms.end()), median(processing_ms));
  return 0;
}

/// The longest the GUI thread goes without serving its event loop while a one-hour trial is
/// opened, processed and charted (the bound: a tenth of a second).
int longestStall() {
  QTemporaryDir dir;
  auto simulation = sim::simulate("pipe", 6, {{"prior_static_s", 1795}, {"posterior_static_s", 1795}});
  if (!simulation) return std::fprintf(stderr, "%s\n", simulation.error().str().c_str()), 1;
  if (sim::writeSimulation(*simulation, dir.path().toStdString())) return 1;
  ui::MainWindow window;
  window.setInteractive(false);
  window.resize(1600, 1000);
  window.show();
  QElapsedTimer since_tick;
  double longest_ms = 0;
  QTimer tick;
  tick.setInterval(5);
  QObject::connect(&tick, &QTimer::timeout, [&] {
    longest_ms = std::max(longest_ms, static_cast<double>(since_tick.nsecsElapsed()) * 1e-6);
    since_tick.restart();
  });
  QElapsedTimer total;
  total.start();
  since_tick.start();
  tick.start();
  if (const QString e = test::openAndWait(window, {dir.filePath("trial.json")}); !e.isEmpty()) return 1;
  test::waitForProcessing(window.document());
  const double total_s = static_cast<double>(total.nsecsElapsed()) * 1e-9;
  std::printf(
      "one-hour trial (%zu samples) opened, processed and charted in %.1f s; longest GUI stall %.0f ms "
      "(bound 100 ms)\n",
      window.document().trial()->streams.front().size(), total_s, longest_ms);
  return 0;
}

int frameTime() {
  // A helix along the pipe: 100,000 samples over 3 m.
  constexpr std::size_t n = 100'000;
  nav::ProcessResult result;
  nav::Trajectory tr;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 0.01 * static_cast<double>(k), u = static_cast<double>(k) / n;
    nav::NavState s;
    s.p_global_m = Eigen::Vector3d(0.005 * std::cos(40 * u), 3 * u, 0.005 * std::sin(40 * u));
    s.v_global_mps = Eigen::Vector3d(0, 3.0 / (0.01 * n), 0);
    tr.time_s.push_back(t);
    tr.states.push_back(s);
    tr.accel_global_mps2.emplace_back(Eigen::Vector3d::Zero());
  }
  result.baseline = tr;
  result.estimate = tr;
  result.final_sample = n - 1;
  TrialFile file;
  file.path = PathSpec{Eigen::Vector3d::UnitY(), 3.0, 0.02, 0, true};
  for (int i = 1; i < 19; ++i) file.landmark_distances_m.push_back(0.16 * i);
  ui::TrajectoryScene scene;
  QElapsedTimer build;
  build.start();
  scene.show(result, file);
  const double build_ms = static_cast<double>(build.nsecsElapsed()) * 1e-6;
  vtkNew<vtkRenderWindow> window;
  window->SetMultiSamples(0);
  window->SetSize(1280, 800);
  window->AddRenderer(scene.renderer());
  window->Render();  // the first frame compiles the shaders
  constexpr int frames = 60;
  QElapsedTimer clock;
  clock.start();
  for (int f = 0; f < frames; ++f) {
    scene.renderer()->GetActiveCamera()->Azimuth(3);
    window->Render();
  }
  const double frame_ms = static_cast<double>(clock.nsecsElapsed()) * 1e-6 / frames;
  std::printf(
      "3D frame, %zu-point trajectory in its pipe, 1280x800: %.1f ms a frame (%.0f fps; scene built in "
      "%.0f ms); target 33 ms\n",
      n, frame_ms, 1000 / frame_ms, build_ms);
  window->RemoveRenderer(scene.renderer());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const bool with_gl = qEnvironmentVariableIsSet("DISPLAY");
  if (!with_gl) qputenv("QT_QPA_PLATFORM", "offscreen");
  imutrace::ui::setVtkSurfaceFormat();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("imutrace-bench");
  if (const int failed = sliderToUpdate(); failed != 0) return failed;
  if (const int failed = longestStall(); failed != 0) return failed;
  if (!with_gl) {
    std::printf("3D frame: no display (run under xvfb-run, as packaging/dev.sh bench does)\n");
    return 0;
  }
  return frameTime();
}
