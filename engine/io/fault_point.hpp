#pragma once

#include <string_view>

namespace hps::io {

// A named point of the publishing sequence where the fault-injection tests
// stop the program deterministically. HPS_FAULT_POINT=<action>:<point>
// with <action> `kill` (SIGKILL, as a crash or `kill -9` would), `fail`
// (a write error, as a full disk would) or `stop` (SIGSTOP, until SIGCONT), e.g. `kill:written:moments.csv` or
// `fail:before-publish`. Without the variable nothing happens.
//
// Points: `written:<file name>` after each result file is closed,
// `before-publish` when every file is written and synced,
// `published` after the rename, before the old folder is removed.
void fault_point(std::string_view point);

}  // namespace hps::io
