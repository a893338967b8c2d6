#pragma once
// Running another program (a scheduler's client such as sbatch) and reading what it prints.
#include <optional>
#include <string>
#include <vector>

namespace ff {

// The executable `name` resolves to: name itself when it holds a '/', else the first executable
// file of that name in $PATH's folders; nullopt when there is none.
std::optional<std::string> findProgram(const std::string& name);

struct ProgramResult {
  int exit_code = -1;   // the program's exit status; -1 when a signal ended it
  int signal = 0;       // that signal, else 0
  std::string out, err; // everything it wrote to stdout and stderr
};

// Runs argv[0] (looked up as findProgram does) with argv, standard input from /dev/null, and waits
// for it. Throws ff::Error when it cannot be started (not found, not executable, no process).
ProgramResult runProgram(const std::vector<std::string>& argv);

}  // namespace ff
