#include "levyswarm/hw_bridge/thymio.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

namespace levyswarm::hw_bridge {
namespace {

TEST(Thymio, ProxToRangeInterpolatesTheCalibration) {
  ThymioConfig c;
  c.calibration = {{1000, 0.10}, {3000, 0.02}};
  c.ir_max_range_m = 0.12;
  EXPECT_DOUBLE_EQ(prox_to_range(c, 0), 0.12);     // nothing seen
  EXPECT_DOUBLE_EQ(prox_to_range(c, 999), 0.12);
  EXPECT_DOUBLE_EQ(prox_to_range(c, 1000), 0.10);
  EXPECT_DOUBLE_EQ(prox_to_range(c, 2000), 0.06);
  EXPECT_DOUBLE_EQ(prox_to_range(c, 4500), 0.02);  // saturated
}

TEST(Thymio, WheelTargetsKeepTheTurnRadius) {
  ThymioConfig c;
  c.units_per_mps = 1000;   // 1 unit = 1 mm/s
  c.units_per_radps = 50;   // a 10 cm wheel base
  c.max_target = 200;
  EXPECT_EQ(wheel_targets(c, 0.1, 0.0), (std::pair<int, int>{100, 100}));
  EXPECT_EQ(wheel_targets(c, 0.0, 2.0), (std::pair<int, int>{-100, 100}));  // counter-clockwise
  // (300, 500) units would pass 200: both wheels scaled by 2/5.
  EXPECT_EQ(wheel_targets(c, 0.4, 2.0), (std::pair<int, int>{120, 200}));
  EXPECT_EQ(wheel_targets(c, NAN, 0.0), (std::pair<int, int>{0, 0}));
}

// A fake Aseba node with its variables where no Thymio has them: the driver must find them from
// the description. It runs loaded bytecode on its timer0, with the few instructions the failsafe
// program uses, as the Aseba VM does (vm/vm.c): a stand-in for the robot's own timer.
class FakeNode {
 public:
  static constexpr uint16_t kNode = 9;
  static constexpr uint16_t kProx = 100, kLeft = 3, kRight = 120, kTimerPeriod = 121, kFree = 123;
  static constexpr uint16_t kTimer0 = 0xFFFE - 1;  // the second local event

