#pragma once
// Republishes a recording on the bus: every channel's raw payloads, with the type name and QoS
// kinds the recorder noted, paced by their simulated log times.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>

#include "levyswarm/bus/participant.h"
#include "levyswarm/record/mcap_reader.h"

namespace levyswarm::record {

struct ReplayOptions {
  double rate = 1.0;  ///< simulated seconds per wall second; 0 = as fast as possible
  double wait_for_readers_s = 0.0;  ///< wait up to this long for every topic to have a reader
};

struct ReplayStats {
  uint64_t messages = 0;
  uint64_t channels = 0;
  uint64_t skipped_channels = 0;  ///< not "cdr", or no DDS type name (the 3D scene's JSON)
  uint64_t skipped_messages = 0;  ///< messages of those channels: not on the bus, not republished
};

/// Replays a recording (opened with open_recording); returns when done or when stop is set.
/// Throws std::runtime_error.
ReplayStats replay(const McapReader& reader, bus::BusOptions bus, const ReplayOptions& o,
                   const std::atomic<bool>& stop);

}  // namespace levyswarm::record
