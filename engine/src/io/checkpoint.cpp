#include "io/checkpoint.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/run_config.h"
#include "io/atomic_file.h"

namespace wcf {
namespace {

constexpr char kMagic[8] = {'W', 'C', 'F', 'C', 'K', 'P', 'T', '\0'};
constexpr std::uint32_t kVersion = 2;  // 2: density stored as rho - rho0
constexpr std::size_t kHeaderBytes = 296;
constexpr std::size_t kBytesPerParticle = 4 + 1 + 8 + 8 + 5 * 4;  // before padding

std::size_t pad8(std::size_t v) { return (v + 7) & ~static_cast<std::size_t>(7); }

// Bytes of one particle set's arrays (each padded to 8).
std::uint64_t set_bytes(std::uint64_t n) {
  return pad8(4 * n) + pad8(n) + 2 * 8 * n + 5 * pad8(4 * n);
}

// Little-endian fixed-layout header (the offsets of docs/formats.md section 6).
class Header {
 public:
  Header() : b_(kHeaderBytes, 0) {}
  explicit Header(std::vector<unsigned char> b) : b_(std::move(b)) {}
  template <class T>
  void put(std::size_t off, T v) { std::memcpy(b_.data() + off, &v, sizeof(T)); }
  template <class T>
  T get(std::size_t off) const {
    T v;
    std::memcpy(&v, b_.data() + off, sizeof(T));
    return v;
  }
  unsigned char* data() { return b_.data(); }
  const unsigned char* data() const { return b_.data(); }

 private:
  std::vector<unsigned char> b_;
};

// Layout of the scalars: one table for writer and reader.
template <bool Write, class CK>
void layout(Header& h, CK& ck) {
  auto f64 = [&](std::size_t off, auto& v) {
    if constexpr (Write) h.put<double>(off, v); else v = h.get<double>(off);
  };
  auto u64 = [&](std::size_t off, auto& v) {
    if constexpr (Write) h.put<std::uint64_t>(off, v); else v = h.get<std::uint64_t>(off);
  };
  auto& s = ck.solver;
  auto& d = ck.driver;
  u64(24, ck.case_hash);
  f64(56, s.t);
  u64(64, s.step);
  u64(72, s.created);
  u64(80, s.removed);
  u64(88, s.next_id);
  f64(96, s.last_dt);
  for (int k = 0; k < 2; ++k) {
    f64(104 + 8 * k, s.counters.mass_in[k]);
    f64(120 + 8 * k, s.counters.mass_out[k]);
    f64(136 + 8 * k, s.counters.eta_raw[k]);
    f64(152 + 8 * k, s.counters.eta_filtered[k]);
    f64(168 + 8 * k, s.counters.du[k]);
    f64(184 + 8 * k, s.absorb_h0[k]);
    double reserved = 0;  // version 1 held the absorption's target levels at t = 0 (always 0)
    f64(200 + 8 * k, reserved);
  }
  u64(216, d.next_output);
  u64(224, d.n_snapshots);
  u64(232, d.interactions);
  f64(240, d.last_dt);
  f64(248, d.wall_s);
  u64(256, d.logs.run_log);
  u64(264, d.logs.log_csv);
  u64(272, d.last_row_step);
}

class HashingWriter {
 public:
  explicit HashingWriter(AtomicFile& f) : f_(f) {}
  void write(const void* p, std::size_t n) {
    h_ = fnv1a64(p, n, h_);
    f_.write(p, n);
  }
  void array(const void* p, std::size_t n) {
    write(p, n);
    static const char zeros[8] = {0};
    write(zeros, pad8(n) - n);
  }
  std::uint64_t hash() const { return h_; }

