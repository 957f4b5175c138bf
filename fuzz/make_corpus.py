#!/usr/bin/env python3
"""Writes the seed corpora of fuzz/corpus/<target>/ from data/ and the tests' inputs.

Run from the repository's root when the inputs change: python3 fuzz/make_corpus.py. It needs
GDAL's ogr2ogr, sqlite3 and zip (./dev's packages) for the GeoPackage, KML and zip seeds. Seeds
stay small (a few KiB, a GeoPackage about 30 KiB): libFuzzer mutates them, it does not need many.
"""
import json
import os
import shutil
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORPUS = os.path.join(ROOT, "fuzz", "corpus")
DATA = os.path.join(ROOT, "data")
SEPARATOR = b"\n--sunroute-fuzz-part--\n"  # fuzz/import_file.cpp's kPartSeparator


def write(target, name, content):
    folder = os.path.join(CORPUS, target)
    os.makedirs(folder, exist_ok=True)
    if isinstance(content, str):
        content = content.encode()
    with open(os.path.join(folder, name), "wb") as out:
        out.write(content)


def read(*parts):
    with open(os.path.join(*parts), "rb") as f:
        return f.read()


# ---- instance_json: data/'s instances, docs/CLI.md's full example, the tests' variants ----
def instances():
    write("instance_json", "sample-instance.json", read(DATA, "sample-instance.json"))
    write("instance_json", "paper-section7.json", read(DATA, "paper-section7.json"))
    for i, line in enumerate(read(DATA, "batch.jsonl").decode().splitlines()):
        if line.strip():
            write("instance_json", "batch-%d.json" % (i + 1), line)
    base = {"uav": {"max_range_km": 1.5, "max_flight_min": 25, "full_charge_min": 234.99,
                    "reserve": 0},
            "charging": "static", "start_min": 0, "monotone": False, "algorithm": "exact",
            "source": "S", "target": "D",
            "nodes": [{"id": "S", "x_km": 0, "y_km": 3.5, "rho": 0.8},
                      {"id": "L1", "x_km": 1.2, "y_km": 3.9, "rho": 0.4},
                      {"id": "D", "x_km": 2.0, "y_km": 3.5, "rho": 0.5}]}
    write("instance_json", "valid.json", json.dumps(base))
    full = dict(base, path=["S", "L1", "D"], algorithm="cta",
                params={"max_expansions": 5000000, "time_limit_ms": 60000, "certify": False},
                start_energy=0.8,
                blocks=[{"place": "L1", "from_min": 300, "to_min": 420}],
                no_fly=[{"ring": [[0.5, 3.2], [0.9, 3.2], [0.9, 3.8], [0.5, 3.8]],
                         "from_min": 0, "to_min": 90}],
                charge_factors=[{"place": "L1", "from_min": 0, "to_min": 240, "factor": 0.5}])
    write("instance_json", "fleet-fields.json", json.dumps(full))
    for algorithm in ["goa", "goa-unpruned", "d-dij", "w-dij"]:
        write("instance_json", "static-%s.json" % algorithm, json.dumps(dict(base, algorithm=algorithm)))
    dynamic = dict(base, charging="dynamic", time_step_min=0.5, night_flight=True)
    for algorithm in ["exact", "heuristic", "dg-cta"]:
        extra = {"params": {"gamma1": 0.3, "nop_max": 3, "max_paths": 50}} if algorithm == "heuristic" else {}
        write("instance_json", "dynamic-%s.json" % algorithm,
              json.dumps(dict(dynamic, algorithm=algorithm, **extra)))
    solar = {"charging": "dynamic", "charging_model": "solar-position",
             "site": {"latitude_deg": 51.5074, "longitude_deg": -0.1278,
                      "origin_utc_min": 29963880, "utc_offset_min": 0},
             "source": "S", "target": "D",
             "nodes": [{"id": "S", "x_km": 0, "y_km": 0, "rho": 1},
                       {"id": "M", "x_km": 1.0, "y_km": 0, "rho": 0.8},
                       {"id": "D", "x_km": 2.0, "y_km": 0, "rho": 1}]}
    write("instance_json", "solar-position.json", json.dumps(solar))
    # Bad inputs that reach different checks (the tests' error cases).
    write("instance_json", "nan.json", '{"start_min": NaN}')
    write("instance_json", "duplicate-key.json", '{"source": "S", "target": "D", "source": "L1"}')
    write("instance_json", "nested-duplicate.json", '{"a/b~": {"x": [1, {"k": 1, "k": 2}]}}')
    write("instance_json", "array.json", '[{"k": 1}, {"k": 2}]')
    write("instance_json", "bad-rho.json", json.dumps(dict(base, nodes=[dict(base["nodes"][0], rho=0)] + base["nodes"][1:])))
    write("instance_json", "big-number.json", '{"start_min": 1e400}')
    write("instance_json", "bad-utf8.json", b'{"source": "\xff\xfe", "target": "D"}')


