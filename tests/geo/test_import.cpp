// Import of every accepted format and of every kind of bad data (geo/import.hpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include <cpl_vsi.h>

#include "geo/export.hpp"
#include "geo/geo_error.hpp"
#include "geo/import.hpp"
#include "geo/layers.hpp"
#include "tests/geo/geo_fixtures.hpp"

namespace sunroute::test {
namespace {

using geo::GeoError;

// The error an import of `paths` throws (fails the test when it succeeds).
GeoError import_error(const std::vector<std::string>& paths,
                      const geo::ImportOptions& options = {}) {
  try {
    geo::import_map(paths, options);
  } catch (const GeoError& error) {
    return error;
  }
  FAIL("the import succeeded");
  throw;  // unreachable
}

std::map<std::string, geo::LandingPlace> by_id(const geo::GeoMap& map) {
  std::map<std::string, geo::LandingPlace> places;
  for (const auto& place : map.places)
    places[place.id] = place;
  return places;
}

// Two imports hold the same landing places: ids, positions (to 1e-7 degrees, what RFC 7946
// files keep) and attributes.
void require_same_places(const geo::GeoMap& a, const geo::GeoMap& b) {
  const auto left = by_id(a), right = by_id(b);
  REQUIRE(left.size() == right.size());
  for (const auto& [id, place] : left) {
    INFO("place " << id);
    const auto other = right.find(id);
    REQUIRE(other != right.end());
    CHECK(std::abs(place.position.lon - other->second.position.lon) < 2e-7);
    CHECK(std::abs(place.position.lat - other->second.position.lat) < 2e-7);
    CHECK(place.rho == Approx(other->second.rho).margin(1e-9));
    CHECK(place.capacity == other->second.capacity);
  }
}

}  // namespace

TEST_CASE("the sample city reads the same from GeoJSON, Shapefile, GeoPackage and CSV") {
  const auto json = geo::import_map(
      {sample_city("geojson/landing_places.geojson"), sample_city("geojson/stores.geojson"),
       sample_city("geojson/regions.geojson")},
      {});
  CHECK(json.map.places.size() == 465);
  CHECK(json.map.stores.size() == 15);
  CHECK(json.map.regions.size() == 15);
  CHECK(json.map.time_zone == "America/Phoenix");  // read from the stores' time_zone field
  const auto shp = geo::import_map({sample_city("shp/landing_places.shp"),
                                    sample_city("shp/stores.shp"), sample_city("shp/regions.shp")},
                                   {});
  const auto gpkg = geo::import_map({sample_city("phoenix.gpkg")}, {});
  REQUIRE(gpkg.layers.size() == 3);  // one file, several layers
  CHECK(gpkg.layers[0].driver == "GPKG");
  const auto csv = geo::import_map({sample_city("csv/landing_places.csv")}, {});
  require_same_places(json.map, shp.map);
  require_same_places(json.map, gpkg.map);
  require_same_places(json.map, csv.map);
  // Closures survive the Shapefile's 10-character field names (closed_fro).
  std::size_t closed_json = 0, closed_shp = 0;
  for (const auto& place : json.map.places)
    closed_json += place.closed.size();
  for (const auto& place : shp.map.places)
    closed_shp += place.closed.size();
  CHECK(closed_json == 8);
  CHECK(closed_shp == closed_json);
}

TEST_CASE("a zipped Shapefile is read through /vsizip/") {
  const TempDir dir;
  const auto city = geo::import_map({sample_city("phoenix.gpkg")}, {});
  // Written by GDAL's Shapefile driver (.shp.zip), then read back by the importer.
  const std::string zip = dir.file(
      "city.shp.zip", geo::write_layers(geo::map_layers(city.map), geo::ExportFormat::shp));
  const auto zipped = geo::import_map({zip}, {});
  CHECK(zipped.layers.size() == 3);
  CHECK(zipped.map.stores.size() == 15);
  require_same_places(city.map, zipped.map);
}

TEST_CASE("the source CRS is honoured: a projected GeoJSON CRS and a GeoPackage in EPSG:4326") {
  const TempDir dir;
  // Downtown Phoenix in UTM 12N (cs2cs EPSG:4326 EPSG:32612: 400179.648 3701514.106), in the
  // pre-RFC 7946 GeoJSON "crs" member that GDAL still honours.
  const auto utm = dir.file("places.geojson", R"({"type":"FeatureCollection",
    "crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::32612"}},
    "features":[{"type":"Feature","properties":{"id":"P1","rho":0.5},
    "geometry":{"type":"Point","coordinates":[400179.648,3701514.106]}}]})");
  const auto imported = geo::import_map({utm}, {});
  CHECK(imported.layers.at(0).crs == "WGS 84 / UTM zone 12N");
  const geo::LonLat at = imported.map.places.at(0).position;
  CHECK(at.lon == Approx(kPhoenix.lon).margin(1e-7));  // lon first: traditional GIS order
  CHECK(at.lat == Approx(kPhoenix.lat).margin(1e-7));
  // EPSG:4326 declares latitude first; the GeoPackage's points still come out as lon, lat.
  const auto gpkg = geo::import_map({sample_city("phoenix.gpkg")}, {});
  for (const auto& store : gpkg.map.stores) {
    CHECK(store.position.lon < -111.9);
    CHECK(store.position.lat > 33.3);
  }
}

