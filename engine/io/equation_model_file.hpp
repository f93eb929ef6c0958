#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hps/io/toml_section.hpp"
#include "hps/mpc/model.hpp"

namespace hps::io {

// A [model] table that defines its plant by equations (it has an
// `equations` table) rather than naming a built-in model. The layout is
// documented in docs/equation-models.md.
bool defines_equation_model(const TomlSection& model);

// Reads and checks the equation model of `model` (the [model] table; every
// key of it is consumed). `document` is the scenario's text, for the column
// of a problem inside an expression. Warnings (non-smooth functions) are
// appended to `warnings` as "file:line:column: key: message". Throws
// ScenarioError for everything the model cannot be built from.
std::shared_ptr<const mpc::Model> read_equation_model(TomlSection& model, std::string_view document,
                                                      std::vector<std::string>& warnings);

}  // namespace hps::io
