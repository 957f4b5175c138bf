#pragma once
// OGC API - Features - Part 1: Core, with GeoJSON, at /ogcapi: every map's landing places,
// stores and regions, and its planned routes (legs and stops, with their times), as collections
// that QGIS (and GDAL's OAPIF driver) add as live layers.
#include "server/api/router.hpp"
#include "server/db/database.hpp"

namespace sunroute::api {

// Adds the landing page, /conformance, /collections, /collections/{cid},
// /collections/{cid}/items and /collections/{cid}/items/{fid} to `router`.
void add_ogcapi_routes(Router& router, const db::Database& database);

}  // namespace sunroute::api