TEST_CASE("KML placemarks with ExtendedData import as landing places") {
  const TempDir dir;
  const std::string kml = dir.file("places.kml", R"(<?xml version="1.0" encoding="UTF-8"?>
<kml xmlns="http://www.opengis.net/kml/2.2"><Document><Folder><name>landing_places</name>
<Placemark><name>Roof</name><ExtendedData><Data name="id"><value>K1</value></Data>
<Data name="rho"><value>0.7</value></Data></ExtendedData>
<Point><coordinates>-112.07,33.45,0</coordinates></Point></Placemark>
<Placemark><name>Garden</name><ExtendedData><Data name="id"><value>K2</value></Data>
<Data name="rho"><value>0.4</value></Data></ExtendedData>
<Point><coordinates>-112.06,33.44,0</coordinates></Point></Placemark>
</Folder></Document></kml>)");
  const auto imported = geo::import_map({kml}, {});
  const auto places = by_id(imported.map);
  REQUIRE(places.size() == 2);
  CHECK(places.at("K1").rho == Approx(0.7));
  CHECK(places.at("K2").position.lon == Approx(-112.06));
  CHECK(places.at("K2").position.lat == Approx(33.44));
}

TEST_CASE("a field mapping reads files that name their fields otherwise") {
  const TempDir dir;
  const std::string csv = dir.file("spots.csv",
                                   "spot,longitude,latitude,eff,slots\n"
                                   "A,-112.07,33.45,0.5,2\n"
                                   "B,-112.06,33.45,0.9,1\n");
  geo::ImportOptions options;
  options.mapping = geo::parse_field_mapping("id=spot,rho=eff,capacity=slots,layer:spots=places");
  const auto places = by_id(geo::import_map({csv}, options).map);
  REQUIRE(places.size() == 2);
  CHECK(places.at("A").rho == 0.5);
  CHECK(places.at("A").capacity == 2);
  CHECK(places.at("B").position.lon == Approx(-112.06));

  CHECK_THROWS_AS(geo::parse_field_mapping("colour=red"), GeoError);
  CHECK_THROWS_AS(geo::parse_field_mapping("layer:x=lakes"), GeoError);
  options.mapping = geo::parse_field_mapping("rho=efficiency");
  const GeoError error = import_error({csv}, options);
  CHECK(error.code() == ErrorCode::invalid_argument);
  CHECK_THAT(error.what(), Catch::Contains("efficiency"));
}

