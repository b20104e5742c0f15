// A hostile client against the real server, over raw sockets: every reproducer of the
// hostile-clients issue (malformed bytes, framing, pipelining, slow and idle connections,
// shutdown with kept connections, clients that leave) with what the server must do instead.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>
#include <zlib.h>

#include <fstream>
#include <future>
#include <regex>
#include <sstream>

#include <spdlog/sinks/base_sink.h>

#include "api/openapi.hpp"
#include "tests/raw_client.hpp"
#include "tests/server_support.hpp"

namespace cbt::test {
namespace {

using Clock = std::chrono::steady_clock;

const std::string kLivez = "GET /livez HTTP/1.1\r\nHost: t\r\n\r\n";
const std::string kHidden = "GET /version HTTP/1.1\r\nHost: t\r\n\r\n";

std::string post(const std::string& path, const std::string& body, const std::string& headers = "") {
  return "POST " + path +
         " HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
         "\r\n" + headers + "\r\n" + body;
}

std::string metrics_of(const Running& s) { return s.client().Get("/metrics")->body; }

// A sink whose text is read under the lock its writers take: the access line of a request is
// written after its reply is sent, on a worker thread.
class CaptureSink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  std::string text() {
    std::lock_guard<std::mutex> lock(mutex_);
    return out_;
  }

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    spdlog::memory_buf_t formatted;
    formatter_->format(msg, formatted);
    out_.append(formatted.data(), formatted.size());
  }
  void flush_() override {}

 private:
  std::string out_;
};

// The default logger, captured for one test, in the server's format.
class CapturedLog {
 public:
  explicit CapturedLog(const std::string& format) {
    previous_ = spdlog::default_logger();
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("captured", sink_));
    server::ServeConfig c;
    c.log_format = format;
    server::configure_logging(c);
  }
  ~CapturedLog() {
    spdlog::set_default_logger(previous_);
    server::ServeConfig c;
    server::configure_logging(c);
  }
  std::vector<std::string> lines() const {
    std::vector<std::string> out;
    std::istringstream in(sink_->text());
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }
  // The lines once `n` of them contain `part` (or after 10 s).
  std::vector<std::string> lines_when(std::size_t n, const std::string& part) const {
    for (int i = 0; i < 1000; ++i) {
      std::vector<std::string> all = lines();
      if (static_cast<std::size_t>(std::count_if(
              all.begin(), all.end(), [&](const std::string& l) { return l.find(part) != std::string::npos; })) >= n)
        return all;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return lines();
  }

 private:
  std::shared_ptr<CaptureSink> sink_ = std::make_shared<CaptureSink>();
  std::shared_ptr<spdlog::logger> previous_;
};

