#include "tools/hps/named_options.hpp"

#include <sstream>
#include <stdexcept>

namespace hps::cli {

void parse_named_options(CLI::App& app, const std::vector<std::pair<std::string, std::string>>& named) {
  std::vector<std::string> known;
  for (const CLI::Option* o : app.get_options()) {
    if (o->get_group().empty() || o->get_lnames().empty() || o->get_lnames()[0] == "help") continue;
    std::string name = o->get_lnames()[0];
    for (char& c : name) c = c == '-' ? '_' : c;
    known.push_back(name);
  }
  std::vector<std::string> words;
  for (const auto& [name, value] : named) {
    std::string option = name;
    for (char& c : option) c = c == '_' ? '-' : c;
    CLI::Option* o = app.get_option_no_throw("--" + option);
    if (!o || o->get_group().empty() || name == "help") {
      throw std::invalid_argument("unknown option '" + name + "' (known: " + CLI::detail::join(known, ", ") + ")");
    }
    if (o->get_expected_max() == 0) {  // a flag
      if (value == "true") {
        words.push_back("--" + option);
      } else if (value != "false") {
        throw std::invalid_argument(name + ": expected True or False, got '" + value + "'");
      }
      continue;
    }
    words.push_back("--" + option);
    std::istringstream values(value);
    for (std::string v; values >> v;) words.push_back(v);
  }
  try {
    std::vector<std::string> reversed(words.rbegin(), words.rend());  // CLI11 takes them last first
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    std::string message = e.what();
    for (const auto& [name, value] : named) {
      std::string option = name;
      for (char& c : option) c = c == '_' ? '-' : c;
      for (auto at = message.find("--" + option); at != std::string::npos; at = message.find("--" + option)) {
        message.replace(at, option.size() + 2, name);
      }
    }
    throw std::invalid_argument(message);
  }
}

}  // namespace hps::cli
