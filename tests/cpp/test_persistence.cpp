// Specification of saving and loading (docs/file-formats.md): round trips keep everything,
// and anything but a complete, valid file of the right kind, version and width is a
// FormatError.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "becca/core/checksum.hpp"
#include "becca/core/persistence.hpp"

#include "test_states.hpp"

namespace {

using becca::Engine;
using becca::Event;
using becca::FormatError;
using becca::Goal;
using becca::LearningParams;
using becca::SequenceLibrary;
using Bytes = std::vector<std::uint8_t>;

using becca_test::bits;

// A library with removals (so next_id exceeds the largest id), varied lengths and counters.
SequenceLibrary<64> sample_library() {
  LearningParams p;
  p.max_length = 4;
  p.initial_weight = 1.5;
  p.reinforce_amount = 0.25;
  p.weaken_factor = 0.75;
  p.drop_threshold = 0.1;
  p.capacity = 100;
  SequenceLibrary<64> lib(p, 50);
  lib.add({bits({1}), bits({2})});
  const auto b = lib.add({bits({1, 3}), bits({4}), bits({5, 49})});
  lib.add({bits({}), bits({6}), bits({7}), bits({8})});
  const auto d = lib.add({bits({9}), bits({10})});
  lib.reinforce(b);
  lib.weaken(b);
  lib.record_use(b);
  lib.remove(0);
  lib.remove(d);
  return lib;
}

// Recomputes the CRC trailer after a deliberate edit, so the check under test is reached.
void fix_checksum(Bytes& bytes) {
  const std::uint32_t crc = becca::crc32(bytes.data(), bytes.size() - 4);
  for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

void put_u32(Bytes& bytes, std::size_t offset, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes[offset + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::string message_of_load(const Bytes& bytes) {
  try {
    becca::deserialize_library<64>(bytes.data(), bytes.size());
  } catch (const FormatError& e) {
    return e.what();
  }
  return "(no error)";
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("becca-test-" + std::to_string(std::random_device{}()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

// --- CRC-32 -------------------------------------------------------------------------------

TEST(Crc32, MatchesTheStandardCheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(becca::crc32(text, 9), 0xCBF43926u);  // the published CRC-32/ISO-HDLC check value
}

TEST(Crc32, OfPiecesEqualsCrcOfTheWhole) {
  const char* text = "The quick brown fox jumps over the lazy dog";
  const std::size_t n = std::strlen(text);
  EXPECT_EQ(becca::crc32(text + 10, n - 10, becca::crc32(text, 10)), becca::crc32(text, n));
}

TEST(Crc32, OfNothingIsZero) { EXPECT_EQ(becca::crc32(nullptr, 0), 0u); }

// --- Round trips --------------------------------------------------------------------------

TEST(Persistence, LibraryRoundTripKeepsEverything) {
  const auto lib = sample_library();
  const Bytes bytes = becca::serialize(lib);
  const auto loaded = becca::deserialize_library<64>(bytes.data(), bytes.size());
  EXPECT_EQ(loaded.params(), lib.params());
  EXPECT_EQ(loaded.n_bits(), lib.n_bits());
  EXPECT_EQ(loaded.next_id(), lib.next_id());
  ASSERT_EQ(loaded.ids(), lib.ids());
  for (const auto id : lib.ids()) {
    EXPECT_EQ(loaded.sequence(id), lib.sequence(id));
    const auto a = lib.info(id), b = loaded.info(id);
    EXPECT_EQ(a.weight, b.weight);
    EXPECT_EQ(a.uses, b.uses);
    EXPECT_EQ(a.successes, b.successes);
    EXPECT_EQ(a.failures, b.failures);
  }
}

TEST(Persistence, SavingTheLoadedLibraryGivesTheSameBytes) {
  const Bytes bytes = becca::serialize(sample_library());
  const auto loaded = becca::deserialize_library<64>(bytes.data(), bytes.size());
  EXPECT_EQ(becca::serialize(loaded), bytes);
}

TEST(Persistence, LoadedLibraryKeepsIssuingFreshIdsAndFindsDuplicates) {
  auto lib = sample_library();
  const Bytes bytes = becca::serialize(lib);
  auto loaded = becca::deserialize_library<64>(bytes.data(), bytes.size());
  EXPECT_EQ(loaded.add({bits({20}), bits({21})}), lib.add({bits({20}), bits({21})}));
  const auto before = loaded.size();
  EXPECT_EQ(loaded.add({bits({1, 3}), bits({4}), bits({5, 49})}), 1u);
  EXPECT_EQ(loaded.size(), before);
  EXPECT_EQ(loaded.matching(bits({1, 3})), lib.matching(bits({1, 3})));
  EXPECT_EQ(loaded.matching_indexed(bits({1, 3})), lib.matching_scan(bits({1, 3})));
}

TEST(Persistence, EmptyLibraryRoundTrips) {
  SequenceLibrary<1024> lib(LearningParams{}, 1000);
  const Bytes bytes = becca::serialize(lib);
  const auto loaded = becca::deserialize_library<1024>(bytes.data(), bytes.size());
  EXPECT_EQ(loaded.size(), 0u);
  EXPECT_EQ(loaded.n_bits(), 1000u);
}

TEST(Persistence, WideLibraryRoundTrips) {
  SequenceLibrary<256> lib(LearningParams{}, 246);
  lib.add({bits<256>({0, 100, 245}), bits<256>({64, 128, 200})});
  const Bytes bytes = becca::serialize(lib);
  const auto loaded = becca::deserialize_library<256>(bytes.data(), bytes.size());
  EXPECT_EQ(loaded.sequence(0), lib.sequence(0));
}

Engine<64> sample_engine() {
  Engine<64> engine(LearningParams{}, 62);
  const Goal<64> goal(bits({61}));
  engine.observe(bits({1}), goal);
  engine.observe(bits({2}), goal);
  engine.observe(bits({61}), goal);  // stores [1, 2, 61]
  engine.reset_history();
  engine.library().add({bits({3}), bits({4}), bits({5}), bits({61})});
  engine.observe(bits({3, 9}), goal);
  engine.follow(1, 3);
  engine.observe(bits({4}), goal);  // following, 1 step done
  return engine;
}

TEST(Persistence, EngineRoundTripKeepsHistoryAndThePlanBeingFollowed) {
  const auto engine = sample_engine();
  const Bytes bytes = becca::serialize(engine);
  const auto loaded = becca::deserialize_engine<64>(bytes.data(), bytes.size());
  EXPECT_EQ(loaded.n_bits(), 62u);
  EXPECT_EQ(loaded.history(), engine.history());
  EXPECT_EQ(loaded.following(), engine.following());
  EXPECT_EQ(loaded.steps_followed(), 1u);
  EXPECT_EQ(loaded.expectation()->plan, engine.expectation()->plan);
  EXPECT_EQ(loaded.expectation()->observed, engine.expectation()->observed);
  EXPECT_EQ(loaded.library().ids(), engine.library().ids());
  EXPECT_EQ(becca::serialize(loaded), bytes);
}

TEST(Persistence, LoadedEngineContinuesLikeTheOriginal) {
  auto engine = sample_engine();
  const Bytes bytes = becca::serialize(engine);
  auto loaded = becca::deserialize_engine<64>(bytes.data(), bytes.size());
  const Goal<64> goal(bits({61}));
  for (const auto& s : {bits({5}), bits({61})}) EXPECT_EQ(loaded.observe(s, goal), engine.observe(s, goal));
  EXPECT_EQ(becca::serialize(loaded), becca::serialize(engine));
}

// --- Damaged input ------------------------------------------------------------------------

TEST(Persistence, LibraryTruncatedAtEveryOffsetIsAFormatError) {
  const Bytes bytes = becca::serialize(sample_library());
  for (std::size_t size = 0; size < bytes.size(); ++size)
    EXPECT_THROW(becca::deserialize_library<64>(bytes.data(), size), FormatError) << "size " << size;
}

TEST(Persistence, EngineTruncatedAtEveryOffsetIsAFormatError) {
  const Bytes bytes = becca::serialize(sample_engine());
  for (std::size_t size = 0; size < bytes.size(); ++size)
    EXPECT_THROW(becca::deserialize_engine<64>(bytes.data(), size), FormatError) << "size " << size;
}

TEST(Persistence, LibraryWithAnyByteFlippedIsAFormatError) {
  const Bytes bytes = becca::serialize(sample_library());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (std::uint8_t flip : {0x01, 0x80, 0xFF}) {
      Bytes damaged = bytes;
      damaged[i] ^= flip;
      EXPECT_THROW(becca::deserialize_library<64>(damaged.data(), damaged.size()), FormatError) << "byte " << i;
    }
  }
}

TEST(Persistence, EngineWithAnyByteFlippedIsAFormatError) {
  const Bytes bytes = becca::serialize(sample_engine());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    Bytes damaged = bytes;
    damaged[i] ^= 0x10;
    EXPECT_THROW(becca::deserialize_engine<64>(damaged.data(), damaged.size()), FormatError) << "byte " << i;
  }
}

TEST(Persistence, TrailingBytesAreAFormatError) {
  Bytes bytes = becca::serialize(sample_library());
  bytes.insert(bytes.end() - 4, 0);
  fix_checksum(bytes);
  EXPECT_THROW(becca::deserialize_library<64>(bytes.data(), bytes.size()), FormatError);
}

TEST(Persistence, WrongVersionIsAFormatErrorNamingTheVersion) {
  Bytes bytes = becca::serialize(sample_library());
  put_u32(bytes, 8, 2);
  fix_checksum(bytes);
  EXPECT_NE(message_of_load(bytes).find("version 2"), std::string::npos) << message_of_load(bytes);
}

TEST(Persistence, AFileLoadsIntoAnyWidthThatHoldsItsNBits) {
  const Bytes bytes = becca::serialize(sample_library());  // width 64, n_bits 50
  const auto wide = becca::deserialize_library<256>(bytes.data(), bytes.size());
  EXPECT_EQ(wide.n_bits(), 50u);
  EXPECT_EQ(wide.ids(), sample_library().ids());
  // Back at width 64 the bytes are the original ones.
  const auto back = becca::deserialize_library<64>(becca::serialize(wide).data(), becca::serialize(wide).size());
  EXPECT_EQ(becca::serialize(back), bytes);
}

TEST(Persistence, AWideFileLoadsAtItsNarrowestWidthAndPlansThere) {
  // Issue 15 item 5: SequenceLibrary<1024> with n_bits 8, loaded at width 64.
  SequenceLibrary<1024> lib(LearningParams{}, 8);
  lib.add({becca::State<1024>().set(1), becca::State<1024>().set(2)});
  const Bytes bytes = becca::serialize(lib);
  const auto narrow = becca::deserialize_library<64>(bytes.data(), bytes.size());
  const auto plans = narrow.plans(bits({1}), Goal<64>(bits({2})));
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans[0].steps_to_goal, 1u);
}

TEST(Persistence, AWidthTooNarrowForNBitsIsAFormatError) {
  SequenceLibrary<256> lib(LearningParams{}, 100);
  const Bytes bytes = becca::serialize(lib);
  EXPECT_THROW(becca::deserialize_library<64>(bytes.data(), bytes.size()), FormatError);
  const Bytes engine_bytes = becca::serialize(Engine<256>(LearningParams{}, 100));
  EXPECT_THROW(becca::deserialize_engine<64>(engine_bytes.data(), engine_bytes.size()), FormatError);
}

TEST(Persistence, WeightsSaturateSoTheSavedFileLoads) {
  LearningParams p;
  p.initial_weight = 1e308;
  p.reinforce_amount = 1e308;
  SequenceLibrary<64> lib(p, 8);
  const auto id = lib.add({bits({1}), bits({2})});
  lib.reinforce(id);
  lib.add({bits({1}), bits({2})});  // a duplicate reinforces too
  EXPECT_EQ(lib.weight(id), becca::kMaxWeight);
  const Bytes bytes = becca::serialize(lib);
  EXPECT_EQ(becca::deserialize_library<64>(bytes.data(), bytes.size()).weight(id), becca::kMaxWeight);
}

TEST(Persistence, NextIdAboveTheLargestIdIsAFormatError) {
  Bytes bytes = becca::serialize(sample_library());
  const std::size_t next_id_offset = 20 + 4 + 4 * 8 + 8;
  for (int i = 0; i < 8; ++i) bytes[next_id_offset + i] = 0xFF;  // 2^64 - 1
  fix_checksum(bytes);
  EXPECT_NE(message_of_load(bytes).find("next_id"), std::string::npos);
}

TEST(Persistence, TheLastIdIsRefusedInsteadOfWrapping) {
  Bytes bytes = becca::serialize(SequenceLibrary<64>(LearningParams{}, 8));
  const std::size_t next_id_offset = 20 + 4 + 4 * 8 + 8;
  for (int i = 0; i < 8; ++i) bytes[next_id_offset + i] = static_cast<std::uint8_t>(becca::kMaxId >> (8 * i));
  fix_checksum(bytes);
  auto lib = becca::deserialize_library<64>(bytes.data(), bytes.size());
  EXPECT_THROW(lib.add({bits({1}), bits({2})}), std::overflow_error);
  EXPECT_EQ(lib.size(), 0u);
}

TEST(Persistence, EngineFileIsNotALibraryFileAndViceVersa) {
  const Bytes engine_bytes = becca::serialize(sample_engine());
  EXPECT_THROW(becca::deserialize_library<64>(engine_bytes.data(), engine_bytes.size()), FormatError);
  const Bytes lib_bytes = becca::serialize(sample_library());
  EXPECT_THROW(becca::deserialize_engine<64>(lib_bytes.data(), lib_bytes.size()), FormatError);
}

// Offsets of the first record in sample_library(): header 20 + params 44 + next_id + count.
constexpr std::size_t kFirstRecord = 20 + 4 + 4 * 8 + 8 + 8 + 8;

TEST(Persistence, InvalidParametersWithAValidChecksumAreAFormatError) {
  Bytes bytes = becca::serialize(sample_library());
  put_u32(bytes, 20, 1);  // max_length 1
  fix_checksum(bytes);
  EXPECT_NE(message_of_load(bytes).find("max_length"), std::string::npos) << message_of_load(bytes);
}

TEST(Persistence, BitsAboveNBitsWithAValidChecksumAreAFormatError) {
  Bytes bytes = becca::serialize(sample_library());
  put_u32(bytes, 16, 10);  // n_bits 50 -> 10, but a stored state has bit 49 set
  fix_checksum(bytes);
  EXPECT_NE(message_of_load(bytes).find("n_bits"), std::string::npos) << message_of_load(bytes);
}

TEST(Persistence, BadSequenceLengthWithAValidChecksumIsAFormatError) {
  Bytes bytes = becca::serialize(sample_library());
  put_u32(bytes, kFirstRecord + 8, 9);  // length of the first record
  fix_checksum(bytes);
  EXPECT_NE(message_of_load(bytes).find("length"), std::string::npos) << message_of_load(bytes);
}

TEST(Persistence, IdsOutOfOrderWithAValidChecksumAreAFormatError) {
  SequenceLibrary<64> lib;
  lib.add({bits({1}), bits({2})});
  lib.add({bits({3}), bits({4})});
  Bytes bytes = becca::serialize(lib);
  const std::size_t record = 8 + 4 + 8 + 3 * 8 + 2 * 8;
  put_u32(bytes, kFirstRecord + record, 0);  // second id := 0
  fix_checksum(bytes);
  EXPECT_NE(message_of_load(bytes).find("ascending"), std::string::npos) << message_of_load(bytes);
}

TEST(Persistence, DuplicateSequencesWithAValidChecksumAreAFormatError) {
  SequenceLibrary<64> lib;
  lib.add({bits({1}), bits({2})});
  lib.add({bits({1}), bits({3})});
  Bytes bytes = becca::serialize(lib);
  const std::size_t record = 8 + 4 + 8 + 3 * 8 + 2 * 8;
  bytes[kFirstRecord + record + 8 + 4 + 8 + 3 * 8 + 8] = 1u << 2;  // second record's state 1 := {2}
  fix_checksum(bytes);
  EXPECT_NE(message_of_load(bytes).find("duplicate"), std::string::npos) << message_of_load(bytes);
}

TEST(Persistence, HugeSequenceCountWithAValidChecksumIsAFormatError) {
  Bytes bytes = becca::serialize(sample_library());
  for (int i = 0; i < 8; ++i) bytes[kFirstRecord - 8 + i] = 0xFF;
  fix_checksum(bytes);
  EXPECT_THROW(becca::deserialize_library<64>(bytes.data(), bytes.size()), FormatError);
}

// --- Files --------------------------------------------------------------------------------

class PersistenceFiles : public TempDir {};
constexpr std::size_t kHeaderSizeForTests = 20;

TEST_F(PersistenceFiles, SaveThenLoadRoundTrips) {
  const auto lib = sample_library();
  becca::save(lib, path("lib.bin"));
  const auto loaded = becca::load_library<64>(path("lib.bin"));
  EXPECT_EQ(becca::serialize(loaded), becca::serialize(lib));
}

TEST_F(PersistenceFiles, EngineSaveThenLoadRoundTrips) {
  const auto engine = sample_engine();
  becca::save(engine, path("engine.bin"));
  EXPECT_EQ(becca::serialize(becca::load_engine<64>(path("engine.bin"))), becca::serialize(engine));
}

TEST_F(PersistenceFiles, SaveReplacesAnExistingFileAndLeavesNoTemporaryFile) {
  becca::save(sample_library(), path("lib.bin"));
  SequenceLibrary<64> small;
  small.add({bits({1}), bits({2})});
  becca::save(small, path("lib.bin"));
  EXPECT_EQ(becca::load_library<64>(path("lib.bin")).size(), 1u);
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1u);
}

TEST_F(PersistenceFiles, SavingIntoAMissingDirectoryIsAnIoError) {
  EXPECT_THROW(becca::save(sample_library(), path("no/such/dir/lib.bin")), becca::IoError);
}

TEST_F(PersistenceFiles, LoadingAMissingFileIsAnIoError) {
  EXPECT_THROW(becca::load_library<64>(path("missing.bin")), becca::IoError);
}

TEST_F(PersistenceFiles, HeaderTellsKindWidthAndNBits) {
  becca::save(sample_engine(), path("engine.bin"));
  const auto header = becca::read_file_header(path("engine.bin"));
  EXPECT_EQ(header.kind, becca::FileKind::engine);
  EXPECT_EQ(header.version, becca::kFormatVersion);
  EXPECT_EQ(header.width, 64u);
  EXPECT_EQ(header.n_bits, 62u);
}

TEST_F(PersistenceFiles, SavingOverASymlinkIsRefusedAndKeepsTheLink) {
  becca::save(sample_library(), path("real.bin"));
  std::filesystem::create_symlink(path("real.bin"), path("link.bin"));
  EXPECT_THROW(becca::save(sample_library(), path("link.bin")), becca::IoError);
  EXPECT_TRUE(std::filesystem::is_symlink(path("link.bin")));
}

TEST_F(PersistenceFiles, SavingOverADirectoryOrDeviceIsRefused) {
  std::filesystem::create_directory(path("dir.bin"));
  EXPECT_THROW(becca::save(sample_library(), path("dir.bin")), becca::IoError);
  EXPECT_THROW(becca::save(sample_library(), "/dev/null"), becca::IoError);
}

TEST_F(PersistenceFiles, APathWithANulByteIsRefused) {
  EXPECT_THROW(becca::save(sample_library(), path("a") + std::string(1, '\0') + "b"), std::invalid_argument);
}

TEST_F(PersistenceFiles, ATemporaryFileOfAKilledSaveIsRemovedByTheNextSave) {
  // A pid that cannot be running (above the kernel's pid_max of 2^22).
  const std::string stale = path(".lib.bin.becca-tmp-99999999-1");
  std::ofstream(stale) << "half a file";
  const std::string live = path(".lib.bin.becca-tmp-" + std::to_string(::getpid()) + "-1");
  std::ofstream(live) << "a save in progress";
  becca::save(sample_library(), path("lib.bin"));
  EXPECT_FALSE(std::filesystem::exists(stale));
  EXPECT_TRUE(std::filesystem::exists(live));
}

TEST_F(PersistenceFiles, LoadingADeviceIsAnIoError) {
  EXPECT_THROW(becca::load_library<64>("/dev/zero"), becca::IoError);
}

TEST_F(PersistenceFiles, AStreamedLoadReportsADamagedFileAsAChecksumMismatch) {
  Bytes bytes = becca::serialize(sample_library());
  bytes[kHeaderSizeForTests + 2] ^= 0x40;  // max_length: a field error, and a wrong checksum
  std::ofstream(path("bad.bin"), std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                         static_cast<std::streamsize>(bytes.size()));
  try {
    becca::load_library<64>(path("bad.bin"));
    FAIL() << "a damaged file loaded";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
}

TEST_F(PersistenceFiles, TruncatedFileIsAFormatError) {
  becca::save(sample_library(), path("lib.bin"));
  std::filesystem::resize_file(path("lib.bin"), 30);
  EXPECT_THROW(becca::load_library<64>(path("lib.bin")), FormatError);
}

}  // namespace
