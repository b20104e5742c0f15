// A raw TCP client for the server tests: bytes exactly as written, replies as they arrive.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <regex>
#include <string>
#include <vector>

namespace cbt::test {

// One TCP connection to the server, spoken to byte by byte.
class Raw {
 public:
  explicit Raw(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    ::inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~Raw() { ::close(fd_); }
  bool connected() const { return connected_; }
  bool send(const std::string& data) {
    return ::send(fd_, data.data(), data.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(data.size());
  }
  void shutdown_write() { ::shutdown(fd_, SHUT_WR); }
  // Whether a byte arrives within `limit`, without reading it.
  bool readable(std::chrono::milliseconds limit) {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, static_cast<int>(limit.count())) > 0;
  }
  // Everything that arrives until the server closes (closed() is then true) or `quiet` passes
  // without a byte.
  std::string read(std::chrono::milliseconds quiet = std::chrono::milliseconds(2000)) {
    std::string out;
    for (;;) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(quiet.count())) <= 0) return out;
      char buf[65536];
      ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        closed_ = true;
        return out;
      }
      out.append(buf, static_cast<std::size_t>(n));
    }
  }
  // Reads until `n` replies have arrived whole (each ends with its JSON body's newline), the
  // server closes, or `limit` passes.
  std::string replies(std::size_t n, std::chrono::milliseconds limit = std::chrono::milliseconds(10'000));
  bool closed() const { return closed_; }

 private:
  int fd_ = -1;
  bool connected_ = false, closed_ = false;
};

// The status codes of the replies in `bytes`, in order.
inline std::vector<int> statuses(const std::string& bytes) {
  std::vector<int> out;
  static const std::regex status_line("HTTP/1\\.1 (\\d{3}) ");
  for (auto it = std::sregex_iterator(bytes.begin(), bytes.end(), status_line); it != std::sregex_iterator(); ++it)
    out.push_back(std::stoi((*it)[1]));
  return out;
}

inline std::string Raw::replies(std::size_t n, std::chrono::milliseconds limit) {
  std::string out;
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end && !closed_) {
    if (statuses(out).size() >= n && !out.empty() && out.back() == '\n') break;
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    out += read(std::min(left, std::chrono::milliseconds(50)));
  }
  return out;
}

}  // namespace cbt::test
