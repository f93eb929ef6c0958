#include "hps/io/event_reader.hpp"

#include <optional>
#include <set>
#include <string>

namespace hps::io {

std::vector<uq::Event> read_events(TomlSection& top, const uq::Scenario& scenario) {
  std::vector<uq::Event> events;
  if (!top.has("events")) return events;
  const toml::node& node = top.node("events");
  const toml::array* array = node.as_array();
  if (!array || !array->is_array_of_tables()) {
    top.fail("events", "expected an array of tables ([[events]] sections)");
  }
  const std::vector<std::string> names = scenario.quantity_names();
  std::string known;
  for (const std::string& n : names) known += " " + n;
  const double final_time = scenario.problem.time_of_step(scenario.problem.steps());
  std::set<std::string> seen;
  for (std::size_t i = 0; i < array->size(); ++i) {
    TomlSection s(*array->get(i)->as_table(), "events[" + std::to_string(i) + "]", top.file());
    uq::Event e;
    e.name = s.string("name");
    if (e.name.empty()) s.fail("name", "expected a non-empty name");
    if (!seen.insert(e.name).second) s.fail("name", "expected a name no other event has, got \"" + e.name + "\" twice");
    e.quantity = s.string("quantity");
    for (std::size_t q = 0; q < names.size(); ++q) {
      if (names[q] == e.quantity) e.quantity_index = static_cast<int>(q);
    }
    if (e.quantity_index < 0) {
      s.fail("quantity", "expected a state or input of the model (" + known.substr(1) + "), got \"" + e.quantity + "\"");
    }
    const bool above = s.has("above"), below = s.has("below");
    if (above == below) s.fail(above ? "below" : "", "expected exactly one of above = LEVEL or below = LEVEL");
    e.direction = above ? uq::EventDirection::Above : uq::EventDirection::Below;
    e.level = s.number(above ? "above" : "below");
    if (s.has("window")) {
      const Eigen::VectorXd w = s.vector("window");
      if (w.size() != 2 || !(w(0) >= 0.0) || !(w(0) <= w(1)) || !(w(1) <= final_time * (1 + 1e-12))) {
        s.fail("window", "expected [t0, t1] with 0 <= t0 <= t1 <= the final time " + std::to_string(final_time));
      }
      e.window_start = w(0);
      e.window_end = w(1);
    }
    if (const std::optional<std::string> check = s.optional_string("check")) {
      if (*check == "integration") {
        e.check = uq::EventCheck::Integration;
      } else if (*check != "instants") {
        s.fail("check", "expected \"instants\" (the sample instants only) or \"integration\" (also between them, on "
                        "the plant's integration grid), got \"" + *check + "\"");
      }
    }
    s.finish();
    events.push_back(std::move(e));
  }
  return events;
}

}  // namespace hps::io
