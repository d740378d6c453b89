// Compiled as C++17: websocketpp 0.8.2 (Debian 12) does not compile as C++20.
#define ASIO_STANDALONE
#include "levyswarm/view/web_server.h"

#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <utility>

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace levyswarm::view {

using Server = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;

struct WebServer::Impl {
  Server server;
  std::thread thread;
  std::string page;
  int port = 0;
  mutable std::mutex mutex;
  std::set<Handle, std::owner_less<Handle>> clients;
  std::string scene, frame;
  std::function<std::string()> greeting;
  std::size_t connections = 0;

  void send_all(const std::string& text, bool droppable) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& h : clients) {
      websocketpp::lib::error_code ec;
      auto con = server.get_con_from_hdl(h, ec);
      if (ec || !con) continue;
      // A page that has not taken the last megabyte of frames gets no more until it has.
      if (droppable && con->get_buffered_amount() > (1u << 20)) continue;
      con->send(text, websocketpp::frame::opcode::text);
    }
  }
};

WebServer::WebServer(const WebServerOptions& o, std::string page) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.page = std::move(page);
  // websocketpp logs to stdout by default; stdout is the run's JSON line.
  s.server.clear_access_channels(websocketpp::log::alevel::all);
  s.server.clear_error_channels(websocketpp::log::elevel::all);
  s.server.init_asio();
  s.server.set_reuse_addr(true);
  s.server.set_open_handler([this](Handle h) {
    Impl& i = *impl_;
    std::lock_guard<std::mutex> lock(i.mutex);
    i.clients.insert(h);
    ++i.connections;
    websocketpp::lib::error_code ec;
    if (!i.scene.empty()) i.server.send(h, i.scene, websocketpp::frame::opcode::text, ec);
    if (i.greeting) i.server.send(h, i.greeting(), websocketpp::frame::opcode::text, ec);
    if (!i.frame.empty()) i.server.send(h, i.frame, websocketpp::frame::opcode::text, ec);
  });
  s.server.set_close_handler([this](Handle h) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->clients.erase(h);
  });
  s.server.set_fail_handler([this](Handle h) {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->clients.erase(h);
  });
  s.server.set_http_handler([this](Handle h) {
    auto con = impl_->server.get_con_from_hdl(h);
    const std::string resource = con->get_resource();
    if (resource == "/" || resource.rfind("/?", 0) == 0 || resource == "/index.html") {
      con->set_status(websocketpp::http::status_code::ok);
      con->append_header("Content-Type", "text/html; charset=utf-8");
      con->append_header("Cache-Control", "no-store");
      con->set_body(impl_->page);
    } else {
      con->set_status(websocketpp::http::status_code::not_found);
      con->append_header("Content-Type", "text/plain");
      con->set_body("not found\n");
    }
  });
  websocketpp::lib::error_code ec;
  asio::ip::tcp::endpoint endpoint(asio::ip::make_address(o.host, ec), static_cast<unsigned short>(o.port));
  if (ec) throw std::runtime_error("view: '" + o.host + "' is not an IP address");
  s.server.listen(endpoint, ec);
  if (ec) throw std::runtime_error("view: cannot listen on " + o.host + ":" + std::to_string(o.port) + ": " + ec.message());
  s.server.start_accept(ec);
  if (ec) throw std::runtime_error("view: cannot accept connections: " + ec.message());
  auto local = s.server.get_local_endpoint(ec);
  s.port = ec ? o.port : local.port();
  s.thread = std::thread([this] { impl_->server.run(); });
}

WebServer::~WebServer() {
  Impl& s = *impl_;
  websocketpp::lib::error_code ec;
  s.server.stop_listening(ec);
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    for (const auto& h : s.clients) s.server.close(h, websocketpp::close::status::going_away, "view stopped", ec);
  }
  s.server.stop();
  if (s.thread.joinable()) s.thread.join();
}

int WebServer::port() const { return impl_->port; }

void WebServer::publish_scene(std::string json) {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->scene = json;
  }
  impl_->send_all(json, false);
}

void WebServer::publish_frame(std::string json) {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->frame = json;
  }
  impl_->send_all(json, true);
}

void WebServer::set_greeting(std::function<std::string()> greeting) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->greeting = std::move(greeting);
}

std::size_t WebServer::connections() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->connections;
}

std::size_t WebServer::clients() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->clients.size();
}

}  // namespace levyswarm::view
