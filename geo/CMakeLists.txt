# The GIS layer: the only code that includes GDAL, PROJ or GEOS. Depends on core, never the
# other way round; the server depends on it.
find_package(GDAL 3.6 REQUIRED)
find_package(PROJ REQUIRED CONFIG)
find_package(GEOS REQUIRED CONFIG)
find_package(date REQUIRED CONFIG)
# A GeoPackage's metadata are checked with SQLite before GDAL opens it (import_watchdog.cpp).
find_package(SQLite3 3.37 REQUIRED)

add_library(sunroute_geo STATIC
  geo_error.cpp
  gdal_support.cpp
  clock.cpp
  field_mapping.cpp
  layer_reader.cpp
  import.cpp
  import_watchdog.cpp
  frame.cpp
  map_instance.cpp
  route.cpp
  regions.cpp
  export.cpp
  geojson_writer.cpp
  layers.cpp
  fleet.cpp
  missions.cpp
)
target_include_directories(sunroute_geo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sunroute_geo PUBLIC sunroute_core
                      PRIVATE GDAL::GDAL PROJ::proj GEOS::geos_c date::date-tz SQLite::SQLite3
                              sunroute_warnings)
