#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>

#include <gtest/gtest.h>

#include "levyswarm/view/web_server.h"

namespace levyswarm::view {
namespace {

// One HTTP/1.0 GET on localhost; returns the whole response.
std::string http_get(int port, const std::string& path) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return {};
  }
  const std::string req = "GET " + path + " HTTP/1.0\r\nHost: localhost\r\n\r\n";
  (void)!::write(fd, req.data(), req.size());
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  return out;
}

TEST(WebServer, ServesThePageOnAFreePortAnd404sTheRest) {
  WebServer dut({"127.0.0.1", 0}, "<html>hello swarm</html>");
  ASSERT_GT(dut.port(), 0);
  const std::string page = http_get(dut.port(), "/");
  EXPECT_NE(page.find("200"), std::string::npos) << page;
  EXPECT_NE(page.find("<html>hello swarm</html>"), std::string::npos) << page;
  EXPECT_NE(http_get(dut.port(), "/etc/passwd").find("404"), std::string::npos);
  EXPECT_EQ(dut.clients(), 0u);
}

TEST(WebServer, ABusyPortIsAClearError) {
  WebServer first({"127.0.0.1", 0}, "x");
  try {
    WebServer second({"127.0.0.1", first.port()}, "y");
    FAIL() << "two servers on one port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WebServer({"not-an-address", 0}, "z"), std::runtime_error);
}

}  // namespace
}  // namespace levyswarm::view