# ---- route_body: the README's and the API tests' bodies, on fuzz_support's small map ----
def route_bodies():
    bodies = {
        "static.json": {"from": "S01", "to": "P0250", "depart": "2026-06-21T08:00:00"},
        "dynamic.json": {"from": "S01", "to": "P0334", "depart": "2026-06-21T08:00:00",
                         "charging": "dynamic"},
        "solar.json": {"from": "S02", "to": "P0400", "depart": "2026-06-21T08:00:00-07:00",
                       "charging": "dynamic", "charging_model": "solar-position",
                       "time_step_min": 0.5},
        "heuristic.json": {"from": "S01", "to": "P0010", "depart": "2026-06-21T15:00:00Z",
                           "charging": "dynamic", "algorithm": "heuristic", "reserve": 0.1,
                           "night_flight": True},
        "points.json": {"from": [-112.074, 33.4484], "to": [-112.06, 33.452],
                        "depart": "2026-06-21T08:00:00"},
        "closed.json": {"from": "S01", "to": "P0251", "depart": "2025-03-20T07:50:00",
                        "algorithm": "goa"},
        "compare.json": {"from": "S01", "to": "P0250", "depart": "2026-06-21T08:00:00",
                         "algorithms": ["exact", "goa", "cta", "d-dij", "w-dij"]},
        "compare-dynamic.json": {"from": "S01", "to": "P0334", "depart": "2026-06-21T08:00:00",
                                 "charging": "dynamic", "algorithms": ["exact", "dg-cta"]},
        "unknown-place.json": {"from": "S01", "to": "NOPE", "depart": "2026-06-21T08:00:00"},
        "bad-time.json": {"from": "S01", "to": "P0250", "depart": "2026-06-21T08:00:00+99:99"},
        "typo.json": {"from": "S01", "to": "P0250", "depart": "2026-06-21T08:00:00", "rho": 1},
    }
    for name, body in bodies.items():
        write("route_body", name, json.dumps(body))
    write("route_body", "duplicate.json", '{"from":"S01","from":"P0001","to":"P0250","depart":"2026-06-21T08:00:00"}')


