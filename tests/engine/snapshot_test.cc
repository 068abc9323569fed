// Snapshots: a run restored from a snapshot continues bit for bit like the run that saved it,
// and a file that is not a whole, valid snapshot is refused with a std::runtime_error.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>

#include "engine/world.h"
#include "engine/scenes/pour_periodic.h"
#include "engine/scenes/settle_demo.h"
#include "tests/engine/test_support.h"

namespace interlock {
namespace {

// Removes the file when the test ends, pass or fail.
struct TempFile {
  std::string path;
  explicit TempFile(const std::string& stem) : path(test::TempPath(stem)) {}
  ~TempFile() { std::remove(path.c_str()); }
};

std::vector<char> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void WriteBytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// First index where two arrays differ bitwise (EXPECT_EQ semantics on doubles), or -1.
template <typename T>
std::int64_t FirstDifference(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!(a[k] == b[k])) return static_cast<std::int64_t>(k);
  }
  return -1;
}

void ExpectIdentical(const World& a, const World& b) {
  const Bodies& x = a.bodies();
  const Bodies& y = b.bodies();
  EXPECT_EQ(a.step_count(), b.step_count());
  EXPECT_EQ(a.time(), b.time());
  ASSERT_EQ(x.size(), y.size());
  EXPECT_EQ(FirstDifference(x.id, y.id), -1) << "slot order differs";
  EXPECT_EQ(FirstDifference(x.position, y.position), -1) << "positions differ";
  EXPECT_EQ(FirstDifference(x.velocity, y.velocity), -1) << "velocities differ";
  EXPECT_EQ(FirstDifference(x.angular_velocity, y.angular_velocity), -1) << "spins differ";
  EXPECT_EQ(FirstDifference(x.force, y.force), -1) << "forces differ";
  const PairList& p = a.state().pairs;
  const PairList& q = b.state().pairs;
  EXPECT_EQ(p.first, q.first);
  EXPECT_EQ(p.second, q.second);
  EXPECT_EQ(p.touching, q.touching);
  EXPECT_EQ(FirstDifference(p.shear, q.shear), -1) << "shear histories differ";
  EXPECT_EQ(FirstDifference(p.rolling, q.rolling), -1) << "rolling moments differ";
  const WallPairList& u = a.state().wall_pairs;
  const WallPairList& v = b.state().wall_pairs;
  EXPECT_EQ(u.body, v.body);
  EXPECT_EQ(u.touching, v.touching);
  EXPECT_EQ(FirstDifference(u.shear, v.shear), -1) << "wall shear histories differ";
  ASSERT_EQ(a.state().walls.size(), b.state().walls.size());
  for (std::size_t w = 0; w < a.state().walls.size(); ++w) {
    EXPECT_EQ(a.state().walls[w].force, b.state().walls[w].force);
  }
}

World SettlingScene(int threads) {
  PourSceneOptions o;
  o.world.threads = threads;
  return MakePourScene(JitteredLattice(2, 3), {}, o);  // 512 spheres
}

// Runs `before` steps, saves, runs `after` more; restores and runs `after`: the two must agree
// bit for bit.
void ExpectRoundTripBitForBit(World original, int before, int after) {
  TempFile file("roundtrip");
  ASSERT_TRUE(original.Run(before).ok());
  // The saved state must carry real contact history, or the test proves little.
  std::size_t shear_history = 0;
  for (std::size_t k = 0; k < original.state().pairs.size(); ++k) {
    shear_history += original.state().pairs.touching[k] &&
                     SquaredNorm(original.state().pairs.shear[k]) > 0.0;
  }
  ASSERT_GT(shear_history, 20u) << "too few contacts with shear history at the save point";
  std::size_t wall_history = 0;
  for (std::size_t k = 0; k < original.state().wall_pairs.size(); ++k) {
    wall_history += original.state().wall_pairs.touching[k];
  }
  ASSERT_GT(wall_history, 10u);

  original.SaveSnapshot(file.path);
  const auto rebuilds_before = original.stage_times().neighbor_rebuilds;
  ASSERT_TRUE(original.Run(after).ok());
  ASSERT_GT(original.stage_times().neighbor_rebuilds, rebuilds_before)
      << "the continuation should cross a neighbour rebuild (history transfer)";

  World restored = World::LoadSnapshot(file.path);
  EXPECT_EQ(restored.step_count(), before);
  EXPECT_EQ(restored.time_step(), original.time_step());
  EXPECT_EQ(restored.skin(), original.skin());
  EXPECT_EQ(restored.thread_count(), original.thread_count());
  ASSERT_TRUE(restored.Run(after).ok());
  ExpectIdentical(original, restored);
}

