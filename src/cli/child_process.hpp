// Runs another program (no shell) with the parent's stdin, stdout and
// stderr, and waits for it.
#pragma once
#include <string>
#include <vector>

namespace granflow::cli {

struct ChildResult {
  int exit_code = 0;  // the child's exit code, or 128 + signal when it was killed
  bool signalled = false;
  int signal = 0;
};

// argv[0] is the program's path. Throws IoError when it cannot be started.
ChildResult run_child(const std::vector<std::string>& argv);

}  // namespace granflow::cli
