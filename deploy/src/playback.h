#pragma once
// What `levyswarm view FILE` and `levyswarm foxglove FILE` share: a recording played on a thread
// of its own while the command waits for Ctrl-C or --duration.

#include <atomic>
#include <chrono>
#include <functional>

namespace levyswarm::cli {

using PlaybackClock = std::chrono::steady_clock;

/// True when the command should end (a stop, or duration_s > 0 since start); else waits 50 ms.
bool wait_or_stop(const std::atomic<bool>& stop, double duration_s, PlaybackClock::time_point start);

/// Runs play(halt) on a thread until it ends; then waits (the page or server stays up, its
/// clients keep what they have) for a stop or --duration, which also set halt. What play throws
/// ends the wait and is thrown again here, after the thread has joined.
void play_until_stopped(const std::atomic<bool>& stop, double duration_s, PlaybackClock::time_point start,
                        const std::function<void(const std::atomic<bool>& halt)>& play);

}  // namespace levyswarm::cli
