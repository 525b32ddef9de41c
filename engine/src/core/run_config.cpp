#include "core/run_config.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

namespace wcf {

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

namespace {

// At most 80 characters of s, for error messages (a hostile line can be megabytes long).
std::string excerpt(const std::string& s) {
  return s.size() <= 80 ? s : s.substr(0, 77) + "...";
}

// Decimal notation only: strtod would also take hexadecimal ("0x1p3"), which no writer produces
// and the Python readers reject.
bool decimal_chars(const std::string& v) {
  return v.find_first_not_of("0123456789+-.eE") == std::string::npos;
}

// Whether s is well-formed UTF-8 (formats.md: run.conf is UTF-8 text): no stray continuation
// bytes, no truncated, overlong or surrogate sequences, nothing above U+10FFFF.
bool valid_utf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b = static_cast<unsigned char>(s[i]);
    int len = 0;
    std::uint32_t cp = 0;
    if (b < 0x80) { ++i; continue; }
    if (b >= 0xC2 && b <= 0xDF) { len = 2; cp = b & 0x1F; }
    else if (b >= 0xE0 && b <= 0xEF) { len = 3; cp = b & 0x0F; }
    else if (b >= 0xF0 && b <= 0xF4) { len = 4; cp = b & 0x07; }
    else return false;
    if (i + len > s.size()) return false;
    for (int k = 1; k < len; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      if ((c & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (c & 0x3F);
    }
    if ((len == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)))
      return false;
    i += len;
  }
  return true;
}

struct Entry {
  std::string value;
  int line = 0;
};

class Reader {
 public:
  Reader(std::map<std::string, Entry> entries, std::string source)
      : entries_(std::move(entries)), source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    const Entry& e = entries_.at(key);
    throw InputError(source_ + ":" + std::to_string(e.line) + ": key '" + key + "': " + what +
                     " (value '" + excerpt(e.value) + "')");
  }

  const std::string& str(const std::string& key) const { return entries_.at(key).value; }

  double f64(const std::string& key) const {
    const std::string& v = str(key);
    errno = 0;
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (v.empty() || !decimal_chars(v) || end != v.c_str() + v.size() || errno == ERANGE ||
        !std::isfinite(d))
      fail(key, "expected a finite real number");
    return d;
  }

  double positive(const std::string& key) const {
    const double d = f64(key);
    if (!(d > 0)) fail(key, "expected a value > 0");
    return d;
  }

  double non_negative(const std::string& key) const {
    const double d = f64(key);
    if (d < 0) fail(key, "expected a value >= 0");
    return d;
  }

  int integer(const std::string& key) const {
    const std::string& v = str(key);
    errno = 0;
    char* end = nullptr;
    const long l = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || end != v.c_str() + v.size() || errno == ERANGE || l < -1000000 ||
        l > 1000000)
      fail(key, "expected an integer");
    return static_cast<int>(l);
  }

  template <class E>
  E choice(const std::string& key, const std::vector<std::pair<std::string, E>>& options) const {
    const std::string& v = str(key);
    std::string expected;
    for (const auto& [name, val] : options) {
      if (v == name) return val;
      expected += (expected.empty() ? "" : " or ") + ("'" + name + "'");
    }
    fail(key, "expected " + expected);
  }

 private:
  std::map<std::string, Entry> entries_;
  std::string source_;
};

const std::vector<std::string> kSnapshotFieldNames = {"id", "type", "x",   "z", "vx",
                                                      "vz", "rho",  "p", "gx", "gz"};

}  // namespace

const std::vector<std::string>& run_config_keys() {
  static const std::vector<std::string> keys = {
      "format",        "case_name",   "particles_file", "gravity",
      "rho0",          "c0",          "eos",            "tait_gamma",
      "dp",            "h",           "mass_fluid",     "mass_boundary",
      "visc_alpha",    "visc_boundary_factor", "density_diffusion", "delta", "boundary",
      "mdbc_det_min",  "mdbc_corrector", "wall_guard",
      "pressure_reference_top", "pressure_reference_blend", "cfl",         "still_water_level", "domain_xmin",
      "domain_xmax",   "domain_zmin", "domain_zmax",    "rho_min",
      "rho_max",       "t_end",       "dt_out",         "output_fields",
      "threads",
      // section 2.1: open boundaries and damping
      "open_boundaries", "inlet_x",   "outlet_x",       "buffer_layers",
      "inlet_file",    "current_file", "outlet_level",  "obc_det_min",
      "inlet_vertical_velocity",
      "damping",       "damping_x0",  "damping_x1",     "damping_beta",
      "damping_components",
      // absorbing (Flather) open boundaries
      "outlet_absorption", "inlet_absorption", "absorption_strip", "absorption_tau",
      "outlet_strip_end", "outlet_absorption_tau",
      // section 2.2: in-run probes
      "probes_file", "probe_dt"};
  return keys;
}

