// server/framing.hpp on its own: the head read as sent, and the chunked grammar followed across
// any split of the bytes into reads.
#include <gtest/gtest.h>

#include "server/framing.hpp"

namespace cbt::server {
namespace {

TEST(Framing, TheHeadIsReadAsSent) {
  const RawHead h =
      read_head("POST / HTTP/1.1\r\nHost: t\r\nContent-Length:  %35 \r\nX-A:\r\ncontent-length: 7\r\n\r\n");
  EXPECT_TRUE(h.problem.empty()) << h.problem;
  EXPECT_EQ(h.values("Content-Length"), (std::vector<std::string_view>{"%35", "7"}));
  EXPECT_EQ(h.values("X-A"), std::vector<std::string_view>{""});
  for (const char* bad : {"POST / HTTP/1.1\r\nHost : t\r\n\r\n", "POST / HTTP/1.1\r\nHost\r\n\r\n",
                          "POST / HTTP/1.1\r\n: t\r\n\r\n", "POST / HTTP/1.1\r\nA: b\r\n\tc\r\n\r\n",
                          "POST / HTTP/1.1\r\nA(b): c\r\n\r\n", "POST / HTTP/1.1\r\nA: b\x01\r\n\r\n"})
    EXPECT_FALSE(read_head(bad).problem.empty()) << bad;
}

// Every way of cutting `body` into two reads gives the same verdict as one read.
bool frames(const std::string& body, bool& complete) {
  ChunkedFraming whole;
  const bool ok = whole.feed(body);
  complete = whole.complete();
  for (std::size_t cut = 0; cut <= body.size(); ++cut) {
    ChunkedFraming split;
    const bool ok2 = split.feed(body.substr(0, cut)) && split.feed(body.substr(cut));
    EXPECT_EQ(ok2, ok) << "cut at " << cut << " of " << body;
    EXPECT_EQ(split.complete(), complete) << "cut at " << cut;
  }
  return ok;
}

TEST(Framing, ChunkedBodiesFollowRfc9112) {
  bool complete = false;
  for (const std::string good :
       {"5\r\nhello\r\n0\r\n\r\n", "A\r\n0123456789\r\n0\r\n\r\n", "00a;x=\"y\"\r\n0123456789\r\n0\r\n\r\n",
        "1\r\na\r\n1 ;e\r\nb\r\n0\r\nTrailer: x\r\n\r\n", "0\r\n\r\n"}) {
    EXPECT_TRUE(frames(good, complete)) << good;
    EXPECT_TRUE(complete) << good;
  }
  EXPECT_TRUE(frames("5\r\nhel", complete));  // not yet complete, not yet wrong
  EXPECT_FALSE(complete);
  for (const std::string bad : {"0x5\r\nhello\r\n0\r\n\r\n", "+5\r\nhello\r\n0\r\n\r\n", "5zz\r\nhello\r\n0\r\n\r\n",
                                "5\nhello\r\n0\r\n\r\n", "5\r\nhelloX\r\n0\r\n\r\n", "5\r\nhello0\r\n\r\n",
                                " 5\r\nhello\r\n0\r\n\r\n", "\r\n", "1000000000000000\r\n", "0\r\n\r\nX"})
    EXPECT_FALSE(frames(bad, complete)) << bad;
}

}  // namespace
}  // namespace cbt::server
