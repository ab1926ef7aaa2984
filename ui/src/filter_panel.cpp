#include "imutrace/ui/filter_panel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <cmath>

#include "imutrace/nav/device_models.hpp"
#include "imutrace/nav/filter_settings.hpp"
#include "imutrace/ui/trial_document.hpp"

namespace imutrace::ui {
namespace {

constexpr int kSliderSteps = 1000;

/// Slider position of a value in the setting's range, and back.
int positionOf(const nav::SettingInfo& info, double v) {
  const double u = info.logarithmic
                       ? std::log(std::max(v, info.minimum) / info.minimum) / std::log(info.maximum / info.minimum)
                       : (v - info.minimum) / (info.maximum - info.minimum);
  return static_cast<int>(std::lround(std::clamp(u, 0.0, 1.0) * kSliderSteps));
}

double valueOf(const nav::SettingInfo& info, int position) {
  const double u = static_cast<double>(position) / kSliderSteps;
  const double v = info.logarithmic ? info.minimum * std::pow(info.maximum / info.minimum, u)
                                    : info.minimum + u * (info.maximum - info.minimum);
  // Three significant digits: what a slider step means, and what reads well.
  return QString::number(v, 'g', 3).toDouble();
}

/// The setting the solution chooser stands for.
constexpr std::string_view kSmoother = "smoother";

/// A slider the mouse wheel moves only once it has focus (a click or Tab): a wheel turned to
/// scroll the panel passes over it without changing a setting.
class FocusSlider : public QSlider {
 public:
  using QSlider::QSlider;