# ---- mission_body and weather_body: the README's and the fleet API tests' bodies ----
def fleet_bodies():
    missions = {
        "two.json": {"missions": [{"id": "A1", "to": "P0250", "release": "2025-03-20T08:00:00"},
                                  {"id": "A2", "to": "P0251", "release": "2025-03-20T08:10:00"}]},
        "one.json": {"id": "M1", "to": "P0334", "release": "2025-03-20T09:00:00-07:00",
                     "weight": 2, "store": "S02"},
        "point.json": {"to": [-112.065, 33.451], "release": "2025-03-20T08:00:00Z"},
        "now.json": {"missions": [{"to": "P0250", "release": "2025-03-20T09:00:00"}],
                     "now": "2025-03-20T08:30:00"},
        "bad.json": {"missions": [{"to": "P1", "release": "x", "colour": 1}]},
        "soon.json": {"missions": [{"to": "P0250", "release": "soon"}, {"to": 5, "release": "x"}]},
        "unknown.json": {"missions": [{"to": "P9999", "release": "2025-03-20T08:00:00"}]},
        "store-as-destination.json": {"to": "S01", "release": "2025-03-20T08:00:00"},
    }
    for name, body in missions.items():
        write("mission_body", name, json.dumps(body))
    ring = [[-112.07, 33.447], [-112.06, 33.447], [-112.06, 33.452], [-112.07, 33.452],
            [-112.07, 33.447]]
    weather = {
        "rain.json": {"type": "Feature",
                      "properties": {"id": "storm-1", "kind": "rain", "from": "2025-03-20T08:05:00",
                                     "to": "2025-03-20T10:00:00"},
                      "geometry": {"type": "Polygon", "coordinates": [ring]}},
        "cloud.json": {"type": "FeatureCollection", "features": [
            {"type": "Feature",
             "properties": {"kind": "cloud", "factor": 0.4, "from": "2025-03-20T08:00:00Z",
                            "to": "2025-03-20T12:00:00Z", "arrival": "2025-03-20T07:30:00Z"},
             "geometry": {"type": "MultiPolygon", "coordinates": [[ring]]}},
            {"type": "Feature",
             "properties": {"kind": "wind", "from": "2025-03-20T08:00:00", "to": "2025-03-20T09:00:00"},
             "geometry": {"type": "Polygon", "coordinates": [ring, [[-112.066, 33.448], [-112.064, 33.448], [-112.065, 33.450], [-112.066, 33.448]]]}}]},
        "bowtie.json": {"type": "Feature",
                        "properties": {"kind": "rain", "from": "2025-03-20T08:00:00", "to": "2025-03-20T09:00:00"},
                        "geometry": {"type": "Polygon", "coordinates": [[[-112.07, 33.447], [-112.06, 33.452], [-112.06, 33.447], [-112.07, 33.452], [-112.07, 33.447]]]}},
    }
    for name, body in weather.items():
        write("weather_body", name, json.dumps(body))