RunConfig parse_run_config(const std::string& text, const std::string& source) {
  const auto& keys = run_config_keys();
  std::map<std::string, Entry> entries;
  std::istringstream in(text);
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    // text only: a control character (NUL, ...) would e.g. cut a file name short at the OS
    // (a carriage return only as the end of a CRLF line end)
    for (std::size_t k = 0; k < raw.size(); ++k) {
      const auto ch = static_cast<unsigned char>(raw[k]);
      if ((ch < 0x20 && ch != '\t' && !(ch == '\r' && k + 1 == raw.size())) || ch == 0x7f)
        throw InputError(source + ":" + std::to_string(line_no) + ": control character (byte " +
                         std::to_string(ch) + ") in a text line");
    }
    if (!valid_utf8(raw))
      throw InputError(source + ":" + std::to_string(line_no) + ": not UTF-8 text");
    std::string line = raw;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) continue;
    const auto eq = line.find('=');
    const std::string where = source + ":" + std::to_string(line_no) + ": ";
    if (eq == std::string::npos)
      throw InputError(where + "expected 'key = value', got '" + excerpt(trim(raw)) + "'");
    const std::string key = trim(line.substr(0, eq));
    const std::string value = trim(line.substr(eq + 1));
    if (key.empty()) throw InputError(where + "empty key in '" + excerpt(trim(raw)) + "'");
    bool known = false;
    for (const auto& k : keys) known = known || (k == key);
    if (!known) throw InputError(where + "unknown key '" + excerpt(key) + "'");
    auto it = entries.find(key);
    if (it != entries.end())
      throw InputError(where + "duplicate key '" + key + "' (first given on line " +
                       std::to_string(it->second.line) + ")");
    entries[key] = Entry{value, line_no};
  }
  for (const auto& k : keys) {
    if (entries.find(k) == entries.end())
      throw InputError(source + ": missing key '" + k + "'");
  }

  Reader r(entries, source);
  RunConfig c;
  c.format = r.str("format");
  if (c.format != "wcf-run 1") r.fail("format", "expected 'wcf-run 1'");
  c.case_name = r.str("case_name");
  c.particles_file = r.str("particles_file");
  if (c.particles_file.empty()) r.fail("particles_file", "expected a file name");
  c.gravity = r.non_negative("gravity");
  c.rho0 = r.positive("rho0");
  c.c0 = r.positive("c0");
  c.eos = r.choice<EosKind>("eos", {{"morris", EosKind::morris}, {"tait", EosKind::tait}});
  c.tait_gamma = r.positive("tait_gamma");
  c.dp = r.positive("dp");
  c.h = r.positive("h");
  c.mass_fluid = r.positive("mass_fluid");
  c.mass_boundary = r.positive("mass_boundary");
  c.visc_alpha = r.non_negative("visc_alpha");
  c.visc_boundary_factor = r.non_negative("visc_boundary_factor");
  c.density_diffusion = r.choice<DiffusionKind>(
      "density_diffusion", {{"fourtakas", DiffusionKind::fourtakas}, {"none", DiffusionKind::none}});
  c.delta = r.non_negative("delta");
  c.boundary =
      r.choice<BoundaryKind>("boundary", {{"mdbc", BoundaryKind::mdbc}, {"dbc", BoundaryKind::dbc}});
  c.mdbc_det_min = r.non_negative("mdbc_det_min");
  c.mdbc_corrector = r.choice<bool>("mdbc_corrector", {{"on", true}, {"off", false}});
  c.wall_guard = r.non_negative("wall_guard");
  if (r.str("pressure_reference_top") == "none") {
    c.pressure_reference = false;
    if (r.str("pressure_reference_blend") != "none")
      r.fail("pressure_reference_blend", "expected 'none' when pressure_reference_top is 'none'");
  } else {
    c.pressure_reference = true;
    c.pressure_reference_top = r.f64("pressure_reference_top");
    c.pressure_reference_blend = r.positive("pressure_reference_blend");
  }
  c.cfl = r.positive("cfl");
  if (c.cfl > 1.0) r.fail("cfl", "expected 0 < cfl <= 1");
  c.still_water_level = r.f64("still_water_level");
  c.domain_xmin = r.f64("domain_xmin");
  c.domain_xmax = r.f64("domain_xmax");
  c.domain_zmin = r.f64("domain_zmin");
  c.domain_zmax = r.f64("domain_zmax");
  if (!(c.domain_xmax > c.domain_xmin)) r.fail("domain_xmax", "expected domain_xmax > domain_xmin");
  if (!(c.domain_zmax > c.domain_zmin)) r.fail("domain_zmax", "expected domain_zmax > domain_zmin");
  c.rho_min = r.positive("rho_min");
  c.rho_max = r.positive("rho_max");
  if (!(c.rho_min < c.rho0)) r.fail("rho_min", "expected rho_min < rho0");
  if (!(c.rho_max > c.rho0)) r.fail("rho_max", "expected rho_max > rho0");
  c.t_end = r.positive("t_end");
  c.dt_out = r.positive("dt_out");
  {
    const std::string& list = r.str("output_fields");
    if (list.empty() || list.back() == ',')
      r.fail("output_fields", "expected a comma-separated list of field names");
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ',')) {
      item = trim(item);
      bool ok = false;
      for (const auto& f : kSnapshotFieldNames) ok = ok || (f == item);
      if (!ok) r.fail("output_fields", "unknown field '" + item + "' (known: id, type, x, z, vx, vz, rho, p, gx, gz)");
      bool dup = false;
      for (const auto& f : c.output_fields) dup = dup || (f == item);
      if (dup) r.fail("output_fields", "field '" + item + "' listed twice");
      c.output_fields.push_back(item);
    }
  }
  c.threads = r.integer("threads");
  if (c.threads < 0) r.fail("threads", "expected an integer >= 0 (0 = all cores)");
  if (c.boundary == BoundaryKind::mdbc && c.mdbc_det_min <= 0)
    r.fail("mdbc_det_min", "expected a value > 0 when boundary = mdbc");

  c.open_boundaries = r.choice<bool>("open_boundaries", {{"on", true}, {"off", false}});
  c.inlet_x = r.f64("inlet_x");
  c.outlet_x = r.f64("outlet_x");
  c.buffer_layers = r.integer("buffer_layers");
  auto optional_file = [&](const std::string& key) {
    const std::string& v = r.str(key);
    if (v.empty()) r.fail(key, "expected a file name or 'none'");
    return v == "none" ? std::string() : v;
  };
  c.inlet_file = optional_file("inlet_file");
  c.current_file = optional_file("current_file");
  c.outlet_level = r.f64("outlet_level");
  c.obc_det_min = r.non_negative("obc_det_min");
  c.inlet_w_continuity = r.choice<bool>("inlet_vertical_velocity", {{"zero", false}, {"continuity", true}});
  if (c.open_boundaries) {
    if (!(c.outlet_x > c.inlet_x)) r.fail("outlet_x", "expected outlet_x > inlet_x");
    if (c.buffer_layers < 1) r.fail("buffer_layers", "expected at least 1 layer");
    if (!(c.outlet_level > 0)) r.fail("outlet_level", "expected a surface height > 0 (above the bed)");
  }
  c.damping = r.choice<bool>("damping", {{"on", true}, {"off", false}});
  c.damping_x0 = r.f64("damping_x0");
  c.damping_x1 = r.f64("damping_x1");
  c.damping_beta = r.non_negative("damping_beta");
  const std::string comps = r.choice<std::string>(
      "damping_components", {{"xz", "xz"}, {"z", "z"}, {"x", "x"}});
  c.damping_x = comps.find('x') != std::string::npos;
  c.damping_z = comps.find('z') != std::string::npos;
  if (c.damping && !(c.damping_x1 > c.damping_x0))
    r.fail("damping_x1", "expected damping_x1 > damping_x0");
  const std::vector<std::pair<std::string, bool>> absorption = {{"flather", true}, {"none", false}};
  c.outlet_absorption = r.choice<bool>("outlet_absorption", absorption);
  c.inlet_absorption = r.choice<bool>("inlet_absorption", absorption);
  c.absorption_strip = r.non_negative("absorption_strip");
  c.absorption_tau = r.non_negative("absorption_tau");
  c.outlet_strip_end = r.f64("outlet_strip_end");
  c.outlet_absorption_tau = r.non_negative("outlet_absorption_tau");
  if (c.open_boundaries && (c.outlet_absorption || c.inlet_absorption)) {
    if (!(c.absorption_strip >= 2.0 * c.dp * (1.0 - 1e-9)))
      r.fail("absorption_strip", "expected a strip width >= 2 dp (the level is a weighted particle count)");
    if (!(c.outlet_strip_end <= c.outlet_x + 1e-9 * std::max(1.0, std::fabs(c.outlet_x))))
      r.fail("outlet_strip_end", "expected the outlet's strip to end at or before the outlet: outlet_strip_end <= outlet_x");
    if (!(2.0 * c.absorption_strip <= c.outlet_strip_end - c.inlet_x))
      r.fail("absorption_strip",
             "expected the inlet and outlet strips not to overlap: 2 absorption_strip <= outlet_strip_end - inlet_x");
    if (!(c.still_water_level > 0))
      r.fail("still_water_level", "expected a depth > 0 with absorbing open boundaries (sqrt(g/d))");
  }
  c.probes_file = optional_file("probes_file");
  c.probe_dt = r.non_negative("probe_dt");
  if (c.probes_file.empty() && c.probe_dt != 0)
    r.fail("probe_dt", "expected 0 when probes_file = none");
  if (!c.probes_file.empty() && !(c.probe_dt > 0))
    r.fail("probe_dt", "expected a sampling interval > 0 with a probes_file");
  if (c.probe_dt > c.t_end) r.fail("probe_dt", "expected probe_dt <= t_end");
  return c;
}

