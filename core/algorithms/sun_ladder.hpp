#pragma once
// The exact time-dependent solver in continuous time: the energy ladder of exact.cpp with the
// clock as the cost (internal to core/algorithms; docs/ALGORITHMS.md, "The sun ladder", says why
// it is exact and when it applies).
//
// Where every place's rate is its peak times one shared daily shape s(t) that is log-concave
// over each daylight run (the Kaplanis sun, and the solar-position one), some fastest plan takes
// off from every stop where it waits at one of a few events: just enough battery for the leg (a
// rung of the ladder), a full battery, or the ends of a daylight run (the first take-off after
// sunrise, the last one that lands by sunset; with night flight, sunset). So a label is a place and
// a battery level from a finite set, its value the earliest time it is reached: a time-dependent
// Dijkstra (A*) over the ladders with first-in-first-out edges, as fast as the static search, and
// exact to the floating point of the charging model's closed forms (no time step).
#include <cstdint>

#include "core/charging.hpp"
#include "core/graph.hpp"
#include "core/plan.hpp"
#include "core/search_meter.hpp"

namespace sunroute {

// True when the sun ladder is exact for this instance: the Kaplanis model, or the solar-position
// model where its shape is log-concave (every day has a sunrise and a sunset), without charge
// factors that change a rate, and no blocks or no-fly zones (those need the time grid).
bool sun_ladder_applies(const Graph& graph, const ChargingModel& charging);

struct SunLadderResult {
  Plan plan;                // the fastest plan, when one arrives before `incumbent_arrival`
  bool found = false;       // false: nothing arrives before incumbent_arrival (or it stopped)
  bool complete = true;     // false when the meter stopped the search
  Minutes lower_bound = 0;  // on the arrival time (clock minutes) of every plan
  std::uint64_t labels = 0;
};

// The fastest plan that arrives before `incumbent_arrival` (clock minutes; +inf for none), within
// the meter's limits. When it stops early, lower_bound is still a bound (the least key left).
SunLadderResult sun_ladder_search(const Graph& graph, const ChargingModel& charging,
                                  Minutes incumbent_arrival, SearchMeter& meter);

}  // namespace sunroute
