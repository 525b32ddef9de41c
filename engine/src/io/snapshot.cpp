#include "io/snapshot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <type_traits>

#include "core/run_config.h"
#include "io/atomic_file.h"

namespace wcf {
namespace {

constexpr char kMagic[8] = {'W', 'C', 'F', 'S', 'N', 'A', 'P', '\0'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 88;
constexpr std::size_t kEntryBytes = 32;
enum Dtype : std::uint32_t { kU8 = 1, kU32 = 2, kF32 = 3, kF64 = 4 };

std::size_t dtype_size(std::uint32_t d) {
  switch (d) {
    case kU8: return 1;
    case kU32: return 4;
    case kF32: return 4;
    case kF64: return 8;
    default: return 0;
  }
}

// Dtype of each field of version 1 as written ("rho" is also read as f64: gencase writes the
// initial densities in double so that rho - rho0 starts exact, formats.md section 1).
const std::map<std::string, std::uint32_t>& field_dtypes() {
  static const std::map<std::string, std::uint32_t> m = {
      {"id", kU32}, {"type", kU8}, {"x", kF64},  {"z", kF64},  {"vx", kF32},
      {"vz", kF32}, {"rho", kF32}, {"p", kF32}, {"gx", kF32}, {"gz", kF32}};
  return m;
}

std::size_t pad8(std::size_t v) { return (v + 7) & ~static_cast<std::size_t>(7); }

template <class T>
void put(std::vector<unsigned char>& buf, std::size_t off, T v) {
  std::memcpy(buf.data() + off, &v, sizeof(T));
}
template <class T>
T get(const std::vector<unsigned char>& buf, std::size_t off) {
  T v;
  std::memcpy(&v, buf.data() + off, sizeof(T));
  return v;
}

// The column of field n: in ps, or p for "p" (a null p: none). nullptr for "rho" (converted
// from / to rho_dev by the writer and the reader) and for names without a column. Const for the
// writer, mutable for the reader.
template <class PS, class PV>
auto field_column(PS& ps, PV* p, const std::string& n) {
  using Ptr = std::conditional_t<std::is_const_v<PS>, const void*, void*>;
  if (n == "id") return Ptr(ps.id.data());
  if (n == "type") return Ptr(ps.type.data());
  if (n == "x") return Ptr(ps.x.data());
  if (n == "z") return Ptr(ps.z.data());
  if (n == "vx") return Ptr(ps.vx.data());
  if (n == "vz") return Ptr(ps.vz.data());
  if (n == "gx") return Ptr(ps.gx.data());
  if (n == "gz") return Ptr(ps.gz.data());
  if (n == "p" && p) return Ptr(p->data());
  return Ptr(nullptr);
}

}  // namespace

bool Snapshot::has(const std::string& name) const {
  for (const auto& f : fields)
    if (f == name) return true;
  return false;
}

void write_snapshot(const std::string& path, const ParticleSet& ps, const std::vector<float>* p,
                    const std::vector<std::string>& fields, double rho0, double time,
                    std::uint64_t step, bool durable) {
  std::vector<std::string> names = {"id", "type"};
  for (const auto& f : fields) {
    if (f == "id" || f == "type") continue;
    if (field_dtypes().count(f) == 0)
      throw std::runtime_error("write_snapshot: unknown field '" + f + "'");
    names.push_back(f);
  }
  const std::size_t n = ps.size();
  if (p == nullptr || p->size() != n) {
    for (const auto& f : names)
      if (f == "p") throw std::runtime_error("write_snapshot: field 'p' requested but not given");
  }
  const auto counts = ps.count_by_type();
  const std::size_t table_end = kHeaderBytes + kEntryBytes * names.size();
  std::vector<std::size_t> offsets;
  std::size_t off = pad8(table_end);
  for (const auto& f : names) {
    offsets.push_back(off);
    off = pad8(off + n * dtype_size(field_dtypes().at(f)));
  }
  const std::size_t file_bytes = off;

  std::vector<unsigned char> head(pad8(table_end), 0);
  std::memcpy(head.data(), kMagic, 8);
  put<std::uint32_t>(head, 8, kVersion);
  put<std::uint32_t>(head, 12, 2);
  put<std::uint64_t>(head, 16, n);
  put<std::uint64_t>(head, 24, counts[kFluid]);
  put<std::uint64_t>(head, 32, counts[kBoundary]);
  put<std::uint64_t>(head, 40, counts[kInlet]);
  put<std::uint64_t>(head, 48, counts[kOutlet]);
  put<double>(head, 56, time);
  put<std::uint64_t>(head, 64, step);
  put<std::uint64_t>(head, 72, file_bytes);
  put<std::uint32_t>(head, 80, static_cast<std::uint32_t>(names.size()));
  put<std::uint32_t>(head, 84, 0);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::size_t e = kHeaderBytes + kEntryBytes * i;
    std::memcpy(head.data() + e, names[i].c_str(), std::min<std::size_t>(names[i].size(), 15));
    put<std::uint32_t>(head, e + 16, field_dtypes().at(names[i]));
    put<std::uint32_t>(head, e + 20, 1);
    put<std::uint64_t>(head, e + 24, offsets[i]);
  }