TEST(Snapshot, SettlingSceneContinuesBitForBit) {
  ExpectRoundTripBitForBit(SettlingScene(1), 4500, 1500);
}

TEST(Snapshot, RollingResistanceContinuesBitForBit) {
  // The rolling moments are contact history too (engine/rolling_resistance.h).
  World world = SettlingScene(1);
  ContactProperties c = world.model().materials[0].contact;
  c.rolling_friction = 0.1;
  world.SetPairProperties(0, 0, c);
  ASSERT_TRUE(world.Run(4500).ok());
  std::size_t rolling = 0;
  for (std::size_t k = 0; k < world.state().pairs.size(); ++k) {
    rolling += SquaredNorm(world.state().pairs.rolling[k]) > 0.0;
  }
  ASSERT_GT(rolling, 20u) << "too few contacts with a rolling moment";
  TempFile file("rolling");
  world.SaveSnapshot(file.path);
  const auto rebuilds_before = world.stage_times().neighbor_rebuilds;
  ASSERT_TRUE(world.Run(1500).ok());
  ASSERT_GT(world.stage_times().neighbor_rebuilds, rebuilds_before)
      << "the continuation should cross a neighbour rebuild (the moments' transfer)";
  World restored = World::LoadSnapshot(file.path);
  ASSERT_TRUE(restored.Run(1500).ok());
  ExpectIdentical(world, restored);
}

TEST(Snapshot, DenseBedTwoThreadsContinuesBitForBit) {
  // Two threads: per-thread force buffers are not saved and must not need to be.
  ExpectRoundTripBitForBit(test::DenseBed(2), 300, 400);
}

TEST(Snapshot, ResavedSnapshotRestoresTheSameRun) {
  // Save, restore, save again: both files restore runs identical bit for bit.
  TempFile a("first"), b("second");
  World world = SettlingScene(1);
  ASSERT_TRUE(world.Run(3000).ok());
  world.SaveSnapshot(a.path);
  World::LoadSnapshot(a.path).SaveSnapshot(b.path);
  EXPECT_EQ(ReadBytes(a.path).size(), ReadBytes(b.path).size());
  World from_a = World::LoadSnapshot(a.path);
  World from_b = World::LoadSnapshot(b.path);
  ASSERT_TRUE(from_a.Run(1000).ok());
  ASSERT_TRUE(from_b.Run(1000).ok());
  ExpectIdentical(from_a, from_b);
}

// Saving the same state twice gives the same file: structs with padding (Domain,
// ContactProperties) are written field by field (raw structs once left 3 stray bytes).
TEST(Snapshot, ResaveIsByteIdentical) {
  TempFile a("first"), b("second");
  World world = SettlingScene(1);
  ASSERT_TRUE(world.Run(3000).ok());
  world.SaveSnapshot(a.path);
  World::LoadSnapshot(a.path).SaveSnapshot(b.path);
  const auto bytes_a = ReadBytes(a.path), bytes_b = ReadBytes(b.path);
  ASSERT_EQ(bytes_a.size(), bytes_b.size());
  std::vector<std::size_t> differing;
  for (std::size_t k = 0; k < bytes_a.size(); ++k) {
    if (bytes_a[k] != bytes_b[k]) differing.push_back(k);
  }
  EXPECT_TRUE(differing.empty()) << "re-saving a restored world changed " << differing.size()
                                 << " bytes, the first at offset "
                                 << (differing.empty() ? 0 : differing[0]);
}

