// Specification of continual recording (docs/algorithm.md, "Continual recording"): which
// windows of the stream are stored and when, how the candidate table is bounded, that
// recording off changes nothing, and that an engine file keeps the recorder's state.
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <random>
#include <stdexcept>
#include <vector>

#include "becca/core/engine.hpp"
#include "becca/core/persistence.hpp"
#include "becca/core/recorder.hpp"

#include "test_states.hpp"

namespace {

using becca::Engine;
using becca::Goal;
using becca::LearningParams;
using becca::RecordingParams;
using S = becca::State<64>;

using becca_test::bits;

RecordingParams recording(std::size_t threshold = 2, std::size_t capacity = 4096, std::uint64_t forget_after = 0) {
  RecordingParams p;
  p.enabled = true;
  p.recurrence_threshold = threshold;
  p.candidate_capacity = capacity;
  p.forget_after = forget_after;
  return p;
}

LearningParams max_length(std::size_t n) {
  LearningParams p;
  p.max_length = n;
  return p;
}

const Goal<64> kGoal(bits({60}));

void observe_all(Engine<64>& engine, const std::vector<S>& states) {
  for (const S& s : states) engine.observe(s);
}

TEST(Recorder, AWindowIsStoredWhenItRecursThresholdTimesNotBefore) {
  Engine<64> engine(max_length(2), 64, recording(3));
  const S a = bits({1}), b = bits({2}), c = bits({3});
  observe_all(engine, {a, b, c, a, b, c});  // (a, b) seen twice
  EXPECT_EQ(engine.library().size(), 0u);
  observe_all(engine, {a, b});  // the third sighting
  ASSERT_EQ(engine.library().size(), 1u);
  EXPECT_EQ(engine.library().sequence(engine.library().ids()[0]), (std::vector<S>{a, b}));
  EXPECT_EQ(engine.recorded(), 1u);
}

TEST(Recorder, EveryWindowLengthUpToMaxLengthIsCounted) {
  Engine<64> engine(max_length(3), 64, recording(2));
  const S a = bits({1}), b = bits({2}), c = bits({3}), d = bits({4});
  observe_all(engine, {a, b, c, d, a, b, c});
  // Recurring windows ending at the second c: (b, c) and (a, b, c); (a, b) earlier.
  const auto& lib = engine.library();
  std::vector<std::vector<S>> stored;
  for (const auto id : lib.ids()) stored.push_back(lib.sequence(id));
  EXPECT_EQ(stored, (std::vector<std::vector<S>>{{a, b}, {b, c}, {a, b, c}}));
}

TEST(Recorder, AStoredWindowIsReinforcedAfterThresholdMoreSightings) {
  Engine<64> engine(max_length(2), 64, recording(2));
  const S a = bits({1}), b = bits({2});
  observe_all(engine, {a, b, a, b});  // (a,b) twice -> stored; (b,a) once
  const auto id = engine.library().ids()[0];
  EXPECT_DOUBLE_EQ(engine.library().weight(id), 1.0);
  observe_all(engine, {a, b});  // (b,a) stored at its 2nd sighting; (a,b) seen once more
  EXPECT_DOUBLE_EQ(engine.library().weight(id), 1.0);
  observe_all(engine, {a, b});  // (a,b) twice since being stored: reinforced
  EXPECT_DOUBLE_EQ(engine.library().weight(id), 2.0);
  EXPECT_EQ(engine.recorded(), 2u);
}

TEST(Recorder, ThresholdOneStoresEveryWindowAtOnce) {
  Engine<64> engine(max_length(3), 64, recording(1));
  observe_all(engine, {bits({1}), bits({2}), bits({3})});
  EXPECT_EQ(engine.library().size(), 3u);  // (1,2), (2,3), (1,2,3)
  EXPECT_EQ(engine.recorder().candidate_count(), 0u);
}

TEST(Recorder, WindowsStartingWithAnEmptyStateAreSkipped) {
  Engine<64> engine(max_length(2), 64, recording(1));
  observe_all(engine, {S(), bits({1})});
  EXPECT_EQ(engine.library().size(), 0u);
}

TEST(Recorder, CandidateTableNeverExceedsItsCapacity) {
  Engine<64> engine(max_length(3), 64, recording(100, 5));
  for (int i = 0; i < 50; ++i) {
    engine.observe(bits({i % 40}));
    EXPECT_LE(engine.recorder().candidate_count(), 5u);
  }
  EXPECT_EQ(engine.recorder().candidate_count(), 5u);
}

TEST(Recorder, AFullTableForgetsTheLeastRecentlySeenCandidate) {
  // Capacity 1: the window (a, b) is pushed out by (b, c) before it recurs, so it never
  // reaches threshold 2, while with room it would.
  const S a = bits({1}), b = bits({2}), c = bits({3});
  Engine<64> small(max_length(2), 64, recording(2, 1));
  observe_all(small, {a, b, c, a, b});
  EXPECT_EQ(small.library().size(), 0u);
  Engine<64> roomy(max_length(2), 64, recording(2, 3));
  observe_all(roomy, {a, b, c, a, b});
  EXPECT_EQ(roomy.library().size(), 1u);
}

TEST(Recorder, ForgetAfterDropsCandidatesUnseenForLonger) {
  const S a = bits({1}), b = bits({2});
  std::vector<S> stream = {a, b};
  for (int i = 0; i < 4; ++i) stream.push_back(bits({10 + i}));
  stream.push_back(a);
  stream.push_back(b);  // (a, b) again 6 steps after its first sighting
  Engine<64> forgetful(max_length(2), 64, recording(2, 4096, 5));
  observe_all(forgetful, stream);
  EXPECT_EQ(forgetful.library().size(), 0u);
  Engine<64> patient(max_length(2), 64, recording(2, 4096, 6));
  observe_all(patient, stream);
  EXPECT_EQ(patient.library().size(), 1u);
}

TEST(Recorder, ForgetAfterBoundsTheTableByTheStepsItCovers) {
  Engine<64> engine(max_length(2), 64, recording(100, 4096, 3));
  for (int i = 0; i < 40; ++i) engine.observe(bits({i}));
  // Each step adds one length-2 window; only those of the last 4 steps survive.
  EXPECT_EQ(engine.recorder().candidate_count(), 4u);
}

TEST(Recorder, RecordingOffBehavesExactlyAsBefore) {
  RecordingParams off = recording(1);
  off.enabled = false;
  Engine<64> plain, with_params_off(LearningParams{}, 64, off);
  const std::vector<S> stream = {bits({1}), bits({2}), bits({1}), bits({2}), bits({3, 60}), bits({1}), bits({2})};
  for (const S& s : stream) EXPECT_EQ(plain.observe(s, kGoal), with_params_off.observe(s, kGoal));
  EXPECT_EQ(plain.history(), with_params_off.history());
  EXPECT_EQ(plain.library().ids(), with_params_off.library().ids());
  for (const auto id : plain.library().ids())
    EXPECT_EQ(plain.library().sequence(id), with_params_off.library().sequence(id));
  EXPECT_EQ(with_params_off.recorded(), 0u);
  EXPECT_EQ(with_params_off.recorder().candidate_count(), 0u);
}

TEST(Recorder, RecordingDoesNotChangeTheEventsOfTheLearningRules) {
  Engine<64> plain(max_length(3)), recording_on(max_length(3), 64, recording(2));
  const std::vector<S> stream = {bits({1}), bits({2}), bits({3, 60}), bits({1}), bits({2}), bits({3, 60})};
  for (const S& s : stream) EXPECT_EQ(plain.observe(s, kGoal), recording_on.observe(s, kGoal));
  EXPECT_GT(recording_on.recorded(), 0u);
}

TEST(Recorder, InvalidParametersAreRejected) {
  EXPECT_THROW(Engine<64>(LearningParams{}, 64, recording(0)), std::invalid_argument);
  EXPECT_THROW(Engine<64>(LearningParams{}, 64, recording(2, 0)), std::invalid_argument);
  EXPECT_THROW(Engine<64>(LearningParams{}, 64, recording(2, (std::size_t{1} << 31) + 1)), std::invalid_argument);
  EXPECT_NO_THROW(Engine<64>(LearningParams{}, 64, recording(2, std::size_t{1} << 31)));
}

// A long random stream through a small table, with forgetting: candidates come and go, their
// places in the table are reused, and the table stays an LRU list of distinct windows whose
// last sightings run from oldest to newest; a saved engine reads back with the same table and
// goes on exactly as the original.
TEST(Recorder, TheTableStaysConsistentOverALongStreamOfArrivalsAndRemovals) {
  std::mt19937_64 rng(11);
  Engine<64> engine(max_length(4), 64, recording(3, 16, 25));
  std::vector<S> stream;
  for (int i = 0; i < 3000; ++i) stream.push_back(bits({static_cast<int>(rng() % 6), 8 + static_cast<int>(rng() % 3)}));
  for (std::size_t t = 0; t < stream.size(); ++t) {
    engine.observe(stream[t]);
    const auto table = engine.recorder().candidates();
    ASSERT_LE(table.size(), 16u);
    ASSERT_EQ(table.size(), engine.recorder().candidate_count());
    for (std::size_t i = 0; i < table.size(); ++i) {
      ASSERT_GE(table[i].count, 1u);
      ASSERT_LT(table[i].count, 3u);
      ASSERT_LE(engine.recorder().step() - table[i].last_seen, 25u);
      if (i > 0) ASSERT_LE(table[i - 1].last_seen, table[i].last_seen) << "step " << t;
      for (std::size_t j = 0; j < i; ++j) ASSERT_NE(table[i].hash, table[j].hash);
    }
    if (t == 1500) {
      const auto bytes = becca::serialize(engine);
      Engine<64> copy = becca::deserialize_engine<64>(bytes.data(), bytes.size());
      for (std::size_t u = t + 1; u < stream.size(); ++u) {
        ASSERT_EQ(engine.observe(stream[u]), copy.observe(stream[u]));
        const auto a = engine.recorder().candidates(), b = copy.recorder().candidates();
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t i = 0; i < a.size(); ++i) {
          ASSERT_EQ(a[i].hash, b[i].hash);
          ASSERT_EQ(a[i].count, b[i].count);
          ASSERT_EQ(a[i].last_seen, b[i].last_seen);
        }
      }
      EXPECT_EQ(engine.library().ids(), copy.library().ids());
      EXPECT_GT(engine.recorded(), 0u);
      return;
    }
  }
}

