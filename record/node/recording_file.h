#pragma once
// Opening a recording for replay or viewing: a truncated file (no summary or footer: a recorder
// that was killed, a copy cut short) is refused unless the user allows a partial one, and then
// it says how much was recovered.

#include <filesystem>
#include <memory>
#include <string>

#include "levyswarm/record/mcap_reader.h"

namespace levyswarm::record {

struct OpenedRecording {
  std::unique_ptr<McapReader> reader;
  /// Empty for a complete file; else one line saying what was recovered, e.g. "run.mcap is
  /// truncated: recovered 20 310 messages, t = 0 .. 21.41 s of the run's 80.6 s limit (...)".
  std::string partial_note;
};

/// Throws BadRecording for a file that is not MCAP, is corrupt, or is truncated while
/// allow_partial is false (the message says how much --allow-partial would recover).
OpenedRecording open_recording(const std::filesystem::path& file, bool allow_partial);

/// What a partial reader holds, in one line (without the file name): messages, simulated time,
/// bytes, and the time limit of the run from its rt/swarm/arena if recorded.
std::string describe_recovered(const McapReader& reader);

}  // namespace levyswarm::record
