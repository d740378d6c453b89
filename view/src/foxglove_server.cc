// Compiled as C++17: websocketpp 0.8.2 (Debian 12) does not compile as C++20.
#define ASIO_STANDALONE
#include "levyswarm/view/foxglove_server.h"

#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace levyswarm::view::foxglove {

namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;

// Larger client messages are closed by websocketpp (1009) before we see them; up to it they get
// a status from ClientSession, which refuses anything over kMaxClientMessageBytes.
constexpr std::size_t kMaxFrameBytes = 4u << 20;

struct Client {
  ClientSession session;
  std::string subprotocol;
  std::string name;  // remote endpoint, for the lines on stderr
  bool dropped = false;
};

}  // namespace

struct Server::Impl {
  ServerOptions options;
  WsServer server;
  std::thread thread;
  int port = 0;
  std::string session_id;
  mutable std::mutex mutex;
  std::map<Handle, Client, std::owner_less<Handle>> clients;
  std::set<Handle, std::owner_less<Handle>> refused;  // offered no subprotocol we speak
  std::map<uint32_t, Channel> channels;
  // Held while the subscribe callback runs, and to change it: its owner may unset it and go.
  std::mutex callback_mutex;
  std::function<void(uint32_t, const std::function<void(uint64_t, std::string_view)>&)> subscribed;
  std::size_t connections = 0;
  std::size_t dropped = 0;

  void send_text(Handle h, const std::string& text) {
    websocketpp::lib::error_code ec;
    server.send(h, text, websocketpp::frame::opcode::text, ec);
  }

  // Caller holds mutex. A client over its backlog gets nothing more and is closed.
  bool send_binary(Handle h, Client& c, const std::string& bytes) {
    if (c.dropped) return false;
    websocketpp::lib::error_code ec;
    auto con = server.get_con_from_hdl(h, ec);
    if (ec || !con) return false;
    const std::size_t backlog = con->get_buffered_amount();
    if (backlog > options.max_backlog_bytes) {
      c.dropped = true;
      ++dropped;
      std::fprintf(stderr, "%s: client %s (%s) is %.1f MiB behind: dropped, the run goes on\n",
                   options.who.c_str(), c.name.c_str(), c.subprotocol.c_str(),
                   static_cast<double>(backlog) / (1 << 20));
      // The close frame waits behind the backlog: the handshake's timeout cuts the connection.
      con->close(websocketpp::close::status::policy_violation, "too far behind", ec);
      return false;
    }
    con->send(bytes, websocketpp::frame::opcode::binary);
    return true;
  }
};

