#pragma once

// Running the hps program from a test and reading what a study wrote: the
// end-to-end tests of one run, resume, shards and MPI ranks compare folders
// with these.

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace hps::testing {

struct Command {
  int exit_code;  // -1: killed by a signal (or popen failed)
  std::string output;
};

// Runs a shell command line and reads what it prints (stdout and stderr).
inline Command run_command(const std::string& command_line) {
  const std::string command = command_line + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, "popen failed: " + command};
  std::string text;
  char buffer[4096];
  while (const std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) text.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

inline std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// What one uncertainty study wrote, timings aside: every CSV, and
// summary.json without the fields that are times or the process's threads.
inline std::map<std::string, std::string> study_files(const std::filesystem::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".csv") files[name] = file_text(entry.path());
  }
  std::ifstream in(folder / "summary.json");
  nlohmann::json summary = nlohmann::json::parse(in);
  for (const char* key : {"wall_seconds", "cpu_seconds", "samples_per_second", "mean_closed_loop_seconds", "threads",
                          "run_options", "parts", "wall_seconds_all_parts", "cpu_seconds_all_parts"}) {
    summary.erase(key);
  }
  files["summary.json"] = summary.dump(1);
  return files;
}

}  // namespace hps::testing
