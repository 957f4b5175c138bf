#include "server/cli/options.hpp"

namespace sunroute::cli {

namespace po = boost::program_options;

po::variables_map parse_options(const std::vector<std::string>& args,
                                const po::options_description& options) {
  po::variables_map values;
  try {
    po::store(po::command_line_parser(args).options(options).run(), values);
    po::notify(values);
  } catch (const po::error& error) {
    throw io::InputError(io::ErrorCode::invalid_argument, "", error.what());
  }
  return values;
}

}  // namespace sunroute::cli