TEST(Recorder, MaxWindowBoundsTheRecordedLengthBelowMaxLength) {
  RecordingParams p = recording(1);
  p.max_window = 2;
  Engine<64> engine(max_length(4), 64, p);
  observe_all(engine, {bits({1}), bits({2}), bits({3}), bits({4})});
  for (const auto id : engine.library().ids()) EXPECT_EQ(engine.library().sequence(id).size(), 2u);
  EXPECT_EQ(engine.library().size(), 3u);  // (1,2), (2,3), (3,4)
  p.max_window = 1;
  EXPECT_THROW(Engine<64>(LearningParams{}, 64, p), std::invalid_argument);
}

TEST(RecorderPersistence, MaxWindowAloneWritesVersionThreeAndRoundTrips) {
  RecordingParams p = recording(2);
  p.max_window = 3;
  Engine<64> engine(max_length(5), 64, p);
  observe_all(engine, {bits({1}), bits({2})});
  const auto bytes = becca::serialize(engine);
  EXPECT_EQ(becca::read_header(bytes.data(), bytes.size()).version, becca::kEngineViewFormatVersion);
  const Engine<64> loaded = becca::deserialize_engine<64>(bytes.data(), bytes.size());
  EXPECT_EQ(loaded.recording_params(), engine.recording_params());
  EXPECT_EQ(loaded.recording_view(), nullptr);
}