TEST(Snapshot, RestoreBeforeFirstStep) {
  // A prepared but never stepped world: the restored one starts from the same forces.
  TempFile file("fresh");
  World world = SettlingScene(1);
  world.Prepare();
  world.SaveSnapshot(file.path);
  World restored = World::LoadSnapshot(file.path);
  ASSERT_TRUE(world.Run(500).ok());
  ASSERT_TRUE(restored.Run(500).ok());
  ExpectIdentical(world, restored);
}

void ExpectRefused(const std::string& path, const std::string& what_fragment) {
  try {
    World::LoadSnapshot(path);
    ADD_FAILURE() << "LoadSnapshot accepted a bad file";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << "message should name the file: " << what;
    EXPECT_NE(what.find(what_fragment), std::string::npos) << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected std::runtime_error, got another exception: " << e.what();
  }
}

TEST(Snapshot, TruncatedFilesAreRefused) {
  TempFile good("good"), cut("cut");
  World world = SettlingScene(1);
  ASSERT_TRUE(world.Run(2000).ok());
  world.SaveSnapshot(good.path);
  const std::vector<char> bytes = ReadBytes(good.path);
  ASSERT_GT(bytes.size(), 1000u);
  const std::size_t n = bytes.size();
  // Empty, inside the magic, inside the version, inside the options, inside the body arrays,
  // and one byte short of the end (inside the final energy ledger).
  for (std::size_t length : {std::size_t{0}, std::size_t{5}, std::size_t{8}, std::size_t{10},
                             std::size_t{12}, std::size_t{40}, std::size_t{300}, n / 3, n / 2,
                             n - 41, n - 1}) {
    SCOPED_TRACE("truncated to " + std::to_string(length) + " of " + std::to_string(n) + " bytes");
    WriteBytes(cut.path, std::vector<char>(bytes.begin(), bytes.begin() + length));
    ExpectRefused(cut.path, length < 8 ? "wrong magic" : "");
  }
}

TEST(Snapshot, MissingFileIsRefused) {
  const std::string path = test::TempPath("does_not_exist");
  std::remove(path.c_str());
  EXPECT_THROW(World::LoadSnapshot(path), std::runtime_error);
}

TEST(Snapshot, GarbageIsRefused) {
  TempFile file("garbage");
  std::mt19937_64 rng(99);
  std::vector<char> noise(4096);
  for (char& c : noise) c = static_cast<char>(rng());
  WriteBytes(file.path, noise);
  ExpectRefused(file.path, "wrong magic");

  // A text file.
  const std::string text = "x y z\n0.1 0.2 0.3\n";
  WriteBytes(file.path, std::vector<char>(text.begin(), text.end()));
  ExpectRefused(file.path, "wrong magic");

  // The right magic followed by noise.
  const char magic[8] = {'I', 'L', 'S', 'N', 'A', 'P', '\0', '\0'};
  std::copy(magic, magic + 8, noise.begin());
  noise[8] = 1;  // version 1 in little-endian
  noise[9] = noise[10] = noise[11] = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    std::mt19937_64 r(seed);
    for (std::size_t k = 12; k < noise.size(); ++k) noise[k] = static_cast<char>(r());
    WriteBytes(file.path, noise);
    SCOPED_TRACE("noise seed " + std::to_string(seed));
    ExpectRefused(file.path, "not a valid Interlock snapshot");
  }
}

TEST(Snapshot, WrongVersionIsRefused) {
  TempFile file("version");
  World world = SettlingScene(1);
  world.Prepare();
  world.SaveSnapshot(file.path);
  std::vector<char> bytes = ReadBytes(file.path);
  bytes[8] = 99;  // newer than this build
  WriteBytes(file.path, bytes);
  ExpectRefused(file.path, "format version 99");
  bytes[8] = 4;  // older than the oldest it reads (5)
  WriteBytes(file.path, bytes);
  ExpectRefused(file.path, "format version 4");
}

