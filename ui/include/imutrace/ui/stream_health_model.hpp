#pragma once
// A table model over the timing-health report of a trial (core's StreamHealth), one row a stream.

#include <QAbstractTableModel>
#include <vector>

#include "imutrace/timing/timing_report.hpp"

namespace imutrace::ui {

class StreamHealthModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column {
    Sensor,
    Samples,
    Duration,
    Nominal,
    Rate,
    Drift,
    Jitter,
    Dropped,
    MaxGap,
    Duplicates,
    Skipped,
    Saturated,
    ColumnCount
  };

  using QAbstractTableModel::QAbstractTableModel;

  void setHealth(std::vector<StreamHealth> health);
  [[nodiscard]] const std::vector<StreamHealth>& health() const { return health_; }

  [[nodiscard]] int rowCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] int columnCount(const QModelIndex& parent = {}) const override;
  [[nodiscard]] QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  [[nodiscard]] QVariant headerData(int section, Qt::Orientation orientation,
                                    int role = Qt::DisplayRole) const override;

 private:
  std::vector<StreamHealth> health_;
};

}  // namespace imutrace::ui