  FakeNode() {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    ::listen(listen_fd_, 1);
    socklen_t len = sizeof a;
    getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  ~FakeNode() {
    ::shutdown(listen_fd_, SHUT_RDWR);
    ::close(listen_fd_);
    if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);
    thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  int port() const { return port_; }
  int16_t memory(uint16_t at) const { return memory_[at]; }
  void set_memory(uint16_t at, int16_t v) { memory_[at] = v; }
  bool running() const { return running_; }
  // The robot's clock: one timer0 event (the test is the clock, so nothing depends on timing).
  void tick() {
    std::lock_guard lock(vm_mutex_);
    if (!running_ || bytecode_.empty()) return;
    for (uint16_t i = 1; i + 1 < bytecode_[0]; i += 2)
      if (bytecode_[i] == kTimer0) execute(bytecode_[i + 1]);
  }
  // Another program takes the robot (Aseba Studio loaded one): the failsafe no longer runs.
  void replace_program() {
    std::lock_guard lock(vm_mutex_);
    bytecode_.clear();
  }

 private:
  void send(uint16_t type, const std::vector<uint8_t>& payload) {
    std::vector<uint8_t> b{static_cast<uint8_t>(payload.size() & 0xFF), static_cast<uint8_t>(payload.size() >> 8),
                           kNode, 0, static_cast<uint8_t>(type & 0xFF), static_cast<uint8_t>(type >> 8)};
    b.insert(b.end(), payload.begin(), payload.end());
    (void)!::write(fd_, b.data(), b.size());
  }
  static void put(std::vector<uint8_t>& p, uint16_t w) {
    p.push_back(static_cast<uint8_t>(w & 0xFF));
    p.push_back(static_cast<uint8_t>(w >> 8));
  }
  static void put(std::vector<uint8_t>& p, const std::string& s) {
    p.push_back(static_cast<uint8_t>(s.size()));
    p.insert(p.end(), s.begin(), s.end());
  }
  void describe() {
    // Layout: [0,3) pad, 3 left target, [4,100) pad, [100,107) prox, [107,120) pad, 120 right,
    // [121,123) timer.period; free from 123.
    const std::vector<std::pair<std::string, uint16_t>> vars{
        {"pad.a", 3}, {"motor.left.target", 1}, {"pad.b", 96}, {"prox.horizontal", 7},
        {"pad.c", 13}, {"motor.right.target", 1}, {"timer.period", 2}};
    const std::vector<std::string> events{"button.center", "timer0", "timer1"};
    std::vector<uint8_t> d;
    put(d, std::string("thymio-II"));
    for (uint16_t w : {uint16_t{5}, uint16_t{1000}, uint16_t{32}, uint16_t{256},
                       static_cast<uint16_t>(vars.size()), static_cast<uint16_t>(events.size()), uint16_t{0}})
      put(d, w);
    send(aseba::kDescription, d);
    for (const auto& [name, size] : vars) {
      std::vector<uint8_t> v;
      put(v, size);
      put(v, name);
      send(aseba::kNamedVariableDescription, v);
    }
    for (const auto& name : events) {
      std::vector<uint8_t> v;
      put(v, name);
      put(v, std::string("an event"));
      send(aseba::kLocalEventDescription, v);
    }
  }
  // Runs the thread at pc until STOP: the failsafe program's instructions only.
  void execute(uint16_t pc) {
    std::vector<int16_t> stack;
    auto pop = [&] {
      const int16_t v = stack.back();
      stack.pop_back();
      return v;
    };
    for (int steps = 0; steps < 1000; ++steps) {
      const uint16_t op = bytecode_[pc];
      const uint16_t arg = op & 0x0FFF;
      switch (op >> 12) {
        case 0x0: return;  // STOP
        case 0x1: stack.push_back(static_cast<int16_t>(static_cast<int16_t>(arg << 4) >> 4)); ++pc; break;
        case 0x3: stack.push_back(memory_[arg]); ++pc; break;
        case 0x4: memory_[arg] = pop(); ++pc; break;
        case 0x8: {
          const int16_t b = pop(), a = pop();
          ASSERT_TRUE((op & 0xFF) == 2 || (op & 0xFF) == 3) << "unexpected operator " << (op & 0xFF);
          stack.push_back(static_cast<int16_t>((op & 0xFF) == 2 ? a + b : a - b));
          ++pc;
          break;
        }
        case 0x9: pc = static_cast<uint16_t>(pc + static_cast<int16_t>(static_cast<int16_t>(arg << 4) >> 4)); break;
        case 0xA: {
          const int16_t b = pop(), a = pop();
          ASSERT_EQ(op & 0xFF, 0xC) << "unexpected comparison";
          pc = static_cast<uint16_t>(a > b ? pc + 2 : pc + static_cast<int16_t>(bytecode_[pc + 1]));
          break;
        }
        default: FAIL() << "unexpected bytecode " << std::hex << op;
      }
    }
    FAIL() << "the thread never stopped";
  }
  void serve() {
    for (int i = 0; i < 7; ++i) memory_[kProx + i] = static_cast<int16_t>(i == 2 ? 4450 : 0);
    fd_ = ::accept(listen_fd_, nullptr, nullptr);
    if (fd_ < 0) return;
    aseba::Splitter split;
    uint8_t buf[1024];
    for (;;) {
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n <= 0) return;
      split.feed(buf, static_cast<std::size_t>(n));
      while (auto m = split.next()) {
        auto word = [&](std::size_t i) { return static_cast<uint16_t>(m->payload[2 * i] | (m->payload[2 * i + 1] << 8)); };
        if (m->type == aseba::kListNodes) {
          std::vector<uint8_t> p;
          put(p, uint16_t{5});
          send(aseba::kNodePresent, p);
        } else if (m->type == aseba::kGetNodeDescription && word(0) == kNode) {
          describe();
        } else if (m->type == aseba::kGetVariables && word(0) == kNode) {
          std::vector<uint8_t> p;
          put(p, word(1));
          for (uint16_t i = 0; i < word(2); ++i) put(p, static_cast<uint16_t>(memory_[word(1) + i]));
          send(aseba::kVariables, p);
        } else if (m->type == aseba::kSetVariables && word(0) == kNode) {
          for (std::size_t i = 2; i < m->payload.size() / 2; ++i)
            memory_[word(1) + i - 2] = static_cast<int16_t>(word(i));
        } else if (m->type == aseba::kSetBytecode && word(0) == kNode) {
          std::lock_guard lock(vm_mutex_);
          bytecode_.assign(word(1), 0);
          for (std::size_t i = 2; i < m->payload.size() / 2; ++i) bytecode_.push_back(word(i));
          running_ = false;
        } else if (m->type == aseba::kReset && word(0) == kNode) {
          running_ = false;
        } else if (m->type == aseba::kRun && word(0) == kNode) {
          std::lock_guard lock(vm_mutex_);
          running_ = true;
          for (uint16_t i = 1; i + 1 < bytecode_[0]; i += 2)
            if (bytecode_[i] == 0xFFFF) execute(bytecode_[i + 1]);  // init
        }
      }
    }
  }