// --- Recording view ------------------------------------------------------------------------
// Bits 0-7 are "the view" (what recurs), 8-9 commands, 20+ detail that never recurs.

void set_view(Engine<64>& engine) {
  engine.set_recording_view(bits({0, 1, 2, 3, 4, 5, 6, 7}), bits({0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
}

TEST(RecorderView, WindowsAreCountedAndStoredOverTheProjectedStates) {
  Engine<64> engine(max_length(2), 64, recording(2));
  set_view(engine);
  // The view (1 then 2, command 8) recurs; the detail bits (20+) never do.
  observe_all(engine, {bits({1, 20}), bits({2, 8, 21}), bits({1, 22}), bits({2, 8, 23})});
  ASSERT_EQ(engine.library().size(), 1u);
  EXPECT_EQ(engine.library().sequence(engine.library().ids()[0]), (std::vector<S>{bits({1}), bits({2, 8})}));
}

TEST(RecorderView, TheFirstElementKeepsOnlyItsOwnMask) {
  Engine<64> engine(max_length(2), 64, recording(2));
  set_view(engine);
  // The command bit that led into state 1 (9, then 8) differs; the first mask drops it, so
  // the two windows are sightings of one candidate.
  observe_all(engine, {bits({1, 9}), bits({2, 8}), bits({1, 8}), bits({2, 8})});
  ASSERT_EQ(engine.library().size(), 1u);
  EXPECT_EQ(engine.library().sequence(engine.library().ids()[0]), (std::vector<S>{bits({1}), bits({2, 8})}));
}

TEST(RecorderView, AWindowWhoseProjectedFirstElementIsEmptyIsSkipped) {
  Engine<64> engine(max_length(2), 64, recording(1));
  set_view(engine);
  observe_all(engine, {bits({8, 20}), bits({2, 8})});  // first element: only command + detail
  EXPECT_EQ(engine.library().size(), 0u);
}

TEST(RecorderView, WithoutAViewWholeStatesAreRecordedAsBefore) {
  Engine<64> engine(max_length(2), 64, recording(2));
  observe_all(engine, {bits({1, 20}), bits({2, 8, 21}), bits({1, 22}), bits({2, 8, 23})});
  EXPECT_EQ(engine.library().size(), 0u);  // the detail bits make every window distinct
  EXPECT_EQ(engine.recording_view(), nullptr);
}

TEST(RecorderView, SettingOrClearingTheViewClearsTheCandidates) {
  Engine<64> engine(max_length(3), 64, recording(5));
  observe_all(engine, {bits({1}), bits({2}), bits({3})});
  EXPECT_GT(engine.recorder().candidate_count(), 0u);
  set_view(engine);
  EXPECT_EQ(engine.recorder().candidate_count(), 0u);
  ASSERT_NE(engine.recording_view(), nullptr);
  EXPECT_EQ(engine.recording_view()->first, bits({0, 1, 2, 3, 4, 5, 6, 7}));
  engine.observe(bits({1}));
  engine.observe(bits({2}));
  EXPECT_GT(engine.recorder().candidate_count(), 0u);
  engine.clear_recording_view();
  EXPECT_EQ(engine.recorder().candidate_count(), 0u);
  EXPECT_EQ(engine.recording_view(), nullptr);
}

TEST(RecorderView, BadMasksAreRejected) {
  Engine<64> engine(LearningParams{}, 10, recording(2));
  EXPECT_THROW(engine.set_recording_view(S(), bits({1})), std::invalid_argument);        // empty first
  EXPECT_THROW(engine.set_recording_view(bits({1, 12}), bits({1})), std::invalid_argument);  // bit >= n_bits
  EXPECT_THROW(engine.set_recording_view(bits({1}), bits({11})), std::invalid_argument);
  EXPECT_EQ(engine.recording_view(), nullptr);
}

TEST(RecorderPersistence, AnEngineWithAViewWritesVersionThreeAndRoundTrips) {
  Engine<64> engine(max_length(3), 64, recording(3, 10, 7));
  set_view(engine);
  observe_all(engine, {bits({1, 20}), bits({2, 8}), bits({1, 21}), bits({2, 8}), bits({5})});
  const auto bytes = becca::serialize(engine);
  EXPECT_EQ(becca::read_header(bytes.data(), bytes.size()).version, becca::kEngineViewFormatVersion);
  Engine<64> loaded = becca::deserialize_engine<64>(bytes.data(), bytes.size());
  ASSERT_NE(loaded.recording_view(), nullptr);
  EXPECT_EQ(*loaded.recording_view(), *engine.recording_view());
  EXPECT_EQ(loaded.recorder().candidate_count(), engine.recorder().candidate_count());
  for (const S& s : {bits({1, 22}), bits({2, 8}), bits({1, 23}), bits({2, 8})}) {
    engine.observe(s);
    loaded.observe(s);
  }
  EXPECT_EQ(loaded.library().ids(), engine.library().ids());
  EXPECT_EQ(loaded.recorded(), engine.recorded());
  EXPECT_GT(engine.recorded(), 0u);
}

TEST(RecorderPersistence, AViewWithAnEmptyFirstMaskInTheFileIsAFormatError) {
  Engine<64> engine(max_length(2), 64, recording(2));
  set_view(engine);
  auto bytes = becca::serialize(engine);
  // The view's two masks (8 bytes each for W = 64) end just before the CRC: zero the first one.
  for (std::size_t i = bytes.size() - 4 - 16; i < bytes.size() - 4 - 8; ++i) bytes[i] = 0;
  const std::uint32_t crc = becca::crc32(bytes.data(), bytes.size() - 4);
  for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  EXPECT_THROW(becca::deserialize_engine<64>(bytes.data(), bytes.size()), becca::FormatError);
}

TEST(RecorderPersistence, AnEngineWithoutRecordingWritesVersionOne) {
  Engine<64> engine;
  engine.observe(bits({1}));
  const auto bytes = becca::serialize(engine);
  EXPECT_EQ(becca::read_header(bytes.data(), bytes.size()).version, becca::kFormatVersion);
}

TEST(RecorderPersistence, RoundTripKeepsParametersCountersAndCandidates) {
  Engine<64> engine(max_length(3), 64, recording(3, 10, 7));
  observe_all(engine, {bits({1}), bits({2}), bits({1}), bits({2}), bits({1}), bits({2}), bits({5})});
  const auto bytes = becca::serialize(engine);
  EXPECT_EQ(becca::read_header(bytes.data(), bytes.size()).version, becca::kEngineRecordingFormatVersion);
  Engine<64> loaded = becca::deserialize_engine<64>(bytes.data(), bytes.size());
  EXPECT_EQ(loaded.recording_params(), engine.recording_params());
  EXPECT_EQ(loaded.recorded(), engine.recorded());
  EXPECT_EQ(loaded.recorder().step(), engine.recorder().step());
  ASSERT_EQ(loaded.recorder().candidate_count(), engine.recorder().candidate_count());
  const auto a = engine.recorder().candidates(), b = loaded.recorder().candidates();
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].hash, b[i].hash);
    EXPECT_EQ(a[i].count, b[i].count);
    EXPECT_EQ(a[i].last_seen, b[i].last_seen);
  }
  // Both continue identically.
  for (const S& s : {bits({1}), bits({2}), bits({5}), bits({1})}) {
    engine.observe(s);
    loaded.observe(s);
  }
  EXPECT_EQ(loaded.library().ids(), engine.library().ids());
  EXPECT_EQ(loaded.recorded(), engine.recorded());
}

