#include "core/dispatch/fleet.hpp"

#include <array>
#include <cmath>
#include <limits>

namespace sunroute::dispatch {
namespace {

template <typename E, std::size_t N>
std::optional<E> lookup(const std::array<std::pair<E, std::string_view>, N>& table,
                        std::string_view name) {
  for (const auto& [value, text] : table)
    if (text == name) return value;
  return std::nullopt;
}

template <typename E, std::size_t N>
std::string_view name_of(const std::array<std::pair<E, std::string_view>, N>& table, E value) {
  for (const auto& [v, text] : table)
    if (v == value) return text;
  return "unknown";
}

constexpr std::array kPlanners{std::pair{Planner::rank, std::string_view("rank")},
                               std::pair{Planner::prioritized, std::string_view("prioritized")}};
constexpr std::array kWeather{std::pair{WeatherKind::cloud, std::string_view("cloud")},
                              std::pair{WeatherKind::rain, std::string_view("rain")},
                              std::pair{WeatherKind::wind, std::string_view("wind")}};
constexpr std::array kReasons{std::pair{RerouteReason::capacity, std::string_view("capacity")},
                              std::pair{RerouteReason::closure, std::string_view("closure")},
                              std::pair{RerouteReason::cloud, std::string_view("cloud")},
                              std::pair{RerouteReason::rain, std::string_view("rain")},
                              std::pair{RerouteReason::wind, std::string_view("wind")},
                              std::pair{RerouteReason::uav_busy, std::string_view("uav_busy")},
                              std::pair{RerouteReason::delayed, std::string_view("delayed")}};
constexpr std::array kStatuses{
    std::pair{MissionStatus::planned, std::string_view("planned")},
    std::pair{MissionStatus::undeliverable, std::string_view("undeliverable")}};
constexpr std::array kStates{std::pair{UavState::idle, std::string_view("idle")},
                             std::pair{UavState::flying, std::string_view("flying")},
                             std::pair{UavState::charging, std::string_view("charging")},
                             std::pair{UavState::waiting, std::string_view("waiting")}};
constexpr std::array kEvents{std::pair{EventKind::release, std::string_view("release")},
                             std::pair{EventKind::departure, std::string_view("departure")},
                             std::pair{EventKind::landing, std::string_view("landing")},
                             std::pair{EventKind::delivery, std::string_view("delivery")},
                             std::pair{EventKind::return_home, std::string_view("return")},
                             std::pair{EventKind::weather, std::string_view("weather")},
                             std::pair{EventKind::closure, std::string_view("closure")},
                             std::pair{EventKind::reroute, std::string_view("reroute")}};

}  // namespace

StoreIndex nearest_store(const FleetMap& map, Km x_km, Km y_km) {
  StoreIndex best = 0;
  Km best_km = std::numeric_limits<Km>::infinity();
  for (StoreIndex s = 0; s < map.stores.size(); ++s) {
    const FleetPlace& store = map.places[map.stores[s].place];
    const Km km = std::hypot(store.x_km - x_km, store.y_km - y_km);
    if (km < best_km) best_km = km, best = s;
  }
  return best;
}

std::string_view to_string(Planner planner) {
  return name_of(kPlanners, planner);
}
std::optional<Planner> planner_from_string(std::string_view name) {
  return lookup(kPlanners, name);
}
std::string_view to_string(WeatherKind kind) {
  return name_of(kWeather, kind);
}
std::optional<WeatherKind> weather_kind_from_string(std::string_view name) {
  return lookup(kWeather, name);
}
std::string_view to_string(RerouteReason reason) {
  return name_of(kReasons, reason);
}
std::string_view to_string(MissionStatus status) {
  return name_of(kStatuses, status);
}
std::string_view to_string(UavState state) {
  return name_of(kStates, state);
}
std::string_view to_string(EventKind kind) {
  return name_of(kEvents, kind);
}

}  // namespace sunroute::dispatch
