#include "sonarvision/nn/fast_mlp.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"
#include "xor_data.h"

namespace sv {
namespace {

using test::Xor;

TEST(MlpBatchTrainer, LanesLearnTheirOwnDataSets) {
  const Dataset x4 = Xor(4), x3 = Xor(3);
  MlpConfig c;
  c.hidden = "4";
  c.epochs = 3000;
  int snapshots = 0;
  const auto nets =
      MlpBatchTrainer::Train({&x4, &x3, &x4}, c, {100, 3000}, [&](int, const std::vector<Mlp>& n) {
        EXPECT_EQ(n.size(), 3u);
        ++snapshots;
      });
  EXPECT_EQ(snapshots, 2);
  ASSERT_EQ(nets.size(), 3u);
  for (const auto& net : nets) {
    EXPECT_EQ(net.layers(), (std::vector<int>{2, 4, 2}));
    for (const auto& row : x4.rows) {
      EXPECT_GT(net.Distribution(row)[static_cast<std::size_t>(row[2])], 0.7);
    }
  }
  // Lanes 0 and 2 saw the same data from different streams: different weights, same skill.
  EXPECT_NE(nets[0].ToJson(), nets[2].ToJson());
  EXPECT_THROW_WITH(MlpBatchTrainer::Train({}, c, {}, {}), InputError, "training sets at once");
}

TEST(MlpBatchTrainer, ALaneDependsOnlyOnItsDataSeedAndRate) {
  // Two rates in one batch, seeds given per lane: each network is what it is trained alone.
  const Dataset x4 = Xor(4), x3 = Xor(3);
  MlpConfig c;
  c.hidden = "4";
  c.epochs = 300;
  const auto mixed = MlpBatchTrainer::Train({&x4, &x3, &x4}, c, {}, {}, FastMlpIsa::kBest,
                                            {7, 8, 9}, {0.3, 0.9, 0.9});
  c.learning_rate = 0.9;
  const auto alone = MlpBatchTrainer::Train({&x4}, c, {}, {}, FastMlpIsa::kBest, {9});
  EXPECT_EQ(mixed[2].ToJson(), alone[0].ToJson());
  c.learning_rate = 0.3;
  const auto first = MlpBatchTrainer::Train({&x3, &x4}, c, {}, {}, FastMlpIsa::kBest, {1, 7});
  EXPECT_EQ(mixed[0].ToJson(), first[1].ToJson());
  EXPECT_THROW_WITH(MlpBatchTrainer::Train({&x4}, c, {}, {}, FastMlpIsa::kBest, {1, 2}), InputError,
                    "one seed per training set");
  EXPECT_THROW_WITH(MlpBatchTrainer::Train({&x4}, c, {}, {}, FastMlpIsa::kBest, {}, {0.0}),
                    InputError, "learning rates must be in (0, 1000]");
}

TEST(MlpBatchTrainer, EveryInstructionSetGivesTheSameFloats) {
  // SSE2 always; AVX2 and AVX-512 where this CPU has them (the widest is what kBest picks).
  const Dataset x4 = Xor(4), x3 = Xor(3);
  MlpConfig c;
  c.hidden = "4";
  c.epochs = 500;
  const std::vector<const Dataset*> sets = {&x4, &x3, &x4, &x3, &x4};
  const auto reference = MlpBatchTrainer::Train(sets, c, {}, {}, FastMlpIsa::kSse2);
  int compared = 0;
  for (FastMlpIsa isa : {FastMlpIsa::kAvx2, FastMlpIsa::kAvx512, FastMlpIsa::kBest}) {
    if (isa != FastMlpIsa::kBest && static_cast<int>(isa) > static_cast<int>(FastMlpBestIsa())) {
      SCOPED_TRACE(ToString(isa));
      EXPECT_THROW_WITH(MlpBatchTrainer::Train(sets, c, {}, {}, isa), InputError,
                        "this CPU has no " + std::string(ToString(isa)));
      continue;
    }
    const auto nets = MlpBatchTrainer::Train(sets, c, {}, {}, isa);
    ASSERT_EQ(nets.size(), reference.size());
    for (std::size_t k = 0; k < nets.size(); ++k)
      EXPECT_EQ(nets[k].ToJson(), reference[k].ToJson()) << ToString(isa) << " lane " << k;
    ++compared;
  }
  EXPECT_GE(compared, 1);
  std::printf("this CPU's widest: %s\n", ToString(FastMlpBestIsa()));
}

}  // namespace
}  // namespace sv
