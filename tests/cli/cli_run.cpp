#include "tests/cli/cli_run.hpp"

#include <sstream>

#include "server/cli/commands.hpp"

namespace sunroute::test {

Run run(const std::vector<std::string>& args) {
  std::istringstream in;
  std::ostringstream out, err;
  const int status = cli::main_command(args, in, out, err);
  return {status, out.str(), err.str()};
}

Run run_solve(const std::vector<std::string>& args, const std::string& input) {
  std::istringstream in(input);
  std::ostringstream out, err;
  const int status = cli::solve_command(args, in, out, err);
  return {status, out.str(), err.str()};
}

}  // namespace sunroute::test
