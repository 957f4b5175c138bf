// The local metric frame against geodesic distances, and the map's clock (geo/frame, geo/clock).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <random>
#include <vector>

#include "geo/clock.hpp"
#include "geo/frame.hpp"
#include "geo/geo_error.hpp"
#include "tests/geo/geo_fixtures.hpp"

namespace sunroute::test {
namespace {

// The largest relative difference between core km (projected, scaled) and the geodesic over
// random pairs of places spread across a 20 km square around `centre`.
double worst_relative_error(const geo::LocalFrame& frame, geo::LonLat centre) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> offset(-10.0, 10.0);
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const geo::LonLat a = km_from(centre, offset(random), offset(random));
    const geo::LonLat b = km_from(centre, offset(random), offset(random));
    const double geodesic = geo::geodesic_km(a, b);
    if (geodesic < 0.05) continue;
    const geo::XyKm p = frame.to_local(a), q = frame.to_local(b);
    const double core = std::hypot(q.x_km - p.x_km, q.y_km - p.y_km);
    worst = std::max(worst, std::abs(core - geodesic) / geodesic);
  }
  return worst;
}

}  // namespace

TEST_CASE("core distances agree with geodesic distances to better than 0.1% across 20 km") {
  SECTION("Phoenix, in UTM zone 12N") {
    const auto frame = geo::LocalFrame::utm_for(kPhoenix);
    CHECK(frame.epsg() == 32612);
    CHECK(worst_relative_error(frame, kPhoenix) < 1e-4);
  }
  SECTION("a city at the edge of its UTM zone, where UTM alone is off by almost 0.1%") {
    const geo::LonLat edge{-113.95, 0.5};  // zone 12's central meridian is -111
    const auto frame = geo::LocalFrame::utm_for(edge);
    CHECK(frame.scale() < 1 - 9e-4);  // the projection's own scale there
    CHECK(worst_relative_error(frame, edge) < 1e-4);
  }
  SECTION("a CRS the user names") {
    const auto frame = geo::LocalFrame::from_epsg(26912, kPhoenix);  // NAD83 / UTM 12N
    CHECK(worst_relative_error(frame, kPhoenix) < 1e-3);
    CHECK_THROWS_AS(geo::LocalFrame::from_epsg(4326, kPhoenix), geo::GeoError);  // not projected
    CHECK_THROWS_AS(geo::LocalFrame::from_epsg(999999, kPhoenix), geo::GeoError);
  }
  SECTION("positions come back where they were") {
    const auto frame = geo::LocalFrame::utm_for(kPhoenix);
    const geo::LonLat back = frame.to_lon_lat(frame.to_local(kPhoenix));
    CHECK(back.lon == Approx(kPhoenix.lon).margin(1e-9));
    CHECK(back.lat == Approx(kPhoenix.lat).margin(1e-9));
  }
}

TEST_CASE("ISO 8601 times convert to UTC with their offset or the map's zone") {
  const double utc = 1782059400.0;  // 2026-06-21T16:30:00Z
  CHECK(geo::parse_iso8601("2026-06-21T16:30:00Z", "UTC") == utc);
  CHECK(geo::parse_iso8601("2026-06-21T09:30:00-07:00", "Europe/London") == utc);
  CHECK(geo::parse_iso8601("2026-06-21T09:30-0700", "UTC") == utc);
  CHECK(geo::parse_iso8601("2026-06-21T09:30:00", "America/Phoenix") == utc);  // MST, no DST
  CHECK(geo::parse_iso8601("2026-06-21 17:30", "Europe/London") == utc);       // BST = UTC+1
  CHECK(geo::parse_iso8601("2026-06-21T16:30:00.250Z", "UTC") == Approx(utc + 0.25));
  CHECK(geo::format_iso8601_utc(utc) == "2026-06-21T16:30:00Z");
  CHECK_THROWS_AS(geo::parse_iso8601("21/06/2026 09:30", "UTC"), geo::GeoError);
  CHECK_THROWS_AS(geo::parse_iso8601("2026-06-21T25:00:00Z", "UTC"), geo::GeoError);
  // Offsets are RFC 3339's: hours to 23, minutes to 59 (date::parse alone takes any digits).
  for (const char* bad : {"2026-06-21T09:30:00+99:99", "2026-06-21T09:30:00-24:00",
                          "2026-06-21T09:30:00+05:60", "2026-06-21T09:30+2400"}) {
    CAPTURE(bad);
    CHECK_THROWS_AS(geo::parse_iso8601(bad, "UTC"), geo::GeoError);
  }
  CHECK(geo::parse_iso8601("2026-06-22T16:29:00+23:59", "UTC") == utc);
  CHECK(geo::parse_iso8601("2026-06-21T04:30:00-12:00", "UTC") == utc);
  CHECK_THROWS_AS(geo::check_time_zone("Mars/Olympus_Mons"), geo::GeoError);
}

TEST_CASE("the core's clock starts at 06:00 local time of the departure's day") {
  // 08:00 MST: day 0 is that day, two hours after its 06:00.
  const auto morning = geo::core_clock_for(geo::parse_iso8601("2026-06-21T08:00:00-07:00", "UTC"),
                                           "America/Phoenix");
  CHECK(morning.start_min == Approx(120));
  CHECK(morning.utc_offset_min == -420);
  CHECK(geo::format_iso8601_utc(morning.origin) == "2026-06-21T13:00:00Z");
  // 03:00 is in the night of the day before: 21 hours after its 06:00.
  const auto night = geo::core_clock_for(geo::parse_iso8601("2026-06-21T03:00:00-07:00", "UTC"),
                                         "America/Phoenix");
  CHECK(night.start_min == Approx(21 * 60));
  CHECK(geo::format_iso8601_utc(night.to_utc(night.start_min)) == "2026-06-21T10:00:00Z");
  // London in summer: 06:00 BST is 05:00Z.
  const auto london =
      geo::core_clock_for(geo::parse_iso8601("2026-06-21T12:00:00Z", "UTC"), "Europe/London");
  CHECK(geo::format_iso8601_utc(london.origin) == "2026-06-21T05:00:00Z");
  CHECK(london.utc_offset_min == 60);
}

TEST_CASE("format_iso8601_utc writes what the C library's gmtime and strftime write") {
  std::mt19937_64 random(20261214);
  std::uniform_int_distribution<std::int64_t> seconds(
      -30610224000, 253402300799);  // 1000-9999 (%Y pads no further)
  std::vector<std::int64_t> times{0, 59, 86399, 86400, 951782400, 4102444799, 4102444800};
  for (int i = 0; i < 2000; ++i)
    times.push_back(seconds(random));
  for (const std::int64_t t : times) {
    const std::time_t time = static_cast<std::time_t>(t);
    std::tm parts{};
    REQUIRE(gmtime_r(&time, &parts));
    char expected[32];
    std::strftime(expected, sizeof expected, "%Y-%m-%dT%H:%M:%SZ", &parts);
    INFO("t = " << t);
    CHECK(geo::format_iso8601_utc(static_cast<double>(t)) == expected);
  }
}

}  // namespace sunroute::test
