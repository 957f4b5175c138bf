// The sunroute executable. Exceptions are caught here, at the edge, and nowhere deeper.
#include <exception>
#include <iostream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "server/cli/commands.hpp"

int main(int argc, char** argv) {
  try {
    std::ios::sync_with_stdio(false);
    return sunroute::cli::main_command({argv + 1, argv + argc}, std::cin, std::cout, std::cerr);
  } catch (const std::exception& error) {
    const sunroute::ErrorInfo& internal = sunroute::error_info(sunroute::ErrorCode::internal);
    std::cerr << nlohmann::json{{"code", internal.name}, {"message", error.what()}}.dump() << "\n";
    return internal.exit_status;
  }
}
