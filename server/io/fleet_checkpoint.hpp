#pragma once
// A dispatcher's checkpoint (core/dispatch/checkpoint.hpp) in JSON, as the server stores it
// beside a fleet's input log so that a restart restores it and replays only the calls after it
// (docs/FLEET.md, "Restart"). Written and read by the server only, but not trusted on reading:
// a checkpoint that does not parse, is of another format, or does not fit together throws
// CheckpointError, and the server replays the whole log instead.
//
// Every double is written so that it reads back to the same bits (nlohmann's shortest
// round-trip form; infinities and NaN, which JSON has no numbers for, as "inf", "-inf", "nan").
// Stops, windows and ledger spans are arrays, not objects: a fleet of 20,000 missions has a
// few hundred thousand of them.
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "core/dispatch/checkpoint.hpp"

namespace sunroute::io {

// The format written; a checkpoint of any other is not read (the log is replayed instead).
inline constexpr int kCheckpointFormat = 1;

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Everything but the settings, which are the fleet's (its snapshot holds them).
std::string checkpoint_json(const dispatch::DispatcherCheckpoint& checkpoint);
// The checkpoint `text` holds, with `settings`. Throws CheckpointError.
dispatch::DispatcherCheckpoint read_checkpoint_json(const std::string& text,
                                                    const dispatch::RoutingSettings& settings);

}  // namespace sunroute::io