 protected:
  void wheelEvent(QWheelEvent* event) override {
    if (hasFocus()) {
      QSlider::wheelEvent(event);
    } else {
      event->ignore();  // to the scroll area
    }
  }
};

}  // namespace

FilterPanel::FilterPanel(TrialDocument* document, QWidget* parent) : QWidget(parent), document_(document) {
  auto* outer = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  solution_ = new QComboBox(this);
  solution_->addItems({"Filter and smoother", "Forward filter", "Base algorithm only"});
  solution_->setToolTip("What processing computes and the charts show (the base algorithm is always drawn beside)");
  top->addWidget(new QLabel("Solution", this));
  top->addWidget(solution_, 1);
  outer->addLayout(top);

  auto* scroll = new QScrollArea(this);
  scroll->setWidgetResizable(true);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  auto* inner = new QWidget(scroll);
  auto* form = new QFormLayout(inner);
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  form->setRowWrapPolicy(QFormLayout::WrapLongRows);  // a narrow panel puts the label above its slider
  for (const nav::SettingInfo& info : nav::filterSettingInfos()) {
    if (info.name == kSmoother) continue;
    const std::string name(info.name);
    Row row;
    auto* label = new QLabel(QString::fromStdString(std::string(info.description)), inner);
    label->setToolTip(QString::fromStdString(name));
    label->setWordWrap(true);  // a narrow panel keeps its sliders in view
    if (info.isSwitch()) {
      row.toggle = new QCheckBox(inner);
      row.toggle->setObjectName(QString::fromStdString("switch-" + name));
      connect(row.toggle, &QCheckBox::toggled, this, [this, name](bool on) { change(name, on ? 1 : 0); });
      form->addRow(label, row.toggle);
    } else {
      auto* line = new QHBoxLayout;
      row.slider = new FocusSlider(Qt::Horizontal, inner);
      row.slider->setFocusPolicy(Qt::StrongFocus);
      row.slider->setObjectName(QString::fromStdString("slider-" + name));
      row.slider->setRange(0, kSliderSteps);
      // Wide enough to move: a narrow panel then puts the label above it (WrapLongRows).
      row.slider->setMinimumWidth(110);
      row.slider->setToolTip(QString("%1 … %2 %3%4")
                                 .arg(info.minimum)
                                 .arg(info.maximum)
                                 .arg(QString::fromStdString(std::string(info.unit)))
                                 .arg(info.logarithmic ? " (logarithmic)" : ""));
      row.value = new QLineEdit(inner);
      // No validator: one would keep text it finds unfinished ("1e", "-") or out of its range in
      // the box without a word, another value in effect. change() takes any number (parsed
      // with a point, whatever the desktop's locale) and says why one is not taken.
      row.value->setMaximumWidth(90);
      // Never narrower than a value it shows (squeezed, it showed "005" for 0.005).
      row.value->setMinimumWidth(row.value->fontMetrics().horizontalAdvance("0.0001396") + 12);
      line->addWidget(row.slider, 1);
      line->addWidget(row.value);
      line->addWidget(new QLabel(QString::fromStdString(std::string(info.unit)), inner));
      connect(row.slider, &QSlider::valueChanged, this, [this, info, name](int position) {
        if (!refreshing_) change(name, valueOf(info, position));
      });
      connect(row.value, &QLineEdit::editingFinished, this, [this, name, edit = row.value] {
        bool ok = false;
        const double v = edit->text().toDouble(&ok);
        if (ok) {
          change(name, v);
        } else {
          emit statusMessage("\"" + edit->text() + "\" is not a number: " + QString::fromStdString(name) + " kept");
          refresh();
        }
      });
      form->addRow(label, line);
    }
    rows_[name] = row;
  }
  scroll->setWidget(inner);
  outer->addWidget(scroll, 1);
  auto* buttons = new QHBoxLayout;
  auto* defaults = new QPushButton("Defaults", this);
  defaults->setObjectName("defaults");
  defaults->setToolTip(
      "An IMU's datasheet values (its noise, and the σ it needs uncalibrated) and imutrace's "
      "measurement σ");
  auto* devices = new QMenu(defaults);
  for (const nav::DeviceModel& model : nav::deviceModels()) {
    QAction* action = devices->addAction(QString::fromUtf8(model.label.data(), static_cast<int>(model.label.size())));
    action->setToolTip(QString::fromUtf8(model.description.data(), static_cast<int>(model.description.size())));
    const std::string name(model.name), label(model.label);
    connect(action, &QAction::triggered, this, [this, name, label] {
      nav::FilterSettings settings;
      if (!nav::applyDevice(settings, name, ""))
        document_->setSettings(settings, QString::fromStdString("Filter settings: the " + label + "'s datasheet"));
    });
  }
  devices->setToolTipsVisible(true);
  defaults->setMenu(devices);
  auto* trial = new QPushButton("Trial's values", this);
  trial->setToolTip("The trial file's: its noise file (Allan deviation) and its \"filter\" object");
  buttons->addWidget(defaults);
  buttons->addWidget(trial);
  buttons->addStretch(1);
  outer->addLayout(buttons);

  connect(solution_, &QComboBox::activated, this,
          [this](int index) { document_->setSolution(static_cast<Solution>(index)); });
  connect(trial, &QPushButton::clicked, this,
          [this] { document_->setSettings(document_->trialSettings(), "Filter settings: the trial's"); });
  connect(document_, &TrialDocument::settingsChanged, this, &FilterPanel::refresh);
  connect(document_, &TrialDocument::trialChanged, this, &FilterPanel::refresh);
  refresh();
}

QSlider* FilterPanel::slider(const std::string& name) const {
  const auto it = rows_.find(name);
  return it == rows_.end() ? nullptr : it->second.slider;
}

QLineEdit* FilterPanel::valueBox(const std::string& name) const {
  const auto it = rows_.find(name);
  return it == rows_.end() ? nullptr : it->second.value;
}

void FilterPanel::refresh() {
  refreshing_ = true;
  const nav::FilterSettings& s = document_->edits().settings;
  solution_->setCurrentIndex(static_cast<int>(document_->edits().solution()));
  for (const nav::SettingInfo& info : nav::filterSettingInfos()) {
    const auto it = rows_.find(info.name);
    if (it == rows_.end()) continue;
    const double v = *nav::settingValue(s, info.name);
    const Row& row = it->second;
    if (row.toggle) {
      const QSignalBlocker block(row.toggle);
      row.toggle->setChecked(v != 0);
    } else {
      row.slider->setValue(positionOf(info, v));
      row.value->setText(QString::number(v, 'g', 4));
      row.value->setCursorPosition(0);  // its start in view
    }
  }
  refreshing_ = false;
}

void FilterPanel::change(const std::string& name, double value) {
  if (refreshing_) return;
  nav::FilterSettings s = document_->edits().settings;
  if (auto error = nav::setSetting(s, name, value)) {
    emit statusMessage(QString::fromStdString(error->message) + ": kept " +
                       QString::number(*nav::settingValue(document_->edits().settings, name), 'g', 4));
    refresh();
    return;
  }
  // One undo step per setting while it is being dragged, named as the panel names it.
  const auto& infos = nav::filterSettingInfos();
  const auto info = std::find_if(infos.begin(), infos.end(), [&](const auto& i) { return i.name == name; });
  if (info == infos.end()) return;  // setSetting knew it: not reached
  const QString description = QString::fromStdString(std::string(info->description));
  if (info->isSwitch()) {
    // A step of its own each time: merged, "Switch off" would name a step that switched it on again.
    document_->setSettings(s, QString(value != 0 ? "Switch on: %1" : "Switch off: %1").arg(description));
  } else {
    document_->setSettings(s, QString("Change %1").arg(description), static_cast<int>(info - infos.begin()));
  }
}

}  // namespace imutrace::ui
