// Invariant checks of the engine's input readers, shared by the libFuzzer harnesses
// (engine/fuzz/fuzz_*.cpp) and the regression test of the default build
// (engine/tests/test_fuzz_regressions.cpp). docs/fuzzing.md.
//
// Each check_* function feeds one input to one reader. The reader must either reject it with
// wcf::InputError (a clean, documented error: fine) or accept it; accepted input must satisfy
// the invariants of docs/formats.md (values finite, counts and sizes consistent, orderings
// strict in the precision the engine computes with). A violated invariant throws
// InvariantViolation; any other exception (std::bad_alloc, std::length_error, ...) is a bug
// as well and is left to propagate.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/run_config.h"
#include "io/inlet_series.h"
#include "io/snapshot.h"
#include "physics/inlet_profile.h"

namespace wcf::fuzz {

// Silent acceptance of nonsense: the input was accepted but breaks an invariant.
class InvariantViolation : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

enum class Outcome { accepted, rejected };

#define WCF_FUZZ_REQUIRE(cond, what)                                                       \
  do {                                                                                     \
    if (!(cond)) throw ::wcf::fuzz::InvariantViolation(std::string(what) + " [" #cond "]"); \
  } while (0)

inline bool finite_all(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}
inline bool finite_all(const std::vector<float>& v) {
  for (float x : v)
    if (!std::isfinite(x)) return false;
  return true;
}
template <class T>
bool strictly_increasing(const std::vector<T>& v) {
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1])) return false;
  return true;
}