 private:
  AtomicFile& f_;
  std::uint64_t h_ = kFnvOffset;
};

void write_set(HashingWriter& w, const ParticleSet& ps) {
  const std::size_t n = ps.size();
  w.array(ps.id.data(), 4 * n);
  w.array(ps.type.data(), n);
  w.array(ps.x.data(), 8 * n);
  w.array(ps.z.data(), 8 * n);
  for (const auto* v : {&ps.vx, &ps.vz, &ps.rho_dev, &ps.gx, &ps.gz}) w.array(v->data(), 4 * n);
}

std::size_t read_set(const std::vector<unsigned char>& buf, std::size_t off, std::size_t n,
                     ParticleSet& ps) {
  ps.resize(n);
  auto take = [&](void* dst, std::size_t bytes) {
    std::memcpy(dst, buf.data() + off, bytes);
    off += pad8(bytes);
  };
  take(ps.id.data(), 4 * n);
  take(ps.type.data(), n);
  take(ps.x.data(), 8 * n);
  take(ps.z.data(), 8 * n);
  for (auto* v : {&ps.vx, &ps.vz, &ps.rho_dev, &ps.gx, &ps.gz}) take(v->data(), 4 * n);
  return off;
}

}  // namespace

std::uint64_t fnv1a64(const void* data, std::size_t bytes, std::uint64_t h) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

std::uint64_t hash_files(const std::vector<std::string>& paths) {
  std::uint64_t h = kFnvOffset;
  std::vector<char> chunk(1 << 16);
  for (const auto& p : paths) {
    std::ifstream in(p, std::ios::binary);
    if (!in) throw InputError(p + ": cannot open (needed for the case hash of the checkpoint)");
    while (in) {
      in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
      h = fnv1a64(chunk.data(), static_cast<std::size_t>(in.gcount()), h);
    }
    const unsigned char sep = 0xff;  // file boundary
    h = fnv1a64(&sep, 1, h);
  }
  return h;
}

void write_checkpoint(const std::string& path, const Checkpoint& ck, bool durable) {
  const std::uint64_t na = ck.solver.active.size(), ni = ck.solver.inactive.size();
  const std::uint64_t file_bytes = kHeaderBytes + set_bytes(na) + set_bytes(ni) + 8;
  Header h;
  std::memcpy(h.data(), kMagic, 8);
  h.put<std::uint32_t>(8, kVersion);
  h.put<std::uint32_t>(12, 0);
  h.put<std::uint64_t>(16, file_bytes);
  char backend[16] = {0};
  std::memcpy(backend, ck.backend.c_str(), std::min<std::size_t>(ck.backend.size(), 15));
  std::memcpy(h.data() + 32, backend, 16);
  h.put<std::int32_t>(48, ck.threads);
  h.put<std::uint32_t>(52, ck.driver.restarts);
  layout<true>(h, ck);
  h.put<std::uint64_t>(280, na);
  h.put<std::uint64_t>(288, ni);
  AtomicFile f(path, durable);
  HashingWriter w(f);
  w.write(h.data(), kHeaderBytes);
  write_set(w, ck.solver.active);
  write_set(w, ck.solver.inactive);
  const std::uint64_t sum = w.hash();
  f.write(&sum, 8);
  if (f.bytes_written() != file_bytes)
    throw OutputError(path + ": internal error: wrote " + std::to_string(f.bytes_written()) +
                      " bytes, expected " + std::to_string(file_bytes));
  f.commit();
}

Checkpoint read_checkpoint(const std::string& path) {
  auto fail = [&](const std::string& what) -> void { throw InputError(path + ": " + what); };
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open the checkpoint (no complete checkpoint: was the run started without "
                "--restart first, and did it reach its first output?)");
  std::vector<unsigned char> buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (buf.size() < kHeaderBytes + 8)
    fail("truncated: " + std::to_string(buf.size()) + " bytes, a checkpoint has at least " +
         std::to_string(kHeaderBytes + 8));
  if (std::memcmp(buf.data(), kMagic, 8) != 0) fail("bad magic (expected \"WCFCKPT\\0\"; not a checkpoint)");
  Header h(std::vector<unsigned char>(buf.begin(), buf.begin() + kHeaderBytes));
  const auto version = h.get<std::uint32_t>(8);
  if (version != kVersion)
    fail("unsupported checkpoint version " + std::to_string(version) + " (expected " + std::to_string(kVersion) + ")");
  const auto file_bytes = h.get<std::uint64_t>(16);
  if (file_bytes != buf.size())
    fail("file_bytes = " + std::to_string(file_bytes) + " but the file has " +
         std::to_string(buf.size()) + " bytes (truncated or corrupt)");
  std::uint64_t stored;
  std::memcpy(&stored, buf.data() + buf.size() - 8, 8);
  if (fnv1a64(buf.data(), buf.size() - 8) != stored) fail("checksum mismatch (corrupt checkpoint)");
  const auto na = h.get<std::uint64_t>(280), ni = h.get<std::uint64_t>(288);
  if (na > buf.size() / kBytesPerParticle || ni > buf.size() / kBytesPerParticle ||
      kHeaderBytes + set_bytes(na) + set_bytes(ni) + 8 != file_bytes)
    fail("particle counts (" + std::to_string(na) + " active, " + std::to_string(ni) +
         " inactive) do not match the file size");
  Checkpoint ck;
  char backend[17] = {0};
  std::memcpy(backend, h.data() + 32, 16);
  ck.backend = backend;
  ck.threads = h.get<std::int32_t>(48);
  ck.driver.restarts = h.get<std::uint32_t>(52);
  layout<false>(h, ck);
  std::size_t off = read_set(buf, kHeaderBytes, na, ck.solver.active);
  read_set(buf, off, ni, ck.solver.inactive);
  ck.solver.counters.n_inactive = ni;
  return ck;
}

}  // namespace wcf
