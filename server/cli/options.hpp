#pragma once
// Command-line parsing shared by the subcommands (Boost.Program_options).
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "server/io/errors.hpp"

namespace sunroute::cli {

// Parses `args` (without the subcommand name) against `options`; a bad option becomes an
// InputError(invalid_argument) naming it.
boost::program_options::variables_map parse_options(
    const std::vector<std::string>& args,
    const boost::program_options::options_description& options);

}  // namespace sunroute::cli
