// GeoJSON (RFC 7946) written directly from a FeatureLayer: the API writes a route or a layer on
// every request, and GDAL's driver (a file in /vsimem/, json-c, then our own parse to add the
// collection's members) took two thirds of a static route's time. Everything else goes
// through GDAL (export.cpp); GDAL reads these files back in the tests.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "geo/export.hpp"

namespace sunroute::geo {
namespace {

// A JSON string; invalid UTF-8 becomes U+FFFD, so the document is always valid JSON.
void append_string(std::string& out, std::string_view text) {
  out += '"';
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
      ++i;
    } else if (c < 0x20) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", c);
      out += escape;
      ++i;
    } else if (c < 0x80) {
      // A run of plain ASCII at once (most of every document).
      std::size_t end = i + 1;
      while (end < text.size()) {
        const auto next = static_cast<unsigned char>(text[end]);
        if (next < 0x20 || next >= 0x80 || next == '"' || next == '\\') break;
        ++end;
      }
      out.append(text.substr(i, end - i));
      i = end;
    } else {
      // The length of a well-formed sequence starting here, or 0.
      const std::size_t length = c >= 0xF0 && c <= 0xF4 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 ? 2 : 0;
      bool valid = length > 0 && i + length <= text.size();
      for (std::size_t k = 1; valid && k < length; ++k)
        valid = (static_cast<unsigned char>(text[i + k]) & 0xC0) == 0x80;
      if (valid) {
        out.append(text.substr(i, length));
        i += length;
      } else {
        out += "\xEF\xBF\xBD";
        ++i;
      }
    }
  }
  out += '"';
}

// A property value: the shortest text that reads back as the same double (std::to_chars), always
// as a real number: a whole one is written 720.0, not 720, since GDAL and QGIS type a field
// Integer from its first features and then truncate or drop the decimals of later ones.
void append_number(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "null";  // JSON has no NaN or infinity
    return;
  }
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  const std::string_view written(text, static_cast<std::size_t>(end - text));
  out.append(written);
  if (written.find_first_of(".e") == std::string_view::npos) out += ".0";
}

// A coordinate: at most 7 decimals (RFC 7946 section 11.2: about 1 cm), no trailing zeros.
void append_coordinate(std::string& out, double value) {
  // std::to_chars with a precision writes what printf("%.7f") writes ([charconv.to.chars]), with
  // no format string to interpret (snprintf was 7% of a route's time in the server).
  char text[400];  // room for any double in fixed notation
  const auto end = std::to_chars(text, text + sizeof text, value, std::chars_format::fixed, 7).ptr;
  std::string_view trimmed(text, static_cast<std::size_t>(end - text));
  if (trimmed.find('.') != std::string_view::npos) {
    while (trimmed.back() == '0')
      trimmed.remove_suffix(1);
    if (trimmed.back() == '.') trimmed.remove_suffix(1);
  }
  if (trimmed == "-0") trimmed = "0";
  out.append(trimmed);
}

// A coordinate's value as append_coordinate writes it (rounded to 7 decimals), read back.
double written_value(double value) {
  char text[400];
  const auto end = std::to_chars(text, text + sizeof text, value, std::chars_format::fixed, 7).ptr;
  double back = 0;
  std::from_chars(text, end, back);
  return back == 0 ? 0.0 : back;  // "-0" is written "0"
}

// The box of a feature's coordinates as written.
std::optional<std::array<double, 4>> written_box(const Feature& feature) {
  std::optional<std::array<double, 4>> box;
  auto add = [&box](LonLat p) {
    if (!std::isfinite(p.lon) || !std::isfinite(p.lat)) return;  // written null
    const double x = written_value(p.lon), y = written_value(p.lat);
    if (!box) {
      box = std::array<double, 4>{x, y, x, y};
      return;
    }
    auto& b = *box;
    b = {std::min(b[0], x), std::min(b[1], y), std::max(b[2], x), std::max(b[3], y)};
  };
  const Geometry& g = feature.geometry;
  switch (feature.kind) {
    case GeometryKind::point:
      add(g.point);
      break;
    case GeometryKind::line:
      for (const LonLat p : g.line)
        add(p);
      break;
    default:
      for (const Polygon& polygon : g.polygons)
        for (const Ring& ring : polygon.rings)
          for (const LonLat p : ring)
            add(p);
  }
  return box;
}