# ---- http_request: raw requests as clients send them, good and bad framing ----
def http_requests():
    requests = {
        "get-health.http": b"GET /health HTTP/1.1\r\nHost: localhost\r\n\r\n",
        "get-maps-1.0.http": b"GET /api/v1/maps HTTP/1.0\r\n\r\n",
        "post-route.http": b"POST /api/v1/maps/1/routes HTTP/1.1\r\nHost: h\r\nContent-Type: application/json\r\nContent-Length: 26\r\n\r\n{\"from\":\"S01\",\"to\":\"P1\"}\r\n",
        "post-chunked.http": b"POST /api/v1/solve HTTP/1.1\r\nHost: h\r\nContent-Type: application/json; charset=utf-8\r\nTransfer-Encoding: chunked\r\n\r\n5\r\n{\"a\":\r\n2\r\n1}\r\n0\r\nX-Trailer: t\r\n\r\n",
        "expect-continue.http": b"POST /api/v1/maps/1/missions HTTP/1.1\r\nHost: h\r\nExpect: 100-continue\r\nContent-Type: application/json\r\nContent-Length: 2\r\n\r\n{}",
        "upload.http": b"POST /api/v1/maps?name=mine&format=geojson HTTP/1.1\r\nHost: h\r\nContent-Type: application/geo+json\r\nContent-Length: 4\r\n\r\nabcd",
        "pipelined.http": b"GET /health HTTP/1.1\r\nHost: h\r\n\r\nGET /api/v1/maps/7 HTTP/1.1\r\nHost: h\r\n\r\nHEAD /api/v1/routes/3?f=gpkg HTTP/1.1\r\nHost: h\r\nConnection: close\r\n\r\n",
        "query.http": b"GET /ogcapi/collections/places/items?bbox=-112.1%2C33.4%2C-112%2C33.5&limit=10&f=json&x=%zz HTTP/1.1\r\nHost: h\r\n\r\n",
        "options.http": b"OPTIONS /api/v1/maps/1/routes HTTP/1.1\r\nHost: h\r\nOrigin: http://x\r\nAccess-Control-Request-Method: POST\r\n\r\n",
        "wrong-method.http": b"DELETE /api/v1/solve HTTP/1.1\r\nHost: h\r\n\r\n",
        "no-host.http": b"GET / HTTP/1.1\r\n\r\n",
        "two-hosts.http": b"GET / HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n",
        "cl-list.http": b"POST /api/v1/solve HTTP/1.1\r\nHost: h\r\nContent-Length: 2, 2\r\n\r\n{}",
        "te-and-cl.http": b"POST /api/v1/solve HTTP/1.1\r\nHost: h\r\nContent-Length: 3\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n",
        "te-gzip.http": b"POST /api/v1/solve HTTP/1.1\r\nHost: h\r\nTransfer-Encoding: gzip, chunked\r\n\r\n0\r\n\r\n",
        "te-1.0.http": b"POST /api/v1/solve HTTP/1.0\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n",
        "too-large.http": b"POST /api/v1/solve HTTP/1.1\r\nHost: h\r\nContent-Length: 99999999999\r\n\r\n",
        "charset.http": b"POST /api/v1/maps/1/routes HTTP/1.1\r\nHost: h\r\nContent-Type: application/json; charset=\"UTF-16\"\r\nContent-Length: 2\r\n\r\n{}",
        "text-plain.http": b"POST /api/v1/maps/1/routes HTTP/1.1\r\nHost: h\r\nContent-Type: text/plain\r\nContent-Length: 2\r\n\r\n{}",
        "bad-id.http": b"GET /api/v1/maps/-1 HTTP/1.1\r\nHost: h\r\n\r\nGET /api/v1/maps/99999999999999999999 HTTP/1.1\r\nHost: h\r\n\r\n",
        "obs-fold.http": b"GET /health HTTP/1.1\r\nHost: h\r\nX-A: a\r\n b\r\n\r\n",
    }
    for name, request in requests.items():
        write("http_request", name, request)


