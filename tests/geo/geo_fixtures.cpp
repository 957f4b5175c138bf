#include "tests/geo/geo_fixtures.hpp"

#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include <gdal_priv.h>
#include <geodesic.h>
#include <ogrsf_frmts.h>

#include "geo/clock.hpp"
#include "geo/import.hpp"

namespace sunroute::test {

geo::LonLat km_from(geo::LonLat origin, double east_km, double north_km) {
  geod_geodesic g;
  geod_init(&g, 6378137.0, 1 / 298.257223563);
  double lat = 0, lon = 0;
  geod_direct(&g, origin.lat, origin.lon, 0.0, north_km * 1000.0, &lat, &lon, nullptr);
  double lat2 = 0, lon2 = 0;
  geod_direct(&g, lat, lon, 90.0, east_km * 1000.0, &lat2, &lon2, nullptr);
  return {lon2, lat2};
}

std::string point_collection(const std::vector<PointFeature>& features) {
  std::ostringstream text;
  text.precision(10);
  text << "{\"type\":\"FeatureCollection\",\"features\":[";
  for (std::size_t i = 0; i < features.size(); ++i) {
    text << (i ? "," : "") << "{\"type\":\"Feature\",\"properties\":{" << features[i].properties
         << "},\"geometry\":{\"type\":\"Point\",\"coordinates\":[" << features[i].at.lon << ","
         << features[i].at.lat << "]}}";
  }
  text << "]}";
  return text.str();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string sample_city(const std::string& relative) {
  return std::string(SUNROUTE_DATA_DIR) + "/phoenix/" + relative;
}

const geo::GeoMap& sample_city_map() {
  static const geo::GeoMap map = geo::import_map({sample_city("phoenix.gpkg")}, {}).map;
  return map;
}

geo::RouteRequest downtown_to(const std::string& place, const std::string& model) {
  geo::RouteRequest request;
  request.from = "S01";
  request.to = place;
  request.depart = geo::parse_iso8601("2026-06-21T08:00:00", "America/Phoenix");
  request.charging_model = model;
  return request;
}

std::string LayerInfo::field_type(const std::string& field) const {
  for (const auto& [name, type] : fields)
    if (name == field) return type;
  return "";
}

std::vector<LayerInfo> read_with_gdal(const std::string& path) {
  GDALAllRegister();
  GDALDatasetUniquePtr dataset(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  std::vector<LayerInfo> layers;
  if (!dataset) return layers;
  for (OGRLayer* layer : dataset->GetLayers()) {
    LayerInfo info{layer->GetName(), layer->GetFeatureCount(), {}, {}};
    info.geometry = OGRGeometryTypeToName(layer->GetGeomType());
    const OGRFeatureDefn* definition = layer->GetLayerDefn();
    for (int i = 0; i < definition->GetFieldCount(); ++i) {
      const OGRFieldDefn* field = definition->GetFieldDefn(i);
      info.fields.emplace_back(field->GetNameRef(),
                               OGRFieldDefn::GetFieldTypeName(field->GetType()));
    }
    layers.push_back(std::move(info));
  }
  return layers;
}

const LayerInfo& layer_named(const std::vector<LayerInfo>& layers, const std::string& name) {
  for (const auto& layer : layers)
    if (layer.name == name) return layer;
  FAIL("no layer " << name);
  throw;
}

}  // namespace sunroute::test
