#include "sonarvision/core/shard.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <fstream>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

std::filesystem::path FreshDir(const std::string& name) {
  const auto d =
      std::filesystem::temp_directory_path() / ("sv_shard_test_" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(d);
  return d;
}

PartialHeader Header(int index, int count, std::uint64_t seed = 1) {
  PartialHeader h;
  h.command = "demo";
  h.profile = "p";
  h.seed = seed;
  h.settings = {{"--runs", "10"}};
  h.shard = {index, count};
  return h;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Shard, ParseAndOwnership) {
  const ShardSpec s = ShardSpec::Parse("1/3");
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 3);
  EXPECT_FALSE(s.Owns(0));
  EXPECT_TRUE(s.Owns(1));
  EXPECT_TRUE(s.Owns(4));
  for (const char* bad : {"", "1", "3/3", "-1/2", "1/0", "a/b", "1/2x", "1 /2"})
    EXPECT_NE(ErrorOf([&] { ShardSpec::Parse(bad); }).find("--shard"), std::string::npos) << bad;
}

TEST(Shard, ResumeDoesOnlyTheMissingUnits) {
  const auto d = FreshDir("resume");
  {
    PartialStore store(d, Header(0, 2), 7);
    EXPECT_EQ(store.Pending(), (std::vector<std::size_t>{0, 2, 4, 6}));
    EXPECT_EQ(store.OwnedCount(), 4u);
    store.Write(2, {{"x", 2}});
  }
  {
    std::ofstream torn(PartialUnitPath(d, 4));
    torn << "{\"x\":";  // a file torn by hand is computed again
  }
  PartialStore again(d, Header(0, 2), 7);
  EXPECT_EQ(again.Pending(), (std::vector<std::size_t>{0, 4, 6}));
}

TEST(Shard, StoreRefusesAnotherRunsDirectory) {
  const auto d = FreshDir("other");
  PartialStore store(d, Header(0, 2), 7);
  EXPECT_NE(ErrorOf([&] { PartialStore(d, Header(0, 2, 5), 7); }).find("seed is 1, not 5"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { PartialStore(d, Header(1, 2), 7); }).find("shard is 0/2, not 1/2"),
            std::string::npos);
}

TEST(Shard, MergeReturnsUnitsInOrder) {
  const auto root = FreshDir("merge");
  std::vector<std::filesystem::path> dirs;
  for (int i = 0; i < 3; ++i) {
    dirs.push_back(root / std::to_string(i));
    PartialStore s(dirs.back(), Header(i, 3), 8);
    for (std::size_t k : s.Pending()) s.Write(k, {{"k", k}});
  }
  const auto units = MergePartials({dirs[2], dirs[0], dirs[1]}, Header(0, 1), 8);
  ASSERT_EQ(units.size(), 8u);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(units[k]["k"], k);
}

TEST(Shard, MergeWhileStopsWhereTheWorkHasEnough) {
  const auto root = FreshDir("while");
  std::vector<std::filesystem::path> dirs;
  for (int i = 0; i < 2; ++i) {
    dirs.push_back(root / std::to_string(i));
    PartialStore s(dirs.back(), Header(i, 2), 20);
    for (std::size_t k : s.Pending())
      if (k < 6) s.Write(k, {{"k", k}});  // the first 6 of at most 20 units
  }
  std::vector<std::size_t> seen;
  auto take_until = [&](std::size_t last) {
    seen.clear();
    return [&seen, last](std::size_t k, const nlohmann::json& u) {
      EXPECT_EQ(u["k"], k);
      seen.push_back(k);
      return k < last;
    };
  };
  EXPECT_EQ(MergePartialsWhile(dirs, Header(0, 1), 20, take_until(5), {}), 6u);
  EXPECT_EQ(seen, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5}));
  const std::string short_of = ErrorOf([&] {
    MergePartialsWhile(dirs, Header(0, 1), 20, take_until(8),
                       [](std::size_t k) { return ": run beyond " + std::to_string(k); });
  });
  EXPECT_EQ(short_of, dirs[0].string() + ": unit 6 is missing (shard 0/2): run beyond 6");
  EXPECT_NE(ErrorOf([&] {
              MergePartialsWhile(dirs, Header(0, 1), 21, take_until(5), {});
            }).find("units is 20, not 21"),
            std::string::npos);
}

TEST(Shard, MergeRefusesPartialsThatDoNotBelongTogether) {
  const auto root = FreshDir("refuse");
  auto make = [&](const std::string& name, int i, int n, std::uint64_t seed, bool finish) {
    PartialStore s(root / name, Header(i, n, seed), 6);
    if (finish)
      for (std::size_t k : s.Pending()) s.Write(k, {{"k", k}});
    return root / name;
  };
  const auto a = make("a", 0, 2, 1, true), b = make("b", 1, 2, 1, true);
  const auto c = make("c", 1, 2, 9, true), d = make("d", 0, 2, 1, true);
  const auto e = make("e", 1, 2, 1, false), f = make("f", 1, 3, 1, true);
  const auto h = Header(0, 1);
  EXPECT_NO_THROW(MergePartials({a, b}, h, 6));
  const std::string other_seed = ErrorOf([&] { MergePartials({a, c}, h, 6); });
  EXPECT_NE(other_seed.find(c.string()), std::string::npos) << other_seed;
  EXPECT_NE(other_seed.find("seed is 9, not 1"), std::string::npos) << other_seed;
  EXPECT_NE(ErrorOf([&] {
              MergePartials({a, d, b}, h, 6);
            }).find("both are shard 0/2"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { MergePartials({a}, h, 6); }).find("shard(s) 1/2 missing"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              MergePartials({a, e}, h, 6);
            }).find("unit 1 is missing"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              MergePartials({a, f}, h, 6);
            }).find("shards of 3 and of 2"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              MergePartials({a, b}, h, 7);
            }).find("units is 6, not 7"),
            std::string::npos);
  PartialHeader other = h;
  other.settings["--runs"] = "11";
  EXPECT_NE(ErrorOf([&] {
              MergePartials({a, b}, other, 6);
            }).find("setting '--runs' is 10, not 11"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { MergePartials({root / "none"}, h, 6); }).find("not a partial result"),
            std::string::npos);
}

TEST(ShardSet, TakesEachShardOfOneCountOnceAndNamesWhatIsWrong) {
  ShardSet set;
  set.Add(ShardSpec{1, 3}, "p1");
  set.Add(ShardSpec{0, 3}, "p0");
  const ShardSpec of_two{0, 2}, again{1, 3};
  EXPECT_THROW_WITH(set.Add(of_two, "q"), InputError, "q and p1: shards of 2 and of 3");
  EXPECT_THROW_WITH(set.Add(again, "r"), InputError, "p1 and r: both are shard 1/3");
  EXPECT_THROW_WITH(set.Complete("merge"), InputError, "merge: shard(s) 2/3 missing");
  set.Add(ShardSpec{2, 3}, "p2");
  const std::map<int, std::filesystem::path>& all = set.Complete("merge");
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all.at(0), "p0");
  EXPECT_EQ(all.at(2), "p2");
}

}  // namespace
}  // namespace sv
