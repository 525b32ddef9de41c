// WCFSNAP v1 snapshot write/read round trip and validation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/run_config.h"
#include "io/snapshot.h"

using namespace wcf;
namespace fs = std::filesystem;

namespace {

constexpr double kRho0 = 1000.0;

// Densities as rho - rho0 (rho 1001.5, 1000, 999, 1000.2, 1000.7 kg/m^3).
ParticleSet sample() {
  ParticleSet ps;
  ps.push_back(10, kFluid, 0.123456789012345, -1e-9, 0.5f, -0.25f, 1.5f);
  ps.push_back(3, kBoundary, -0.01, -0.02, 0.f, 0.f, 0.f, 0.02f, 0.04f);
  ps.push_back(77, kInlet, 1.0, 0.5, 0.3f, 0.f, -1.f);
  ps.push_back(5, kOutlet, 2.0, 0.25, 0.1f, 0.2f, 0.2f);
  ps.push_back(6, kFluid, 3.0, 0.75, -0.1f, 0.f, 0.7f);
  return ps;
}

// The file's "rho" is f32 rho0 + rho_dev: read back, rho_dev is within half an ulp of 1000
// (3.1e-5 kg/m^3) of what was written.
void expect_dev_near(const std::vector<float>& got, const std::vector<float>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 3.1e-5) << "particle " << i;
}

std::string tmp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("wcf_test_" + name)).string();
}

}  // namespace

