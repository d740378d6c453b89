// levyswarm._brain: what a Python brain sees and answers, as bindings of the one in-memory
// schema (agents/sensor_frame.h): Frame, Neighbour, Beacon, Command, and the seeded Rng. Small
// on purpose (no world, no bus): levyswarm-agent imports it into every robot process.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

#include "levyswarm/agents/rng.h"
#include "levyswarm/agents/sensor_frame.h"

namespace py = pybind11;
using namespace levyswarm;

PYBIND11_MODULE(_brain, m) {
  m.doc() = "The frame a levyswarm brain sees, the command it answers, and its seeded random stream.";

  py::class_<agents::NeighbourReading>(m, "Neighbour",
                                       "A neighbour measured by active sensing: range and bearing, never its position.")
      .def_readonly("id", &agents::NeighbourReading::id, "robot id when the sensor can tell it, else -1")
      .def_readonly("range_m", &agents::NeighbourReading::range_m, "centre-to-centre distance, in metres")
      .def_readonly("bearing_rad", &agents::NeighbourReading::bearing_rad,
                    "azimuth in the body frame, counter-clockwise from forward, in radians")
      .def_readonly("elevation_rad", &agents::NeighbourReading::elevation_rad,
                    "above the body's x-y plane (3D only, else 0), in radians")
      .def("__repr__", [](const agents::NeighbourReading& n) {
        return "Neighbour(id=" + std::to_string(n.id) + ", range_m=" + std::to_string(n.range_m) +
               ", bearing_rad=" + std::to_string(n.bearing_rad) + ")";
      });

  py::class_<agents::BeaconReading>(m, "Beacon",
                                    "A target heard: an unfound target within sensing range, or a found "
                                    "target's repelling pheromone within its awareness radius.")
      .def_readonly("target_id", &agents::BeaconReading::target_id, "the target's id (claim it with Command(claim=...))")
      .def_readonly("range_m", &agents::BeaconReading::range_m, "distance to the target, in metres")
      .def_readonly("bearing_rad", &agents::BeaconReading::bearing_rad, "body frame, counter-clockwise, in radians")
      .def_readonly("elevation_rad", &agents::BeaconReading::elevation_rad, "3D only (else 0), in radians")
      .def_readonly("repelling", &agents::BeaconReading::repelling, "True once the target is found (pheromone on)")
      .def("__repr__", [](const agents::BeaconReading& b) {
        return "Beacon(target_id=" + std::to_string(b.target_id) + ", range_m=" + std::to_string(b.range_m) +
               ", bearing_rad=" + std::to_string(b.bearing_rad) + ", repelling=" + (b.repelling ? "True" : "False") +
               ")";
      });

  py::class_<agents::SensorFrame>(m, "Frame",
                                  "One control step's readings, exactly what the C++ brain sees. Body frame: x "
                                  "forward, y left, z up (REP-103); no position, no map.")
      .def_readonly("step", &agents::SensorFrame::step, "lockstep index k of the frame (a real body: its frame counter)")
      .def_readonly("time_s", &agents::SensorFrame::time_s, "time of the frame, in seconds (simulated, or a real body's)")
      .def_readonly("dt_s", &agents::SensorFrame::dt_s, "control period the answer is applied for, in seconds")
      .def_readonly("ir_ranges_m", &agents::SensorFrame::ir_ranges_m,
                    "IR range to the nearest surface per sensor, in metres (ir_max_range_m when nothing is seen), "
                    "in the order of params['ir_angles_rad'] (a list, copied on each access)")
      .def_readonly("ir_max_range_m", &agents::SensorFrame::ir_max_range_m, "the IR sensors' range, in metres")
      .def_readonly("neighbours", &agents::SensorFrame::neighbours,
                    "robots within communication range (list of Neighbour; sort by id if order matters)")
      .def_readonly("beacons", &agents::SensorFrame::beacons, "targets heard (list of Beacon), by ascending id")
      .def_readonly("clearance_below_m", &agents::SensorFrame::clearance_below_m,
                    "3D: distance down to the seabed, in metres (1e9 in 2D)")
      .def_readonly("clearance_above_m", &agents::SensorFrame::clearance_above_m,
                    "3D: distance up to the surface, in metres (1e9 in 2D)");

  py::class_<agents::MotionCommand>(m, "Command",
                                    "A brain's answer: the body command and an optional claim. 2D: linear_mps "
                                    "(speed) and angular_radps (turn rate); 3D: linear_mps is the surge, "
                                    "angular_radps the yaw rate and vertical_mps the heave. Clamped to the robot's "
                                    "limits (params['speed_mps'], ...); NaN or Inf fails the brain.")
      .def(py::init([](double linear_mps, double angular_radps, double vertical_mps, std::optional<int32_t> claim) {
             agents::MotionCommand c;
             c.linear_mps = linear_mps;
             c.angular_radps = angular_radps;
             c.vertical_mps = vertical_mps;
             c.claim_target = claim;
             return c;
           }),
           py::kw_only(), py::arg("linear_mps") = 0.0, py::arg("angular_radps") = 0.0, py::arg("vertical_mps") = 0.0,
           py::arg("claim") = py::none())
      .def_readwrite("linear_mps", &agents::MotionCommand::linear_mps,
                     "forward speed (surge underwater), in metres per second")
      .def_readwrite("angular_radps", &agents::MotionCommand::angular_radps,
                     "yaw rate, counter-clockwise, in radians per second")
      .def_readwrite("vertical_mps", &agents::MotionCommand::vertical_mps, "heave (3D only, up positive), in m/s")
      .def_readwrite("claim", &agents::MotionCommand::claim_target,
                     "id of a target the robot claims to have caught (a Beacon within catch range), or None")
      .def("__repr__", [](const agents::MotionCommand& c) {
        return "Command(linear_mps=" + std::to_string(c.linear_mps) + ", angular_radps=" + std::to_string(c.angular_radps) +
               ", vertical_mps=" + std::to_string(c.vertical_mps) +
               ", claim=" + (c.claim_target ? std::to_string(*c.claim_target) : std::string("None")) + ")";
      });

  py::class_<Rng>(m, "Rng",
                  "A seeded xoshiro256** stream with portable distributions: the same numbers on every host. "
                  "A brain draws only from the rng reset() gives it (the robot's stream of the trial seed).")
      .def(py::init<uint64_t>(), py::arg("seed"))
      .def_static("for_robot", &Rng::for_robot, py::arg("trial_seed"), py::arg("robot_id"),
                  "robot robot_id's stream of trial trial_seed (what reset() is given)")
      .def("next_u64", &Rng::next_u64, "next raw 64 bits")
      .def("uniform01", &Rng::uniform01, "uniform on [0, 1)")
      .def("uniform", &Rng::uniform, py::arg("lo"), py::arg("hi"), "uniform on [lo, hi)")
      .def("normal", py::overload_cast<>(&Rng::normal), "standard normal (Box-Muller)")
      .def("normal", py::overload_cast<double, double>(&Rng::normal), py::arg("mean"), py::arg("stddev"))
      .def("exponential", &Rng::exponential, "exponential with rate 1")
      .def("below", &Rng::below, py::arg("n"), "uniform integer in [0, n), n > 0");
}
