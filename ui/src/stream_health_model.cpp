#include "imutrace/ui/stream_health_model.hpp"

#include <QBrush>
#include <QColor>
#include <cmath>

namespace imutrace::ui {

void StreamHealthModel::setHealth(std::vector<StreamHealth> health) {
  beginResetModel();
  health_ = std::move(health);
  endResetModel();
}

int StreamHealthModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(health_.size());
}

int StreamHealthModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : ColumnCount;
}

QVariant StreamHealthModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount()) return {};
  const StreamHealth& h = health_[static_cast<std::size_t>(index.row())];
  if (role == Qt::ToolTipRole) {
    QStringList lines{QString::fromStdString(h.file)};
    for (const auto& w : h.warnings) lines << QString::fromStdString(w);
    return lines.join('\n');
  }
  if (role == Qt::BackgroundRole && index.column() == Sensor && !h.warnings.empty())
    return QBrush(QColor(255, 236, 179));
  if (role == Qt::TextAlignmentRole && index.column() != Sensor) return int(Qt::AlignRight | Qt::AlignVCenter);
  if (role != Qt::DisplayRole) return {};
  switch (index.column()) {
    case Sensor:
      return QString::fromStdString(h.sensor);
    case Samples:
      return QString::number(h.samples);
    case Duration:
      return QString::number(h.duration_s, 'f', 3);
    case Nominal:
      return h.nominal_rate_hz > 0 ? QString::number(h.nominal_rate_hz, 'f', 3) : QString("–");
    case Rate:
      return QString::number(h.rate_hz, 'f', 4);
    case Drift:
      return QString::number(std::abs(h.drift_ppm) < 0.05 ? 0.0 : h.drift_ppm, 'f', 1);
    case Jitter:
      return QString::number(h.jitter_ms, 'f', 3);
    case Dropped:
      return QString::number(h.dropped);
    case MaxGap:
      return QString::number(h.max_gap_s, 'f', 3);
    case Duplicates:
      return QString::number(h.duplicate_epochs);
    case Skipped:
      return QString::number(h.skipped_rows);
    case Saturated:
      return QString::number(h.saturated);
    default:
      return {};
  }
}

QVariant StreamHealthModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  static const char* const titles[ColumnCount] = {"Sensor",      "Samples",     "Duration (s)", "Nominal (Hz)",
                                                  "Rate (Hz)",   "Drift (ppm)", "Jitter (ms)",  "Dropped",
                                                  "Max gap (s)", "Dup. epochs", "Skipped rows", "At range limit"};
  return section >= 0 && section < ColumnCount ? QString(titles[section]) : QVariant();
}

}  // namespace imutrace::ui
