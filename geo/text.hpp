#pragma once
// Text helpers of the GIS layer that its users share (header only, standard library only): file
// extensions, driver and layer names, CSV headers and media types compare without case.
#include <cctype>
#include <string>
#include <string_view>

namespace sunroute::geo {

// `text` in ASCII lower case (other bytes, UTF-8 among them, as they are).
inline std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace sunroute::geo
