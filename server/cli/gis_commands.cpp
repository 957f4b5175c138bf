// `sunroute import`, `route` and `export`: the GIS layer on the command line (docs/CLI.md).
#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>

#include "core/algorithms/registry.hpp"
#include "core/charging.hpp"
#include "geo/frame.hpp"
#include "geo/import.hpp"
#include "geo/layers.hpp"
#include "geo/regions.hpp"
#include "geo/route.hpp"
#include "server/cli/commands.hpp"
#include "server/cli/options.hpp"
#include "server/io/instance_json.hpp"
#include "server/io/map_json.hpp"
#include "server/io/route_export.hpp"
#include "server/io/route_request.hpp"

namespace sunroute::cli {
namespace {

namespace po = boost::program_options;
using nlohmann::ordered_json;

// The route request of `sunroute route`, read by the API's own reader (the same checks, codes
// and messages as POST /routes) from the JSON its options make; the pointer names the option.
io::RouteBody read_route_options(const po::variables_map& values, const geo::GeoMap& map) {
  static const std::map<std::string, std::string> kOptionOf{{"/from", "--from"},
                                                            {"/to", "--to"},
                                                            {"/depart", "--depart"},
                                                            {"/charging", "--charging"},
                                                            {"/charging_model", "--charging-model"},
                                                            {"/algorithm", "--algorithm"},
                                                            {"/reserve", "--reserve"},
                                                            {"/night_flight", "--night-flight"},
                                                            {"/time_step_min", "--time-step"},
                                                            {"/uav", "--uav"},
                                                            {"/payload_kg", "--payload"}};
  nlohmann::json body = {{"charging", values["charging"].as<std::string>()},
                         {"algorithm", values["algorithm"].as<std::string>()},
                         {"time_step_min", values["time-step"].as<double>()}};
  // Given or the drone profile's defaults.
  if (values.count("reserve")) body["reserve"] = values["reserve"].as<double>();
  if (values.count("night-flight")) body["night_flight"] = true;
  if (values.count("payload")) body["payload_kg"] = values["payload"].as<double>();
  if (values.count("uav")) {
    // paper-2022 by its id, or a profile as a JSON file (the command line has no database).
    const std::string uav = values["uav"].as<std::string>();
    if (uav == kPaperProfileId) {
      body["uav"] = uav;
    } else {
      std::ifstream file(uav, std::ios::binary);
      if (!file)
        fail(ErrorCode::invalid_argument,
             "--uav is paper-2022 or a drone profile's JSON file; cannot open \"" + uav + "\"",
             "--uav");
      try {
        body["uav"] = nlohmann::json::parse(file);
      } catch (const nlohmann::json::exception& error) {
        fail(ErrorCode::invalid_json, uav + ": " + error.what(), "--uav");
      }
    }
  }
  for (const char* key : {"from", "to", "depart"})
    if (values.count(key)) body[key] = values[key].as<std::string>();
  if (values.count("charging-model"))
    body["charging_model"] = values["charging-model"].as<std::string>();
  try {
    // The command line plans alone on its machine: finer and coarser steps than a server's.
    return io::read_route_body(body, map,
                               io::RouteLimits{.min_time_step = 0.01, .max_time_step = 60});
  } catch (const Error& error) {
    // A field of an inline profile is named by the option and its pointer in the file.
    const std::string& pointer = error.pointer();
    if (pointer.rfind("/uav/", 0) == 0)
      throw Error(error.code(), error.what(), "--uav " + pointer.substr(4));
    const auto option = kOptionOf.find(pointer);
    throw Error(error.code(), error.what(), option == kOptionOf.end() ? pointer : option->second);
  }
}

}  // namespace

int import_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description options("sunroute import FILE...: check and summarise a dataset");
  options.add_options()("help,h", "show this help")(
      "file", po::value<std::vector<std::string>>()->composing(), "GIS files (positional)");
  options.add(import_options());
  return guarded(err, [&] {
    po::positional_options_description positional;
    positional.add("file", -1);
    const po::variables_map values = parse_options(args, options, positional);
    if (values.count("help")) {
      out << options;
      return 0;
    }
    geo::ImportResult imported =
        geo::import_map(files_of(values, "file"), read_import_options(values));
    const ordered_json summary = io::import_and_partition(imported, values["epsg"].as<int>());
    out << summary.dump(2) << "\n";
    return 0;
  });
}

