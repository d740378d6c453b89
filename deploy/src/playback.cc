#include "playback.h"

#include <exception>
#include <stdexcept>
#include <string>
#include <thread>

namespace levyswarm::cli {

bool wait_or_stop(const std::atomic<bool>& stop, double duration_s, PlaybackClock::time_point start) {
  if (stop) return true;
  if (duration_s > 0 && PlaybackClock::now() - start > std::chrono::duration<double>(duration_s)) return true;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  return false;
}

void play_until_stopped(const std::atomic<bool>& stop, double duration_s, PlaybackClock::time_point start,
                        const std::function<void(const std::atomic<bool>& halt)>& play) {
  std::atomic<bool> done{false}, halt{false};
  std::string error;
  std::thread player([&] {
    try {
      play(halt);
    } catch (const std::exception& e) {
      error = e.what();
    }
    done = true;
  });
  while (!wait_or_stop(stop, duration_s, start)) {
    if (done && !error.empty()) break;
  }
  halt = true;
  player.join();
  if (!error.empty()) throw std::runtime_error(error);
}

}  // namespace levyswarm::cli