TEST_CASE("bad features are refused with the file, layer, feature and field") {
  const TempDir dir;
  const geo::LonLat a = kPhoenix, b = km_from(kPhoenix, 1, 0);
  auto collection = [&](const std::string& name, const std::string& features) {
    return dir.file(name, "{\"type\":\"FeatureCollection\",\"features\":[" + features + "]}");
  };

  SECTION("no geometry") {
    const auto path =
        collection("places.geojson",
                   R"({"type":"Feature","properties":{"id":"P1","rho":0.5},"geometry":null})");
    const GeoError error = import_error({path});
    CHECK(error.where().layer == "places");
    CHECK(error.where().feature == 0);
    CHECK_THAT(error.what(), Catch::Contains("places.geojson") && Catch::Contains("no geometry"));
  }
  SECTION("a line where a point belongs") {
    const auto path = collection(
        "places.geojson",
        R"({"type":"Feature","properties":{"id":"P1","rho":0.5},"geometry":{"type":"LineString","coordinates":[[-112.07,33.44],[-112.06,33.45]]}})");
    CHECK_THAT(import_error({path}).what(),
               Catch::Contains("LINESTRING where a landing place needs a Point"));
  }
  SECTION("rho out of (0, 1]") {
    for (const char* rho : {"0", "1.5", "-0.2"}) {
      const auto path = dir.file(
          "places.geojson", point_collection({{"\"id\":\"P1\",\"rho\":" + std::string(rho), a}}));
      const GeoError error = import_error({path});
      CHECK(error.where().field == "rho");
      CHECK_THAT(error.what(), Catch::Contains("rho must be in [0.01, 1]"));
    }
  }
  SECTION("no efficiency: an error unless a default is set") {
    const auto path = dir.file("places.geojson", point_collection({{"\"id\":\"P1\"", a}}));
    CHECK_THAT(import_error({path}).what(), Catch::Contains("--default-rho"));
    geo::ImportOptions options;
    options.default_rho = 0.6;
    CHECK(geo::import_map({path}, options).map.places.at(0).rho == 0.6);
  }
  SECTION("a duplicate id, also across files and kinds") {
    const auto places = dir.file(
        "places.geojson",
        point_collection({{"\"id\":\"P1\",\"rho\":0.5", a}, {"\"id\":\"P1\",\"rho\":0.7", b}}));
    CHECK(import_error({places}).code() == ErrorCode::duplicate_id);
    const auto one =
        dir.file("one_places.geojson", point_collection({{"\"id\":\"X\",\"rho\":0.5", a}}));
    const auto stores = dir.file("stores.geojson", point_collection({{"\"id\":\"X\"", b}}));
    const GeoError error = import_error({one, stores});
    CHECK(error.code() == ErrorCode::duplicate_id);
    CHECK_THAT(error.what(), Catch::Contains("\"X\""));
  }
  SECTION("text that is not UTF-8 is refused with its feature and field") {
    const auto latin1 = dir.file("latin1.geojson", point_collection({{"\"id\":\"P\xff"
                                                                      "1\",\"rho\":0.5",
                                                                      a}}));
    const GeoError error = import_error({latin1});
    CHECK(error.code() == ErrorCode::invalid_data);
    CHECK(error.where().field == "id");
    CHECK(error.where().feature == 0);
    CHECK_THAT(error.what(), Catch::Contains("is not UTF-8 text"));
  }
  SECTION("NaN and out-of-range coordinates") {
    const auto nan = dir.file("nan.csv", "id,lon,lat,rho\nA,nan,33.4,0.5\n");
    const GeoError error = import_error({nan});
    CHECK(error.where().field == "lon");
    const auto far = dir.file("far.csv", "id,lon,lat,rho\nA,-112,95,0.5\n");
    CHECK_THAT(import_error({far}).what(), Catch::Contains("outside the world"));
  }
  SECTION("an invalid polygon is repaired with MakeValid and reported, or refused") {
    const auto stores = dir.file("stores.geojson", point_collection({{"\"id\":\"S1\"", a}}));
    // A bow tie: its edges cross.
    const auto regions = collection(
        "regions.geojson",
        R"({"type":"Feature","properties":{"store_id":"S1"},"geometry":{"type":"Polygon","coordinates":[[[-112.08,33.44],[-112.06,33.46],[-112.06,33.44],[-112.08,33.46],[-112.08,33.44]]]}})");
    const auto repaired = geo::import_map({stores, regions}, {});
    REQUIRE(repaired.map.regions.size() == 1);
    CHECK(repaired.map.regions[0].polygons.size() == 2);  // the two triangles of the bow tie
    // (the other warning: no time zone, so times are UTC)
    REQUIRE(repaired.map.warnings.size() == 2);
    CHECK_THAT(repaired.map.warnings[0],
               Catch::Contains("feature 0: invalid polygon (Self-intersection") &&
                   Catch::Contains("repaired with MakeValid"));
    geo::ImportOptions strict;
    strict.repair_polygons = false;
    CHECK_THAT(import_error({stores, regions}, strict).what(), Catch::Contains("invalid polygon"));
  }
  SECTION("bounds on work: features, vertices per region and file size are too_big") {
    geo::ImportOptions bounded;
    bounded.max_features = 1;
    const auto two = dir.file(
        "two_places.geojson",
        point_collection({{"\"id\":\"P1\",\"rho\":0.5", a}, {"\"id\":\"P2\",\"rho\":0.5", b}}));
    CHECK(import_error({two}, bounded).code() == ErrorCode::too_big);
    geo::ImportOptions few_vertices;
    few_vertices.max_polygon_points = 4;  // a closed square has 5
    const auto stores = dir.file("stores.geojson", point_collection({{"\"id\":\"S1\"", a}}));
    const auto square = collection(
        "regions.geojson",
        R"({"type":"Feature","properties":{"store_id":"S1"},"geometry":{"type":"Polygon","coordinates":[[[-112.08,33.44],[-112.06,33.44],[-112.06,33.46],[-112.08,33.46],[-112.08,33.44]]]}})");
    const GeoError vertices = import_error({stores, square}, few_vertices);
    CHECK(vertices.code() == ErrorCode::too_big);
    CHECK_THAT(vertices.what(), Catch::Contains("5 vertices"));
    geo::ImportOptions small_files;
    small_files.max_file_bytes = 10;
    CHECK(import_error({two}, small_files).code() == ErrorCode::too_big);
  }
  SECTION("a region of an unknown store") {
    const auto stores = dir.file("stores.geojson", point_collection({{"\"id\":\"S1\"", a}}));
    const auto regions = collection(
        "regions.geojson",
        R"({"type":"Feature","properties":{"store_id":"S9"},"geometry":{"type":"Polygon","coordinates":[[[-112.08,33.44],[-112.06,33.44],[-112.06,33.46],[-112.08,33.44]]]}})");
    CHECK_THAT(import_error({stores, regions}).what(), Catch::Contains("\"S9\""));
  }
  SECTION("a Shapefile without its .prj has no CRS") {
    const auto city = geo::import_map({sample_city("geojson/stores.geojson")}, {});
    const auto zip = dir.file("stores.shp.zip", geo::write_layers({geo::map_layers(city.map)[1]},
                                                                  geo::ExportFormat::shp));
    // Unzip without the .prj: GDAL's own /vsizip/ copy, so no zip tool is needed.
    for (const char* ext : {".shp", ".shx", ".dbf"}) {
      VSILFILE* from = VSIFOpenL(("/vsizip/" + zip + "/stores" + ext).c_str(), "rb");
      REQUIRE(from);
      std::string bytes;
      char buffer[4096];
      for (std::size_t n; (n = VSIFReadL(buffer, 1, sizeof buffer, from)) > 0;)
        bytes.append(buffer, n);
      VSIFCloseL(from);
      dir.file(std::string("stores") + ext, bytes);
    }
    const GeoError error = import_error({dir.path("stores.shp")});
    CHECK_THAT(error.what(), Catch::Contains("has no CRS"));
    geo::ImportOptions options;
    options.source_crs = "EPSG:4326";
    CHECK(geo::import_map({dir.path("stores.shp")}, options).map.stores.size() == 15);
  }
}