TEST(RecorderPersistence, ACorruptedCandidateTableIsAFormatError) {
  Engine<64> engine(max_length(2), 64, recording(3));
  observe_all(engine, {bits({1}), bits({2})});  // one candidate, sightings 1
  auto bytes = becca::serialize(engine);
  // The candidate's sightings field sits 16 bytes before the last-seen field and the CRC.
  const std::size_t sightings = bytes.size() - 4 - 16;
  bytes[sightings] = 3;  // = threshold: invalid for a candidate
  const std::uint32_t crc = becca::crc32(bytes.data(), bytes.size() - 4);
  for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  EXPECT_THROW(becca::deserialize_engine<64>(bytes.data(), bytes.size()), becca::FormatError);
}

TEST(RecorderPersistence, TruncatedRecordingSectionIsAFormatError) {
  Engine<64> engine(max_length(2), 64, recording(3));
  observe_all(engine, {bits({1}), bits({2})});
  auto bytes = becca::serialize(engine);
  bytes.erase(bytes.end() - 12, bytes.end() - 4);
  const std::uint32_t crc = becca::crc32(bytes.data(), bytes.size() - 4);
  for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  EXPECT_THROW(becca::deserialize_engine<64>(bytes.data(), bytes.size()), becca::FormatError);
}

TEST(RecorderPersistence, LibraryFilesStayAtVersionOneAndRejectVersionTwo) {
  becca::SequenceLibrary<64> lib;
  lib.add({bits({1}), bits({2})});
  auto bytes = becca::serialize(lib);
  EXPECT_EQ(becca::read_header(bytes.data(), bytes.size()).version, 1u);
  bytes[8] = 2;
  const std::uint32_t crc = becca::crc32(bytes.data(), bytes.size() - 4);
  for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  EXPECT_THROW(becca::deserialize_library<64>(bytes.data(), bytes.size()), becca::FormatError);
}