Server::Server(const ServerOptions& o) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = o;
  s.session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  // websocketpp logs to stdout by default; stdout is the run's JSON line.
  s.server.clear_access_channels(websocketpp::log::alevel::all);
  s.server.clear_error_channels(websocketpp::log::elevel::all);
  s.server.init_asio();
  s.server.set_reuse_addr(true);
  s.server.set_max_message_size(kMaxFrameBytes);
  s.server.set_validate_handler([this](Handle h) {
    Impl& i = *impl_;
    auto con = i.server.get_con_from_hdl(h);
    const auto& offered = con->get_requested_subprotocols();
    if (const auto p = choose_subprotocol(offered)) {
      con->select_subprotocol(*p);
      return true;
    }
    // Accepted so that the client can read why it is closed: a status, then close 1002. A
    // client that offered a name gets it back, or its WebSocket would fail before it reads.
    if (!offered.empty()) con->select_subprotocol(offered.front());
    std::lock_guard<std::mutex> lock(i.mutex);
    i.refused.insert(h);
    return true;
  });
  s.server.set_open_handler([this](Handle h) {
    Impl& i = *impl_;
    auto con = i.server.get_con_from_hdl(h);
    con->set_close_handshake_timeout(1000);
    std::lock_guard<std::mutex> lock(i.mutex);
    ++i.connections;
    if (i.refused.erase(h)) {
      std::string offer;
      for (const auto& p : con->get_requested_subprotocols()) offer += (offer.empty() ? "" : ", ") + p;
      i.send_text(h, status_json(StatusLevel::kError,
                                 "subprotocol refused: offered [" + offer + "]; this server speaks " +
                                     std::string(kSubprotocolV1) + " and " + std::string(kSubprotocolSdk)));
      websocketpp::lib::error_code ec;
      i.server.close(h, websocketpp::close::status::protocol_error, "unsupported subprotocol", ec);
      return;
    }
    Client& c = i.clients[h];
    c.subprotocol = con->get_subprotocol();
    c.name = con->get_remote_endpoint();
    i.send_text(h, server_info_json(i.options.name, i.session_id, true, i.options.metadata));
    std::vector<Channel> all;
    for (const auto& [id, ch] : i.channels) all.push_back(ch);
    if (!all.empty()) i.send_text(h, advertise_json(all));
  });
  const auto forget = [this](Handle h) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->clients.erase(h);
    impl_->refused.erase(h);
  };
  s.server.set_close_handler(forget);
  s.server.set_fail_handler(forget);
  s.server.set_message_handler([this](Handle h, WsServer::message_ptr msg) {
    Impl& i = *impl_;
    std::vector<uint32_t> added;
    {
      std::lock_guard<std::mutex> lock(i.mutex);
      auto it = i.clients.find(h);
      if (it == i.clients.end()) return;
      Client& c = it->second;
      std::set<uint32_t> before;
      for (const auto& [id, ch] : i.channels)
        if (c.session.subscription_of(id)) before.insert(id);
      const auto statuses =
          msg->get_opcode() == websocketpp::frame::opcode::text
              ? c.session.on_text(msg->get_payload(), [&](uint32_t ch) { return i.channels.count(ch) > 0; })
              : c.session.on_binary(msg->get_payload());
      for (const auto& st : statuses) i.send_text(h, st);
      for (const auto& [id, ch] : i.channels)
        if (c.session.subscription_of(id) && !before.count(id)) added.push_back(id);
    }
    // What a new subscriber needs at once (the scene so far), sent to it alone.
    std::lock_guard<std::mutex> callback_lock(i.callback_mutex);
    if (!i.subscribed) return;
    for (const uint32_t ch : added) {
      const auto send = [this, h, ch](uint64_t t, std::string_view payload) {
        Impl& j = *impl_;
        std::lock_guard<std::mutex> lock(j.mutex);
        auto it = j.clients.find(h);
        if (it == j.clients.end()) return;
        if (const auto sub = it->second.session.subscription_of(ch))
          j.send_binary(h, it->second, message_data_frame(*sub, t, payload));
      };
      i.subscribed(ch, send);
    }
  });
  s.server.set_http_handler([this](Handle h) {
    auto con = impl_->server.get_con_from_hdl(h);
    con->set_status(websocketpp::http::status_code::upgrade_required);
    con->append_header("Content-Type", "text/plain");
    con->set_body("a Foxglove WebSocket server: open ws://" + impl_->options.host + ":" +
                  std::to_string(impl_->port) + " in Foxglove or Lichtblick\n");
  });
  websocketpp::lib::error_code ec;
  asio::ip::tcp::endpoint endpoint(asio::ip::make_address(o.host, ec), static_cast<unsigned short>(o.port));
  if (ec) throw std::runtime_error("foxglove: '" + o.host + "' is not an IP address");
  s.server.listen(endpoint, ec);
  if (ec) throw std::runtime_error("foxglove: cannot listen on " + o.host + ":" + std::to_string(o.port) + ": " + ec.message());
  s.server.start_accept(ec);
  if (ec) throw std::runtime_error("foxglove: cannot accept connections: " + ec.message());
  auto local = s.server.get_local_endpoint(ec);
  s.port = ec ? o.port : local.port();
  s.thread = std::thread([this] { impl_->server.run(); });
}

Server::~Server() {
  Impl& s = *impl_;
  websocketpp::lib::error_code ec;
  s.server.stop_listening(ec);
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    for (const auto& [h, c] : s.clients) s.server.close(h, websocketpp::close::status::going_away, "server stopped", ec);
  }
  s.server.stop();
  if (s.thread.joinable()) s.thread.join();
}

int Server::port() const { return impl_->port; }

uint32_t Server::add_channel(Channel channel) {
  Impl& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  channel.id = static_cast<uint32_t>(s.channels.size() + 1);
  s.channels[channel.id] = channel;
  const std::string text = advertise_json({channel});
  for (const auto& [h, c] : s.clients) s.send_text(h, text);
  return channel.id;
}

void Server::publish(uint32_t channel_id, uint64_t time_ns, std::string_view payload) {
  Impl& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  for (auto& [h, c] : s.clients)
    if (const auto sub = c.session.subscription_of(channel_id))
      s.send_binary(h, c, message_data_frame(*sub, time_ns, payload));
}

void Server::publish_time(uint64_t time_ns) {
  Impl& s = *impl_;
  const std::string frame = time_frame(time_ns);
  std::lock_guard<std::mutex> lock(s.mutex);
  for (auto& [h, c] : s.clients) s.send_binary(h, c, frame);
}

void Server::on_subscribe(
    std::function<void(uint32_t, const std::function<void(uint64_t, std::string_view)>&)> f) {
  std::lock_guard<std::mutex> lock(impl_->callback_mutex);
  impl_->subscribed = std::move(f);
}

std::size_t Server::clients() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->clients.size();
}

std::size_t Server::subscriptions() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::size_t n = 0;
  for (const auto& [h, c] : impl_->clients) n += c.session.subscriptions();
  return n;
}

std::size_t Server::connections() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->connections;
}

std::size_t Server::dropped() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->dropped;
}

}  // namespace levyswarm::view::foxglove
