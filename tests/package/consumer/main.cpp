#include <cstdio>

#include "hps/mpc/closed_loop.hpp"
#include "hps/spectral/lgl.hpp"
#include "hps/version.hpp"
#include "hps/models/registry.hpp"

int main() {
  const auto rule = hps::spectral::lgl_rule(4);
  const auto model = hps::models::builtin_models().make("cstr");
  std::printf("hps %s: %s, LGL(4) weight %.4f\n", std::string(hps::version()).c_str(), model->info().name.c_str(),
              rule.weights(0));
  return rule.nodes.size() == 4 ? 0 : 1;
}