// ---- Replaying a stream over a view (replay_windows; docs/algorithm.md, "Goal-group replay") ----

std::vector<std::vector<S>> replayed(const std::vector<S>& stream, const std::vector<bool>& starts, const S& first,
                                     const S& rest, std::size_t max_window, std::size_t threshold) {
  std::vector<std::vector<S>> out;
  becca::replay_windows<64>(stream, starts, first, rest, max_window, threshold,
                            [&](const std::vector<S>& w) { out.push_back(w); });
  return out;
}

TEST(ReplayWindows, EveryThresholdthSightingOfAProjectedWindowIsAdded) {
  const S first = bits({0, 1, 2}), rest = bits({0, 1, 2, 8});
  // 1 -> 2 (command 8) three times, the detail bits (20+) never repeat.
  const std::vector<S> stream{bits({1, 20}), bits({2, 8, 21}), bits({1, 22}), bits({2, 8, 23}),
                              bits({1, 24}), bits({2, 8, 25})};
  const auto adds = replayed(stream, {}, first, rest, 2, 2);
  // (1, 2+8) is seen at t = 1, 3, 5: added at its second sighting only (the third starts a new count);
  // (2, 1) is seen at t = 2, 4: added at t = 4.
  ASSERT_EQ(adds.size(), 2u);
  EXPECT_EQ(adds[0], (std::vector<S>{bits({1}), bits({2, 8})}));
  EXPECT_EQ(adds[1], (std::vector<S>{bits({2}), bits({1})}));
}

