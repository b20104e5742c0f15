#include "server/connection.hpp"

#include "server/framing.hpp"

#include <netdb.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <tuple>
#include <vector>

namespace cbt::server {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

thread_local Connection* this_connection = nullptr;

// How long a connection stays open for requests already on their way once the server drains or
// stops, and how long a closed connection lingers to let the reply reach the client.
constexpr milliseconds kDrainWindow{250};
constexpr milliseconds kLinger{1000};
constexpr std::size_t kMaxLingering = 1024;

int millis_until(Clock::time_point t) {
  auto left = std::chrono::duration_cast<milliseconds>(t - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(left, 0, 1000));
}

void address_of(int sock, bool peer, std::string& ip, int& port) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  int rc = peer ? ::getpeername(sock, reinterpret_cast<sockaddr*>(&a), &len)
                : ::getsockname(sock, reinterpret_cast<sockaddr*>(&a), &len);
  if (rc != 0) return;
  char host[NI_MAXHOST], serv[NI_MAXSERV];
  if (::getnameinfo(reinterpret_cast<sockaddr*>(&a), len, host, sizeof host, serv, sizeof serv,
                    NI_NUMERICHOST | NI_NUMERICSERV) != 0)
    return;
  ip = host;
  port = std::atoi(serv);
}

}  // namespace

Connection* Connection::current() { return this_connection; }

void forget_content_encoding(const httplib::Request& req) {
  // httplib hands handlers a const Request; the headers are its own copy, not yet read by it.
  const_cast<httplib::Request&>(req).headers.erase("Content-Encoding");
}

bool Connection::hold_reply(std::size_t bytes) {
  if (!held_total_) return true;
  std::uint64_t now = held_total_->load();
  do {
    if (now + bytes > held_limit_) return false;
  } while (!held_total_->compare_exchange_weak(now, now + bytes));
  held_ += bytes;
  return true;
}

void Connection::check_client() {
  if (buffered_ || client_gone_) return;
  char c;
  if (::recv(sock_, &c, 1, MSG_PEEK | MSG_DONTWAIT) == 0) client_gone_ = true;
}