// Offset of the 64-bit count that precedes the body position array: found as the count n
// followed by the bytes of position[0].
std::size_t PositionCountOffset(const std::vector<char>& bytes, const World& world) {
  const std::uint64_t n = world.bodies().size();
  std::vector<char> pattern(8 + sizeof(Vec3));
  std::memcpy(pattern.data(), &n, 8);
  std::memcpy(pattern.data() + 8, &world.bodies().position[0], sizeof(Vec3));
  const auto it = std::search(bytes.begin(), bytes.end(), pattern.begin(), pattern.end());
  return it == bytes.end() ? 0 : static_cast<std::size_t>(it - bytes.begin());
}

// Lowers the address-space limit while alive, so that an absurd allocation fails with
// std::bad_alloc instead of exhausting the machine. Not under AddressSanitizer, which needs a
// huge address space of its own.
class AddressSpaceLimit {
 public:
  explicit AddressSpaceLimit(rlim_t bytes) {
    ok_ = getrlimit(RLIMIT_AS, &saved_) == 0;
    if (!ok_) return;
    rlimit lowered = saved_;
    lowered.rlim_cur = std::min<rlim_t>(bytes, saved_.rlim_max);
    ok_ = setrlimit(RLIMIT_AS, &lowered) == 0;
  }
  ~AddressSpaceLimit() {
    if (ok_) setrlimit(RLIMIT_AS, &saved_);
  }
  bool ok() const { return ok_; }

 private:
  rlimit saved_{};
  bool ok_ = false;
};

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kUnderAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kUnderAsan = true;
#else
constexpr bool kUnderAsan = false;
#endif
#else
constexpr bool kUnderAsan = false;
#endif

// A corrupted array count is refused with a runtime_error before any allocation (it once threw
// std::bad_alloc, or with overcommit could exhaust memory).
TEST(Snapshot, CorruptArrayLengthIsRefused) {
  // One flipped bit in an array length (2^35 + 512 positions: 0.8 TB) must be caught by
  // comparing with the bytes left in the file, not by attempting the allocation.
  if (kUnderAsan) GTEST_SKIP() << "needs an address-space limit, incompatible with ASan";
  TempFile good("good"), bad("bad");
  World world = SettlingScene(1);
  world.Prepare();
  world.SaveSnapshot(good.path);
  std::vector<char> bytes = ReadBytes(good.path);
  const std::size_t at = PositionCountOffset(bytes, world);
  ASSERT_GT(at, 12u) << "position array not found in the file";
  bytes[at + 4] ^= 0x08;  // bit 35 of the count
  WriteBytes(bad.path, bytes);
  AddressSpaceLimit limit(std::size_t{16} << 30);  // 16 GiB
  ASSERT_TRUE(limit.ok());
  ExpectRefused(bad.path, "not a valid Interlock snapshot");
}

// LoadSnapshot checks that the body arrays have one entry per body and that pair slots are in
// range before building a world from them.
TEST(Snapshot, InconsistentArrayLengthsAreRefused) {
  // A well-formed file whose velocity array is one body short: the arrays no longer describe
  // the same bodies, and stepping such a world would read past the end of an array.
  TempFile good("good"), bad("bad");
  World world = SettlingScene(1);
  world.Prepare();
  world.SaveSnapshot(good.path);
  std::vector<char> bytes = ReadBytes(good.path);
  const std::size_t at = PositionCountOffset(bytes, world);
  ASSERT_GT(at, 12u);
  const std::uint64_t n = world.bodies().size();
  const std::size_t velocity_count = at + 8 + n * sizeof(Vec3);
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + velocity_count, 8);
  ASSERT_EQ(stored, n) << "layout assumption: the velocity array follows the positions";
  const std::uint64_t shorter = n - 1;
  std::memcpy(bytes.data() + velocity_count, &shorter, 8);
  const std::size_t last_velocity = velocity_count + 8 + shorter * sizeof(Vec3);
  bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(last_velocity),
              bytes.begin() + static_cast<std::ptrdiff_t>(last_velocity + sizeof(Vec3)));
  WriteBytes(bad.path, bytes);
  ExpectRefused(bad.path, "not a valid Interlock snapshot");
}

}  // namespace
}  // namespace interlock
