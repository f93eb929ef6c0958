#include "hps/uq/study/event.hpp"

#include <cmath>

namespace hps::uq {
namespace {

template <class ValueAt>
EventMargin worst_margin_of(const Event& event, Eigen::Index instants, const Eigen::Ref<const Eigen::VectorXd>& times,
                            ValueAt value_at) {
  EventMargin worst;
  const double sign = event.direction == EventDirection::Above ? 1.0 : -1.0;
  for (Eigen::Index k = 0; k < instants; ++k) {
    if (!in_window(event, times(k))) continue;
    const double v = value_at(k);
    if (!std::isfinite(v)) continue;
    const double margin = sign * (v - event.level);
    if (margin > worst.margin) {
      worst.margin = margin;
      worst.time = times(k);
    }
  }
  return worst;
}

}  // namespace

EventMargin worst_margin(const Event& event, const Eigen::Ref<const Eigen::MatrixXd>& values,
                         const Eigen::Ref<const Eigen::VectorXd>& times) {
  return worst_margin_of(event, values.cols(), times, [&](Eigen::Index k) { return values(event.quantity_index, k); });
}

EventMargin worst_margin_flat(const Event& event, const Eigen::Ref<const Eigen::VectorXd>& flat, int quantities,
                              const Eigen::Ref<const Eigen::VectorXd>& times) {
  return worst_margin_of(event, flat.size() / quantities, times,
                         [&](Eigen::Index k) { return flat(event.quantity_index + quantities * k); });
}

const char* direction_name(EventDirection direction) { return direction == EventDirection::Above ? "above" : "below"; }

const char* check_name(EventCheck check) { return check == EventCheck::Integration ? "integration" : "instants"; }

}  // namespace hps::uq
