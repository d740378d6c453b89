#include "levyswarm/agents/brain.h"

namespace levyswarm::agents {

namespace {

class ControllerBrain final : public Brain {
 public:
  ControllerBrain(std::shared_ptr<const Controller> controller, Rng rng)
      : controller_(std::move(controller)), rng_(rng) {}
  MotionCommand step(const SensorFrame& frame, double dt_s) override {
    return controller_->step(state_, frame, dt_s, rng_);
  }
  Mode mode() const override { return state_.mode; }
  const ControllerCounters* counters() const override { return &state_.counters; }

 private:
  std::shared_ptr<const Controller> controller_;
  ControllerState state_;
  Rng rng_;
};

}  // namespace

BrainFactory controller_brains(const ControllerParams& params) {
  auto controller = std::make_shared<const Controller>(params);
  return [controller](int32_t robot_id, uint64_t trial_seed) -> std::unique_ptr<Brain> {
    return std::make_unique<ControllerBrain>(controller,
                                             Rng::for_robot(trial_seed, static_cast<uint32_t>(robot_id)));
  };
}

}  // namespace levyswarm::agents