// One buffered stream for the whole connection (httplib's own is made per request and drops
// what it read ahead, which lost pipelined requests). Reads watch the request's deadline and,
// while the head is read, its size.
class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(int sock, Connection& conn, const ConnectionLimits& limits)
      : sock_(sock), conn_(conn), limits_(limits) {}

  void begin_request() {
    in_head_ = true;
    head_bytes_ = 0;
    chunked_.reset();
    reply_deadline_ = {};
    deadline_ = Clock::now() + std::chrono::seconds(limits_.header_timeout_s);
  }
  // The head was read; a chunked body's bytes are followed from here on.
  void end_head(bool chunked) {
    in_head_ = false;
    deadline_ = Clock::now() + std::chrono::seconds(limits_.read_timeout_s);
    chunked_.reset();
    if (chunked) chunked_.emplace();
  }
  bool buffered() const { return off_ < len_; }
  bool at_eof() const { return eof_; }

  bool is_readable() const override {
    pollfd p{sock_, POLLIN, 0};
    return buffered() || ::poll(&p, 1, 0) > 0;
  }
  bool is_writable() const override {
    pollfd p{sock_, POLLOUT, 0};
    return ::poll(&p, 1, 0) > 0;
  }

  ssize_t read(char* ptr, std::size_t size) override {
    reply_deadline_ = {};  // reading: the reply (a 100 Continue aside) has not begun
    if (!buffered() && !fill()) return eof_ ? 0 : -1;
    std::size_t n = std::min(size, len_ - off_);
    if (in_head_ && (head_bytes_ += n) > limits_.max_header_bytes) {
      conn_.headers_too_large_ = true;
      return -1;
    }
    std::memcpy(ptr, buf_.data() + off_, n);
    off_ += n;
    conn_.buffered_ = buffered();
    if (in_head_) conn_.head_.append(ptr, n);
    if (!in_head_ && chunked_ && !chunked_->feed({ptr, n})) {
      conn_.framing_error_ = chunked_->error();
      return -1;
    }
    return static_cast<ssize_t>(n);
  }

  // One deadline for the whole reply, from its first write: a client that takes it slowly
  // holds the worker that long at most, not a send timeout per piece.
  ssize_t write(const char* ptr, std::size_t size) override {
    if (reply_deadline_ == Clock::time_point{})
      reply_deadline_ = Clock::now() + std::chrono::seconds(limits_.reply_timeout_s);
    for (;;) {
      if (Clock::now() >= reply_deadline_) break;
      pollfd p{sock_, POLLOUT, 0};
      const int r = ::poll(&p, 1, millis_until(reply_deadline_));
      if (r == 0 || (r < 0 && errno == EINTR)) continue;
      if (r < 0) break;
      ssize_t n = ::send(sock_, ptr, size, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n >= 0) return n;
      if (errno != EINTR && errno != EAGAIN) break;
    }
    conn_.write_failed_ = true;
    return -1;
  }

  void write_all(const std::string& data) {
    for (std::size_t done = 0; done < data.size();) {
      ssize_t n = write(data.data() + done, data.size() - done);
      if (n <= 0) return;
      done += static_cast<std::size_t>(n);
    }
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override { address_of(sock_, true, ip, port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { address_of(sock_, false, ip, port); }
  socket_t socket() const override { return sock_; }

 private:
  bool fill() {
    for (;;) {
      if (Clock::now() >= deadline_) {
        conn_.timed_out_ = true;
        return false;
      }
      pollfd p{sock_, POLLIN, 0};
      int r = ::poll(&p, 1, millis_until(deadline_));
      if (r == 0 || (r < 0 && errno == EINTR)) continue;
      if (r < 0) return false;
      ssize_t n = ::recv(sock_, buf_.data(), buf_.size(), 0);
      if (n > 0) {
        off_ = 0;
        len_ = static_cast<std::size_t>(n);
        return true;
      }
      if (n == 0) {
        eof_ = true;
        return false;
      }
      if (errno != EINTR && errno != EAGAIN) return false;
    }
  }

  int sock_;
  Connection& conn_;
  const ConnectionLimits& limits_;
  std::array<char, 16384> buf_{};
  std::size_t off_ = 0, len_ = 0;
  bool in_head_ = false, eof_ = false;
  std::size_t head_bytes_ = 0;
  std::optional<ChunkedFraming> chunked_;  // a chunked body being read
  Clock::time_point reply_deadline_{};     // set by the reply's first write
  Clock::time_point deadline_{};
};

// Closed connections, kept a moment after their last reply: input is read and discarded until
// the client closes or kLinger passes, so the kernel does not answer unread input with a reset
// that would destroy the reply in flight.
class ConnectionServer::Lingerer {
 public:
  Lingerer() {
    if (::pipe(wake_) != 0) wake_[0] = wake_[1] = -1;
    thread_ = std::thread([this] { run(); });
  }
  ~Lingerer() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    poke();
    thread_.join();
    for (const auto& [sock, until] : socks_) ::close(sock);
    ::close(wake_[0]);
    ::close(wake_[1]);
  }
  void add(int sock) {
    ::shutdown(sock, SHUT_WR);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_ || socks_.size() >= kMaxLingering) {
        ::close(sock);
        return;
      }
      socks_.emplace_back(sock, Clock::now() + kLinger);
    }
    poke();
  }

 private:
  void poke() {
    char c = 1;
    [[maybe_unused]] ssize_t n = ::write(wake_[1], &c, 1);
  }
  // The wake-up pipe, then each socket still lingering (those past their time closed); an
  // empty list when the Lingerer stops.
  std::vector<pollfd> to_watch() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) return {};
    const auto now = Clock::now();
    std::erase_if(socks_, [&](const auto& s) {
      if (s.second > now) return false;
      ::close(s.first);
      return true;
    });
    std::vector<pollfd> fds{{wake_[0], POLLIN, 0}};
    for (const auto& s : socks_) fds.push_back({s.first, POLLIN, 0});
    return fds;
  }
  // Input on a lingering socket is discarded; at its end (or an error) the socket is closed.
  // Requires: mutex_ held.
  void drain(int sock) {
    char buf[4096];
    const ssize_t n = ::recv(sock, buf, sizeof buf, MSG_DONTWAIT);
    if (n > 0 || (n < 0 && (errno == EAGAIN || errno == EINTR))) return;
    auto it = std::find_if(socks_.begin(), socks_.end(), [&](const auto& s) { return s.first == sock; });
    if (it == socks_.end()) return;
    ::close(it->first);
    socks_.erase(it);
  }
  void run() {
    for (std::vector<pollfd> fds = to_watch(); !fds.empty(); fds = to_watch()) {
      ::poll(fds.data(), fds.size(), fds.size() > 1 ? 100 : -1);
      if (fds[0].revents) {
        char buf[64];
        [[maybe_unused]] ssize_t n = ::read(wake_[0], buf, sizeof buf);
      }
      std::lock_guard<std::mutex> lock(mutex_);
      for (std::size_t i = 1; i < fds.size(); ++i)
        if (fds[i].revents) drain(fds[i].fd);
    }
  }

  int wake_[2];
  std::mutex mutex_;
  bool stop_ = false;
  std::vector<std::pair<int, Clock::time_point>> socks_;
  std::thread thread_;
};