  AtomicFile out(path, durable);
  out.write(head.data(), head.size());
  const char zeros[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::vector<float> rho;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::size_t bytes = n * dtype_size(field_dtypes().at(names[i]));
    if (names[i] == "rho") {
      rho.resize(n);
      for (std::size_t a = 0; a < n; ++a) rho[a] = static_cast<float>(rho0 + ps.rho_dev[a]);
    }
    out.write(names[i] == "rho" ? rho.data() : field_column(ps, p, names[i]), bytes);
    out.write(zeros, pad8(bytes) - bytes);
  }
  if (out.bytes_written() != file_bytes)
    throw std::runtime_error("write_snapshot: wrote " + std::to_string(out.bytes_written()) +
                             " bytes, expected " + std::to_string(file_bytes));
  out.commit();
}

Snapshot read_snapshot(const std::string& path, double rho0) {
  // Header and field table are read and checked first; the arrays are allocated only once
  // the sizes they imply are known to fit the file (a corrupt n cannot exhaust memory).
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open particle file");
  in.seekg(0, std::ios::end);
  const std::uint64_t actual = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0, std::ios::beg);
  auto fail = [&](const std::string& what) -> void { throw InputError(path + ": " + what); };
  if (actual < kHeaderBytes)
    fail("file too short for a WCFSNAP header (" + std::to_string(actual) + " bytes, expected at least " +
         std::to_string(kHeaderBytes) + "; truncated?)");
  std::vector<unsigned char> buf(kHeaderBytes);
  in.read(reinterpret_cast<char*>(buf.data()), kHeaderBytes);
  if (!in) fail("cannot read the header");
  if (std::memcmp(buf.data(), kMagic, 8) != 0) fail("bad magic (expected \"WCFSNAP\\0\"; not a WCFSNAP file)");
  const auto version = get<std::uint32_t>(buf, 8);
  if (version != kVersion) fail("unsupported version " + std::to_string(version) + " (expected 1)");
  const auto ndim = get<std::uint32_t>(buf, 12);
  if (ndim != 2) fail("ndim = " + std::to_string(ndim) + " (expected 2)");
  const auto n = get<std::uint64_t>(buf, 16);
  const std::uint64_t counts[4] = {get<std::uint64_t>(buf, 24), get<std::uint64_t>(buf, 32),
                                   get<std::uint64_t>(buf, 40), get<std::uint64_t>(buf, 48)};
  const double time = get<double>(buf, 56);
  const auto file_bytes = get<std::uint64_t>(buf, 72);
  if (file_bytes != actual)
    fail("file_bytes = " + std::to_string(file_bytes) + " but the file has " + std::to_string(actual) +
         " bytes (" + (actual < file_bytes ? "truncated" : "trailing data or corrupt header") + ")");
  if (get<std::uint32_t>(buf, 84) != 0)
    fail("reserved header word is " + std::to_string(get<std::uint32_t>(buf, 84)) + ", expected 0");
  if (!std::isfinite(time)) fail("time is not finite");
  for (int t = 0; t < 4; ++t)
    if (counts[t] > actual) fail("count of type " + std::to_string(t) + " (" + std::to_string(counts[t]) +
                                 ") exceeds the file size");
  if (counts[0] + counts[1] + counts[2] + counts[3] != n)
    fail("n = " + std::to_string(n) + " differs from the sum of the per-type counts (" +
         std::to_string(counts[0]) + " + " + std::to_string(counts[1]) + " + " +
         std::to_string(counts[2]) + " + " + std::to_string(counts[3]) + ")");
  if (n > actual) fail("n = " + std::to_string(n) + " particles cannot fit in " + std::to_string(actual) + " bytes");
  const auto nfields = get<std::uint32_t>(buf, 80);
  if (n > 0 && nfields == 0) fail("n = " + std::to_string(n) + " particles but no field");
  const std::uint64_t table_end = kHeaderBytes + std::uint64_t(kEntryBytes) * nfields;
  if (table_end > actual)
    fail("field table (" + std::to_string(nfields) + " entries) runs past the end of the file");
  buf.resize(table_end);
  in.read(reinterpret_cast<char*>(buf.data() + kHeaderBytes),
          static_cast<std::streamsize>(table_end - kHeaderBytes));
  if (!in) fail("cannot read the field table");

