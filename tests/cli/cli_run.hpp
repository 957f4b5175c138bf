#pragma once
// The command line run in-process: what the CLI tests share (the API tests link no CLI, so this
// is not part of geo_fixtures).
#include <string>
#include <vector>

namespace sunroute::test {

// One `sunroute ARGS...` run in-process (cli::main_command), with empty standard input.
struct Run {
  int status;
  std::string out, err;
};
Run run(const std::vector<std::string>& args);

}  // namespace sunroute::test
