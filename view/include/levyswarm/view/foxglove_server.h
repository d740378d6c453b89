#pragma once
// A Foxglove WebSocket server (foxglove_protocol.h on websocketpp and standalone asio; this
// header names neither): channels advertised to every client, each message sent to the clients
// subscribed to its channel, the simulated clock through the "time" capability. Never blocks its
// callers: a client that falls too far behind is dropped and named on stderr.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "levyswarm/view/foxglove_protocol.h"

namespace levyswarm::view::foxglove {

struct ServerOptions {
  std::string host = "127.0.0.1";  ///< the address to listen on; localhost by default
  int port = 8765;                  ///< 0: any free port (see Server::port()); 8765 is Foxglove's default
  std::string name = "levyswarm";   ///< serverInfo's name
  std::map<std::string, std::string> metadata;  ///< serverInfo's metadata
  /// A client with more than this many bytes queued for sending is dropped, bytes.
  std::size_t max_backlog_bytes = 16u << 20;
  /// Printed before each line on stderr, e.g. "levyswarm foxglove".
  std::string who = "levyswarm foxglove";
};

class Server {
 public:
  /// Listens; throws std::runtime_error if the address is bad or the port cannot be bound.
  explicit Server(const ServerOptions& options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const;
  /// Adds a channel (its id is set here, from 1) and advertises it to every client; returns the id.
  uint32_t add_channel(Channel channel);
  /// Sends a message to every client subscribed to the channel, timed time_ns (simulated ns).
  void publish(uint32_t channel_id, uint64_t time_ns, std::string_view payload);
  /// The clock: a Time message to every client.
  void publish_time(uint64_t time_ns);
  /// Called on the server's thread when a client subscribes to a channel, with a function that
  /// sends one message to that client alone (e.g. the whole scene so far). Setting another (or
  /// none) waits for a call under way to end.
  void on_subscribe(std::function<void(uint32_t channel_id, const std::function<void(uint64_t, std::string_view)>& send)> f);

  std::size_t clients() const;
  /// Subscriptions of all clients now.
  std::size_t subscriptions() const;
  /// Clients that have connected since the server started (also those that left or were dropped).
  std::size_t connections() const;
  /// Clients dropped for falling behind.
  std::size_t dropped() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace levyswarm::view::foxglove