TEST(Hostile, JsonLogsSurviveInvalidUtf8AndNewlinesInPaths) {
  CapturedLog log("json");
  Running s;
  spdlog::set_level(spdlog::level::info);  // Running lowers it to warn
  for (const char* path : {"/%ff", "/%c3", "/a%0ab", "/%22%7d"}) {
    Raw c(s.port());
    ASSERT_TRUE(c.send(std::string("GET ") + path + " HTTP/1.1\r\nHost: t\r\nConnection: close\r\n\r\n"));
    EXPECT_EQ(statuses(c.read()), std::vector<int>{404}) << path;
  }
  EXPECT_EQ(s.client().Get("/livez")->status, 200);  // still serving
  std::vector<std::string> access;
  for (const std::string& l : log.lines_when(5, "\"access\"")) {  // the four paths and /livez
    auto j = nlohmann::json::parse(l, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << l;
    if (j["msg"] == "access" && j["path"] != "/livez") access.push_back(j["path"]);
  }
  ASSERT_EQ(access.size(), 4u);
  EXPECT_EQ(access[0], "/\xef\xbf\xbd");  // U+FFFD for the invalid byte
  EXPECT_EQ(access[2], "/a\nb");
}

TEST(Hostile, TextLogsCannotBeForgedByANewlineInThePath) {
  CapturedLog log("text");
  Running s;
  spdlog::set_level(spdlog::level::info);
  Raw c(s.port());
  ASSERT_TRUE(
      c.send("GET /x%0a2026-01-01T00:00:00.000+00:00%20info%20access%20status=200 HTTP/1.1\r\nHost: t\r\n"
             "Connection: close\r\n\r\n"));
  EXPECT_EQ(statuses(c.read()), std::vector<int>{404});
  int forged = 0, escaped = 0;
  for (const std::string& l : log.lines_when(1, " access ")) {
    forged += l.rfind("2026-01-01", 0) == 0;
    escaped += l.find(" access ") != std::string::npos && l.find("path=\"/x\\n2026-01-01") != std::string::npos;
  }
  EXPECT_EQ(forged, 0);
  EXPECT_EQ(escaped, 1);
}

TEST(Hostile, PipelinedRequestsAreAllAnsweredInOrder) {
  Running s;
  Raw c(s.port());
  std::string burst;
  for (int i = 0; i < 5; ++i) burst += kLivez;
  burst += kHidden;
  ASSERT_TRUE(c.send(burst));
  std::string replies = c.read(std::chrono::milliseconds(500));
  EXPECT_EQ(statuses(replies), std::vector<int>(6, 200));
  EXPECT_NE(replies.rfind("\"version\""), std::string::npos);
}

// A body the server did not read must never be parsed as a request of its own.
TEST(Hostile, AnUnreadBodyIsNeverTakenForTheNextRequest) {
  server::ServeConfig config;
  config.limits.max_body_bytes = 4096;
  Running s(config);
  {
    Raw c(s.port());
    ASSERT_TRUE(c.send("POST /requirements HTTP/1.1\r\nHost: t\r\nContent-Type: text/plain\r\nContent-Length: " +
                       std::to_string(kHidden.size()) + "\r\n\r\n" + kHidden));
    std::string r = c.read();
    EXPECT_EQ(statuses(r), std::vector<int>{415});
    EXPECT_NE(r.find("Connection: close"), std::string::npos);
    EXPECT_TRUE(c.closed());
  }
  {
    Raw c(s.port());
    ASSERT_TRUE(c.send("POST /requirements HTTP/1.1\r\nHost: t\r\nContent-Length: 9999\r\n\r\n" + kHidden));
    EXPECT_EQ(statuses(c.read()), std::vector<int>{413});
    EXPECT_TRUE(c.closed());
  }
  {
    Raw c(s.port());  // a POST without any length: what follows cannot be a body
    ASSERT_TRUE(c.send("POST /validate HTTP/1.1\r\nHost: t\r\n\r\n" + kHidden));
    EXPECT_EQ(statuses(c.read()), std::vector<int>{411});
    EXPECT_TRUE(c.closed());
  }
}

TEST(Hostile, AmbiguousFramingIsRefusedAndTheConnectionClosed) {
  Running s;
  const std::vector<std::pair<std::string, int>> cases = {
      {"Content-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n", 400},
      {"Content-Length: 2\r\nContent-Length: 40\r\n\r\n{}", 400},
      {"Content-Length: 2\r\nContent-Length: 2\r\n\r\n{}", 400},
      {"Content-Length: +2\r\n\r\n{}", 400},
      {"Transfer-Encoding: gzip, chunked\r\n\r\n0\r\n\r\n", 501},
      // the head as sent, not as httplib reads it: values are never percent-decoded, a space
      // before a colon is no field name, nor a folded line
      {"Content-Length: %32\r\n\r\n{}", 400},
      {"Content-Length: 2 2\r\n\r\n{}", 400},
      {"Content-Length : 2\r\n\r\n{}", 400},
      {"Transfer-Encoding : chunked\r\nContent-Length: 2\r\n\r\n{}", 400},
      {"Transfer-Encoding: %63hunked\r\n\r\n2\r\n{}\r\n0\r\n\r\n", 501},
      {"X-Note: a\r\n folded\r\nContent-Length: 2\r\n\r\n{}", 400},
      {"Bad Name: x\r\nContent-Length: 2\r\n\r\n{}", 400},
      {"Expect: fancy\r\nContent-Length: 2\r\n\r\n{}", 417},
      // chunk sizes are hex digits, each chunk's data exactly that long and followed by CRLF
      {"Transfer-Encoding: chunked\r\n\r\n0x2\r\n{}\r\n0\r\n\r\n", 400},
      {"Transfer-Encoding: chunked\r\n\r\n+2\r\n{}\r\n0\r\n\r\n", 400},
      {"Transfer-Encoding: chunked\r\n\r\n-2\r\n{}\r\n0\r\n\r\n", 400},
      {"Transfer-Encoding: chunked\r\n\r\n2zz\r\n{}\r\n0\r\n\r\n", 400},
      {"Transfer-Encoding: chunked\r\n\r\n 2\r\n{}\r\n0\r\n\r\n", 400},
      {"Transfer-Encoding: chunked\r\n\r\n2\n{}\r\n0\r\n\r\n", 400},
      {"Transfer-Encoding: chunked\r\n\r\n2\r\n{}0\r\n\r\n", 400},
      {"Transfer-Encoding: chunked\r\n\r\n1\r\n{}\r\n0\r\n\r\n", 400},
      {"Transfer-Encoding: chunked\r\n\r\n2\r\n{}\r\n0\r\nX-Trailer: 1\r\n\r\n", 400},
  };
  for (const auto& [rest, status] : cases) {
    Raw c(s.port());
    ASSERT_TRUE(c.send("POST /validate HTTP/1.1\r\nHost: t\r\n" + rest + kHidden));
    EXPECT_EQ(statuses(c.read()), std::vector<int>{status}) << rest;
    EXPECT_TRUE(c.closed()) << rest;
  }
}

// The strict chunked framing still takes what RFC 9112 allows: upper- and lower-case hex,
// leading zeros, chunk extensions, several chunks; pipelined after it, the next request.
TEST(Hostile, WellFramedChunkedBodiesAreRead) {
  Running s;
  const std::string doc = R"({"tree": {"type": "condition", "condition": "x"}})";
  for (const std::string& chunks :
       {"31\r\n" + doc + "\r\n0\r\n\r\n", "0031;name=value\r\n" + doc + "\r\n0\r\n\r\n",
        "a\r\n" + doc.substr(0, 10) + "\r\n27\r\n" + doc.substr(10) + "\r\n000\r\n\r\n",
        "A\r\n" + doc.substr(0, 10) + "\r\n27 ; x\r\n" + doc.substr(10) + "\r\n0\r\n\r\n"}) {
    ASSERT_EQ(doc.size(), 0x31u);
    Raw c(s.port());
    ASSERT_TRUE(c.send("POST /validate HTTP/1.1\r\nHost: t\r\nTransfer-Encoding: chunked\r\n\r\n" + chunks + kHidden));
    EXPECT_EQ(statuses(c.replies(2)), (std::vector<int>{200, 200})) << chunks;
  }
}

// Expect: 100-continue: the 100 only when the body will be read; a body its head already
// refuses (413 by its length, 415 by its type or coding, 411 without a length) is answered at
// once, without a 100, and the connection closes.
TEST(Hostile, OneHundredContinueOnlyForABodyThatWillBeRead) {
  Running s;
  const std::string doc = paper();
  const std::string head = "POST /requirements HTTP/1.1\r\nHost: t\r\nExpect: 100-continue\r\n";
  {
    Raw c(s.port());
    ASSERT_TRUE(
        c.send(head + "Content-Type: application/json\r\nContent-Length: " + std::to_string(doc.size()) + "\r\n\r\n"));
    const std::string first = c.replies(1, std::chrono::milliseconds(3000));
    EXPECT_EQ(first.rfind("HTTP/1.1 100 Continue\r\n\r\n", 0), 0u) << first;
    ASSERT_TRUE(c.send(doc));
    EXPECT_EQ(statuses(first + c.replies(1)), (std::vector<int>{100, 200}));
  }
  for (const auto& [fields, status] : std::vector<std::pair<std::string, int>>{
           {"Content-Type: application/json\r\nContent-Length: 99999999\r\n", 413},
           {"Content-Type: text/plain\r\nContent-Length: 5\r\n", 415},
           {"Content-Type: application/json\r\nContent-Encoding: br\r\nContent-Length: 5\r\n", 415},
           {"Content-Type: application/json\r\n", 411},
           {"Content-Type: application/json\r\nContent-Length : 5\r\n", 400}}) {
    Raw c(s.port());
    ASSERT_TRUE(c.send(head + fields + "\r\n"));
    const std::string all = c.read(std::chrono::milliseconds(1000));
    EXPECT_EQ(statuses(all), std::vector<int>{status}) << fields << all;
    EXPECT_TRUE(c.closed()) << fields;
  }
}

TEST(Hostile, AShortBodyIsNotSolved) {
  server::ServeConfig config;
  config.read_timeout_s = 1;
  Running s(config);
  {
    Raw c(s.port());  // the client gives up: the body ends early
    ASSERT_TRUE(c.send("POST /requirements HTTP/1.1\r\nHost: t\r\nContent-Length: 100\r\n\r\n{\"tree\": 1}"));
    c.shutdown_write();
    std::string r = c.read();
    EXPECT_EQ(statuses(r), std::vector<int>{400});
    EXPECT_NE(r.find("the body ended before its announced length"), std::string::npos) << r;
  }
  {
    Raw c(s.port());  // the client waits: the rest never comes
    auto started = Clock::now();
    ASSERT_TRUE(c.send("POST /requirements HTTP/1.1\r\nHost: t\r\nContent-Length: 100\r\n\r\n{\"tree\": 1}"));
    std::string r = c.read(std::chrono::milliseconds(5000));
    EXPECT_EQ(statuses(r), std::vector<int>{408});
    EXPECT_TRUE(c.closed());
    EXPECT_LT(Clock::now() - started, std::chrono::seconds(4));
  }
  EXPECT_EQ(metrics_of(s).find("route=\"/requirements\",status=\"200\""), std::string::npos);
}

TEST(Hostile, HeadersHaveASizeLimitAndADeadline) {
  server::ServeConfig config;
  config.header_timeout_s = 1;
  config.max_header_bytes = 16384;
  Running s(config);
  {
    Raw c(s.port());
    std::string flood = "GET /livez HTTP/1.1\r\nHost: t\r\n";
    for (int i = 0; i < 64; ++i) flood += "X-Pad: " + std::string(8000, 'a') + "\r\n";
    c.send(flood + "\r\n");
    EXPECT_EQ(statuses(c.read()), std::vector<int>{431});
  }
  {
    Raw c(s.port());  // slowloris: a header byte every 200 ms never finishes within 1 s
    auto started = Clock::now();
    std::string head = "GET /livez HTTP/1.1\r\nHost: t\r\nX-Slow: ";
    std::string got;
    for (int i = 0; i < 20 && got.empty(); ++i) {
      c.send(head.substr(0, 1));
      head.erase(0, 1);
      if (head.empty()) head = "a";
      got = c.read(std::chrono::milliseconds(200));
    }
    EXPECT_EQ(statuses(got), std::vector<int>{408});
    EXPECT_LT(Clock::now() - started, std::chrono::milliseconds(2500));
  }
}

TEST(Hostile, RangeHeadersDoNotMultiplyAReply) {
  Running s;
  Raw c(s.port());
  std::string ranges = "bytes=0-0";
  for (int i = 1; i < 200; ++i) ranges += "," + std::to_string(i) + "-" + std::to_string(i);
  ASSERT_TRUE(c.send("GET /openapi.json HTTP/1.1\r\nHost: t\r\nRange: " + ranges + "\r\nConnection: close\r\n\r\n"));
  std::string r = c.read();
  EXPECT_EQ(statuses(r), std::vector<int>{200});
  EXPECT_EQ(r.find("multipart/byteranges"), std::string::npos);
  EXPECT_LT(r.size(), api::openapi_document().size() + 1024);
}

// An error httplib raises before routing is logged and counted as itself, not with the id,
// route and duration of the request before it on the same thread.
TEST(Hostile, ErrorsBeforeRoutingAreCountedAsThemselves) {
  Running s;
  Raw c(s.port());
  ASSERT_TRUE(c.send(post("/validate", paper())));
  std::string first = c.read(std::chrono::milliseconds(300));
  ASSERT_EQ(statuses(first), std::vector<int>{200});
  ASSERT_TRUE(c.send("BREW /pot HTCPCP/1.0\r\n\r\n"));
  std::string second = c.read();
  EXPECT_EQ(statuses(second), std::vector<int>{400});
  auto id = [](const std::string& r) { return r.substr(r.find("X-Request-Id: ") + 14, 16); };
  EXPECT_NE(id(first), id(second));
  std::string m = metrics_of(s);
  EXPECT_NE(m.find("cbtreq_requests_total{route=\"other\",status=\"400\"} 1"), std::string::npos) << m;
  EXPECT_EQ(m.find("cbtreq_requests_total{route=\"/validate\",status=\"400\"}"), std::string::npos) << m;
}

TEST(Hostile, MediaTypesAreCaseInsensitive) {
  Running s;
  for (const char* type : {"Application/JSON", "APPLICATION/JSON; charset=UTF-8", "application/problem+JSON"}) {
    auto r = s.client().Post("/validate", paper(), type);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << type;
  }
}

// `text` compressed as a gzip member (gzip) or a zlib stream (deflate, as RFC 9110 means it).
std::string compressed(const std::string& text, bool gzip) {
  z_stream z{};
  deflateInit2(&z, Z_BEST_COMPRESSION, Z_DEFLATED, gzip ? 16 + MAX_WBITS : MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, static_cast<uLong>(text.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// The request body's Content-Encoding: gzip (x-gzip) and deflate are decoded in any case and
// with identity entries beside them; a coding not decoded, or two layers, is a 415, never read
// as identity; a stream that is not one, ends early or has bytes after its end is a 400; what
// it decodes to is held to the body limit (a 50 MB body in 50 KB is a 413). Every refusal
// closes the connection, as the body was not read as sent.
TEST(Hostile, ContentEncodingIsDecodedOrRefused) {
  Running s;
  const std::string doc = paper();
  std::string plain = s.client().Post("/requirements", doc, "application/json")->body;
  plain = plain.substr(0, plain.find("\"stats\""));  // the answer, without its times
  auto exchange = [&](const std::string& coding, const std::string& body, bool chunked = false) {
    Raw c(s.port());
    std::string head = "POST /requirements HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n";
    if (!coding.empty()) head += "Content-Encoding: " + coding + "\r\n";
    std::string framed;
    if (chunked) {
      char size[32];
      std::snprintf(size, sizeof size, "%zx", body.size());
      framed = head + "Transfer-Encoding: chunked\r\n\r\n" + size + "\r\n" + body + "\r\n0\r\n\r\n";
    } else {
      framed = head + "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
    }
    EXPECT_TRUE(c.send(framed + kHidden));
    const std::string reply = c.replies(2);
    return std::make_pair(reply, c.closed());
  };
  const std::string gz = compressed(doc, true), zl = compressed(doc, false);
  for (const auto& [coding, body] : std::vector<std::pair<std::string, std::string>>{{"gzip", gz},
                                                                                     {"GZIP", gz},
                                                                                     {"Gzip", gz},
                                                                                     {"x-gzip", gz},
                                                                                     {"gzip, identity", gz},
                                                                                     {"identity,GZip", gz},
                                                                                     {"deflate", zl},
                                                                                     {"DEFLATE", zl},
                                                                                     {"identity", doc},
                                                                                     {"IDENTITY", doc}}) {
    for (bool chunked : {false, true}) {
      const auto [reply, closed] = exchange(coding, body, chunked);
      EXPECT_EQ(statuses(reply), (std::vector<int>{200, 200})) << coding << reply;
      EXPECT_NE(reply.find(plain), std::string::npos) << coding;
    }
  }
  for (const char* coding : {"br", "compress", "zstd", "gzip, gzip", "gzip, deflate", "x-unknown", "gzip;q=1"}) {
    const auto [reply, closed] = exchange(coding, gz);
    EXPECT_EQ(statuses(reply), std::vector<int>{415}) << coding << reply;
    EXPECT_NE(reply.find("Content-Encoding"), std::string::npos) << reply;
    EXPECT_TRUE(closed) << coding;
  }
  for (const auto& [what, body] : std::vector<std::pair<std::string, std::string>>{
           {"ends before its compressed stream does", gz.substr(0, gz.size() - 12)},
           {"bytes follow the end of the compressed stream", gz + "junk"},
           {"cannot be decoded", doc}}) {
    const auto [reply, closed] = exchange("gzip", body);
    EXPECT_EQ(statuses(reply), std::vector<int>{400}) << what << reply;
    EXPECT_NE(reply.find(what), std::string::npos) << reply;
    EXPECT_TRUE(closed) << what;
  }
  const std::string bomb = compressed(std::string(50u << 20, ' '), true);
  ASSERT_LT(bomb.size(), 100'000u);
  for (bool chunked : {false, true}) {
    const auto [reply, closed] = exchange("gzip", bomb, chunked);
    EXPECT_EQ(statuses(reply), std::vector<int>{413}) << reply;
    EXPECT_TRUE(closed);
  }
}

// How much more memory the sanitizers' builds take for the same work (ASan's redzones and its
// quarantine of freed blocks, TSan's shadow memory): the bounds below are for what the work
// builds, which the faults these tests reproduce made gigabytes.
constexpr std::uint64_t kRssFactor = test::kSlowdown == 50 ? 8 : test::kSlowdown == 10 ? 4 : 1;

// The peak resident memory of this process so far, in bytes (VmHWM).
std::uint64_t peak_rss() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stoull(line.substr(6)) * 1024;
  return 0;
}

// Trees whose answers grow with nodes x depth: a deep chain of subtrees used many times (80 KB
// of XML), and a JSON chain with many leaves at its bottom. Their node pointers alone pass the
// reply limit, so /validate, /requirements with explain and /check refuse them at once (422)
// instead of building replies of hundreds of MB; a tree under that limit whose /validate reply
// would still pass it (indentation grows with depth too) is refused before the reply is built,
// and any other reply past the limit is refused as it is.
TEST(Hostile, RepliesAreBoundedBeforeTheyAreBuilt) {
  Running s;
  // 900 subtrees, each an Inverter over the next: a chain 900 deep, used 100 times by Main
  std::string xml = R"(<root BTCPP_format="4" main_tree_to_execute="Main">)";
  for (int i = 0; i < 900; ++i)
    xml += "<BehaviorTree ID=\"D" + std::to_string(i) + "\"><Inverter><SubTree ID=\"D" + std::to_string(i + 1) +
           "\"/></Inverter></BehaviorTree>";
  xml += R"(<BehaviorTree ID="D900"><AlwaysSuccess/></BehaviorTree><BehaviorTree ID="Main"><Sequence>)";
  for (int i = 0; i < 100; ++i) xml += R"(<SubTree ID="D0"/>)";
  xml += "</Sequence></BehaviorTree></root>";
  std::string deep = R"({"tree": )";
  for (int i = 0; i < 999; ++i) deep += R"({"type": "sequence", "children": [)";
  for (int i = 0; i < 5'000; ++i) deep += std::string(i ? "," : "") + R"({"type": "condition", "condition": "x"})";
  for (int i = 0; i < 999; ++i) deep += "]}";
  deep += "}";
  ASSERT_LT(xml.size() + deep.size(), 400'000u);  // each well within the body limit
  const std::uint64_t before = peak_rss();
  for (const char* path : {"/validate", "/requirements?explain=true", "/check"}) {
    for (const auto& [body, type] : {std::pair{xml, "application/xml"}, std::pair{deep, "application/json"}}) {
      std::string sent = body;
      if (std::string_view(path) == "/check" && sent.front() == '{')
        sent.insert(1, R"("initial_state": {"x": true}, )");
      auto r = s.client().Post(path, sent, type);
      ASSERT_TRUE(r) << path;
      EXPECT_EQ(r->status, 422) << path << " " << type << "\n" << r->body.substr(0, 400);
      EXPECT_LT(r->body.size(), 10'000u) << path;
      const bool said = r->body.find("node pointers take") != std::string::npos ||
                        r->body.find("the reply would be") != std::string::npos;
      EXPECT_TRUE(said) << path << " " << type << r->body.substr(0, 400);
    }
  }
  EXPECT_LT(peak_rss() - before, kRssFactor * (300u << 20)) << "the refusals grew the process by more than 300 MB";

  // under the pointer limit, over the limit of /validate's reply: measured before it is built
  server::ServeConfig small;
  small.limits.max_reply_bytes = 200'000;
  Running t(small);
  std::string medium = R"({"tree": )";
  for (int i = 0; i < 150; ++i) medium += R"({"type": "sequence", "children": [)";
  for (int i = 0; i < 40; ++i) medium += std::string(i ? "," : "") + R"({"type": "condition", "condition": "x"})";
  for (int i = 0; i < 150; ++i) medium += "]}";
  medium += "}";
  auto v = t.client().Post("/validate", medium, "application/json");
  ASSERT_TRUE(v);
  EXPECT_EQ(v->status, 422) << v->body.substr(0, 400);
  EXPECT_NE(v->body.find("the reply would be"), std::string::npos) << v->body.substr(0, 400);
  // the paper's explained answer under a limit of 1,024 bytes
  server::ServeConfig tiny;
  tiny.limits.max_reply_bytes = 1'024;
  Running u(tiny);
  auto e = u.client().Post("/requirements?explain=true", paper(), "application/json");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->status, 422) << e->body;
  EXPECT_NE(e->body.find("more than the reply limit of 1024 bytes"), std::string::npos) << e->body;
  EXPECT_EQ(u.client().Post("/requirements", paper(), "application/json")->status, 200);
}

// Runs that name a node with a 900,000-character name hundreds of times: the witnesses and the
// check are measured before they are rendered, a 422 instead of a reply of hundreds of MB.
TEST(Hostile, RunsAreMeasuredBeforeTheyAreRendered) {
  Running s;
  // a sequence of 8 fallbacks (a_i | !a_i): R is true, and its one cube has 256 runs, which
  // the check of the empty state lists too
  std::string doc = R"({"tree": {"type": "sequence", "name": ")" + std::string(900'000, 'n') + R"(", "children": [)";
  for (int i = 0; i < 8; ++i)
    doc += std::string(i ? "," : "") + R"({"type": "fallback", "children": [{"type": "condition", "condition": "a)" +
           std::to_string(i) + R"("}, {"type": "condition", "condition": "!a)" + std::to_string(i) + "\"}]}";
  doc += R"(]}, "options": {"semantics": "execution", "max_witnesses": 1000})";
  const std::uint64_t before = peak_rss();
  for (const auto& [path, body] :
       {std::pair{"/requirements?explain=true", doc + "}"}, std::pair{"/check", doc + R"(, "initial_state": {}})"},
        std::pair{"/requirements", doc + R"(, "initial_state": {}})"}}) {
    auto r = s.client().Post(path, body, "application/json");
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 422) << path << r->body.substr(0, 300);
    EXPECT_NE(r->body.find("the reply would be"), std::string::npos) << path << r->body.substr(0, 300);
  }
  EXPECT_LT(peak_rss() - before, kRssFactor * (150u << 20)) << "the refusals grew the process by more than 150 MB";
  // the same runs with a short name are answered
  std::string small = doc;
  small.replace(small.find(std::string(900'000, 'n')), 900'000, "root");
  auto ok = s.client().Post("/requirements?explain=true", small + "}", "application/json");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200) << ok->body.substr(0, 300);
}

// A /validate reply of about 16 MB from 2 KB of XML: 5,000 leaves (the horizon), each under 9
// inverters, through two levels of subtrees.
std::string wide_xml() {
  std::string xml = R"(<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree ID="Leaf">)";
  for (int i = 0; i < 9; ++i) xml += "<Inverter>";
  xml += "<AlwaysSuccess/>";
  for (int i = 0; i < 9; ++i) xml += "</Inverter>";
  xml += R"(</BehaviorTree><BehaviorTree ID="Block"><Sequence>)";
  for (int i = 0; i < 50; ++i) xml += R"(<SubTree ID="Leaf"/>)";
  xml += R"(</Sequence></BehaviorTree><BehaviorTree ID="Main"><Sequence>)";
  for (int i = 0; i < 100; ++i) xml += R"(<SubTree ID="Block"/>)";
  return xml + "</Sequence></BehaviorTree></root>";
}

// Clients that read their replies slowly, or not at all: each reply has one deadline
// (--reply-timeout-s) however it is read, after which the connection closes and its worker is
// free; and the bodies held for clients are bounded together (--max-reply-memory-bytes), a
// reply past the bound a 503 at once.
TEST(Hostile, SlowReadersHoldAWorkerForTheReplyDeadlineAtMost) {
  server::ServeConfig config;
  config.http_threads = 4;
  config.reply_timeout_s = 1;
  Running s(config);
  const std::string xml = wide_xml();
  const std::string request =
      "POST /validate HTTP/1.1\r\nHost: t\r\nContent-Type: application/xml\r\nContent-Length: " +
      std::to_string(xml.size()) + "\r\n\r\n" + xml;
  s.wait_until_connections_idle();  // the four readers take every worker
  std::vector<std::unique_ptr<Raw>> readers;
  for (int i = 0; i < 4; ++i) {
    readers.push_back(std::make_unique<Raw>(s.port()));
    ASSERT_TRUE(readers.back()->send(request));
  }
  // the four never read: once their replies began and their deadline is past, their workers
  // serve others again
  for (auto& r : readers)
    ASSERT_TRUE(r->readable(std::chrono::duration_cast<std::chrono::milliseconds>(test::kTestBudget)));
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  Raw probe(s.port());
  ASSERT_TRUE(probe.send(kLivez));
  EXPECT_EQ(statuses(probe.replies(1)), std::vector<int>{200});
  for (auto& r : readers) {  // each got part of its reply, then the connection closed
    const std::string got = r->read(std::chrono::milliseconds(500));
    EXPECT_LT(got.size(), 15u << 20);
    EXPECT_EQ(got.rfind("HTTP/1.1 200 OK", 0), 0u) << got.size() << " bytes: " << got.substr(0, 400);
  }

  server::ServeConfig held;
  held.max_reply_memory_bytes = 1u << 20;
  Running t(held);
  auto big = t.client().Post("/validate", xml, "application/xml");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 503) << big->body.substr(0, 300);
  EXPECT_NE(big->body.find("the replies waiting for their clients"), std::string::npos) << big->body.substr(0, 300);
  EXPECT_EQ(big->get_header_value("Retry-After"), "1");
  EXPECT_EQ(t.client().Post("/validate", paper(), "application/json")->status, 200);  // held bytes were given back
  EXPECT_EQ(t.client().Post("/validate", paper(), "application/json")->status, 200);
}

// Connections beyond the workers: an idle keep-alive connection is closed to make room; when
// every connection is busy, the newcomer gets 503 at once instead of waiting unanswered.
TEST(Hostile, ConnectionsBeyondTheWorkersAreAnsweredAtOnce) {
  server::ServeConfig config;
  config.http_threads = 4;
  config.header_timeout_s = 20;
  config.keep_alive_timeout_s = 30;
  Running s(config);
  std::vector<std::unique_ptr<Raw>> idle;
  for (int i = 0; i < 8; ++i) {  // each served once, then idle on keep-alive
    idle.push_back(std::make_unique<Raw>(s.port()));
    ASSERT_TRUE(idle.back()->send(kLivez));
    EXPECT_EQ(statuses(idle.back()->replies(1)), std::vector<int>{200}) << i;
  }
  auto probe = s.client();
  probe.set_read_timeout(2, 0);
  EXPECT_EQ(probe.Get("/livez")->status, 200);
  s.wait_until_connections_idle();         // the probe's worker, once it has seen the probe close
  std::vector<std::unique_ptr<Raw>> busy;  // mid-header, so not idle: nothing to close
  for (int i = 0; i < 4; ++i) {
    busy.push_back(std::make_unique<Raw>(s.port()));
    busy.back()->send("GET /livez HTTP/1.1\r\n");
  }
  for (int i = 0;
       i < 1000 && s.server().connections() != std::array<std::uint64_t, 4>{4, 0, 0, s.server().connections()[3]}; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(s.server().connections()[0], 4u);
  ASSERT_EQ(s.server().connections()[1], 0u);
  Raw refused(s.port());
  auto started = Clock::now();
  std::string r = refused.read(std::chrono::milliseconds(1000));
  EXPECT_EQ(statuses(r), std::vector<int>{503});
  EXPECT_NE(r.find("too-many-connections"), std::string::npos);
  EXPECT_LT(Clock::now() - started, std::chrono::milliseconds(500));
  EXPECT_EQ(s.server().connections()[2], 1u);  // refused
  EXPECT_GE(s.server().connections()[3], 5u);  // evicted: 4 for the last idle ones, 1 for the probe at least
  busy.clear();
  for (int i = 0; i < 1000 && s.server().connections()[0] != 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(probe.Get("/livez")->status, 200);
}

// SIGTERM with keep-alive clients: the in-flight reply says Connection: close, and a request
// that was sent on a kept connection is answered, not dropped.
TEST(Hostile, DrainingClosesKeptConnectionsWithoutDroppingRequests) {
  const int k = chain_taking(std::chrono::milliseconds(500));
  Running s;
  Raw inflight(s.port());
  ASSERT_TRUE(inflight.send(post("/requirements", chain(k, 600'000))));
  Raw kept(s.port());
  ASSERT_TRUE(kept.send(kLivez));
  // replies(1) returns as the reply arrives; a read until 500 ms of quiet once let a solve of
  // about that length finish before wait_for_solves() looked.
  ASSERT_EQ(statuses(kept.replies(1)), std::vector<int>{200});
  s.wait_for_solves(1);
  s.server().drain();
  ASSERT_TRUE(kept.send(post("/requirements", paper()) + kLivez));
  std::string late = kept.read();
  EXPECT_EQ(statuses(late), (std::vector<int>{503, 200}));
  EXPECT_NE(late.find("shutting-down"), std::string::npos);
  EXPECT_NE(late.find("Connection: close"), std::string::npos);
  std::string reply = inflight.read(std::chrono::milliseconds(60'000));
  EXPECT_EQ(statuses(reply), std::vector<int>{200});
  EXPECT_NE(reply.find("Connection: close"), std::string::npos);
}

// A client that leaves before its answer is written is counted as 499, not as a 200 it never got.
TEST(Hostile, AReplyTheClientLeftBeforeIsNotCountedAsDelivered) {
  const int k = chain_taking(std::chrono::milliseconds(300));
  Running s;
  {
    Raw c(s.port());
    ASSERT_TRUE(c.send(post("/requirements", chain(k, 600'000))));
    s.wait_for_solves(1);
    c.shutdown_write();
  }
  for (int i = 0; i < 600; ++i) {
    if (metrics_of(s).find("status=\"499\"") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::string m = metrics_of(s);
  EXPECT_NE(m.find("cbtreq_requests_total{route=\"/requirements\",status=\"499\"} 1"), std::string::npos) << m;
  EXPECT_EQ(m.find("cbtreq_requests_total{route=\"/requirements\",status=\"200\"}"), std::string::npos) << m;
}

}  // namespace
}  // namespace cbt::test