// Well-formed UTF-8 (an independent, deliberately plain check of the reader's): lead bytes
// C2-F4, the right number of continuation bytes, no overlong/surrogate/out-of-range code point.
inline bool utf8_ok(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const unsigned b = static_cast<unsigned char>(s[i]);
    const int len = b < 0x80 ? 1 : b < 0xC2 ? 0 : b < 0xE0 ? 2 : b < 0xF0 ? 3 : b < 0xF5 ? 4 : 0;
    if (len == 0 || i + len > s.size()) return false;
    unsigned cp = len == 1 ? b : b & (0x7F >> len);
    for (int k = 1; k < len; ++k) {
      const unsigned c = static_cast<unsigned char>(s[i + k]);
      if (c < 0x80 || c > 0xBF) return false;
      cp = cp << 6 | (c & 0x3F);
    }
    const unsigned min_cp[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < min_cp[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += len;
  }
  return true;
}

// ---- run.conf (formats.md section 2)
inline Outcome check_run_config(const std::string& text) {
  RunConfig c;
  try {
    c = parse_run_config(text, "fuzz/run.conf");
  } catch (const InputError&) {
    return Outcome::rejected;
  }
  const double reals[] = {c.gravity, c.rho0, c.c0, c.tait_gamma, c.dp, c.h, c.mass_fluid,
                          c.mass_boundary, c.visc_alpha, c.visc_boundary_factor, c.delta,
                          c.mdbc_det_min, c.cfl, c.still_water_level, c.domain_xmin,
                          c.domain_xmax, c.domain_zmin, c.domain_zmax, c.rho_min, c.rho_max,
                          c.t_end, c.dt_out, c.inlet_x, c.outlet_x, c.outlet_level,
                          c.obc_det_min, c.damping_x0, c.damping_x1, c.damping_beta,
                          c.absorption_strip, c.absorption_tau, c.outlet_strip_end,
                          c.outlet_absorption_tau};
  for (double v : reals) WCF_FUZZ_REQUIRE(std::isfinite(v), "run.conf: non-finite value accepted");
  WCF_FUZZ_REQUIRE(c.format == "wcf-run 1", "run.conf: format");
  WCF_FUZZ_REQUIRE(!c.particles_file.empty(), "run.conf: empty particles_file");
  WCF_FUZZ_REQUIRE(c.rho0 > 0 && c.c0 > 0 && c.dp > 0 && c.h > 0 && c.mass_fluid > 0 &&
                       c.mass_boundary > 0 && c.tait_gamma > 0,
                   "run.conf: a positive quantity is not > 0");
  WCF_FUZZ_REQUIRE(c.cfl > 0 && c.cfl <= 1, "run.conf: cfl outside (0, 1]");
  WCF_FUZZ_REQUIRE(c.rho_min < c.rho0 && c.rho0 < c.rho_max, "run.conf: density window");
  WCF_FUZZ_REQUIRE(c.domain_xmin < c.domain_xmax && c.domain_zmin < c.domain_zmax,
                   "run.conf: empty domain box");
  WCF_FUZZ_REQUIRE(c.t_end > 0 && c.dt_out > 0 && c.threads >= 0, "run.conf: run control");
  WCF_FUZZ_REQUIRE(c.damping_x || c.damping_z, "run.conf: no damped component");
  if (c.open_boundaries)
    WCF_FUZZ_REQUIRE(c.inlet_x < c.outlet_x && c.buffer_layers >= 1 && c.outlet_level > 0,
                     "run.conf: open boundary geometry");
  if (c.damping) WCF_FUZZ_REQUIRE(c.damping_x0 < c.damping_x1, "run.conf: damping zone");
  for (std::size_t i = 0; i < c.output_fields.size(); ++i) {
    WCF_FUZZ_REQUIRE(!c.output_fields[i].empty(), "run.conf: empty output field");
    for (std::size_t j = 0; j < i; ++j)
      WCF_FUZZ_REQUIRE(c.output_fields[i] != c.output_fields[j], "run.conf: duplicate field");
  }
  // Text values are single printable lines (no control characters such as NUL, which would cut a
  // file name short when it reaches the operating system).
  for (const std::string* s : {&c.case_name, &c.particles_file, &c.inlet_file, &c.current_file}) {
    for (unsigned char ch : *s) WCF_FUZZ_REQUIRE(ch >= 0x20 || ch == '\t', "run.conf: control character in a value");
    WCF_FUZZ_REQUIRE(utf8_ok(*s), "run.conf: a value is not UTF-8");
  }
  // Round trip: what was accepted is written back and re-read identically.
  const std::string text2 = format_run_config(c);
  RunConfig c2;
  try {
    c2 = parse_run_config(text2, "fuzz/run.conf(round trip)");
  } catch (const InputError& e) {
    throw InvariantViolation(std::string("run.conf: accepted, but its own output is rejected: ") +
                             e.what());
  }
  WCF_FUZZ_REQUIRE(format_run_config(c2) == text2, "run.conf: round trip changes the configuration");
  return Outcome::accepted;
}

// ---- inlet.dat (formats.md section 4)
inline Outcome check_inlet_series(const std::string& text) {
  InletSeries s;
  try {
    s = parse_inlet_series(text, "fuzz/inlet.dat");
  } catch (const InputError&) {
    return Outcome::rejected;
  }
  const std::size_t ns = s.n_sections, nh = s.n_heights, nr = s.n_rows;
  WCF_FUZZ_REQUIRE(s.n_sections >= 1 && s.n_sections <= kMaxInletSections, "inlet: n_sections");
  WCF_FUZZ_REQUIRE(s.n_heights >= 1 && s.n_heights <= kMaxInletHeights, "inlet: n_heights");
  WCF_FUZZ_REQUIRE(s.x_sections.size() == ns && s.heights.size() == nh, "inlet: list sizes");
  WCF_FUZZ_REQUIRE(s.t.size() == nr && nr >= 2, "inlet: row count");
  WCF_FUZZ_REQUIRE(s.zs.size() == nr * ns && s.u.size() == nr * ns * nh, "inlet: array sizes");
  WCF_FUZZ_REQUIRE(std::isfinite(s.still_water_level) && s.still_water_level > 0, "inlet: depth");
  WCF_FUZZ_REQUIRE(finite_all(s.x_sections) && finite_all(s.heights) && finite_all(s.t),
                   "inlet: non-finite header value or time");
  WCF_FUZZ_REQUIRE(finite_all(s.zs) && finite_all(s.u), "inlet: non-finite zs/u (float)");
  for (float z : s.zs) WCF_FUZZ_REQUIRE(z > 0, "inlet: zs <= 0");
  WCF_FUZZ_REQUIRE(strictly_increasing(s.t), "inlet: t not strictly increasing");
  WCF_FUZZ_REQUIRE(std::fabs(s.t.front()) <= 1e-9, "inlet: first row not at t = 0");
  WCF_FUZZ_REQUIRE(std::isfinite(s.t_end), "inlet: t_end");
  // The engine evaluates in float: heights and x_sections as the frame holds them.
  std::vector<float> hf(s.heights.begin(), s.heights.end());
  WCF_FUZZ_REQUIRE(strictly_increasing(hf), "inlet: heights not strictly increasing in float");
  for (float h : hf)
    WCF_FUZZ_REQUIRE(h > 0 && h <= static_cast<float>(s.still_water_level), "inlet: height outside (0, d] in float");
  for (double x : s.x_sections) WCF_FUZZ_REQUIRE(std::isfinite(static_cast<float>(x)), "inlet: x_sections overflow float");
  // What the engine computes from it is finite: frames at, before, between and after rows, and
  // the velocity profile of every section at heights over the water column.
  const double times[] = {-1.0, 0.0, 0.5 * (s.t[0] + s.t[1]), s.t.back(), s.t.back() + 1.0};
  for (double tq : times) {
    const InletFrame fr = s.frame_at(tq);
    for (std::size_t i = 0; i < ns; ++i) {
      WCF_FUZZ_REQUIRE(std::isfinite(fr.zs[i]) && fr.zs[i] > 0, "inlet: frame surface");
      const float top = fr.zs[i];
      for (int k = 0; k <= 8; ++k) {
        const float zq = top * static_cast<float>(k) / 8.0f;
        const float v = inlet_velocity(fr, static_cast<int>(i), zq);
        WCF_FUZZ_REQUIRE(std::isfinite(v), "inlet: non-finite imposed velocity");
      }
    }
  }
  return Outcome::accepted;
}

// ---- current.dat (formats.md section 5)
inline Outcome check_current_profile(const std::string& text) {
  CurrentProfile c;
  try {
    c = parse_current_profile(text, "fuzz/current.dat");
  } catch (const InputError&) {
    return Outcome::rejected;
  }
  WCF_FUZZ_REQUIRE(c.z.size() == c.u.size() && c.z.size() >= 2, "current: sizes");
  WCF_FUZZ_REQUIRE(std::isfinite(c.still_water_level) && c.still_water_level > 0, "current: depth");
  WCF_FUZZ_REQUIRE(finite_all(c.z) && finite_all(c.u), "current: non-finite z/u (float)");
  WCF_FUZZ_REQUIRE(strictly_increasing(c.z), "current: z not strictly increasing in float");
  const double d = c.still_water_level, tol = 1e-4 * d;
  WCF_FUZZ_REQUIRE(std::fabs(c.z.front()) <= tol && std::fabs(c.z.back() - d) <= tol,
                   "current: the table does not span the column [0, d]");
  const ProfileTable t = c.table();
  for (int k = -1; k <= 9; ++k) {
    const float v = profile_linear(t, static_cast<float>(d * k / 8.0));
    WCF_FUZZ_REQUIRE(std::isfinite(v), "current: non-finite interpolated velocity");
  }
  return Outcome::accepted;
}

// ---- WCFSNAP (formats.md section 1). read_snapshot reads a path: the bytes go to `scratch`.
inline Outcome check_snapshot(const std::string& bytes, const std::string& scratch) {
  struct Remove {  // the scratch file does not outlive the check
    const std::string& path;
    ~Remove() { std::remove(path.c_str()); }
  } remove_scratch{scratch};
  {
    std::ofstream f(scratch, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!f) throw std::runtime_error("cannot write the scratch file " + scratch);
  }
  Snapshot s;
  try {
    s = read_snapshot(scratch, 1000.0);
  } catch (const InputError&) {
    return Outcome::rejected;
  }
  auto u64 = [&](std::size_t off) {
    std::uint64_t v;
    std::memcpy(&v, bytes.data() + off, 8);
    return v;
  };
  const std::size_t n = s.particles.size();
  WCF_FUZZ_REQUIRE(bytes.size() >= 88, "snapshot: accepted a file shorter than the header");
  WCF_FUZZ_REQUIRE(u64(16) == n, "snapshot: n differs from the header");
  WCF_FUZZ_REQUIRE(u64(72) == bytes.size(), "snapshot: file_bytes differs from the size");
  const ParticleSet& p = s.particles;
  WCF_FUZZ_REQUIRE(p.id.size() == n && p.type.size() == n && p.x.size() == n && p.z.size() == n &&
                       p.vx.size() == n && p.vz.size() == n && p.rho_dev.size() == n &&
                       p.gx.size() == n && p.gz.size() == n,
                   "snapshot: array sizes");
  WCF_FUZZ_REQUIRE(s.p.empty() || s.p.size() == n, "snapshot: pressure size");
  WCF_FUZZ_REQUIRE(s.has("p") == !s.p.empty() || n == 0, "snapshot: pressure presence");
  // Every array lies inside the file: n values of the smallest type (u8) at least.
  if (!s.fields.empty()) WCF_FUZZ_REQUIRE(n <= bytes.size(), "snapshot: more particles than bytes");
  std::uint64_t by_type[4] = {0, 0, 0, 0}, sum = 0;
  for (int t = 0; t < 4; ++t) {
    by_type[t] = u64(24 + 8 * t);
    WCF_FUZZ_REQUIRE(by_type[t] <= n, "snapshot: a per-type count exceeds n");
    sum += by_type[t];
  }
  WCF_FUZZ_REQUIRE(sum == n, "snapshot: per-type counts do not sum to n");
  if (s.has("type")) {
    std::uint64_t c[4] = {0, 0, 0, 0};
    for (std::uint8_t t : p.type) {
      WCF_FUZZ_REQUIRE(t <= 3, "snapshot: type out of range");
      ++c[t];
    }
    for (int t = 0; t < 4; ++t) WCF_FUZZ_REQUIRE(c[t] == by_type[t], "snapshot: type counts");
  }
  for (std::size_t i = 0; i < s.fields.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      WCF_FUZZ_REQUIRE(s.fields[i] != s.fields[j], "snapshot: duplicate field");
  return Outcome::accepted;
}

}  // namespace wcf::fuzz
