#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "hps/io/scenario_file.hpp"
#include "hps/models/registry.hpp"
#include "tests/support/minimal_scenario.hpp"

// [[events]] in a scenario file: what is read, and the errors (file, line,
// key, what was expected) for what is not.

namespace hps::io {
namespace {


// A minimal valid scenario (Van der Pol: states x1, x2; input u; final time 1).
const std::string base = hps::testing::kMinimalScenario;

uq::Scenario parse(const std::string& events) { return parse_scenario(base + events, "e.toml", models::builtin_models()); }

int base_lines() { return static_cast<int>(std::count(base.begin(), base.end(), '\n')); }

TEST(ScenarioEvents, CheckedAtTheInstantsUnlessAskedForTheIntegrationGrid) {
  const uq::Scenario s = parse(R"([[events]]
name = "a"
quantity = "x1"
above = 1.0
[[events]]
name = "b"
quantity = "x1"
above = 1.0
check = "instants"
[[events]]
name = "c"
quantity = "x2"
below = -1.0
check = "integration"
)");
  ASSERT_EQ(s.events.size(), 3u);
  EXPECT_EQ(s.events[0].check, uq::EventCheck::Instants);
  EXPECT_EQ(s.events[1].check, uq::EventCheck::Instants);
  EXPECT_EQ(s.events[2].check, uq::EventCheck::Integration);
}

TEST(ScenarioEvents, NoneByDefault) { EXPECT_TRUE(parse("").events.empty()); }

TEST(ScenarioEvents, ReadsSeveral) {
  const uq::Scenario s = parse(R"([[events]]
name = "high"
quantity = "x2"
above = 4.0
window = [0.2, 0.5]
[[events]]
name = "low input"
quantity = "u"
below = -1.5
)");
  ASSERT_EQ(s.events.size(), 2u);
  const hps::uq::Event& a = s.events[0];
  EXPECT_EQ(a.name, "high");
  EXPECT_EQ(a.quantity_index, 1);
  EXPECT_EQ(a.direction, hps::uq::EventDirection::Above);
  EXPECT_EQ(a.level, 4.0);
  EXPECT_EQ(a.window_start, 0.2);
  EXPECT_EQ(a.window_end, 0.5);
  const hps::uq::Event& b = s.events[1];
  EXPECT_EQ(b.quantity_index, 2);  // states, then inputs
  EXPECT_EQ(b.direction, hps::uq::EventDirection::Below);
  EXPECT_EQ(b.level, -1.5);
  EXPECT_TRUE(std::isinf(b.window_start) && std::isinf(b.window_end));
}

struct BadEvent {
  const char* name;
  std::string text;
  const char* key;
  const char* expected;
  int line;  // within the events text, 1-based
};

void PrintTo(const BadEvent& c, std::ostream* os) { *os << c.name; }

class EventErrors : public ::testing::TestWithParam<BadEvent> {};

TEST_P(EventErrors, NameFileLineKeyAndExpectation) {
  const BadEvent& c = GetParam();
  try {
    parse(c.text);
    FAIL() << "no error for " << c.name;
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_EQ(e.file(), "e.toml");
    EXPECT_EQ(e.key(), c.key) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    EXPECT_EQ(e.line(), base_lines() + c.line) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenario, EventErrors,
    ::testing::Values(
        BadEvent{"unknown_quantity", "[[events]]\nname = \"a\"\nquantity = \"T\"\nabove = 1.0\n", "events[0].quantity",
                 "a state or input of the model (x1 x2 u), got \"T\"", 3},
        BadEvent{"no_level", "[[events]]\nname = \"a\"\nquantity = \"x1\"\n", "events[0]",
                 "exactly one of above = LEVEL or below = LEVEL", 1},
        BadEvent{"both_levels", "[[events]]\nname = \"a\"\nquantity = \"x1\"\nabove = 1.0\nbelow = 2.0\n",
                 "events[0].below", "exactly one of above", 5},
        BadEvent{"level_not_a_number", "[[events]]\nname = \"a\"\nquantity = \"x1\"\nabove = \"hot\"\n",
                 "events[0].above", "expected a number, got a string", 4},
        BadEvent{"window_reversed", "[[events]]\nname = \"a\"\nquantity = \"x1\"\nabove = 1.0\nwindow = [0.5, 0.2]\n",
                 "events[0].window", "0 <= t0 <= t1 <= the final time", 5},
        BadEvent{"window_past_the_end", "[[events]]\nname = \"a\"\nquantity = \"x1\"\nabove = 1.0\nwindow = [0.0, 2.0]\n",
                 "events[0].window", "the final time", 5},
        BadEvent{"unknown_check", "[[events]]\nname = \"a\"\nquantity = \"x1\"\nabove = 1.0\ncheck = \"steps\"\n",
                 "events[0].check",
                 "expected \"instants\" (the sample instants only) or \"integration\" (also between them, on the "
                 "plant's integration grid), got \"steps\"",
                 5},
        BadEvent{"check_not_a_string", "[[events]]\nname = \"a\"\nquantity = \"x1\"\nabove = 1.0\ncheck = true\n",
                 "events[0].check", "expected a string", 5},
        BadEvent{"misspelt_key",
                 "[[events]]\nname = \"a\"\nquantity = \"x1\"\nabove = 1.0\n[[events]]\nname = \"b\"\nquantity = \"x1\"\n"
                 "below = 1.0\nwindw = [0.0, 0.5]\n",
                 "events[1].windw", "window", 9},
        BadEvent{"duplicate_name",
                 "[[events]]\nname = \"a\"\nquantity = \"x1\"\nabove = 1.0\n[[events]]\nname = \"a\"\nquantity = \"x2\"\n"
                 "above = 1.0\n",
                 "events[1].name", "twice", 6},
        BadEvent{"missing_name", "[[events]]\nquantity = \"x1\"\nabove = 1.0\n", "events[0].name", "missing", 1}),
    [](const ::testing::TestParamInfo<BadEvent>& info) { return std::string(info.param.name); });

TEST(ScenarioEvents, MustBeTables) {
  try {
    parse_scenario("events = [1, 2]\n" + base, "e.toml", models::builtin_models());
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "events");
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(std::string(e.what()).find("array of tables"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hps::io
