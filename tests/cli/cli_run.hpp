#pragma once
// The command line run in-process: what the CLI tests share (the API tests link no CLI, so this
// is not part of geo_fixtures).
#include <string>
#include <vector>

namespace sunroute::test {

// What a command run in-process ends with: its exit status, standard output and error.
struct Run {
  int status;
  std::string out, err;
};

// One `sunroute ARGS...` (cli::main_command), with empty standard input.
Run run(const std::vector<std::string>& args);

// One `sunroute solve ARGS...` (cli::solve_command), with `input` on standard input.
Run run_solve(const std::vector<std::string>& args, const std::string& input = "");

}  // namespace sunroute::test
