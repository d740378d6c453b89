#pragma once
// The bridge's real-time logic (DESIGN.md, "Time: lockstep and real time"), apart from DDS and
// from any robot: frames at a fixed rate, the latest command applied, and a watchdog that stops
// the motors. Time is passed in (wall-clock nanoseconds), so tests drive it step by step.

#include <array>
#include <cstdint>
#include <optional>

#include "levyswarm/hw_bridge/driver.h"

namespace levyswarm::hw_bridge {

struct BridgeParams {
  double rate_hz = 10.0;            ///< sensor frames per second
  /// Motors stop when the latest command is older, in s. The agent answers every frame (10 Hz),
  /// so 0.35 s is three lost answers, and a killed agent's robot stops within 0.5 s of the kill
  /// (the robot's own latency included: 0.47 s measured in the playground with 0.4 s).
  double command_timeout_s = 0.35;
  /// Once the world's rt/clock has been heard, the motors stop when it is silent this long, in s
  /// (a killed or stalled world; the agents may still be commanding).
  double world_timeout_s = 0.3;
  double max_linear_mps = 0.2;      ///< |linear| limit applied to every command, in m/s
  double max_angular_radps = 4.0;   ///< |angular| limit, in rad/s
  double max_vertical_mps = 0.2;    ///< |vertical| limit, in m/s
  double period_s() const { return 1.0 / rate_hz; }
};

/// Throws std::invalid_argument naming the field when a value is out of range.
void validate(const BridgeParams& p);

/// Why the motors got what they got at one tick.
enum class MotorState { kCommanded, kNoCommandYet, kCommandTimeout, kBusLost, kWorldLost };
const char* to_string(MotorState s);

/// Sense to act: how old each accepted command's frame was when the command came (the reading,
/// the trip to the brain, its step and the trip back), in 1 ms bins up to 1 s.
struct LatencyHistogram {
  std::array<uint32_t, 1001> bins_ms{};  ///< [i, i + 1) ms; the last bin holds >= 1000 ms
  uint64_t count = 0;
  void add(int64_t age_ns);
  /// The q-quantile (0..1) in ms, to the bin's upper edge; 0 when empty.
  double quantile_ms(double q) const;
};

struct BridgeCounters {
  uint64_t frames = 0;            ///< sensor frames handed out
  uint64_t commands = 0;          ///< commands accepted
  uint64_t rejected = 0;          ///< not finite, or answering no frame of this session
  uint64_t stale = 0;             ///< answering a frame older than the timeout
  uint64_t watchdog_stops = 0;    ///< motor stops: command timeout, lost bus or lost world
  LatencyHistogram sense_to_act;  ///< of the accepted commands
};

class BridgeLoop {
 public:
  explicit BridgeLoop(const BridgeParams& params);

  /// The next frame's (step, stamp): steps count from 0 per session, stamp is now_ns.
  struct FrameId {
    uint64_t step;
    int64_t stamp_ns;
  };
  FrameId next_frame(int64_t now_ns);

  /// A command from the bus, stamped with the frame it answers. Accepted (true) when finite
  /// and answering a frame of this session no older than the timeout; then clamped to the
  /// limits and kept as the latest.
  bool offer(const BodyCommand& command, int64_t answers_stamp_ns, int64_t now_ns);

  /// The world's clock was heard at now_ns (from then on the world must stay audible).
  void world_heard(int64_t now_ns) { world_heard_ns_ = now_ns; }

  /// What the motors get now. bus_alive: someone publishes this robot's commands.
  BodyCommand decide(int64_t now_ns, bool bus_alive);
  MotorState state() const { return state_; }

  /// When decide() would next change its mind on its own: the latest command's timeout or the
  /// world's, whichever comes first (nullopt: nothing pending). The bridge wakes then, not at its
  /// next tick, so that a dead agent stops the motors on time.
  std::optional<int64_t> next_deadline_ns() const;

  /// Forgets the latest command (the robot was lost and found again).
  void reset_command() { latest_.reset(); }

  const BridgeCounters& counters() const { return counters_; }
  const BridgeParams& params() const { return params_; }

 private:
  struct Latest {
    BodyCommand command;
    int64_t received_ns;
  };
  BridgeParams params_;
  int64_t timeout_ns_;
  int64_t world_timeout_ns_;
  std::optional<int64_t> world_heard_ns_;
  std::optional<int64_t> first_stamp_ns_, last_stamp_ns_;
  uint64_t next_step_ = 0;
  std::optional<Latest> latest_;
  MotorState state_ = MotorState::kNoCommandYet;
  BridgeCounters counters_;
};

}  // namespace levyswarm::hw_bridge