# ---- the GIS imports: the sample city cut down, in each format ----
def gis():
    stores = read(DATA, "phoenix", "geojson", "stores.geojson")
    write("import_geojson", "stores.geojson", stores)
    write("import_geojson", "regions.geojson", read(DATA, "phoenix", "geojson", "regions.geojson"))
    places = json.loads(read(DATA, "phoenix", "geojson", "landing_places.geojson"))
    small = dict(places, features=places["features"][:6])
    small["features"][2]["properties"].update(closed_from="2025-03-20T08:00:00", closed_to="2025-03-20T10:00:00")
    write("import_geojson", "places.geojson", json.dumps(small))
    mixed = {"type": "FeatureCollection",
             "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::4326"}},
             "features": json.loads(stores)["features"][:2] + small["features"][:3]}
    write("import_geojson", "mixed-crs.geojson", json.dumps(mixed))
    utm = {"type": "FeatureCollection",
           "crs": {"type": "name", "properties": {"name": "EPSG:26912"}},
           "features": [{"type": "Feature", "id": 7, "properties": {"name": "a", "rho": 0.5},
                         "geometry": {"type": "Point", "coordinates": [400000, 3700000]}}]}
    write("import_geojson", "utm.geojson", json.dumps(utm))
    write("import_geojson", "no-features.geojson", '{"type":"FeatureCollection","features":[]}')
    csv_lines = read(DATA, "phoenix", "csv", "landing_places.csv").decode().splitlines()
    write("import_csv", "places.csv", "\n".join(csv_lines[:8]) + "\n")
    write("import_csv", "stores.csv", "id,name,longitude,latitude,fleet_size,rho,time_zone\nS01,Downtown,-112.0738,33.4487,20,0.95,America/Phoenix\n")
    write("import_csv", "xy.csv", "id;x;y;rho;closed_from;closed_to\n1;-112.1;33.4;0.5;2025-03-20T08:00:00;2025-03-20T09:00:00\n")
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "small.geojson")
        with open(src, "w") as f:
            json.dump({"type": "FeatureCollection", "features": json.loads(stores)["features"][:3] + small["features"][:4]}, f)
        # KML (LIBKML, with ExtendedData)
        kml = os.path.join(tmp, "places.kml")
        subprocess.run(["ogr2ogr", "-f", "LIBKML", kml, src], check=True)
        write("import_kml", "places.kml", read(kml))
        kml_stores = os.path.join(tmp, "stores.kml")
        subprocess.run(["ogr2ogr", "-f", "KML", kml_stores, os.path.join(DATA, "phoenix", "geojson", "stores.geojson")], check=True)
        write("import_kml", "stores.kml", read(kml_stores))
        # GeoPackage: stores, a few places and two regions, vacuumed to small pages
        gpkg = os.path.join(tmp, "small.gpkg")
        subprocess.run(["ogr2ogr", "-f", "GPKG", gpkg, os.path.join(DATA, "phoenix", "geojson", "stores.geojson"), "-nln", "stores", "-limit", "3"], check=True)
        places_src = os.path.join(tmp, "places.geojson")
        with open(places_src, "w") as f:
            json.dump(small, f)
        subprocess.run(["ogr2ogr", "-f", "GPKG", "-update", gpkg, places_src, "-nln", "landing_places"], check=True)
        subprocess.run(["ogr2ogr", "-f", "GPKG", "-update", gpkg, os.path.join(DATA, "phoenix", "geojson", "regions.geojson"), "-nln", "regions", "-limit", "2"], check=True)
        subprocess.run(["sqlite3", gpkg, "PRAGMA page_size=512; VACUUM;"], check=True)
        write("import_gpkg", "small.gpkg", read(gpkg))
        only = os.path.join(tmp, "stores.gpkg")
        subprocess.run(["ogr2ogr", "-f", "GPKG", only, os.path.join(DATA, "phoenix", "geojson", "stores.geojson"), "-limit", "2"], check=True)
        subprocess.run(["sqlite3", only, "PRAGMA page_size=512; VACUUM;"], check=True)
        write("import_gpkg", "stores.gpkg", read(only))
        # Shapefiles: parts joined by the separator, and a stored (uncompressed) zip
        shp = os.path.join(DATA, "phoenix", "shp")
        for layer in ["stores", "regions"]:
            parts = [read(shp, layer + ext) for ext in [".shp", ".shx", ".dbf", ".prj"]]
            write("import_shapefile", layer + ".parts", SEPARATOR.join(parts))
        write("import_shapefile", "stores-no-prj.parts", SEPARATOR.join(read(shp, "stores" + ext) for ext in [".shp", ".shx", ".dbf"]))
        zipped = os.path.join(tmp, "stores.zip")
        subprocess.run(["zip", "-q", "-0", "-j", zipped] + [os.path.join(shp, "stores" + ext) for ext in [".shp", ".shx", ".dbf", ".prj", ".cpg"]], check=True)
        write("import_shapefile", "stores.zip", read(zipped))
        places_shp = os.path.join(tmp, "places.shp")
        subprocess.run(["ogr2ogr", "-f", "ESRI Shapefile", places_shp, places_src], check=True)
        parts = [read(tmp, "places" + ext) for ext in [".shp", ".shx", ".dbf", ".prj"]]
        write("import_shapefile", "places.parts", SEPARATOR.join(parts))


if __name__ == "__main__":
    for target in os.listdir(CORPUS) if os.path.isdir(CORPUS) else []:
        shutil.rmtree(os.path.join(CORPUS, target))
    instances()
    route_bodies()
    fleet_bodies()
    http_requests()
    gis()
