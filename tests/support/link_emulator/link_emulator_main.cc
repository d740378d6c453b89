// levyswarm-link-emulator: one direction of a network link with delay, jitter, loss, reordering
// and a rate limit, for a kernel without sch_netem. iptables-legacy's NFQUEUE target hands it
// the packets of a queue (e.g. `iptables-legacy -A OUTPUT -o eth0 -j NFQUEUE --queue-num 1` in a
// network namespace); it holds each until the link model (link_model.h) lets it go. Stops on
// SIGINT/SIGTERM or after --seconds, letting every held packet through, and prints one line
// of counts. Used by the multi-host tests (tests/system/link_emulator_test.sh).

#include <arpa/inet.h>
#include <linux/netfilter.h>
#include <poll.h>
#include <sys/socket.h>

#include <libnetfilter_queue/libnetfilter_queue.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <queue>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "link_model.h"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

int64_t now_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

struct Held {
  int64_t at_ns;
  uint64_t seq;  // arrival order: equal release times keep it
  uint32_t id;
  bool operator>(const Held& o) const { return at_ns != o.at_ns ? at_ns > o.at_ns : seq > o.seq; }
};

struct Queue {
  levyswarm::link::LinkModel model;
  std::priority_queue<Held, std::vector<Held>, std::greater<Held>> held;
  uint64_t seq = 0, packets = 0, dropped = 0, overtook = 0;
  std::size_t max_held = 0;
  double wait_ms_sum = 0.0;
  int64_t last_release_ns = 0;
};

int on_packet(nfq_q_handle* qh, nfgenmsg*, nfq_data* nfa, void* data) {
  auto& q = *static_cast<Queue*>(data);
  const nfqnl_msg_packet_hdr* ph = nfq_get_msg_packet_hdr(nfa);
  if (!ph) return 0;
  const uint32_t id = ntohl(ph->packet_id);
  unsigned char* payload = nullptr;
  const int len = nfq_get_payload(nfa, &payload);
  const int64_t now = now_ns();
  ++q.packets;
  const auto at = q.model.release_at(now, len > 0 ? static_cast<std::size_t>(len) : 0);
  if (!at) {
    ++q.dropped;
    return nfq_set_verdict(qh, id, NF_DROP, 0, nullptr);
  }
  if (*at < q.last_release_ns) ++q.overtook;
  q.last_release_ns = std::max(q.last_release_ns, *at);
  q.wait_ms_sum += static_cast<double>(*at - now) * 1e-6;
  q.held.push({*at, q.seq++, id});
  q.max_held = std::max(q.max_held, q.held.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"levyswarm-link-emulator: one direction of an emulated link (delay, jitter, loss, reordering, "
               "rate) for the packets of an NFQUEUE queue"};
  int queue_num = 0;
  std::string link = "delay=0";
  uint64_t seed = 1;
  double seconds = 0.0;
  app.add_option("--queue", queue_num, "NFQUEUE queue number (iptables ... -j NFQUEUE --queue-num N)")
      ->required()
      ->check(CLI::Range(0, 65535));
  app.add_option("--link", link,
                 "impairments: delay=MS,jitter=MS,dist=uniform|normal,loss=P,reorder=P,rate=KBIT (any subset)")
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the draws")->capture_default_str();
  app.add_option("--seconds", seconds, "stop after this long (0: at SIGINT/SIGTERM)")->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "levyswarm-link-emulator: %s\n", e.what());
    return 2;
  }
  levyswarm::link::Direction d;
  try {
    d = levyswarm::link::parse_direction(link);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "levyswarm-link-emulator: --link %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  Queue q{levyswarm::link::LinkModel(d, seed), {}};
  nfq_handle* h = nfq_open();
  if (!h) {
    std::fprintf(stderr, "levyswarm-link-emulator: nfq_open: %s (root, and a kernel with nfnetlink_queue?)\n",
                 std::strerror(errno));
    return 1;
  }
  nfq_q_handle* qh = nfq_create_queue(h, static_cast<uint16_t>(queue_num), &on_packet, &q);
  if (!qh || nfq_set_mode(qh, NFQNL_COPY_PACKET, 0xffff) < 0) {
    std::fprintf(stderr, "levyswarm-link-emulator: queue %d: %s (is another program bound to it?)\n", queue_num,
                 std::strerror(errno));
    nfq_close(h);
    return 1;
  }
  nfq_set_queue_maxlen(qh, 65536);
  std::fprintf(stderr, "levyswarm-link-emulator: queue %d: %s (ready)\n", queue_num, link.c_str());
  nfnl_rcvbufsiz(nfq_nfnlh(h), 8 << 20);
  const int fd = nfq_fd(h);
  const int64_t end = seconds > 0 ? now_ns() + static_cast<int64_t>(seconds * 1e9) : 0;
  std::vector<char> buf(1 << 17);
  uint64_t socket_errors = 0;
  while (!g_stop && (end == 0 || now_ns() < end)) {
    int64_t wait = 50000000;  // at most 50 ms: a stop is seen in time
    if (!q.held.empty()) wait = std::min(wait, std::max<int64_t>(0, q.held.top().at_ns - now_ns()));
    pollfd p{fd, POLLIN, 0};
    const timespec ts{static_cast<time_t>(wait / 1000000000), static_cast<long>(wait % 1000000000)};
    if (ppoll(&p, 1, &ts, nullptr) > 0) {
      for (;;) {
        const ssize_t n = recv(fd, buf.data(), buf.size(), MSG_DONTWAIT);
        if (n > 0) {
          nfq_handle_packet(h, buf.data(), static_cast<int>(n));
          continue;
        }
        if (n < 0 && errno == ENOBUFS) ++socket_errors;  // the kernel dropped what we did not read
        break;
      }
    }
    for (const int64_t now = now_ns(); !q.held.empty() && q.held.top().at_ns <= now; q.held.pop())
      nfq_set_verdict(qh, q.held.top().id, NF_ACCEPT, 0, nullptr);
  }
  // What is still held goes through: nothing stays queued behind a stopped emulator.
  for (; !q.held.empty(); q.held.pop()) nfq_set_verdict(qh, q.held.top().id, NF_ACCEPT, 0, nullptr);
  nfq_destroy_queue(qh);
  nfq_close(h);
  const uint64_t passed = q.packets - q.dropped;
  std::printf("{\"queue\":%d,\"packets\":%llu,\"dropped\":%llu,\"overtook\":%llu,\"max_held\":%zu,"
              "\"mean_wait_ms\":%.3f,\"socket_overruns\":%llu}\n",
              queue_num, static_cast<unsigned long long>(q.packets), static_cast<unsigned long long>(q.dropped),
              static_cast<unsigned long long>(q.overtook), q.max_held, passed ? q.wait_ms_sum / static_cast<double>(passed) : 0.0,
              static_cast<unsigned long long>(socket_errors));
  return 0;
}