TEST(Snapshot, RoundTripAllFields) {
  const ParticleSet ps = sample();
  const std::vector<float> p = {1.f, 2.f, 3.f, 4.f, 5.f};
  const std::string path = tmp_path("snap_all.bin");
  write_snapshot(path, ps, &p, {"x", "z", "vx", "vz", "rho", "p", "gx", "gz"}, kRho0, 1.25, 4321);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const Snapshot s = read_snapshot(path, kRho0);
  EXPECT_EQ(s.time, 1.25);
  EXPECT_EQ(s.step, 4321u);
  EXPECT_EQ(s.particles.id, ps.id);
  EXPECT_EQ(s.particles.type, ps.type);
  EXPECT_EQ(s.particles.x, ps.x);
  EXPECT_EQ(s.particles.z, ps.z);
  EXPECT_EQ(s.particles.vx, ps.vx);
  EXPECT_EQ(s.particles.vz, ps.vz);
  expect_dev_near(s.particles.rho_dev, ps.rho_dev);
  EXPECT_EQ(s.particles.gx, ps.gx);
  EXPECT_EQ(s.particles.gz, ps.gz);
  EXPECT_EQ(s.p, p);
  EXPECT_EQ(s.fields.size(), 10u);
  // header layout (formats.md): n at 16, counts at 24..48, file_bytes at 72
  std::ifstream f(path, std::ios::binary);
  std::vector<char> buf((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::uint64_t n, nb, nbytes;
  std::memcpy(&n, buf.data() + 16, 8);
  std::memcpy(&nb, buf.data() + 32, 8);
  std::memcpy(&nbytes, buf.data() + 72, 8);
  EXPECT_EQ(n, 5u);
  EXPECT_EQ(nb, 1u);
  EXPECT_EQ(nbytes, buf.size());
  EXPECT_EQ(std::string(buf.data(), 7), "WCFSNAP");
  fs::remove(path);
}

TEST(Snapshot, SubsetOfFieldsAlwaysHasIdAndType) {
  const ParticleSet ps = sample();
  const std::string path = tmp_path("snap_sub.bin");
  write_snapshot(path, ps, nullptr, {"rho", "x"}, kRho0, 0.0, 0);
  const Snapshot s = read_snapshot(path, kRho0);
  ASSERT_EQ(s.fields, (std::vector<std::string>{"id", "type", "rho", "x"}));
  expect_dev_near(s.particles.rho_dev, ps.rho_dev);
  EXPECT_TRUE(s.p.empty());
  EXPECT_FALSE(s.has("z"));
  EXPECT_THROW(write_snapshot(path, ps, nullptr, {"p"}, kRho0, 0.0, 0), std::runtime_error);
  EXPECT_THROW(write_snapshot(path, ps, nullptr, {"temperature"}, kRho0, 0.0, 0), std::runtime_error);
  fs::remove(path);
}

// gencase writes "rho" as f64 (formats.md section 1): rho - rho0 then starts exact to float
// precision of the deviation, not to an ulp of 1000 (a density step of 1e-6 kg/m^3 survives).
TEST(Snapshot, ReadsDensityWrittenAsDouble) {
  const std::string path = tmp_path("snap_f64.bin");
  const std::uint64_t n = 2;
  const std::vector<double> rho = {1000.000001, 1000.7000015};
  // header 88 + 3 entries x 32 = 184; arrays: id u32 at 184 (8 bytes), type u8 at 192 (8), rho f64 at 200 (16)
  std::vector<unsigned char> b(216, 0);
  auto put = [&](std::size_t off, const void* v, std::size_t k) { std::memcpy(b.data() + off, v, k); };
  auto u32 = [&](std::size_t off, std::uint32_t v) { put(off, &v, 4); };
  auto u64 = [&](std::size_t off, std::uint64_t v) { put(off, &v, 8); };
  put(0, "WCFSNAP", 8);
  u32(8, 1);
  u32(12, 2);
  u64(16, n);
  u64(24, n);
  u64(72, b.size());
  u32(80, 3);
  const char* names[3] = {"id", "type", "rho"};
  const std::uint32_t dtypes[3] = {2, 1, 4};
  const std::uint64_t offs[3] = {184, 192, 200};
  for (int i = 0; i < 3; ++i) {
    put(88 + 32 * i, names[i], std::strlen(names[i]));
    u32(88 + 32 * i + 16, dtypes[i]);
    u32(88 + 32 * i + 20, 1);
    u64(88 + 32 * i + 24, offs[i]);
  }
  u32(184, 1);
  u32(188, 2);
  put(200, rho.data(), 16);
  {
    std::ofstream o(path, std::ios::binary | std::ios::trunc);
    o.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
  const Snapshot s = read_snapshot(path, kRho0);
  ASSERT_EQ(s.particles.size(), 2u);
  EXPECT_NEAR(s.particles.rho_dev[0], 1e-6, 1e-12);
  EXPECT_NEAR(s.particles.rho_dev[1], 0.7000015, 1e-7);
  // a float rho could not hold the first: 1000.000001f == 1000.f
  EXPECT_EQ(static_cast<float>(rho[0]), 1000.f);
  // u32 where rho is expected: rejected, naming both accepted dtypes
  u32(88 + 32 * 2 + 16, 2);
  {
    std::ofstream o(path, std::ios::binary | std::ios::trunc);
    o.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  }
  try {
    read_snapshot(path, kRho0);
    ADD_FAILURE() << "a u32 rho was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'rho'): dtype 2, expected 3 or 4"), std::string::npos) << e.what();
  }
  fs::remove(path);
}

TEST(Snapshot, RejectsTruncatedAndCorruptFiles) {
  const ParticleSet ps = sample();
  const std::string path = tmp_path("snap_bad.bin");
  write_snapshot(path, ps, nullptr, {"x", "z"}, kRho0, 0.0, 0);
  std::ifstream f(path, std::ios::binary);
  std::vector<char> buf((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  f.close();
  auto write = [&](const std::vector<char>& b) {
    std::ofstream o(path, std::ios::binary | std::ios::trunc);
    o.write(b.data(), b.size());
  };
  auto message_of = [&]() -> std::string {
    try {
      read_snapshot(path, kRho0);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  std::vector<char> cut(buf.begin(), buf.end() - 8);
  write(cut);
  EXPECT_NE(message_of().find("truncated"), std::string::npos) << message_of();
  std::vector<char> bad = buf;
  bad[0] = 'X';
  write(bad);
  EXPECT_NE(message_of().find("magic"), std::string::npos);
  bad = buf;
  bad[88 + 2 * 32 + 16] = 3;  // dtype of field 'x' -> f32
  write(bad);
  EXPECT_NE(message_of().find("dtype"), std::string::npos) << message_of();
  bad = buf;
  bad[24] = 9;  // n_fluid wrong
  write(bad);
  EXPECT_NE(message_of().find("count"), std::string::npos) << message_of();
  EXPECT_NE(message_of().find(path), std::string::npos);
  fs::remove(path);
}

// Header checks that run before anything is allocated: a corrupt n cannot exhaust memory;
// overlapping arrays, a non-zero reserved word and a non-finite time are rejected by name.
TEST(Snapshot, ValidatesSizesBeforeAllocating) {
  const ParticleSet ps = sample();
  const std::string path = tmp_path("snap_sizes.bin");
  write_snapshot(path, ps, nullptr, {"x", "z"}, kRho0, 0.0, 0);
  std::ifstream f(path, std::ios::binary);
  const std::vector<char> buf((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  f.close();
  auto message_of = [&](const std::vector<char>& b) -> std::string {
    {
      std::ofstream o(path, std::ios::binary | std::ios::trunc);
      o.write(b.data(), b.size());
    }
    try {
      read_snapshot(path, kRho0);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  auto put_u64 = [](std::vector<char>& b, std::size_t off, std::uint64_t v) {
    std::memcpy(b.data() + off, &v, 8);
  };
  std::vector<char> bad = buf;
  put_u64(bad, 16, 1ull << 61);  // n
  put_u64(bad, 24, (1ull << 61) - 4);  // n_fluid: the counts still sum to n
  const std::string huge = message_of(bad);
  EXPECT_NE(huge.find("exceeds the file size"), std::string::npos) << huge;
  bad = buf;
  const std::uint64_t off_x = [&] { std::uint64_t v; std::memcpy(&v, buf.data() + 88 + 2 * 32 + 24, 8); return v; }();
  put_u64(bad, 88 + 3 * 32 + 24, off_x);  // 'z' at the offset of 'x'
  EXPECT_NE(message_of(bad).find("overlaps that of field 'x'"), std::string::npos) << message_of(bad);
  bad = buf;
  bad[84] = 1;
  EXPECT_NE(message_of(bad).find("reserved header word"), std::string::npos) << message_of(bad);
  bad = buf;
  const double nan = std::nan("");
  std::memcpy(bad.data() + 56, &nan, 8);
  EXPECT_NE(message_of(bad).find("time is not finite"), std::string::npos) << message_of(bad);
  EXPECT_EQ(message_of(buf), "");
  fs::remove(path);
}

// An interrupted writer leaves only PATH.tmp (removed here), never a partial PATH.
TEST(Snapshot, WriteLeavesNoTemporaryFile) {
  const std::string path = tmp_path("snap_atomic.bin");
  write_snapshot(path, sample(), nullptr, {"x"}, kRho0, 0.0, 0);
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const std::string missing_dir = tmp_path("no_such_dir") + "/snap.bin";
  try {
    write_snapshot(missing_dir, sample(), nullptr, {"x"}, kRho0, 0.0, 0);
    ADD_FAILURE() << "writing into a missing directory succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing_dir + ".tmp: cannot create"), std::string::npos)
        << e.what();
  }
  fs::remove(path);
}
