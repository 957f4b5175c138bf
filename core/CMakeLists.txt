# The routing core: pure C++20, standard library only (no Boost, GDAL, PROJ, SQLite, JSON).
add_library(sunroute_core STATIC
  plan.cpp
  uav_profile.cpp
  graph.cpp
  charging.cpp
  solar_position.cpp
  constraints.cpp
  schedule.cpp
  validator.cpp
  generator.cpp
  algorithms/registry.cpp
  algorithms/shortest_path.cpp
  algorithms/baselines.cpp
  algorithms/goa.cpp
  algorithms/exact.cpp
  algorithms/exact_dynamic.cpp
  algorithms/time_grid_search.cpp
  algorithms/charge_bound.cpp
  algorithms/sun_ladder.cpp
  algorithms/k_shortest.cpp
  algorithms/dg_cta.cpp
  algorithms/heuristic.cpp
  dispatch/fleet.cpp
  dispatch/geometry.cpp
  dispatch/ledger.cpp
  dispatch/leg_search.cpp
  dispatch/occupancy.cpp
  dispatch/dispatcher.cpp
  dispatch/checkpoint.cpp
  dispatch/timelines.cpp
  dispatch/trip_search.cpp
  dispatch/uav_choice.cpp
  dispatch/replan.cpp
  dispatch/planners.cpp
  dispatch/rank_repair.cpp
  dispatch/reports.cpp
  dispatch/regions.cpp
  dispatch/positions.cpp
  dispatch/simulation.cpp
  dispatch/synthetic.cpp
)
target_include_directories(sunroute_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sunroute_core PRIVATE sunroute_warnings)