std::string format_run_config(const RunConfig& c) {
  std::ostringstream f;
  f.precision(17);
  auto on_off = [](bool b) { return b ? "on" : "off"; };
  auto file_or_none = [](const std::string& s) { return s.empty() ? std::string("none") : s; };
  std::string fields;
  for (const auto& x : c.output_fields) fields += (fields.empty() ? "" : ",") + x;
  const char* comps = c.damping_x && !c.damping_z ? "x" : (!c.damping_x && c.damping_z ? "z" : "xz");
  f << "format = " << c.format << "\ncase_name = " << c.case_name
    << "\nparticles_file = " << c.particles_file << "\ngravity = " << c.gravity
    << "\nrho0 = " << c.rho0 << "\nc0 = " << c.c0
    << "\neos = " << (c.eos == EosKind::morris ? "morris" : "tait")
    << "\ntait_gamma = " << c.tait_gamma << "\ndp = " << c.dp << "\nh = " << c.h
    << "\nmass_fluid = " << c.mass_fluid << "\nmass_boundary = " << c.mass_boundary
    << "\nvisc_alpha = " << c.visc_alpha << "\nvisc_boundary_factor = " << c.visc_boundary_factor
    << "\ndensity_diffusion = "
    << (c.density_diffusion == DiffusionKind::fourtakas ? "fourtakas" : "none")
    << "\ndelta = " << c.delta << "\nboundary = " << (c.boundary == BoundaryKind::mdbc ? "mdbc" : "dbc")
    << "\nmdbc_det_min = " << c.mdbc_det_min
    << "\nmdbc_corrector = " << on_off(c.mdbc_corrector) << "\nwall_guard = " << c.wall_guard;
  if (c.pressure_reference)
    f << "\npressure_reference_top = " << c.pressure_reference_top
      << "\npressure_reference_blend = " << c.pressure_reference_blend;
  else
    f << "\npressure_reference_top = none\npressure_reference_blend = none";
  f << "\ncfl = " << c.cfl
    << "\nstill_water_level = " << c.still_water_level << "\ndomain_xmin = " << c.domain_xmin
    << "\ndomain_xmax = " << c.domain_xmax << "\ndomain_zmin = " << c.domain_zmin
    << "\ndomain_zmax = " << c.domain_zmax << "\nrho_min = " << c.rho_min
    << "\nrho_max = " << c.rho_max << "\nt_end = " << c.t_end << "\ndt_out = " << c.dt_out
    << "\noutput_fields = " << fields << "\nthreads = " << c.threads
    << "\nopen_boundaries = " << on_off(c.open_boundaries) << "\ninlet_x = " << c.inlet_x
    << "\noutlet_x = " << c.outlet_x << "\nbuffer_layers = " << c.buffer_layers
    << "\ninlet_file = " << file_or_none(c.inlet_file)
    << "\ncurrent_file = " << file_or_none(c.current_file) << "\noutlet_level = " << c.outlet_level
    << "\nobc_det_min = " << c.obc_det_min
    << "\ninlet_vertical_velocity = " << (c.inlet_w_continuity ? "continuity" : "zero")
    << "\ndamping = " << on_off(c.damping)
    << "\ndamping_x0 = " << c.damping_x0 << "\ndamping_x1 = " << c.damping_x1
    << "\ndamping_beta = " << c.damping_beta << "\ndamping_components = " << comps
    << "\noutlet_absorption = " << (c.outlet_absorption ? "flather" : "none")
    << "\ninlet_absorption = " << (c.inlet_absorption ? "flather" : "none")
    << "\nabsorption_strip = " << c.absorption_strip << "\nabsorption_tau = " << c.absorption_tau
    << "\noutlet_strip_end = " << c.outlet_strip_end
    << "\noutlet_absorption_tau = " << c.outlet_absorption_tau
    << "\nprobes_file = " << file_or_none(c.probes_file) << "\nprobe_dt = " << c.probe_dt
    << "\n";
  return f.str();
}

RunConfig read_run_config(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open the run configuration");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_run_config(ss.str(), path);
}

}  // namespace wcf