TEST(ReplayWindows, NoWindowSpansAnEpisodeStart) {
  const S all = bits({0, 1, 2, 3});
  const std::vector<S> stream{bits({1}), bits({2}), bits({1}), bits({2})};
  EXPECT_EQ(replayed(stream, {}, all, all, 2, 1).size(), 3u);  // (1,2), (2,1), (1,2)
  // An episode begins at index 2: the window (2, 1) across it is not counted.
  const auto adds = replayed(stream, {true, false, true, false}, all, all, 2, 1);
  ASSERT_EQ(adds.size(), 2u);
  EXPECT_EQ(adds[0], (std::vector<S>{bits({1}), bits({2})}));
  EXPECT_EQ(adds[1], (std::vector<S>{bits({1}), bits({2})}));
}

TEST(ReplayWindows, AWindowWhoseProjectedFirstElementIsEmptyIsSkipped) {
  const std::vector<S> stream{bits({8, 20}), bits({2, 8}), bits({8, 20}), bits({2, 8})};
  const auto adds = replayed(stream, {}, bits({2}), bits({2, 8}), 2, 1);
  ASSERT_EQ(adds.size(), 1u);  // only (2, 8) -> (8) from index 1; the windows starting at 8+20 are empty
  EXPECT_EQ(adds[0], (std::vector<S>{bits({2}), bits({8})}));
}