TEST_CASE("imports open local files only, with the listed drivers") {
  const TempDir dir;
  CHECK(import_error({"/vsicurl/http://127.0.0.1:9/places.geojson"}).code() == ErrorCode::io_error);
  CHECK(import_error({"http://127.0.0.1:9/places.geojson"}).code() == ErrorCode::io_error);
  CHECK(import_error({dir.path("missing.geojson")}).code() == ErrorCode::io_error);
  // A GML file renamed .txt is not tried with any driver; one named .geojson is not GeoJSON.
  const auto text = dir.file("places.txt", "id,lon,lat\n");
  CHECK_THAT(import_error({text}).what(), Catch::Contains("unsupported file type"));
  // A GeoJSON whose "crs" links to a URL: GDAL would fetch it; sunroute refuses the file
  // before any connection is made (the fetch hook answers every URL with an error).
  const auto linked = dir.file("linked_places.geojson", R"({"type":"FeatureCollection",
    "crs":{"type":"link","properties":{"href":"http://127.0.0.1:9/crs.wkt","type":"ogcwkt"}},
    "features":[{"type":"Feature","properties":{"id":"P1","rho":0.5},
    "geometry":{"type":"Point","coordinates":[-112.07,33.45]}}]})");
  CHECK_THAT(import_error({linked}).what(), Catch::Contains("network access is off"));
  // A "crs" that names a file or a /vsi path: GDAL refuses to read it and falls back to WGS 84
  // with only a logged error; sunroute refuses the file, naming the crs.
  for (const char* name : {"/etc/passwd", "/vsicurl/http://127.0.0.1:9/crs.wkt"}) {
    CAPTURE(name);
    const auto named = dir.file("named_places.geojson", std::string(R"({"type":"FeatureCollection",
      "crs":{"type":"name","properties":{"name":")") + name +
                                                            R"("}},
      "features":[{"type":"Feature","properties":{"id":"P1","rho":0.5},
      "geometry":{"type":"Point","coordinates":[-112.07,33.45]}}]})");
    const GeoError error = import_error({named});
    CHECK(error.code() == ErrorCode::invalid_data);
    CHECK(error.where().field == "crs");
    CHECK_THAT(error.what(), Catch::Contains("names a CRS that cannot be used"));
  }
  const auto fake = dir.file("places.geojson", "<gml:FeatureCollection/>");
  CHECK_THAT(import_error({fake}).what(), Catch::Contains("cannot be read as GeoJSON"));
}