  struct Entry {
    std::string name;
    std::uint64_t off, bytes;
    std::uint32_t dtype;
  };
  std::vector<Entry> entries;
  std::vector<std::string> names;
  for (std::uint32_t i = 0; i < nfields; ++i) {
    const std::size_t e = kHeaderBytes + kEntryBytes * i;
    char name_buf[17] = {0};
    std::memcpy(name_buf, buf.data() + e, 16);
    const std::string name(name_buf);
    const std::string where = "field table entry " + std::to_string(i) + " ('" + name + "'): ";
    const auto it = field_dtypes().find(name);
    if (it == field_dtypes().end()) fail(where + "unknown field name");
    if (std::find(names.begin(), names.end(), name) != names.end()) fail(where + "duplicate field");
    const auto dtype = get<std::uint32_t>(buf, e + 16);
    if (dtype != it->second && !(name == "rho" && dtype == kF64))
      fail(where + "dtype " + std::to_string(dtype) + ", expected " + std::to_string(it->second) +
           (name == "rho" ? " or 4" : ""));
    const auto comps = get<std::uint32_t>(buf, e + 20);
    if (comps != 1) fail(where + "components = " + std::to_string(comps) + ", expected 1");
    const auto off = get<std::uint64_t>(buf, e + 24);
    const std::uint64_t bytes = n * dtype_size(dtype);  // n <= file size: no overflow
    if (off % 8 != 0) fail(where + "offset " + std::to_string(off) + " is not a multiple of 8");
    if (off < table_end || off > actual || bytes > actual - off)
      fail(where + "array [" + std::to_string(off) + ", " + std::to_string(off + bytes) +
           ") lies outside the data area [" + std::to_string(table_end) + ", " + std::to_string(actual) + ")");
    for (const Entry& o : entries)
      if (off < o.off + o.bytes && o.off < off + bytes)
        fail(where + "array overlaps that of field '" + o.name + "'");
    entries.push_back({name, off, bytes, dtype});
    names.push_back(name);
  }

  Snapshot s;
  s.time = time;
  s.step = get<std::uint64_t>(buf, 64);
  s.particles.resize(n);
  std::vector<float> p(n, 0.f);
  for (const Entry& e : entries) {
    in.seekg(static_cast<std::streamoff>(e.off));
    if (e.name == "rho") {  // to rho_dev = rho - rho0, from f32 or f64
      std::vector<unsigned char> raw(e.bytes);
      in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(e.bytes));
      if (!in) fail("cannot read the array of field 'rho'");
      for (std::uint64_t i = 0; i < n; ++i)
        s.particles.rho_dev[i] = static_cast<float>(
            (e.dtype == kF64 ? get<double>(raw, 8 * i) : double(get<float>(raw, 4 * i))) - rho0);
    } else {
      in.read(static_cast<char*>(field_column(s.particles, &p, e.name)), static_cast<std::streamsize>(e.bytes));
      if (!in) fail("cannot read the array of field '" + e.name + "'");
    }
    s.fields.push_back(e.name);
  }
  if (s.has("p")) s.p = std::move(p);
  if (s.has("type")) {
    std::uint64_t c[4] = {0, 0, 0, 0};
    for (std::uint64_t i = 0; i < n; ++i) {
      const auto t = s.particles.type[i];
      if (t > 3) fail("particle " + std::to_string(i) + " has type " + std::to_string(t) + " (expected 0..3)");
      ++c[t];
    }
    for (int t = 0; t < 4; ++t)
      if (c[t] != counts[t])
        fail("header count of type " + std::to_string(t) + " is " + std::to_string(counts[t]) +
             " but the type array holds " + std::to_string(c[t]));
  }
  return s;
}

}  // namespace wcf
