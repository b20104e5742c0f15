// The result cache on its own: least recently used out first, bounded by bytes, counted.
#include <gtest/gtest.h>

#include "server/cache.hpp"

namespace cbt::server {
namespace {

TEST(ResultCache, EvictsLeastRecentlyUsedToStayWithinItsBytes) {
  ResultCache c(30);  // each entry below costs 1 (key) + 9 (body) = 10 bytes
  c.insert("a", {"aaaaaaaaa", 1});
  c.insert("b", {"bbbbbbbbb", 2});
  c.insert("c", {"ccccccccc", 3});
  EXPECT_EQ(c.counts().bytes, 30u);
  ASSERT_TRUE(c.find("a"));  // a is now the most recent; b the least
  c.insert("d", {"ddddddddd", 4});
  EXPECT_FALSE(c.find("b"));
  auto a = c.find("a");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->body, "aaaaaaaaa");
  EXPECT_EQ(a->cubes, 1);
  EXPECT_TRUE(c.find("c"));
  EXPECT_TRUE(c.find("d"));
  ResultCache::Counts n = c.counts();
  EXPECT_EQ(n.entries, 3u);
  EXPECT_EQ(n.bytes, 30u);
  EXPECT_EQ(n.evictions, 1u);
  EXPECT_EQ(n.hits, 4u);
  EXPECT_EQ(n.misses, 1u);
}

TEST(ResultCache, AnEntryLargerThanTheWholeCacheIsNotKept) {
  ResultCache c(8);
  c.insert("k", {"123456789", 0});
  EXPECT_FALSE(c.find("k"));
  EXPECT_EQ(c.counts().entries, 0u);
  EXPECT_EQ(c.counts().bytes, 0u);
}

TEST(ResultCache, ASecondInsertOfAKeyKeepsTheFirst) {
  ResultCache c(100);
  c.insert("k", {"first", 0});
  c.insert("k", {"second", 0});
  EXPECT_EQ(c.find("k")->body, "first");
  EXPECT_EQ(c.counts().entries, 1u);
}

}  // namespace
}  // namespace cbt::server