void append_position(std::string& out, LonLat p) {
  out += '[';
  append_coordinate(out, p.lon);
  out += ',';
  append_coordinate(out, p.lat);
  out += ']';
}

// Twice the signed area (positive: counterclockwise), in degrees squared.
double signed_area(const Ring& ring) {
  double area = 0;
  for (std::size_t i = 0; i + 1 < ring.size(); ++i)
    area += ring[i].lon * ring[i + 1].lat - ring[i + 1].lon * ring[i].lat;
  return area;
}

// RFC 7946 section 3.1.6: exterior rings counterclockwise, holes clockwise.
void append_ring(std::string& out, const Ring& ring, bool exterior) {
  const bool reverse = exterior ? signed_area(ring) < 0 : signed_area(ring) > 0;
  out += '[';
  for (std::size_t k = 0; k < ring.size(); ++k) {
    if (k) out += ',';
    append_position(out, ring[reverse ? ring.size() - 1 - k : k]);
  }
  out += ']';
}

void append_geometry(std::string& out, const Feature& feature) {
  const Geometry& g = feature.geometry;
  switch (feature.kind) {
    case GeometryKind::point:
      out += R"({"type":"Point","coordinates":)";
      append_position(out, g.point);
      break;
    case GeometryKind::line:
      out += R"({"type":"LineString","coordinates":[)";
      for (std::size_t i = 0; i < g.line.size(); ++i) {
        if (i) out += ',';
        append_position(out, g.line[i]);
      }
      out += ']';
      break;
    default: {
      // One polygon is a Polygon (as GDAL writes it), several a MultiPolygon.
      auto append_polygon = [&out](const Polygon& polygon) {
        out += '[';
        for (std::size_t r = 0; r < polygon.rings.size(); ++r) {
          if (r) out += ',';
          append_ring(out, polygon.rings[r], r == 0);
        }
        out += ']';
      };
      if (g.polygons.size() == 1) {
        out += R"({"type":"Polygon","coordinates":)";
        append_polygon(g.polygons.front());
        break;
      }
      out += R"({"type":"MultiPolygon","coordinates":[)";
      for (std::size_t p = 0; p < g.polygons.size(); ++p) {
        if (p) out += ',';
        append_polygon(g.polygons[p]);
      }
      out += ']';
    }
  }
  out += '}';
}

void append_value(std::string& out, const FieldValue& value) {
  if (const auto* text = std::get_if<std::string>(&value))
    append_string(out, *text);
  else if (const auto* integer = std::get_if<long long>(&value))
    out += std::to_string(*integer);
  else if (const auto* real = std::get_if<double>(&value))
    append_number(out, *real);
  else if (const auto* time = std::get_if<UtcTime>(&value))
    append_string(out, format_iso8601_utc(time->seconds));
  else
    out += "null";
}

}  // namespace

std::string write_geojson(const FeatureLayer& layer, std::string_view members,
                          std::vector<WrittenFeature>* written) {
  std::string out = R"({"type":"FeatureCollection","name":)";
  append_string(out, layer.name);
  if (!members.empty()) {
    out += ',';
    out.append(members);
  }
  out += R"(,"features":[)";
  for (std::size_t f = 0; f < layer.features.size(); ++f) {
    const Feature& feature = layer.features[f];
    out += f ? ",\n" : "\n";
    const std::size_t begin = out.size();
    out += R"({"type":"Feature","properties":{)";
    for (std::size_t i = 0; i < layer.fields.size(); ++i) {
      if (i) out += ',';
      append_string(out, layer.fields[i].name);
      out += ':';
      append_value(out, i < feature.values.size() ? feature.values[i] : FieldValue{});
    }
    out += R"(},"geometry":)";
    append_geometry(out, feature);
    out += '}';
    if (written) written->push_back({begin, out.size(), written_box(feature)});
  }
  out += "\n]}\n";
  return out;
}

}  // namespace sunroute::geo
