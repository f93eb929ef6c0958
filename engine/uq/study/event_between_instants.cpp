#include "hps/uq/study/event_between_instants.hpp"

#include <algorithm>
#include <cmath>

namespace hps::uq {
namespace {

// Whether instant k of the watched row covers a time of the window.
bool watched_instant_counts(const Event& event, const Eigen::Ref<const Eigen::VectorXd>& times, Eigen::Index k) {
  if (k == 0) return in_window(event, times(0));
  return std::max(event.window_start, times(k - 1)) <= std::min(event.window_end, times(k));
}

// The watched row's part of the margin, over `instants` columns, folded into `worst`.
template <class ValueAt, class TimeAt>
void fold_watched(const Event& event, Eigen::Index instants, const Eigen::Ref<const Eigen::VectorXd>& times,
                  ValueAt value_at, TimeAt time_at, EventMargin& worst) {
  const double sign = event.direction == EventDirection::Above ? 1.0 : -1.0;
  for (Eigen::Index k = 0; k < instants; ++k) {
    if (!watched_instant_counts(event, times, k)) continue;
    const double v = value_at(k);
    if (!std::isfinite(v)) continue;
    const double margin = sign * (v - event.level);
    if (margin > worst.margin) {
      worst.margin = margin;
      worst.time = time_at(k);
    }
  }
}

}  // namespace

bool checks_between_instants(const Event& event, const Scenario& scenario) {
  return event.check == EventCheck::Integration && event.quantity_index >= 0 &&
         event.quantity_index < scenario.model->nx();
}

Scenario scenario_for_event(const Scenario& scenario, const Event& event) {
  Scenario s = scenario;
  if (!checks_between_instants(event, scenario)) return s;
  mpc::PlantWatch& watch = s.mpc.plant_watch;
  watch.state = event.quantity_index;
  watch.maximum = event.direction == EventDirection::Above;
  watch.from = event.window_start;
  watch.to = event.window_end;
  return s;
}

EventMargin loop_margin(const Event& event, bool watched, const Eigen::Ref<const Eigen::MatrixXd>& values,
                        const Eigen::Ref<const Eigen::VectorXd>& times, const Eigen::Ref<const Eigen::VectorXd>& watched_times) {
  EventMargin worst = worst_margin(event, values, times);
  if (!watched) return worst;
  const Eigen::Index row = values.rows() - 1;
  fold_watched(
      event, values.cols(), times, [&](Eigen::Index k) { return values(row, k); },
      [&](Eigen::Index k) {
        return k < watched_times.size() && std::isfinite(watched_times(k)) ? watched_times(k) : times(k);
      },
      worst);
  return worst;
}

EventMargin loop_margin_flat(const Event& event, bool watched, const Eigen::Ref<const Eigen::VectorXd>& flat,
                             int quantities, const Eigen::Ref<const Eigen::VectorXd>& times) {
  EventMargin worst = worst_margin_flat(event, flat, quantities, times);
  if (!watched) return worst;
  fold_watched(
      event, flat.size() / quantities, times, [&](Eigen::Index k) { return flat(quantities - 1 + quantities * k); },
      [&](Eigen::Index k) { return times(k); }, worst);
  return worst;
}

}  // namespace hps::uq
