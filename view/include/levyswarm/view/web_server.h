#pragma once
// The view's web server: serves the page over HTTP and pushes JSON text to every page over a
// WebSocket on the same port (websocketpp on standalone asio). This header names neither.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

namespace levyswarm::view {

struct WebServerOptions {
  std::string host = "127.0.0.1";  ///< the address to listen on; localhost by default
  int port = 8765;                  ///< 0: any free port (see WebServer::port())
};

class WebServer {
 public:
  /// Listens and serves page at "/"; throws std::runtime_error if the port cannot be bound.
  WebServer(const WebServerOptions& options, std::string page);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  int port() const;
  /// Kept and sent to every page, now and when one connects.
  void publish_scene(std::string json);
  /// Sent to every page (a page that lags behind skips frames); the newest is kept for pages
  /// that connect later.
  void publish_frame(std::string json);
  /// Text sent to a page when it connects, after the scene and before the newest frame (the
  /// trails so far); called on the server's thread.
  void set_greeting(std::function<std::string()> greeting);
  std::size_t clients() const;
  /// Pages that have connected since the server started (also those that left again).
  std::size_t connections() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace levyswarm::view