TEST(ReplayWindows, BadArgumentsAreRejected) {
  const std::vector<S> stream{bits({1}), bits({2})};
  EXPECT_THROW(replayed(stream, {}, bits({1}), bits({1}), 1, 2), std::invalid_argument);
  EXPECT_THROW(replayed(stream, {}, bits({1}), bits({1}), 2, 0), std::invalid_argument);
  EXPECT_THROW(replayed(stream, {true}, bits({1}), bits({1}), 2, 2), std::invalid_argument);
  becca::SequenceLibrary<64> library(max_length(3), 64);
  EXPECT_THROW(becca::replay_windows<64>(stream, {}, bits({1}), bits({1}), 4, 2, library), std::invalid_argument);
}

// The reference: an engine recording over the same view from the start, with a candidate table
// that never forgets, stores exactly the library the replay builds (random streams, several
// views, episode resets).
TEST(ReplayWindows, EqualsRecordingOverTheViewAllAlong) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t max_window = 2 + trial % 4, threshold = 1 + trial % 3;
    // few distinct states, so windows recur
    std::vector<S> stream;
    std::vector<bool> starts;
    for (int t = 0; t < 300; ++t) {
      S s;
      s.set(std::uniform_int_distribution<int>(0, 3)(rng));
      s.set(4 + std::uniform_int_distribution<int>(0, 2)(rng));
      if (rng() % 3 == 0) s.set(10 + rng() % 5);  // bits outside the view, mostly
      s.set(20 + rng() % 2);                       // the "command"
      stream.push_back(s);
      starts.push_back(t == 0 || rng() % 40 == 0);
    }
    const S first = trial % 2 ? bits({0, 1, 2, 3}) : bits({0, 1, 2, 3, 4, 5, 6});
    const S rest = first | bits({20, 21});
    RecordingParams params = recording(threshold, 1u << 20);
    params.max_window = max_window;
    Engine<64> engine(max_length(max_window), 64, params);
    engine.set_recording_view(first, rest);
    becca::SequenceLibrary<64> library(max_length(max_window), 64);
    for (std::size_t t = 0; t < stream.size(); ++t) {
      if (starts[t]) engine.reset_history();
      engine.observe(stream[t]);
    }
    const std::size_t adds = becca::replay_windows<64>(stream, starts, first, rest, max_window, threshold, library);
    EXPECT_GT(adds, 0u);
    ASSERT_EQ(library.size(), engine.library().size()) << "trial " << trial;
    for (auto id : engine.library().ids()) {
      EXPECT_EQ(library.sequence(id), engine.library().sequence(id)) << "trial " << trial;
      EXPECT_EQ(library.weight(id), engine.library().weight(id)) << "trial " << trial;
    }
  }
}

}  // namespace

TEST(RecordingParams, MaxWindowIsZeroOrTwoToTheLongestSequence) {
  RecordingParams p;
  for (std::size_t ok : {std::size_t{0}, std::size_t{2}, becca::kMaxSequenceLength}) {
    p.max_window = ok;
    EXPECT_NO_THROW(p.validate()) << ok;
  }
  for (std::size_t bad : {std::size_t{1}, becca::kMaxSequenceLength + 1}) {
    p.max_window = bad;
    EXPECT_THROW(p.validate(), std::invalid_argument) << bad;
  }
}
