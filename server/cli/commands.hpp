#pragma once
// The `sunroute` subcommands as functions of (arguments, streams) -> exit status, so that tests
// run them without a process. Exit status: 0 done, 2 bad input or usage, 1 internal error.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace sunroute::dispatch {
struct SyntheticDaySpec;  // core/dispatch/synthetic.hpp
}

namespace sunroute::cli {

// `sunroute solve --instance FILE|- [--algorithm NAME] [--path ID,ID,...] [--batch] [--pretty]`
int solve_command(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
                  std::ostream& err);

// `sunroute bench [--queries N] [--seed S] [--mce X] [--quick]`
int bench_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// `sunroute bench --city FILE`: import, route and export timings on a GIS map (bench_city.cpp).
int bench_city(const std::string& file, std::uint32_t queries, std::uint64_t seed,
               std::ostream& out);

// `sunroute bench --fleet [--missions N] [--threads N] [--seed S] [--quick]`: the fleet-dispatch
// day of docs/FLEET.md with both planners and, without --quick, the certified baseline
// (bench_fleet.cpp). Exit status 1 when a plan overfills a place or the certificate changed a plan.
int bench_fleet(const dispatch::SyntheticDaySpec& spec, unsigned threads, bool baseline,
                std::ostream& out, std::ostream& err);

// `sunroute experiment [--figure 10|11|all] [--maps N] [--seed S] [--out DIR] [--quick]`
int experiment_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// `sunroute import FILE... [--mapping M] [--default-rho R] [--time-zone TZ] [--source-crs CRS]`
int import_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// `sunroute route --map FILE --from STORE --to PLACE --depart ISO8601 [--format F] [-o FILE]`
// Exit status 3 when no route exists (the file still says why).
int route_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// `sunroute export --map FILE... [--layer NAME] --format F -o FILE`
int export_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// `sunroute missions --map FILE --count N --seed S [--date D] --out FILE`: a generated day.
int missions_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// `sunroute simulate --map FILE --missions FILE [--weather FILE] [--out DIR] ...`: a day of
// fleet dispatch as a discrete-event simulation (docs/FLEET.md). Exit status 1 if the final
// plans break a capacity (a bug).
int simulate_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// `sunroute serve [--db FILE] [--host H] [--port P] [--threads N]`: the HTTP API until a signal.
int serve_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// `sunroute load URL [--method M] [--body FILE] [-c N] [-d S] [--timeout S]`: closed-loop HTTP
// load, one JSON line of accepted, refused (503) and timed-out requests (scripts/load.sh).
int load_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// `sunroute COMMAND ...`: dispatches to the commands above.
int main_command(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
                 std::ostream& err);

}  // namespace sunroute::cli
