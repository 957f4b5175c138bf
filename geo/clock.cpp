#include "geo/clock.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <regex>
#include <sstream>

// date.h's parse() leaves a local uninitialised on paths GCC 12 cannot rule out, and the
// warning lands in <chrono>; it is the library's, not ours, so it is silenced here alone.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <date/date.h>
#include <date/tz.h>
#pragma GCC diagnostic pop

#include "geo/geo_error.hpp"

namespace sunroute::geo {
namespace {

using Millis = std::chrono::milliseconds;

const date::time_zone* zone(const std::string& time_zone) {
  try {
    return date::locate_zone(time_zone);
  } catch (const std::exception&) {
    throw GeoError(
        ErrorCode::invalid_argument, {},
        "unknown time zone \"" + time_zone + "\" (an IANA name such as America/Phoenix)");
  }
}

// Parses `text` completely with one date::parse format; false if it does not match exactly.
template <class Time>
bool parse_exactly(const std::string& text, const char* format, Time& time,
                   std::chrono::minutes* offset = nullptr) {
  std::istringstream in(text);
  if (offset)
    in >> date::parse(format, time, *offset);
  else
    in >> date::parse(format, time);
  return !in.fail() && in.peek() == std::char_traits<char>::eof();
}

// The offset at the end of `text` is an RFC 3339 one: hours 00 to 23, minutes 00 to 59.
// date::parse takes "+99:99" or "-24:00" as so many minutes.
bool offset_in_range(const std::string& text) {
  static const std::regex kOffset(R"(([+-])(\d{1,2})(?::?(\d{2}))?$)");
  std::smatch match;
  if (!std::regex_search(text, match, kOffset)) return false;
  const int hours = std::stoi(match[2].str());
  const int minutes = match[3].matched ? std::stoi(match[3].str()) : 0;
  return hours <= 23 && minutes <= 59;
}

// The shape of every time this reads, and from it the one date::parse format that reads it:
// digits where date::parse reads numbers, so that it never sees what it misreads. Fuzzing found
// "08:'0:00" read as NaN seconds, then cast to an integer, and an offset "-0-17:00" negated past
// the smallest minute count; and, trying formats in turn, "%FT%T" on a time without seconds
// ("2025-07-20T08:00") read NaN seconds too: undefined behaviour, every one.
struct Shape {
  std::string format;  // for date::parse
  enum Zone { local, utc, offset } zone = local;
  std::string body;  // the text without a trailing Z
};
std::optional<Shape> shape_of(const std::string& text) {
  static const std::regex kShape(
      R"(\d{4}-\d{1,2}-\d{1,2}T\d{1,2}:\d{2}(:\d{2}(\.\d{1,9})?)?([Zz]|[+-]\d{1,2}(:?)(\d{2})?)?)");
  std::smatch match;
  if (!std::regex_match(text, match, kShape)) return std::nullopt;
  Shape shape;
  shape.format = match[1].matched ? "%FT%T" : "%FT%R";
  shape.body = text;
  if (match[3].matched) {
    const std::string zone = match[3].str();
    if (zone == "Z" || zone == "z") {
      shape.zone = Shape::utc;
      shape.body.pop_back();
    } else {
      shape.zone = Shape::offset;
      // "+hh:mm", "+h" and "+hh" are %Ez's; "+hhmm" is %z's.
      shape.format += match[5].matched && match[4].length() == 0 ? "%z" : "%Ez";
    }
  }
  return shape;
}

}  // namespace

void check_time_zone(const std::string& time_zone) {
  zone(time_zone);
}

UtcSeconds parse_iso8601(std::string_view text_view, const std::string& time_zone) {
  std::string text(text_view);
  for (char& c : text)
    if (c == ' ') c = 'T';  // "2026-06-21 09:30" is common in CSV files
  auto seconds = [](date::sys_time<Millis> time) {
    return std::chrono::duration<double>(time.time_since_epoch()).count();
  };
  date::sys_time<Millis> utc;
  std::chrono::minutes offset{0};
  if (const auto shape = shape_of(text)) {
    const char* format = shape->format.c_str();
    if (shape->zone == Shape::utc) {
      if (parse_exactly(shape->body, format, utc)) return seconds(utc);
    } else if (shape->zone == Shape::offset) {
      if (parse_exactly(text, format, utc, &offset) && offset_in_range(text))
        return seconds(utc);  // date::parse already subtracted the offset
    } else {
      date::local_time<Millis> local;
      if (parse_exactly(text, format, local)) {
        // A wall time that occurs twice (autumn) takes the earlier; one that does not exist
        // (spring forward) the instant of the gap.
        const auto* tz = zone(time_zone);
        return seconds(date::zoned_time<Millis>(tz, local, date::choose::earliest).get_sys_time());
      }
    }
  }
  throw GeoError(ErrorCode::invalid_argument, {},
                 "\"" + std::string(text_view) +
                     "\" is not an ISO 8601 time (expected e.g. 2026-06-21T09:30:00-07:00)");
}

std::string format_iso8601_utc(UtcSeconds time) {
  const auto whole = date::sys_seconds(std::chrono::seconds(std::llround(time)));
  const auto day = date::floor<date::days>(whole);
  const date::year_month_day ymd(day);
  const int year = static_cast<int>(ymd.year());
  // date::format builds an ostream per call (a twelfth of a route's time in the server, which
  // writes a time per stop and leg); the same text for years 0000-9999 without one.
  if (year < 0 || year > 9999) return date::format("%FT%TZ", whole);
  const date::hh_mm_ss<std::chrono::seconds> clock(whole - day);
  char text[24];
  std::snprintf(text, sizeof text, "%04d-%02u-%02uT%02d:%02d:%02dZ", year,
                static_cast<unsigned>(ymd.month()), static_cast<unsigned>(ymd.day()),
                static_cast<int>(clock.hours().count()), static_cast<int>(clock.minutes().count()),
                static_cast<int>(clock.seconds().count()));
  return text;
}

std::string format_iso8601_local(UtcSeconds time, const std::string& time_zone) {
  const auto whole = date::sys_seconds(std::chrono::seconds(std::llround(time)));
  const auto* tz = zone(time_zone);
  const auto offset = std::chrono::duration_cast<std::chrono::minutes>(tz->get_info(whole).offset);
  const auto local = tz->to_local(whole);
  // Offsets are within +-18 h, so the two numbers have two digits each.
  const int minutes = static_cast<int>(std::clamp<long long>(offset.count(), -1080, 1080));
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "%c%02d:%02d", minutes < 0 ? '-' : '+',
                std::abs(minutes) / 60, std::abs(minutes) % 60);
  return date::format("%FT%T", local) + suffix;
}

CoreClock core_clock_for(UtcSeconds departure, const std::string& time_zone) {
  const auto* tz = zone(time_zone);
  const auto depart = date::sys_seconds(std::chrono::seconds(std::llround(std::floor(departure))));
  const auto local = tz->to_local(depart);
  const auto day0 = date::floor<date::days>(local - std::chrono::hours(6));
  const auto origin_local = day0 + std::chrono::hours(6);
  const auto origin =
      date::zoned_time<std::chrono::seconds>(tz, origin_local, date::choose::earliest)
          .get_sys_time();
  CoreClock clock;
  clock.origin = static_cast<double>(origin.time_since_epoch().count());
  clock.utc_offset_min =
      std::chrono::duration<double, std::ratio<60>>(tz->get_info(origin).offset).count();
  clock.start_min = clock.to_core(departure);
  return clock;
}

}  // namespace sunroute::geo