// The worker threads, as httplib's task queue: httplib hands each accepted socket to enqueue(),
// which calls process_and_close_socket() on the accept thread at once; that gives the socket to
// submit() or refuses it. A worker waiting between two requests of its connection is idle and
// may be asked, through an eventfd semaphore, to close it for a new connection. A connection
// waiting for its first request is not idle: its client may have sent it already, and nothing
// tells a client to send again on a connection that was never answered (a kept one's client
// knows to retry).
class ConnectionServer::Workers final : public httplib::TaskQueue {
 public:
  Workers(ConnectionServer& server, unsigned count) : server_(server), max_(count) {
    evict_fd_ = ::eventfd(0, EFD_SEMAPHORE | EFD_NONBLOCK | EFD_CLOEXEC);
    for (unsigned i = 0; i < count; ++i) threads_.emplace_back([this] { work(); });
  }
  ~Workers() override {
    server_.workers_ = nullptr;
    ::close(evict_fd_);
  }

  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    cv_.notify_all();
    for (auto& t : threads_) t.join();
  }

  std::pair<std::size_t, std::size_t> open_and_idle() {
    std::lock_guard<std::mutex> lock(mutex_);
    return {busy_ + queue_.size(), idle_};
  }

  // Takes the socket if a worker is free or an idle connection can be closed for it.
  bool submit(int sock) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return false;
    if (busy_ + queue_.size() >= max_) {
      if (idle_ <= evictions_) return false;
      ++evictions_;
      std::uint64_t one = 1;
      [[maybe_unused]] ssize_t n = ::write(evict_fd_, &one, sizeof one);
    }
    queue_.push_back(sock);
    cv_.notify_one();
    return true;
  }

  // Waits until the socket has input (true), or the wait is over: timeout, eviction (when
  // `idle`), or the server stopping (then only kDrainWindow more).
  bool wait_for_input(int sock, Clock::duration timeout, bool idle) {
    auto until = Clock::now() + timeout;
    bool stopping = false;
    if (idle) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++idle_;
    }
    for (;;) {
      if (!stopping && server_.stopping()) {
        stopping = true;
        until = std::min(until, Clock::now() + kDrainWindow);
      }
      if (Clock::now() >= until) return leave_idle(idle, false);
      pollfd p[2] = {{sock, POLLIN, 0}, {evict_fd_, POLLIN, 0}};
      int r = ::poll(p, idle ? 2 : 1, std::min(millis_until(until), 50));
      if (r < 0 && errno != EINTR) return leave_idle(idle, false);
      if (p[0].revents) return leave_idle(idle, true);
      std::uint64_t token = 0;
      if (idle && p[1].revents && ::read(evict_fd_, &token, sizeof token) == sizeof token) {
        std::lock_guard<std::mutex> lock(mutex_);
        --idle_;
        --evictions_;
        ++server_.evicted_;
        return false;
      }
    }
  }

 private:
  bool leave_idle(bool idle, bool input) {
    if (!idle) return input;
    std::lock_guard<std::mutex> lock(mutex_);
    --idle_;
    // An eviction counted on this worker: take its token back, or a later idle one would go.
    std::uint64_t token = 0;
    if (evictions_ > idle_ && ::read(evict_fd_, &token, sizeof token) == sizeof token) --evictions_;
    return input;
  }
  void work() {
    for (;;) {
      int sock;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
        if (queue_.empty()) return;
        sock = queue_.front();
        queue_.pop_front();
        ++busy_;
      }
      server_.serve(sock);
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
    }
  }

  ConnectionServer& server_;
  const std::size_t max_;
  int evict_fd_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<int> queue_;
  std::size_t busy_ = 0, idle_ = 0, evictions_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

