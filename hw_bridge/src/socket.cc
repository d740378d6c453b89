#include "socket.h"

#include <cerrno>
#include <chrono>
#include <cstring>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

namespace levyswarm::hw_bridge::internal {

namespace {

int to_ms(double s) { return s <= 0 ? 0 : static_cast<int>(s * 1000.0 + 0.5); }

std::string last_errno(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

}  // namespace

bool resolve(const std::string& host, int port, sockaddr_in& out, std::string& error) {
  std::memset(&out, 0, sizeof out);
  out.sin_family = AF_INET;
  out.sin_port = htons(static_cast<uint16_t>(port));
  if (port < 0 || port > 65535) {
    error = "port " + std::to_string(port) + " out of range 0-65535";
    return false;
  }
  if (inet_pton(AF_INET, host.c_str(), &out.sin_addr) == 1) return true;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* res = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0 || res == nullptr) {
    error = "cannot resolve host '" + host + "'";
    return false;
  }
  out.sin_addr = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr;
  freeaddrinfo(res);
  return true;
}

bool TcpClient::connect(const std::string& host, int port, double timeout_s, std::string& error) {
  close();
  sockaddr_in addr{};
  if (!resolve(host, port, addr, error)) return false;
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) {
    error = last_errno("socket");
    return false;
  }
  int r = ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  if (r < 0 && errno == EINPROGRESS) {
    pollfd p{fd_, POLLOUT, 0};
    r = ::poll(&p, 1, to_ms(timeout_s));
    int so_error = 0;
    socklen_t len = sizeof so_error;
    if (r == 1) getsockopt(fd_, SOL_SOCKET, SO_ERROR, &so_error, &len);
    if (r != 1 || so_error != 0) {
      error = "connect to " + host + ":" + std::to_string(port) + ": " +
              (r == 0 ? "timed out" : std::strerror(so_error ? so_error : errno));
      close();
      return false;
    }
  } else if (r < 0) {
    error = "connect to " + host + ":" + std::to_string(port) + ": " + std::strerror(errno);
    close();
    return false;
  }
  int one = 1;
  setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return true;
}

bool TcpClient::send_all(const std::vector<uint8_t>& bytes, std::string& error) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 500) == 1) continue;
      error = "send: timed out";
      return false;
    }
    error = last_errno("send");
    return false;
  }
  return true;
}

int TcpClient::receive(std::vector<uint8_t>& out, double timeout_s, std::string& error) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, to_ms(timeout_s));
  if (r == 0) return 0;
  if (r < 0) {
    error = last_errno("poll");
    return errno == EINTR ? 0 : -1;
  }
  uint8_t buf[4096];
  const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
  if (n == 0) {
    error = "the robot closed the connection";
    return -1;
  }
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return 0;
    error = last_errno("recv");
    return -1;
  }
  out.insert(out.end(), buf, buf + n);
  return 1;
}

void TcpClient::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void TcpClient::close_gracefully(double drain_s) {
  if (fd_ < 0) return;
  ::shutdown(fd_, SHUT_WR);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(drain_s);
  uint8_t buf[4096];
  for (;;) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) break;
    pollfd p{fd_, POLLIN, 0};
    const int r = ::poll(&p, 1, to_ms(left));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n == 0) break;  // the peer closed too: nothing unread, no reset
    if (n < 0 && errno != EAGAIN && errno != EINTR) break;
  }
  close();
}

bool UdpSocket::bind(const std::string& host, int port, std::string& error) {
  close();
  sockaddr_in addr{};
  if (!resolve(host, port, addr, error)) return false;
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    error = last_errno("socket");
    return false;
  }
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    error = "bind " + host + ":" + std::to_string(port) + ": " + std::strerror(errno);
    close();
    return false;
  }
  return true;
}

bool UdpSocket::send_to(const std::vector<uint8_t>& bytes, const sockaddr_in& to, std::string& error) {
  const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), 0,
                             reinterpret_cast<const sockaddr*>(&to), sizeof to);
  if (n != static_cast<ssize_t>(bytes.size())) {
    error = last_errno("sendto");
    return false;
  }
  return true;
}

int UdpSocket::receive(std::vector<uint8_t>& out, sockaddr_in& from, double timeout_s,
                       std::string& error) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, to_ms(timeout_s));
  if (r == 0) return 0;
  if (r < 0) {
    if (errno == EINTR) return 0;
    error = last_errno("poll");
    return -1;
  }
  uint8_t buf[2048];
  socklen_t len = sizeof from;
  const ssize_t n = ::recvfrom(fd_, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len);
  if (n < 0) {
    if (errno == EAGAIN || errno == EINTR) return 0;
    error = last_errno("recvfrom");
    return -1;
  }
  out.assign(buf, buf + n);
  return 1;
}

void UdpSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

int UdpSocket::local_port() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (fd_ < 0 || getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) < 0) return -1;
  return ntohs(a.sin_port);
}

}  // namespace levyswarm::hw_bridge::internal
