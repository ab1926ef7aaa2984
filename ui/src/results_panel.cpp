#include "imutrace/ui/results_panel.hpp"

#include <QTextBrowser>
#include <QVBoxLayout>

#include "imutrace/ui/trial_document.hpp"

namespace imutrace::ui {
namespace {

/// The row's label with its unit: first, so that a narrow panel, which cuts the table's right
/// side, never shows a number without it.
QString labelCell(const QString& what, const QString& unit) {
  return "<td>" + what + " (" + unit + ")</td>";
}

/// A row of a vector estimate in `scale`d units with its σ.
QString estimateRow(const QString& what, const nav::Estimate3& e, double scale, const QString& unit, int decimals) {
  QString row = "<tr>" + labelCell(what, unit);
  for (int a = 0; a < 3; ++a) {
    row += QString("<td align=right>%1 ± %2</td>")
               .arg(e.value[a] * scale, 0, 'f', decimals)
               .arg(e.sigma[a] * scale, 0, 'f', decimals);
  }
  return row + "</tr>";
}

}  // namespace

ResultsPanel::ResultsPanel(TrialDocument* document, QWidget* parent) : QWidget(parent), document_(document) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  view_ = new QTextBrowser(this);
  // Cells do not wrap (a narrow panel broke "Accelerometer" inside the word and a value from its
  // σ): the view scrolls instead.
  view_->document()->setDefaultStyleSheet("td { white-space: nowrap; }");
  layout->addWidget(view_);
  connect(document_, &TrialDocument::resultChanged, this, &ResultsPanel::refresh);
  connect(document_, &TrialDocument::processingStarted, this, &ResultsPanel::refresh);
  connect(document_, &TrialDocument::trialChanged, this, &ResultsPanel::refresh);
}

QString ResultsPanel::text() const {
  return view_->toPlainText();
}

void ResultsPanel::refresh() {
  QString html;
  if (document_->isProcessing()) html += "<p><i>Processing…</i></p>";
  const QString error = document_->processingError();
  if (!error.isEmpty()) html += "<p style='color:#b00000'><b>Processing failed:</b> " + error.toHtmlEscaped() + "</p>";
  if (const auto result = document_->result()) {
    html += resultHtml(*result);
  } else if (const auto stale = document_->staleResult()) {
    html +=
        "<div style='color:#808080'><p><b>The last good result</b>, of the inputs before the failed change "
        "(not of those now set):</p>" +
        resultHtml(*stale) + "</div>";
  } else if (error.isEmpty()) {
    html += "<p>No result yet.</p>";
  }
  view_->setHtml(html);
}

QString ResultsPanel::resultHtml(const nav::ProcessResult& result) const {
  QString html;
  const char* solution[] = {"filter and smoother", "forward filter", "base algorithm only"};
  html += QString("<p><b>Solution:</b> %1; gravity %2 m/s²</p>")
              .arg(solution[static_cast<int>(document_->edits().solution())])
              .arg(result.gravity_mps2, 0, 'f', 4);
  html += "<table cellspacing=6><tr><th></th><th>X</th><th>Y</th><th>Z</th></tr>";
  if (result.final_position_m) html += estimateRow("Final position", *result.final_position_m, 1e3, "mm", 1);
  if (result.exit_position_m) html += estimateRow("Exit position", *result.exit_position_m, 1e3, "mm", 1);
  const auto& reference = document_->file().reference_final_position_m;
  if (reference && result.final_position_m) {
    nav::Estimate3 error = *result.final_position_m;
    error.value -= *reference;
    html += estimateRow("Final − reference", error, 1e3, "mm", 1);
  }
  const auto plainRow = [&](const QString& what, const Eigen::Vector3d& v) {
    html += QString("<tr>%1<td align=right>%2</td><td align=right>%3</td><td align=right>%4</td></tr>")
                .arg(labelCell(what, "mm"))
                .arg(v.x() * 1e3, 0, 'f', 1)
                .arg(v.y() * 1e3, 0, 'f', 1)
                .arg(v.z() * 1e3, 0, 'f', 1);
  };
  if (result.estimate == std::nullopt)
    plainRow("Final position (base)", result.baseline.states[result.final_sample].p_global_m);
  if (result.device_fusion && result.device_fusion->trajectory.size() > 0) {
    // The board gives no σ: none is shown.
    plainRow("Final position (board's fusion, no σ)",
             result.device_fusion->trajectory.states[result.final_sample].p_global_m);
  }
  if (result.accel_bias_mps2) html += estimateRow("Accelerometer bias", *result.accel_bias_mps2, 1e3, "mm/s²", 2);
  if (result.gyro_bias_radps) html += estimateRow("Gyroscope bias", *result.gyro_bias_radps, 180e3 / kPi, "m°/s", 1);
  if (result.accel_scale) html += estimateRow("Accelerometer scale error", *result.accel_scale, 1e6, "ppm", 0);
  if (result.gyro_scale) html += estimateRow("Gyroscope scale error", *result.gyro_scale, 1e6, "ppm", 0);
  html += "</table>";
  int used = 0;
  for (const auto& fix : result.landmarks) used += fix.used ? 1 : 0;
  html += QString("<p>Magnet passes: %1 detected, %2 used. Measurement updates: %3 in %4 run%5.</p>")
              .arg(result.landmarks.size())
              .arg(used)
              .arg(result.updates)
              .arg(result.filter_runs)
              .arg(result.filter_runs == 1 ? "" : "s");
  html += "<p><b>Collisions</b> (contact acceleration |a − g| above " +
          QString::number(result.settings.collision_threshold_g) + " g): ";
  if (result.collisions.empty()) html += "none";
  for (std::size_t i = 0; i < result.collisions.size(); ++i) {
    const nav::Collision& c = result.collisions[i];
    html += QString("%1%2 g at %3 s%4%5")
                .arg(i == 0 ? "" : "; ")
                .arg(c.peak_mps2 / kStandardGravity_mps2, 0, 'f', 1)
                .arg(c.time_s, 0, 'f', 3)
                .arg(c.phase ? QString(" (%1)").arg(QString::fromUtf8(phaseKindName(*c.phase).data())) : QString())
                .arg(c.clipped ? ", clipped: at least that" : "");
  }
  html += ".</p><p><b>Notes</b></p><ul>";
  for (const std::string& note : result.notes) html += "<li>" + QString::fromStdString(note).toHtmlEscaped() + "</li>";
  html += "</ul>";
  return html;
}

}  // namespace imutrace::ui
