#pragma once
// Minimal POSIX sockets for the drivers: a TCP client and a UDP endpoint, with timeouts.

#include <cstdint>
#include <string>
#include <vector>

#include <netinet/in.h>

namespace levyswarm::hw_bridge::internal {

/// Resolves "HOST" (IPv4 or a name) and port; false with error set.
bool resolve(const std::string& host, int port, sockaddr_in& out, std::string& error);

class TcpClient {
 public:
  ~TcpClient() { close(); }
  bool connect(const std::string& host, int port, double timeout_s, std::string& error);
  bool send_all(const std::vector<uint8_t>& bytes, std::string& error);
  /// Appends what arrives within timeout_s (at least one byte) to out; 0 on timeout, -1 on error.
  int receive(std::vector<uint8_t>& out, double timeout_s, std::string& error);
  void close();
  /// Closes without losing what was sent: half-close (our FIN after the last bytes), then read
  /// until the peer closes or drain_s passes, then close. Closing with unread bytes makes the
  /// kernel reset the connection, and a peer that sees the reset may drop our last writes.
  void close_gracefully(double drain_s);
  bool open() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

class UdpSocket {
 public:
  ~UdpSocket() { close(); }
  bool bind(const std::string& host, int port, std::string& error);
  bool send_to(const std::vector<uint8_t>& bytes, const sockaddr_in& to, std::string& error);
  /// One datagram within timeout_s: 1 received, 0 timeout, -1 error.
  int receive(std::vector<uint8_t>& out, sockaddr_in& from, double timeout_s, std::string& error);
  void close();
  int local_port() const;

 private:
  int fd_ = -1;
};

}  // namespace levyswarm::hw_bridge::internal