TEST_CASE("an import succeeds whole or not at all") {
  const TempDir dir;
  const auto good =
      dir.file("good_places.geojson", point_collection({{"\"id\":\"P1\",\"rho\":0.5", kPhoenix}}));
  const auto bad =
      dir.file("bad_places.geojson", point_collection({{"\"id\":\"P2\",\"rho\":7", kPhoenix}}));
  geo::ImportResult result;
  result.map.name = "before";
  try {
    result = geo::import_map({good, bad}, {});
  } catch (const GeoError& error) {
    CHECK_THAT(error.what(), Catch::Contains("bad_places.geojson"));
  }
  CHECK(result.map.name == "before");  // nothing of the good file was delivered
  CHECK(result.map.places.empty());
}

TEST_CASE("closures read with their offsets, or as local time in the map's zone") {
  const TempDir dir;
  const auto places = dir.file(
      "places.geojson",
      point_collection(
          {{R"("id":"P1","rho":0.5,"closed_from":"2026-06-21T09:00:00-07:00","closed_to":"2026-06-21T17:00:00Z")",
            kPhoenix},
           {R"("id":"P2","rho":0.5,"closed_from":"2026-06-21T09:00","closed_to":"2026-06-21T10:00")",
            kPhoenix}}));
  geo::ImportOptions options;
  options.time_zone = "America/Phoenix";
  const auto map = by_id(geo::import_map({places}, options).map);
  const double nine_mst = 1782057600.0;  // 2026-06-21T16:00:00Z (date -d ... +%s)
  CHECK(map.at("P1").closed.at(0).from_utc_s == nine_mst);
  CHECK(map.at("P1").closed.at(0).to_utc_s == nine_mst + 3600);
  CHECK(map.at("P2").closed.at(0).from_utc_s == nine_mst);  // 09:00 local = 16:00Z
  const auto backwards = dir.file(
      "back_places.geojson",
      point_collection(
          {{R"("id":"P1","rho":0.5,"closed_from":"2026-06-21T10:00Z","closed_to":"2026-06-21T09:00Z")",
            kPhoenix}}));
  CHECK_THAT(import_error({backwards}).what(), Catch::Contains("end after it starts"));
  const auto garbled = dir.file(
      "garbled_places.geojson",
      point_collection(
          {{R"("id":"P1","rho":0.5,"closed_from":"tomorrow","closed_to":"2026-06-21T09:00Z")",
            kPhoenix}}));
  const GeoError error = import_error({garbled});
  CHECK(error.where().field == "closed_from");
  CHECK_THAT(error.what(), Catch::Contains("not an ISO 8601 time"));
}

}  // namespace sunroute::test
