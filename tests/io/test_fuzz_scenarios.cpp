#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "hps/io/scenario_file.hpp"
#include "hps/models/registry.hpp"

namespace hps::io {
namespace {

std::string paper_text(const char* file) {
  std::ifstream in(std::string(HPS_SOURCE_DIR) + "/models/" + file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Mutations of the paper files — truncation, deleted or duplicated lines,
// replaced characters, random bytes, swapped values — must each end in a
// ScenarioError (or a valid scenario), never a crash, a hang or another
// exception. Hundreds of cases, a fixed seed.
TEST(ScenarioFuzz, RandomAndTruncatedFilesNeverCrash) {
  std::mt19937 rng(1234);
  const std::string sources[] = {paper_text("cstr_paper.toml"), paper_text("vdp_paper.toml")};
  const std::string tokens[] = {"=", "[", "]", "\"", "-1", "0", "1e999", "nan", "inf", "[[", "{", ",", "\n",
                                "[mpc]", "\"max\"", "true", "-0.0", "1e-320", "99999999999999999999", "#"};
  int valid = 0, errors = 0;
  for (int trial = 0; trial < 600; ++trial) {
    std::string text = sources[trial % 2];
    const int kind = trial % 6;
    std::uniform_int_distribution<std::size_t> pos(0, text.size() - 1);
    if (kind == 0) {
      text.resize(pos(rng));  // truncated
    } else if (kind == 1) {
      for (int i = 0; i < 3; ++i) text[pos(rng)] = static_cast<char>(rng() % 256);  // random bytes
    } else if (kind == 2) {
      for (int i = 0; i < 4; ++i) text.insert(pos(rng), tokens[rng() % std::size(tokens)]);
    } else if (kind == 3) {
      const std::size_t a = pos(rng), b = std::min(text.size(), a + rng() % 200);
      text.erase(a, b - a);  // a chunk deleted
    } else if (kind == 4) {
      const std::size_t a = pos(rng), b = std::min(text.size(), a + rng() % 200);
      text.insert(pos(rng), text.substr(a, b - a));  // a chunk duplicated
    } else {
      text = std::string(rng() % 400, ' ');
      for (char& c : text) c = static_cast<char>(rng() % 128);  // noise
    }
    try {
      parse_scenario(text, "fuzz.toml", models::builtin_models());
      ++valid;
    } catch (const ScenarioError& e) {
      ++errors;
      EXPECT_EQ(std::string(e.what()).rfind("fuzz.toml", 0), 0u) << e.what();
    }
  }
  EXPECT_GT(errors, 400);
  std::printf("fuzz: %d valid, %d rejected\n", valid, errors);
}

}  // namespace
}  // namespace hps::io
