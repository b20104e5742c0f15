// The connection layer beneath cpp-httplib's request parser. cbtreq accepts, reads and writes
// the sockets itself (httplib::Server's per-connection hook is overridden) so that a hostile
// client cannot hold the service. What it guarantees:
// - At most `max_connections` connections are served at once. When they are all taken, an idle
//   keep-alive connection (answered, with no byte of a next request) is closed to make room;
//   when none is idle, the new connection gets a 503 and is closed at once. A connection waiting
//   for its first request is not idle (its request may be on its way).
// - A request's line and headers must arrive within `header_timeout_s` of its first byte and
//   hold at most `max_header_bytes` (408 and 431 otherwise); its body must arrive within
//   `read_timeout_s` of the end of the headers.
// - One stream per connection, so pipelined requests are all answered, in order.
// - After a reply marked close_after_reply() (a body left unread, framing in doubt, an error
//   before routing) the connection is closed, so unread bytes are never parsed as a request;
//   the socket lingers a moment, discarding input, so the reply is not lost to a TCP reset.
// - While draining, every reply says `Connection: close`, and requests that were already sent
//   on a kept connection are still read and answered before it closes.
//
// This file pair is the one adapter to cpp-httplib's internals (0.11.4, Debian 12's; CMake
// refuses another version at configure time). What it relies on, each checked by a test in
// tests/server/httplib_test.cpp:
//  1. `Server::process_and_close_socket(socket_t)`, a private virtual, is what the accept loop
//     calls with each accepted socket, on the accept thread: overriding it hands the socket to
//     our workers (which own it from then on).
//  2. `Server::new_task_queue` is called once per listen and its queue is shut down and
//     deleted when listening ends: our Workers are that queue.
//  3. `Server::process_request(Stream&, close_connection, connection_closed, setup)`, protected,
//     reads one request from the stream (the head through Stream::read), calls `setup` once the
//     head is parsed, routes, and writes the reply through Stream::write; false when the reply
//     could not be written. With one stream per connection, pipelined requests survive.
//  4. `Server::svr_sock_`, protected, is INVALID_SOCKET once stop() has run.
//  5. httplib's parser percent-decodes header values (`Content-Length: %35` reads as 5): the
//     framing is read from the raw head instead (Connection::head(), server/framing.hpp).
//  6. httplib's default socket options set SO_REUSEPORT, with which a second process binds a
//     port already taken: the server sets its own (server/http_server.cpp).
//  7. A handler may edit the Request's headers before it reads the body, and httplib decodes
//     a body only by the Content-Encoding it then finds (forget_content_encoding() below).
//  8. Server::stop() does nothing before listening has begun: a stop right after the start is
//     lost, so HttpServer::stop_within() repeats it until the listener returns.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include <httplib.h>

namespace cbt::server {

struct ConnectionLimits {
  unsigned max_connections = 128;     // connections served at once (each holds a worker thread)
  unsigned keep_alive_timeout_s = 5;  // idle time allowed between requests
  unsigned keep_alive_max = 100;      // requests per connection
  unsigned header_timeout_s = 5;      // request line and headers, from the request's first byte
  unsigned read_timeout_s = 10;       // the body, from the end of the headers
  unsigned write_timeout_s = 10;      // each write of the reply
  unsigned reply_timeout_s = 30;      // the whole reply, from its first write
  std::size_t max_header_bytes = 65536;
  std::uint64_t max_reply_memory = 256u << 20;  // bytes of reply bodies held at once, all connections
};

// The connection a request arrived on, as the routes see it: valid on the worker thread from
// the request's first byte until its access line is logged.
class Connection {
 public:
  // The connection of the request this thread is handling, or nullptr.
  static Connection* current();

  // The connection is closed after this reply (and the reply says so).
  void close_after_reply() { close_ = true; }
  bool closing() const { return close_; }
  // The request did not arrive within its deadline / its head was larger than the limit.
  bool timed_out() const { return timed_out_; }
  bool headers_too_large() const { return headers_too_large_; }
  // The client had closed its side (FIN) before the reply was written, or a write failed: the
  // reply may never have reached it.
  bool client_gone() const { return client_gone_ || write_failed_; }
  // Looks, without blocking, whether the client has closed its side; remembers it.
  void check_client();
  // The request's line and headers as they arrived, bytes untouched (at most max_header_bytes).
  std::string_view head() const { return head_; }
  // Why the chunked body broke RFC 9112's framing (server/framing.hpp); empty while it holds.
  const std::string& framing_error() const { return framing_error_; }
  // Counts a reply body of `bytes` toward the bytes all connections hold until their replies
  // are written (ConnectionLimits::max_reply_memory); false, counting nothing, past it.
  bool hold_reply(std::size_t bytes);

 private:
  friend class ConnectionServer;
  friend class ConnectionStream;
  int sock_ = -1;
  bool close_ = false, timed_out_ = false, headers_too_large_ = false;
  bool client_gone_ = false, write_failed_ = false;
  bool buffered_ = false;  // bytes of a next request wait in the stream's buffer
  std::string head_;
  std::string framing_error_;
  std::atomic<std::uint64_t>* held_total_ = nullptr;  // the server's count of held reply bytes
  std::uint64_t held_limit_ = 0;
  std::uint64_t held_ = 0;  // this request's share of it
};

// Removes Content-Encoding from a request whose body has not been read, so that httplib reads
// the body as sent (the caller decodes it; assumption 7 above).
void forget_content_encoding(const httplib::Request& req);

class ConnectionServer : public httplib::Server {
 public:
  explicit ConnectionServer(ConnectionLimits limits);
  ~ConnectionServer() override;

  // Called on the worker thread when a request's first byte arrives, before httplib parses it.
  void on_request_start(std::function<void()> f) { request_start_ = std::move(f); }
  // The complete HTTP reply for a request httplib cannot answer itself: 503 for a connection
  // refused for want of a free worker (called on the accept thread), 408 for a request line
  // that did not arrive in time (on the worker). It also logs and counts the reply.
  void set_unanswered_reply(std::function<std::string(int status)> f) { unanswered_ = std::move(f); }
  // From now on every reply says Connection: close and idle connections are closed.
  void drain() { draining_ = true; }
  bool draining() const { return draining_; }
  // Draining, or stop() was called: connections close once the requests already sent are done.
  bool stopping() const;

  struct Counts {
    std::size_t open = 0, idle = 0;          // served now; of them, waiting for a next request
    std::uint64_t refused = 0, evicted = 0;  // since start: 503 at once; idle ones closed for room
  };
  Counts counts() const;

 private:
  class Workers;
  class Lingerer;
  bool process_and_close_socket(socket_t sock) override;  // on the accept thread: hand over
  void serve(int sock);                                   // on a worker: the connection's life
  void refuse(int sock);

  ConnectionLimits limits_;
  std::function<void()> request_start_;
  std::function<std::string(int)> unanswered_;
  std::atomic<bool> draining_{false};
  std::atomic<std::uint64_t> refused_{0}, evicted_{0};
  std::atomic<std::uint64_t> reply_bytes_{0};  // reply bodies held until written (Connection::hold_reply)
  std::unique_ptr<Lingerer> lingerer_;
  std::atomic<Workers*> workers_{nullptr};  // owned by httplib's task queue while listening
};

}  // namespace cbt::server