  int listen_fd_ = -1, fd_ = -1, port_ = 0;
  std::atomic<int16_t> memory_[256] = {};
  std::mutex vm_mutex_;
  std::vector<uint16_t> bytecode_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

// The node ticks on its own, as a robot's timer does: every timer.period[0] ms once the program
// set it (10 ms before).
class Ticker {
 public:
  explicit Ticker(FakeNode& node) : thread_([this, &node] {
    while (!stop_) {
      node.tick();
      const int period = node.memory(FakeNode::kTimerPeriod);
      std::this_thread::sleep_for(std::chrono::milliseconds(period > 0 ? period : 10));
    }
  }) {}
  ~Ticker() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(ThymioDriver, FindsItsVariablesInTheNodeDescription) {
  FakeNode node;
  Ticker ticker(node);
  node.set_memory(FakeNode::kLeft, 321);  // moving before the bridge came
  ThymioConfig c;
  c.port = node.port();
  ThymioDriver dut(c);
  ASSERT_TRUE(dut.connect(2.0)) << dut.last_error();
  EXPECT_EQ(dut.description().name, "thymio-II");
  EXPECT_TRUE(node.running());
  EXPECT_EQ(dut.failsafe().first_free, FakeNode::kFree);
  EXPECT_EQ(node.memory(FakeNode::kLeft), 0);  // connect stops the robot
  EXPECT_EQ(node.memory(FakeNode::kTimerPeriod), c.failsafe_tick_ms);  // the program's init ran
  SensorFrame r;
  ASSERT_TRUE(dut.read(r, 1.0)) << dut.last_error();
  ASSERT_EQ(r.ir_ranges_m.size(), 7u);
  EXPECT_DOUBLE_EQ(r.ir_ranges_m[2], 0.01);            // 4450: the last calibration point
  EXPECT_DOUBLE_EQ(r.ir_ranges_m[0], c.ir_max_range_m);  // 0: nothing seen
  BodyCommand k;
  k.linear_mps = 0.04;  // 100 units at 2500 units per m/s
  ASSERT_TRUE(dut.write(k)) << dut.last_error();
  ASSERT_TRUE(dut.read(r, 1.0));  // a round trip: the set has been handled
  // Through the failsafe: its variables hold the command and a heartbeat of ttl ticks.
  EXPECT_EQ(node.memory(dut.failsafe().fs_left()), 100);
  EXPECT_EQ(node.memory(dut.failsafe().fs_right()), 100);
  std::this_thread::sleep_for(std::chrono::milliseconds(2 * c.failsafe_tick_ms));
  EXPECT_EQ(node.memory(FakeNode::kLeft), 100);  // ... and the program put it on the motors
  EXPECT_EQ(node.memory(FakeNode::kRight), 100);
  EXPECT_TRUE(dut.stop());  // read back as zero
  EXPECT_EQ(node.memory(FakeNode::kLeft), 0);
  EXPECT_EQ(node.memory(FakeNode::kRight), 0);
  dut.disconnect();
}

TEST(ThymioDriver, TheRobotStopsItselfWhenTheHeartbeatStops) {
  FakeNode node;
  ThymioConfig c;
  c.port = node.port();
  c.failsafe_tick_ms = 50;
  c.heartbeat_timeout_s = 0.3;  // ttl 5 ticks: zeroed at the 6th
  Ticker clock(node);  // until connected (connect waits for the program to tick)
  ThymioDriver dut(c);
  ASSERT_TRUE(dut.connect(2.0)) << dut.last_error();
  clock.stop();  // from here the test is the robot's clock
  BodyCommand k;
  k.linear_mps = 0.08;  // 200 units
  ASSERT_TRUE(dut.write(k));
  SensorFrame r;
  ASSERT_TRUE(dut.read(r, 1.0));
  // The bridge goes silent (killed): the robot's own ticks, counted by the test, stop it.
  for (int i = 0; i < 5; ++i) {
    node.tick();
    EXPECT_EQ(node.memory(FakeNode::kLeft), 200) << "tick " << i;
  }
  node.tick();
  EXPECT_EQ(node.memory(FakeNode::kLeft), 0);
  EXPECT_EQ(node.memory(FakeNode::kRight), 0);
  // A fresh heartbeat drives again.
  ASSERT_TRUE(dut.write(k));
  ASSERT_TRUE(dut.read(r, 1.0));
  node.tick();
  EXPECT_EQ(node.memory(FakeNode::kLeft), 200);
}

TEST(ThymioDriver, NoticesWhenAnotherProgramReplacesTheFailsafe) {
  FakeNode node;
  Ticker ticker(node);
  ThymioConfig c;
  c.port = node.port();
  ThymioDriver dut(c);
  ASSERT_TRUE(dut.connect(2.0)) << dut.last_error();
  SensorFrame r;
  ASSERT_TRUE(dut.read(r, 1.0)) << dut.last_error();
  node.replace_program();
  bool failed = false;
  for (int i = 0; i < 20 && !failed; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    failed = !dut.read(r, 1.0);
  }
  ASSERT_TRUE(failed) << "the driver kept reading from a robot whose failsafe stopped";
  EXPECT_NE(dut.last_error().find("failsafe program stopped"), std::string::npos) << dut.last_error();
  EXPECT_FALSE(dut.write(BodyCommand{}));  // no more writes into someone else's variables
}

TEST(ThymioDriver, ReportsAnUnreachableRobot) {
  ThymioConfig c;
  c.port = 1;  // nothing listens there
  ThymioDriver dut(c);
  EXPECT_FALSE(dut.connect(0.5));
  EXPECT_FALSE(dut.last_error().empty());
}

}  // namespace
}  // namespace levyswarm::hw_bridge
