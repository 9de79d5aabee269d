// becca::agent's random numbers against numpy 2.4.6: the constants below were printed by numpy
// (np.random.SeedSequence(seed).pool, np.random.PCG64(seed).state / random_raw / advance / jumped,
// np.random.default_rng(seed).random()) and are what the C++ generator must reproduce bit for bit.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "becca/agent/random.hpp"

namespace {

using becca::agent::make_uint128;
using becca::agent::PCG64;
using becca::agent::PCG64State;
using becca::agent::SeedSequence;
using becca::agent::uint128;

// What numpy printed for one seed.
struct Reference {
  std::vector<std::uint32_t> entropy;  // the seed as numpy cuts it into 32-bit words
  std::uint32_t pool[4];               // SeedSequence(seed).pool
  uint128 state, inc;                  // PCG64(seed).state after seeding
  std::uint64_t raw[3];                // the first three random_raw() draws
  std::uint64_t raw_xor;               // xor of the first 1000 random_raw() draws
  std::uint64_t raw_fold;              // h = 31 h + draw (mod 2^64) over them
  double random[3];                    // the first three default_rng(seed).random()
  std::uint64_t random_sum;            // sum of random() * 2^53 (exact integers) over 1000 draws
};

std::vector<std::uint32_t> words(std::uint64_t seed) { return SeedSequence::entropy_words(seed); }

const std::vector<Reference>& references() {
  static const std::vector<Reference> refs = {
      {words(0), {0xfe40eb07, 0x4f363a36, 0x4eb2009d, 0xc89a7aa7},
       make_uint128(0x1aa1b5345996452dULL, 0x09585eb7a69561e3ULL), make_uint128(0x418ddadb3af71a82ULL, 0x588133bc447873a9ULL),
       {0xa30febcfd9c2825fULL, 0x4510bdf882d9d721ULL, 0x0a7d3da94ecde8b8ULL}, 0xdbc0b05b11a776b7ULL, 0x393d471b268a2869ULL,
       {0x1.461fd79fb3850p-1, 0x1.1442f7e20b674p-2, 0x1.4fa7b529d9bd0p-5}, 0x409d00b91c1ef868ULL},
      {words(1), {0xa137e185, 0x0de2fab1, 0x950eae78, 0x54dd0a81},
       make_uint128(0x9c5b484bfedb756cULL, 0x2a6e7d6f320fbc7eULL), make_uint128(0x922af2da2645f895ULL, 0xa19857b95740937bULL),
       {0x8306bdf37922e4ffULL, 0xf35196bbc152a866ULL, 0x24e7a4f608ec18cdULL}, 0xbf817f3ddccec34dULL, 0x13e8967dd280c127ULL,
       {0x1.060d7be6f245cp-1, 0x1.e6a32d7782a55p-1, 0x1.273d27b04760cp-3}, 0x3ed9bfa81a1f5328ULL},
      {words(10), {0xbc3964c3, 0x79d2918c, 0x10be3af8, 0xab23d8e2},
       make_uint128(0x18504328e69bb302ULL, 0x09650ce8b3d6511bULL), make_uint128(0x74bc556fb888cfb4ULL, 0x812e24e03af2a1c9ULL),
       {0xf4bc872dc6cb2998ULL, 0x352aa2964396c540ULL, 0xd414f6c8cae6a555ULL}, 0x66168527b8ac1cdfULL, 0x5f88fc6518b55fa9ULL,
       {0x1.e9790e5b8d965p-1, 0x1.a95514b21cb60p-3, 0x1.a829ed9195cd4p-1}, 0x3e793ffe0fcc8d8dULL},
      {words((1ULL << 63) + 5), {0x9e0fd698, 0xb0551a8a, 0x58ee4404, 0xf25b252d},
       make_uint128(0xda3fbbd7a00e04efULL, 0x1f54f7edf9e1adccULL), make_uint128(0x90591fa7d97bef81ULL, 0xf963ed7ba1deea5dULL),
       {0x7af08e89d1f1456dULL, 0xe777e80c301c2fd6ULL, 0xa44875755450c1c0ULL}, 0xf0fa963884734959ULL, 0x8554b1136b53f4edULL,
       {0x1.ebc23a2747c50p-2, 0x1.ceefd01860385p-1, 0x1.4890eaeaa8a18p-1}, 0x3f44afe7c9543631ULL},
      // the list seed [1, 2**40, 7]: its elements' words, concatenated
      {{1, 0, 256, 7}, {0x79e36a1d, 0x42a45509, 0xaaab239e, 0xc6a56ba0},
       make_uint128(0x6ee80171254edc74ULL, 0xa64a3f3fe023ac22ULL), make_uint128(0xfa74bf3597404b20ULL, 0xed6ad53119af3319ULL),
       {0xa74234c4dbf3983fULL, 0x5e7b08f2a4c56960ULL, 0x3081cb9a3349e351ULL}, 0x8d66bbaa2ecb5fc3ULL, 0x1e943192a0e70f95ULL,
       {0x1.4e846989b7e73p-1, 0x1.79ec23ca9315ap-2, 0x1.840e5cd19a4f0p-3}, 0x40af2b13c2bcbdc3ULL},
      // 2**100 + 3: four words
      {{3, 0, 0, 16}, {0x60cdf50f, 0x4fdae4b5, 0x7c2cf860, 0x0c886dbd},
       make_uint128(0xd7babdbb8e978fd9ULL, 0x88ce9a26ee7343acULL), make_uint128(0xd9075d9f2a770b92ULL, 0xa64f11367cc4618fULL),
       {0xc734952954f3a00cULL, 0x190b2e97a6722469ULL, 0x3b1ffa655e52dc13ULL}, 0x4007a6017141b9fdULL, 0x35afcbcccd065a2dULL,
       {0x1.8e692a52a9e74p-1, 0x1.90b2e97a67220p-4, 0x1.d8ffd32af296cp-3}, 0x3d28750fb2cfc9b1ULL},
  };
  return refs;
}

TEST(SeedSequence, CutsAnIntIntoNumpysWords) {
  EXPECT_EQ(SeedSequence::entropy_words(0), (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(SeedSequence::entropy_words(0xffffffffULL), (std::vector<std::uint32_t>{0xffffffffU}));
  EXPECT_EQ(SeedSequence::entropy_words(0x100000000ULL), (std::vector<std::uint32_t>{0, 1}));
}

TEST(SeedSequence, PoolEqualsNumpys) {
  for (const auto& ref : references()) {
    const SeedSequence seeds(ref.entropy);
    ASSERT_EQ(seeds.pool().size(), 4U);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(seeds.pool()[i], ref.pool[i]) << "word " << i << " of entropy[0] " << ref.entropy[0];
  }
}

TEST(SeedSequence, EmptyEntropyIsNumpysEmptyListSeedTheSameAsZero) {
  // numpy: PCG64([]).state == PCG64(0).state (the pool pads missing words with zeros)
  EXPECT_EQ(SeedSequence(std::vector<std::uint32_t>{}).pool(), SeedSequence(0).pool());
  EXPECT_EQ(PCG64{SeedSequence(std::vector<std::uint32_t>{})}.state(), PCG64(0).state());
}

TEST(SeedSequence, RefusesPoolsSmallerThanFourWords) {
  EXPECT_THROW(SeedSequence(std::vector<std::uint32_t>{1}, 3), std::invalid_argument);
}

TEST(SeedSequence, GenerateState64PairsTheLowWordFirst) {
  const SeedSequence seeds(10);
  const auto halves = seeds.generate_state32(8);
  const auto full = seeds.generate_state64(4);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(full[i], halves[2 * i] | (std::uint64_t{halves[2 * i + 1]} << 32));
}

TEST(PCG64, SeededStateEqualsNumpys) {
  for (const auto& ref : references()) {
    const PCG64 generator{SeedSequence(ref.entropy)};
    EXPECT_TRUE(generator.state().state == ref.state) << "entropy[0] " << ref.entropy[0];
    EXPECT_TRUE(generator.state().inc == ref.inc) << "entropy[0] " << ref.entropy[0];
    EXPECT_FALSE(generator.state().has_uint32);
  }
}

TEST(PCG64, RawDrawsEqualNumpysFor1000Steps) {
  for (const auto& ref : references()) {
    PCG64 generator{SeedSequence(ref.entropy)};
    std::uint64_t xor_all = 0, fold = 0;
    for (int i = 0; i < 1000; ++i) {
      const std::uint64_t draw = generator.next64();
      if (i < 3) EXPECT_EQ(draw, ref.raw[i]) << "draw " << i;
      xor_all ^= draw;
      fold = fold * 31 + draw;
    }
    EXPECT_EQ(xor_all, ref.raw_xor) << "entropy[0] " << ref.entropy[0];
    EXPECT_EQ(fold, ref.raw_fold) << "entropy[0] " << ref.entropy[0];
  }
}

TEST(PCG64, RandomEqualsNumpysGeneratorRandomFor1000Draws) {
  for (const auto& ref : references()) {
    PCG64 generator{SeedSequence(ref.entropy)};
    std::uint64_t sum = 0;
    for (int i = 0; i < 1000; ++i) {
      const double value = generator.random();
      ASSERT_GE(value, 0.0);
      ASSERT_LT(value, 1.0);
      if (i < 3) EXPECT_EQ(value, ref.random[i]) << "draw " << i;
      sum += static_cast<std::uint64_t>(value * 9007199254740992.0);  // exact: 53-bit integers
    }
    EXPECT_EQ(sum, ref.random_sum) << "entropy[0] " << ref.entropy[0];
  }
}

TEST(PCG64, SeedingFromAnIntEqualsSeedingFromItsWords) {
  PCG64 a(10);
  PCG64 b{SeedSequence(std::vector<std::uint32_t>{10})};
  EXPECT_EQ(a.state(), b.state());
}

TEST(PCG64, ThirtyTwoBitDrawsUseTheLowHalfThenTheBufferedHighHalf) {
  // numpy: default_rng(10).integers(0, 2**32, size=5, dtype=np.uint32)
  PCG64 generator(10);
  const std::uint32_t expected[] = {0xc6cb2998U, 0xf4bc872dU, 0x4396c540U, 0x352aa296U, 0xcae6a555U};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(generator.next32(), expected[i]) << "draw " << i;
    EXPECT_EQ(generator.state().has_uint32, i % 2 == 0);
  }
}

TEST(PCG64, AdvanceEqualsNumpysAndEqualsStepping) {
  PCG64 jumped(10);
  jumped.advance(12345);
  EXPECT_TRUE(jumped.state().state == make_uint128(0x448b825328904db8ULL, 0x3bced83a38303698ULL));
  PCG64 stepped(10);
  for (int i = 0; i < 12345; ++i) stepped.next64();
  EXPECT_EQ(stepped.state(), jumped.state());

  PCG64 back(10);
  back.advance(~uint128{0});  // numpy's advance(-1): one step back, modulo 2^128
  EXPECT_TRUE(back.state().state == make_uint128(0x0f1658438ade9070ULL, 0x246a887c166ea82aULL));
  back.next64();
  EXPECT_EQ(back.state(), PCG64(10).state());
}

TEST(PCG64, AdvanceDropsTheBufferedHalfAsNumpyDoes) {
  PCG64 generator(5);
  generator.next32();
  ASSERT_TRUE(generator.state().has_uint32);
  generator.advance(3);
  EXPECT_FALSE(generator.state().has_uint32);
  EXPECT_EQ(generator.state().uinteger, 0U);
}

TEST(PCG64, JumpedEqualsNumpys) {
  const PCG64 generator(10);
  const PCG64 jumped = generator.jumped(3);
  EXPECT_TRUE(jumped.state().state == make_uint128(0xec84c8b98887ffadULL, 0x5043c26fec60f18aULL));
  EXPECT_TRUE(jumped.state().inc == generator.state().inc);
  EXPECT_EQ(generator.state(), PCG64(10).state());  // the original is left as it was
}

TEST(PCG64, StateRoundTripContinuesTheStream) {
  PCG64 original(1);
  for (int i = 0; i < 17; ++i) original.random();
  original.next32();  // a buffered half travels with the state
  const PCG64State saved = original.state();
  PCG64 copy = PCG64::from_state(saved);
  EXPECT_EQ(copy.state(), saved);
  EXPECT_EQ(copy.next32(), original.next32());
  for (int i = 0; i < 100; ++i) EXPECT_EQ(copy.next64(), original.next64());
}

TEST(PCG64, AnImportedNumpyStateWithAnEvenIncrementDrawsAsNumpy) {
  // numpy accepts any inc in a state dict; {'state': 5, 'inc': 4} then draws 0xdee81df1b68e179f.
  PCG64State state;
  state.state = 5;
  state.inc = 4;
  state.has_uint32 = true;
  state.uinteger = 9;
  PCG64 generator = PCG64::from_state(state);
  EXPECT_EQ(generator.next64(), 0xdee81df1b68e179fULL);
  EXPECT_EQ(generator.next32(), 9U);  // the buffered half, untouched by a 64-bit draw
}

TEST(PCG64, FreshEntropyGivesDifferentGenerators) {
  // 128 bits from the operating system: two equal states would be a broken random_device.
  EXPECT_NE(PCG64::from_fresh_entropy().state(), PCG64::from_fresh_entropy().state());
}

}  // namespace