ConnectionServer::ConnectionServer(ConnectionLimits limits) : limits_(limits), lingerer_(std::make_unique<Lingerer>()) {
  new_task_queue = [this] {
    auto* w = new Workers(*this, limits_.max_connections);
    workers_ = w;
    return w;
  };
  set_keep_alive_timeout(limits_.keep_alive_timeout_s);
  set_keep_alive_max_count(limits_.keep_alive_max);
  set_read_timeout(limits_.read_timeout_s, 0);
  set_write_timeout(limits_.write_timeout_s, 0);
}

ConnectionServer::~ConnectionServer() = default;

ConnectionServer::Counts ConnectionServer::counts() const {
  Counts c;
  if (Workers* w = workers_; w && is_running()) std::tie(c.open, c.idle) = w->open_and_idle();
  c.refused = refused_;
  c.evicted = evicted_;
  return c;
}

bool ConnectionServer::stopping() const { return draining_ || svr_sock_ == INVALID_SOCKET; }

bool ConnectionServer::process_and_close_socket(socket_t sock) {
  if (Workers* w = workers_; w && w->submit(sock)) return true;
  refuse(sock);
  return false;
}

void ConnectionServer::refuse(int sock) {
  ++refused_;
  if (unanswered_) {
    const std::string reply = unanswered_(503);
    [[maybe_unused]] ssize_t n = ::send(sock, reply.data(), reply.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  }
  lingerer_->add(sock);
}

void ConnectionServer::serve(int sock) {
  Connection conn;
  conn.sock_ = sock;
  this_connection = &conn;
  ConnectionStream stream(sock, conn, limits_);
  Workers& workers = *workers_.load();  // alive: this runs on one of its threads
  const auto keep_alive = std::chrono::seconds(limits_.keep_alive_timeout_s);
  for (unsigned served = 0; served < limits_.keep_alive_max; ++served) {
    if (!stream.buffered() &&
        !workers.wait_for_input(sock, stopping() ? Clock::duration(kDrainWindow) : keep_alive, served > 0))
      break;
    conn = Connection{};
    conn.sock_ = sock;
    conn.buffered_ = stream.buffered();
    conn.held_total_ = &reply_bytes_;
    conn.held_limit_ = limits_.max_reply_memory;
    stream.begin_request();
    if (request_start_) request_start_();
    bool last = served + 1 == limits_.keep_alive_max || stopping();
    bool client_said_close = false;
    bool head_read = false;
    bool written = process_request(stream, last, client_said_close, [&](httplib::Request& req) {
      head_read = true;
      stream.end_head(req.has_header("Transfer-Encoding"));
      req.ranges.clear();  // a Range header must not multiply a small reply
    });
    reply_bytes_ -= conn.held_;  // the reply is written (or given up): its body is freed
    conn.held_ = 0;
    // httplib gives up without a word when the request line itself does not arrive in time.
    if (!written && !head_read && conn.timed_out() && !conn.write_failed_ && unanswered_)
      stream.write_all(unanswered_(408));
    if (!written || client_said_close || conn.closing() || stream.at_eof()) break;
  }
  this_connection = nullptr;
  lingerer_->add(sock);
}

}  // namespace cbt::server
