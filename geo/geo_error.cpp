#include "geo/geo_error.hpp"

namespace sunroute::geo {

std::string describe(const Location& where) {
  std::string text;
  auto add = [&text](const std::string& part) {
    if (!text.empty()) text += ", ";
    text += part;
  };
  if (!where.file.empty()) add(where.file);
  if (!where.layer.empty()) add("layer " + where.layer);
  if (where.feature >= 0) add("feature " + std::to_string(where.feature));
  if (!where.field.empty()) add("field " + where.field);
  return text;
}

GeoError::GeoError(ErrorCode code, const Location& where, const std::string& message)
    : Error(code, describe(where).empty() ? message : describe(where) + ": " + message,
            describe(where)),
      where_(where) {}

}  // namespace sunroute::geo
