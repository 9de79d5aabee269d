// Specification of the state helpers (state.hpp): the word conversions and resize_state agree
// with their bit-by-bit definitions at every width the library is built for, on the fast path
// (a copy of the bitset's words, where its layout allows) and on the portable one.
#include <becca/core/state.hpp>
#include <gtest/gtest.h>

#include <random>

namespace {

template <std::size_t W>
becca::State<W> random_state(std::mt19937_64& rng, double density) {
  std::bernoulli_distribution on(density);
  becca::State<W> s;
  for (std::size_t i = 0; i < W; ++i)
    if (on(rng)) s.set(i);
  return s;
}

// Word j, bit k of the result is bit 64 j + k of the state: the definition, bit by bit.
template <std::size_t W>
void expect_words_of(const becca::State<W>& s, const becca::StateWords<W>& words) {
  for (std::size_t i = 0; i < W; ++i) ASSERT_EQ(s[i], ((words[i / 64] >> (i % 64)) & 1u) != 0) << "bit " << i;
}

template <std::size_t W>
void check_conversions() {
  std::mt19937_64 rng(W);
  for (const double density : {0.0, 0.02, 0.5, 1.0}) {
    for (int trial = 0; trial < 20; ++trial) {
      const auto s = random_state<W>(rng, density);
      const auto words = becca::to_words<W>(s);
      expect_words_of<W>(s, words);
      EXPECT_EQ(words, becca::detail::to_words_portable<W>(s));
      EXPECT_EQ(becca::from_words<W>(words.data()), s);
      EXPECT_EQ(becca::detail::from_words_portable<W>(words.data()), s);
    }
  }
}

TEST(StateWords, ConversionsMatchTheBitDefinitionAt64) { check_conversions<64>(); }
TEST(StateWords, ConversionsMatchTheBitDefinitionAt256) { check_conversions<256>(); }
TEST(StateWords, ConversionsMatchTheBitDefinitionAt1024) { check_conversions<1024>(); }

TEST(StateWords, EdgeBitsOfEveryWord) {
  becca::State<256> s;
  for (std::size_t j = 0; j < 4; ++j) {
    s.set(64 * j);
    s.set(64 * j + 63);
  }
  const auto words = becca::to_words<256>(s);
  for (std::size_t j = 0; j < 4; ++j) EXPECT_EQ(words[j], std::uint64_t{1} | (std::uint64_t{1} << 63));
  EXPECT_EQ(becca::from_words<256>(words.data()), s);
}

template <std::size_t To, std::size_t From>
void check_resize() {
  std::mt19937_64 rng(To * 7 + From);
  for (int trial = 0; trial < 30; ++trial) {
    const auto s = random_state<From>(rng, 0.3);
    const auto r = becca::resize_state<To>(s);
    for (std::size_t i = 0; i < To; ++i) ASSERT_EQ(r[i], i < From && s[i]) << "bit " << i;
  }
}

TEST(ResizeState, CopiesTheCommonBitsAndZeroesTheRest) {
  check_resize<64, 1024>();
  check_resize<1024, 64>();
  check_resize<256, 1024>();
  check_resize<1024, 256>();
  check_resize<64, 256>();
  check_resize<256, 64>();
  check_resize<256, 256>();
}

}  // namespace

namespace {

template <std::size_t W>
void check_fits_in() {
  for (std::size_t bit = 0; bit < W; ++bit) {
    becca::State<W> s;
    s.set(bit);
    for (const std::size_t n_bits : {std::size_t{0}, std::size_t{1}, bit, bit + 1, std::size_t{64}, std::size_t{65},
                                     W - 1, W, W + 5})
      ASSERT_EQ(becca::fits_in<W>(s, n_bits), bit < n_bits) << "bit " << bit << ", n_bits " << n_bits;
  }
  EXPECT_TRUE(becca::fits_in<W>(becca::State<W>{}, 0));
}

TEST(FitsIn, TrueExactlyWhenNoBitIsAtOrAboveNBits) {
  check_fits_in<64>();
  check_fits_in<256>();
  check_fits_in<1024>();
}

}  // namespace
