#include "io/inlet_series.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace wcf {
namespace {

bool parse_real(const std::string& s, double& v) {
  errno = 0;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  // decimal notation only (strtod also takes hexadecimal, which no writer produces)
  return !s.empty() && s.find_first_not_of("0123456789+-.eE") == std::string::npos &&
         end == s.c_str() + s.size() && errno != ERANGE && std::isfinite(v);
}

// v as the engine stores it (float): false when it leaves float's range (inf) or, for
// `nonzero`, rounds to 0 (a value finite in the file must stay finite and keep its sign).
bool fits_float(double v, bool nonzero = false) {
  const float f = static_cast<float>(v);
  return std::isfinite(f) && (!nonzero || v == 0 || f != 0.0f);
}

struct HeaderEntry {
  std::string value;
  int line = 0;
};

// "# key = value" header lines followed by whitespace-separated numeric rows.
struct DatFile {
  std::string source;
  std::map<std::string, HeaderEntry> header;
  std::vector<std::vector<double>> rows;
  std::vector<int> row_line;
  int last_header_line = 0;

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw InputError(source + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void fail_key(const std::string& key, const std::string& what) const {
    const HeaderEntry& e = header.at(key);
    const std::string v = e.value.size() <= 80 ? e.value : e.value.substr(0, 77) + "...";
    fail(e.line, "key '" + key + "': " + what + " (value '" + v + "')");
  }
  const std::string& str(const std::string& key) const { return header.at(key).value; }
  double real(const std::string& key) const {
    double v;
    if (!parse_real(str(key), v)) fail_key(key, "expected a finite real number");
    return v;
  }
  int integer(const std::string& key, int lo, int hi) const {
    const std::string& s = str(key);
    errno = 0;
    char* end = nullptr;
    const long l = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || l < lo || l > hi)
      fail_key(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<int>(l);
  }
  std::vector<double> real_list(const std::string& key) const {
    std::vector<double> out;
    std::stringstream ss(str(key));
    std::string item;
    while (std::getline(ss, item, ',')) {
      double v;
      if (!parse_real(trim(item), v))
        fail_key(key, "expected a comma-separated list of real numbers");
      out.push_back(v);
    }
    return out;
  }
  std::vector<std::string> words(const std::string& key) const {
    std::vector<std::string> out;
    std::stringstream ss(str(key));
    for (std::string w; ss >> w;) out.push_back(w);
    return out;
  }
};

// keys: required, in any order; optional: allowed, not required.
DatFile parse_dat(const std::string& text, const std::string& source,
                  const std::vector<std::string>& keys,
                  const std::vector<std::string>& optional = {}) {
  DatFile f;
  f.source = source;
  std::stringstream ss(text);
  std::string raw;
  int line = 0;
  bool in_data = false;
  while (std::getline(ss, raw)) {
    ++line;
    const std::string l = trim(raw);
    if (l.empty()) continue;
    if (l[0] == '#') {
      if (in_data) f.fail(line, "header line after the data rows");
      const std::string body = trim(l.substr(1));
      const auto eq = body.find('=');
      if (eq == std::string::npos) f.fail(line, "expected '# key = value'");
      const std::string key = trim(body.substr(0, eq));
      if (std::find(keys.begin(), keys.end(), key) == keys.end() &&
          std::find(optional.begin(), optional.end(), key) == optional.end())
        f.fail(line, "unknown key '" + (key.size() <= 80 ? key : key.substr(0, 77) + "...") + "'");
      if (f.header.count(key))
        f.fail(line, "duplicate key '" + key + "' (first on line " +
                         std::to_string(f.header[key].line) + ")");
      f.header[key] = HeaderEntry{trim(body.substr(eq + 1)), line};
      f.last_header_line = line;
      continue;
    }
    if (!in_data) {
      for (const auto& k : keys)
        if (!f.header.count(k)) f.fail(line, "missing header key '" + k + "' before the data");
      in_data = true;
    }
    std::stringstream rs(l);
    std::vector<double> row;
    for (std::string w; rs >> w;) {
      double v;
      if (!parse_real(w, v))
        f.fail(line, "expected a finite real number, got '" + (w.size() <= 80 ? w : w.substr(0, 77) + "...") + "'");
      row.push_back(v);
    }
    f.rows.push_back(std::move(row));
    f.row_line.push_back(line);
  }
  if (!in_data) {
    for (const auto& k : keys)
      if (!f.header.count(k)) f.fail(line, "missing header key '" + k + "'");
    f.fail(line, "no data rows");
  }
  return f;
}

std::string read_text(const std::string& path, const char* what) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open the " + std::string(what));
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void check_format(const DatFile& f, const std::string& expected) {
  if (f.str("format") != expected) f.fail_key("format", "expected '" + expected + "'");
}

void check_words(const DatFile& f, const std::string& key, const std::vector<std::string>& want) {
  const auto got = f.words(key);
  if (got != want) {
    std::string w;
    for (const auto& s : want) w += (w.empty() ? "" : " ") + s;
    f.fail_key(key, "expected '" + w + "'");
  }
}

}  // namespace

InletSeries parse_inlet_series(const std::string& text, const std::string& source) {
  const std::vector<std::string> keys = {"format", "still_water_level", "n_sections", "x_sections",
                                         "n_heights", "heights", "n_rows", "t_end", "columns",
                                         "units"};
  const DatFile f = parse_dat(text, source, keys, {"strip_width", "outlet_strip_end"});
  // format 2 (docs/formats.md section 4) adds strip_width and the last column zs_strip: the
  // theory surface averaged over the absorbing inlet's level strip (the Flather target)
  const std::string& fmt = f.str("format");
  if (fmt != "wcf-inlet 1" && fmt != "wcf-inlet 2") f.fail_key("format", "expected 'wcf-inlet 1' or 'wcf-inlet 2'");
  const bool has_strip = fmt == "wcf-inlet 2";
  if (has_strip && !f.header.count("strip_width"))
    f.fail(f.last_header_line, "missing header key 'strip_width' (format wcf-inlet 2)");
  if (!has_strip && f.header.count("strip_width"))
    f.fail_key("strip_width", "not a key of format wcf-inlet 1 (use wcf-inlet 2)");
  if (!has_strip && f.header.count("outlet_strip_end"))
    f.fail_key("outlet_strip_end", "not a key of format wcf-inlet 1 (use wcf-inlet 2)");
  const bool has_outlet_strip = f.header.count("outlet_strip_end") > 0;
  InletSeries s;
  s.source = source;
  s.still_water_level = f.real("still_water_level");
  if (!(s.still_water_level > 0)) f.fail_key("still_water_level", "expected a depth > 0");
  s.n_sections = f.integer("n_sections", 1, kMaxInletSections);
  s.x_sections = f.real_list("x_sections");
  if (static_cast<int>(s.x_sections.size()) != s.n_sections)
    f.fail_key("x_sections", "expected n_sections = " + std::to_string(s.n_sections) + " values");
  s.n_heights = f.integer("n_heights", 1, kMaxInletHeights);
  s.heights = f.real_list("heights");
  if (static_cast<int>(s.heights.size()) != s.n_heights)
    f.fail_key("heights", "expected n_heights = " + std::to_string(s.n_heights) + " values");
  for (double xs : s.x_sections)
    if (!fits_float(xs)) f.fail_key("x_sections", "value outside the range of float");
  for (int j = 0; j < s.n_heights; ++j) {
    // compared as the engine holds them (float): the profile divides by their differences
    if (j > 0 && !(static_cast<float>(s.heights[j]) > static_cast<float>(s.heights[j - 1])))
      f.fail_key("heights", "expected strictly increasing heights (distinct in single precision)");
    if (!(s.heights[j] > 0 && static_cast<float>(s.heights[j]) > 0 && s.heights[j] < s.still_water_level))
      f.fail_key("heights", "expected heights inside (0, still_water_level)");
  }
  s.n_rows = f.integer("n_rows", 2, 100000000);
  s.t_end = f.real("t_end");
  if (has_strip) {
    s.strip_width = f.real("strip_width");
    if (!(s.strip_width > 0)) f.fail_key("strip_width", "expected a strip width > 0 [m]");
  }
  if (has_outlet_strip) s.outlet_strip_end = f.real("outlet_strip_end");
  std::vector<std::string> cols = {"t"};
  std::vector<std::string> units = {"s"};
  for (int i = 0; i < s.n_sections; ++i) {
    cols.push_back("zs_" + std::to_string(i));
    units.push_back("m");
    for (int j = 0; j < s.n_heights; ++j) {
      cols.push_back("u_" + std::to_string(i) + "_" + std::to_string(j));
      units.push_back("m/s");
    }
  }
  if (has_strip) {
    cols.push_back("zs_strip");
    units.push_back("m");
  }
  if (has_outlet_strip) {
    cols.push_back("zs_outlet_strip");
    units.push_back("m");
  }
  check_words(f, "columns", cols);
  check_words(f, "units", units);
  if (static_cast<int>(f.rows.size()) != s.n_rows)
    f.fail(f.row_line.back(), "expected n_rows = " + std::to_string(s.n_rows) + " data rows, found " +
                                  std::to_string(f.rows.size()));
  s.t.reserve(s.n_rows);
  s.zs.reserve(static_cast<std::size_t>(s.n_rows) * s.n_sections);
  s.u.reserve(static_cast<std::size_t>(s.n_rows) * s.n_sections * s.n_heights);
  for (std::size_t r = 0; r < f.rows.size(); ++r) {
    const auto& row = f.rows[r];
    const int line = f.row_line[r];
    if (row.size() != cols.size())
      f.fail(line, "expected " + std::to_string(cols.size()) + " values (columns), found " +
                       std::to_string(row.size()));
    if (r == 0 && std::fabs(row[0]) > 1e-9) f.fail(line, "the first row must be at t = 0");
    if (r > 0 && !(row[0] > s.t.back())) f.fail(line, "t is not increasing");
    s.t.push_back(row[0]);
    // a surface: above the bed and below ten depths (no wave on a flume reaches that; the
    // velocity profile extrapolated to a far higher surface overflows float, a fuzzing finding)
    const double zs_max = kInletMaxSurfaceDepths * s.still_water_level;
    auto surface_ok = [&](double v) { return v > 0 && static_cast<float>(v) > 0 && v <= zs_max; };
    std::size_t c = 1;
    for (int i = 0; i < s.n_sections; ++i) {
      if (!surface_ok(row[c]))
        f.fail(line, "zs_" + std::to_string(i) + " must be > 0 (above the bed) and at most 10 x still_water_level");
      s.zs.push_back(static_cast<float>(row[c++]));
      for (int j = 0; j < s.n_heights; ++j) {
        if (!fits_float(row[c]))
          f.fail(line, "u_" + std::to_string(i) + "_" + std::to_string(j) + " is outside the range of float");
        s.u.push_back(static_cast<float>(row[c++]));
      }
    }
    if (has_strip) {
      if (!surface_ok(row[c]))
        f.fail(line, "zs_strip must be > 0 (above the bed) and at most 10 x still_water_level");
      s.zs_strip.push_back(static_cast<float>(row[c++]));
    }
    if (has_outlet_strip) {
      if (!surface_ok(row[c]))
        f.fail(line, "zs_outlet_strip must be > 0 (above the bed) and at most 10 x still_water_level");
      s.zs_outlet_strip.push_back(static_cast<float>(row[c++]));
    }
  }
  if (std::fabs(s.t.back() - s.t_end) > 1e-6 * std::max(1.0, std::fabs(s.t_end)))
    f.fail_key("t_end", "does not match the time of the last row (" + std::to_string(s.t.back()) + ")");
  return s;
}

InletSeries read_inlet_series(const std::string& path) {
  return parse_inlet_series(read_text(path, "inlet series"), path);
}

InletSeriesView InletSeries::view() const {
  InletSeriesView v;
  v.n_sections = n_sections;
  v.n_heights = n_heights;
  v.n_rows = static_cast<int>(t.size());
  v.x_sections = x_sections.data();
  v.heights = heights.data();
  v.t = t.data();
  v.zs = zs.data();
  v.u = u.data();
  v.zs_strip = zs_strip.empty() ? nullptr : zs_strip.data();
  v.zs_outlet_strip = zs_outlet_strip.empty() ? nullptr : zs_outlet_strip.data();
  return v;
}

// The interpolation itself is physics/inlet_profile.h (inlet_frame_at), shared with the GPU.
InletFrame InletSeries::frame_at(double time) const { return inlet_frame_at(view(), time); }

double InletSeries::max_surface() const {
  double m = 0;
  for (float v : zs) m = std::max(m, static_cast<double>(v));
  return m;
}

CurrentProfile parse_current_profile(const std::string& text, const std::string& source) {
  const std::vector<std::string> keys = {"format", "still_water_level", "kind", "n_points",
                                         "columns", "units"};
  const DatFile f = parse_dat(text, source, keys);
  check_format(f, "wcf-current 1");
  CurrentProfile c;
  c.source = source;
  c.still_water_level = f.real("still_water_level");
  if (!(c.still_water_level > 0)) f.fail_key("still_water_level", "expected a depth > 0");
  c.kind = f.str("kind");
  const std::vector<std::string> kinds = {"none", "uniform", "linear", "power", "table"};
  if (std::find(kinds.begin(), kinds.end(), c.kind) == kinds.end())
    f.fail_key("kind", "expected none, uniform, linear, power or table");
  const int n = f.integer("n_points", 2, 10000000);
  check_words(f, "columns", {"z", "u"});
  check_words(f, "units", {"m", "m/s"});
  if (static_cast<int>(f.rows.size()) != n)
    f.fail(f.row_line.back(), "expected n_points = " + std::to_string(n) + " data rows, found " +
                                  std::to_string(f.rows.size()));
  for (std::size_t r = 0; r < f.rows.size(); ++r) {
    const auto& row = f.rows[r];
    const int line = f.row_line[r];
    if (row.size() != 2) f.fail(line, "expected 2 values (z u), found " + std::to_string(row.size()));
    if (!fits_float(row[0]) || !fits_float(row[1]))
      f.fail(line, "value outside the range of float");
    // compared as the engine holds them (float): the interpolation divides by the differences
    if (r > 0 && !(static_cast<float>(row[0]) > c.z.back()))
      f.fail(line, "z is not increasing (distinct in single precision)");
    c.z.push_back(static_cast<float>(row[0]));
    c.u.push_back(static_cast<float>(row[1]));
  }
  // formats.md section 5: the rows run from the bed (z = 0) to the still surface (z = d)
  const double span_tol = 1e-6 * c.still_water_level;
  if (std::fabs(f.rows.front()[0]) > span_tol || std::fabs(f.rows.back()[0] - c.still_water_level) > span_tol)
    f.fail(f.row_line.front(), "the rows must span the water column from z = 0 (bed) to z = still_water_level = " +
                                   std::to_string(c.still_water_level) + ", found z from " +
                                   std::to_string(f.rows.front()[0]) + " to " + std::to_string(f.rows.back()[0]));
  return c;
}

CurrentProfile read_current_profile(const std::string& path) {
  return parse_current_profile(read_text(path, "current profile"), path);
}

OpenBoundaryInputs read_open_boundary_inputs(const RunConfig& cfg, const std::string& case_dir) {
  OpenBoundaryInputs in;
  if (!cfg.open_boundaries) return in;
  const std::filesystem::path dir(case_dir);
  const double d = cfg.still_water_level;
  const double tol = 1e-6 * std::max(1.0, std::fabs(d));
  if (!cfg.inlet_file.empty()) {
    in.inlet = read_inlet_series((dir / cfg.inlet_file).string());
    in.has_inlet = true;
    if (std::fabs(in.inlet.still_water_level - d) > tol)
      throw InputError(in.inlet.source + ": still_water_level " +
                       std::to_string(in.inlet.still_water_level) +
                       " differs from run.conf still_water_level " + std::to_string(d));
    const double w = cfg.buffer_layers * cfg.dp;
    for (double xs : in.inlet.x_sections)
      if (xs < -w * (1 + 1e-6) - 1e-12 || xs > 1e-12)
        throw InputError(in.inlet.source + ": x_sections value " + std::to_string(xs) +
                         " lies outside the inlet buffer [" + std::to_string(-w) + ", 0]");
    // the absorbing inlet's target is the theory over its own strip (physics/absorbing_boundary.h)
    if (cfg.inlet_absorption && in.inlet.strip_width > 0 &&
        std::fabs(in.inlet.strip_width - cfg.absorption_strip) > 1e-6 * std::max(1.0, cfg.absorption_strip))
      throw InputError(in.inlet.source + ": strip_width " + std::to_string(in.inlet.strip_width) +
                       " m differs from run.conf absorption_strip " +
                       std::to_string(cfg.absorption_strip) +
                       " m (the inlet's Flather target is the theory averaged over that strip: "
                       "regenerate the case with gencase)");
    // the same for the outlet's target, where the file has one; a strip ahead of the outlet
    // needs one (the incident waves pass it; the still level is its target only next to the outlet)
    const double tol_x = 1e-6 * std::max(1.0, std::fabs(cfg.outlet_x));
    if (cfg.outlet_absorption && cfg.outlet_strip_end < cfg.outlet_x - tol_x &&
        in.inlet.zs_outlet_strip.empty())
      throw InputError(in.inlet.source + ": no zs_outlet_strip column, but run.conf's outlet strip "
                       "ends ahead of the outlet (outlet_strip_end " + std::to_string(cfg.outlet_strip_end) +
                       " m < outlet_x " + std::to_string(cfg.outlet_x) +
                       " m), where its target is the theory over it: regenerate the case with gencase");
    if (cfg.outlet_absorption && !in.inlet.zs_outlet_strip.empty() &&
        (std::fabs(in.inlet.outlet_strip_end - cfg.outlet_strip_end) > tol_x ||
         std::fabs(in.inlet.strip_width - cfg.absorption_strip) > 1e-6 * std::max(1.0, cfg.absorption_strip)))
      throw InputError(in.inlet.source + ": outlet strip [" +
                       std::to_string(in.inlet.outlet_strip_end - in.inlet.strip_width) + ", " +
                       std::to_string(in.inlet.outlet_strip_end) + "] m differs from run.conf's [" +
                       std::to_string(cfg.outlet_strip_end - cfg.absorption_strip) + ", " +
                       std::to_string(cfg.outlet_strip_end) +
                       "] m (outlet_strip_end, absorption_strip): regenerate the case with gencase");
  }
  if (!cfg.current_file.empty()) {
    in.current = read_current_profile((dir / cfg.current_file).string());
    in.has_current = true;
    if (std::fabs(in.current.still_water_level - d) > tol)
      throw InputError(in.current.source + ": still_water_level " +
                       std::to_string(in.current.still_water_level) +
                       " differs from run.conf still_water_level " + std::to_string(d));
  }
  return in;
}

}  // namespace wcf