int route_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description options(
      "sunroute route --map FILE --from STORE_ID --to PLACE_ID --depart ISO8601");
  options.add_options()("help,h", "show this help")(
      "map", po::value<std::vector<std::string>>()->composing(), "GIS file(s) of the map")(
      "from", po::value<std::string>(), "store id")("to", po::value<std::string>(),
                                                    "landing place id")(
      "depart", po::value<std::string>(),
      "departure, ISO 8601 (with an offset, or local time of the map)")(
      "charging", po::value<std::string>()->default_value("static"), "static or dynamic")(
      "charging-model", po::value<std::string>(),
      "static, kaplanis or solar-position (dynamic default: kaplanis)")(
      "algorithm", po::value<std::string>()->default_value("exact"),
      "sunroute solve --help lists them")(
      "format", po::value<std::string>()->default_value("geojson"),
      "geojson, gpkg, kml, gpx, shp (zipped) or plan (QGroundControl)")(
      "output,o", po::value<std::string>()->default_value("-"), "file, or - for standard output")(
      "altitude", po::value<double>()->default_value(60.0), "cruise altitude of the .plan, m")(
      "reserve", po::value<double>(),
      "battery kept at every landing, 0..1 (default: the drone profile's, 0 for paper-2022)")(
      "night-flight", "allow flying at night (default: the drone profile's)")(
      "uav", po::value<std::string>(),
      "the drone: paper-2022 (default) or a drone profile's JSON file (docs/API.md)")(
      "payload", po::value<double>(), "the parcel's mass in kg (default 0)")(
      "time-step", po::value<double>()->default_value(0.1), "exact dynamic solver resolution, min")(
      "time-limit", po::value<double>()->default_value(60),
      "seconds of search (then the best route found, status budget_exceeded)");
  options.add(import_options());
  options.add(search_memory_option());
  return run_command(args, options, out, err, [&](const po::variables_map& values) {
    const io::RouteFormat format = io::route_format(values["format"].as<std::string>(), "--format");
    geo::ImportResult imported =
        geo::import_map(files_of(values, "map"), read_import_options(values));
    geo::RouteRequest request = read_route_options(values, imported.map).request;
    request.epsg = values["epsg"].as<int>();
    request.max_search_bytes = read_search_memory(values);
    const double seconds = values["time-limit"].as<double>();
    if (!(seconds > 0 && seconds <= 86'400))
      fail(ErrorCode::invalid_argument, "--time-limit is from 0 to 86400 seconds", "--time-limit");
    request.time_limit_ms = seconds * 1000.0;
    const double altitude = values["altitude"].as<double>();
    if (!(altitude > 0 && altitude <= 500))
      fail(ErrorCode::invalid_argument, "--altitude is from 0 to 500 m", "--altitude");
    const geo::PlannedRoute route = geo::plan_route(imported.map, request);
    write_output(values["output"].as<std::string>(),
                 io::export_route(route, request, imported.map, format, altitude), out);
    if (route.plan.status != Status::ok) {
      err << ordered_json{{"status", to_string(route.plan.status)}, {"reason", route.plan.reason}}
                 .dump()
          << "\n";
      return route.plan.status == Status::no_route ? error_info(ErrorCode::no_route).exit_status
                                                   : 0;
    }
    return 0;
  });
}

int export_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  po::options_description options("sunroute export --map FILE... --format F -o FILE: map layers");
  options.add_options()("help,h", "show this help")(
      "map", po::value<std::vector<std::string>>()->composing(), "GIS file(s) of the map")(
      "layer", po::value<std::vector<std::string>>()->composing(),
      "landing_places, stores or regions (default: all; GeoJSON takes one)")(
      "format", po::value<std::string>()->default_value("gpkg"), "geojson, gpkg, kml, gpx or shp")(
      "output,o", po::value<std::string>()->default_value("-"), "file, or - for standard output");
  options.add(import_options());
  return run_command(args, options, out, err, [&](const po::variables_map& values) {
    const auto format = geo::export_format(values["format"].as<std::string>());
    if (!format)
      fail(ErrorCode::invalid_argument, "unknown format (geojson, gpkg, kml, gpx or shp)",
           "--format");
    geo::ImportResult imported =
        geo::import_map(files_of(values, "map"), read_import_options(values));
    const geo::LocalFrame frame = geo::LocalFrame::for_map(imported.map, values["epsg"].as<int>());
    geo::partition(imported.map, frame);  // fills store_id, and regions if the data has none
    std::vector<geo::FeatureLayer> layers = geo::map_layers(imported.map);
    if (values.count("layer")) {
      const auto wanted = values["layer"].as<std::vector<std::string>>();
      std::vector<geo::FeatureLayer> chosen;
      for (const std::string& name : wanted) {
        auto found = std::find_if(layers.begin(), layers.end(),
                                  [&name](const auto& layer) { return layer.name == name; });
        if (found == layers.end())
          fail(ErrorCode::invalid_argument,
               "no layer \"" + name + "\" (landing_places, stores, regions)", "--layer");
        chosen.push_back(*found);
      }
      layers = std::move(chosen);
    }
    if (*format == geo::ExportFormat::geojson && layers.size() != 1)
      fail(ErrorCode::invalid_argument, "a GeoJSON file holds one layer: choose it with --layer",
           "--layer");
    if (*format == geo::ExportFormat::gpx) {
      // GPX has one waypoints layer and no polygons: places and stores become waypoints.
      std::vector<geo::FeatureLayer> points;
      for (const auto& layer : layers) {
        if (layer.kind == geo::GeometryKind::point) {
          points.push_back(layer);
        } else if (values.count("layer")) {
          fail(ErrorCode::invalid_argument,
               "GPX holds no polygons: export " + layer.name + " as geojson, gpkg, kml or shp",
               "--layer");
        }
      }
      layers = {geo::merge_layers(points, "waypoints")};
    }
    write_output(values["output"].as<std::string>(), geo::write_layers(layers, *format), out);
    return 0;
  });
}

}  // namespace sunroute::cli
