#include "io/probes.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "core/run_config.h"

namespace wcf {

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string item;
  std::stringstream ss(line);
  while (std::getline(ss, item, ',')) out.push_back(trim(item));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

bool parse_number(const std::string& v, double& d) {
  if (v.empty() || v.find_first_not_of("0123456789+-.eE") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  d = std::strtod(v.c_str(), &end);
  return end == v.c_str() + v.size() && errno != ERANGE && std::isfinite(d);
}

bool valid_name(const std::string& n) {
  return !n.empty() && n.size() <= 64 &&
         n.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-") ==
             std::string::npos;
}

std::string read_text(const std::string& path, const char* what) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open " + what);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

std::vector<ProbeSpec> parse_probes(const std::string& text, const std::string& source) {
  std::vector<ProbeSpec> out;
  std::set<std::string> names;
  std::istringstream in(text);
  std::string line;
  int no = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty()) continue;
    const std::string where = source + ":" + std::to_string(no) + ": ";
    const auto f = split_csv(line);
    if (!header) {
      if (f != std::vector<std::string>{"name", "kind", "x", "z"})
        throw InputError(where + "expected the header 'name,kind,x,z'");
      header = true;
      continue;
    }
    if (f.size() != 4)
      throw InputError(where + "expected 4 comma-separated fields (name,kind,x,z), got " +
                       std::to_string(f.size()));
    ProbeSpec p;
    p.name = f[0];
    if (!valid_name(p.name))
      throw InputError(where + "probe name '" + p.name.substr(0, 80) +
                       "': expected 1 to 64 characters of A-Z a-z 0-9 _ . -");
    if (!names.insert(p.name).second) throw InputError(where + "probe name '" + p.name + "' used twice");
    if (f[1] == "eta") p.kind = ProbeSpec::Kind::eta;
    else if (f[1] == "velocity") p.kind = ProbeSpec::Kind::velocity;
    else throw InputError(where + "probe '" + p.name + "': kind: expected 'eta' or 'velocity', got '" +
                          f[1].substr(0, 80) + "'");
    if (!parse_number(f[2], p.x))
      throw InputError(where + "probe '" + p.name + "': x: expected a finite decimal number");
    if (p.kind == ProbeSpec::Kind::velocity) {
      if (!parse_number(f[3], p.z))
        throw InputError(where + "probe '" + p.name + "': z: expected a finite decimal number (velocity probe)");
    } else if (!f[3].empty()) {
      throw InputError(where + "probe '" + p.name + "': z: expected empty for an eta probe");
    }
    out.push_back(p);
  }
  if (!header) throw InputError(source + ": empty probe list (expected the header 'name,kind,x,z')");
  if (out.empty()) throw InputError(source + ": no probes listed");
  return out;
}

std::vector<ProbeSpec> read_probes(const std::string& path) {
  return parse_probes(read_text(path, "the probe list"), path);
}

std::string probe_csv_header(const std::vector<ProbeSpec>& probes) {
  std::string h = "time";
  for (const auto& p : probes) {
    if (p.kind == ProbeSpec::Kind::eta) h += "," + p.name + "_eta";
    else h += "," + p.name + "_u," + p.name + "_w";
  }
  return h + "\n";
}

std::string probe_csv_row(double time, const std::vector<double>& values) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", time);
  std::string r = buf;
  for (double v : values) {
    if (std::isnan(v)) {
      r += ",nan";
      continue;
    }
    std::snprintf(buf, sizeof buf, ",%.9g", v);
    r += buf;
  }
  return r + "\n";
}

void ProbeLog::open(const std::string& out_dir, const std::vector<ProbeSpec>& probes) {
  f_.open(out_dir + "/probes.csv", 0);
  f_.append(probe_csv_header(probes));
}

void ProbeLog::open_resumed(const std::string& out_dir, const std::vector<ProbeSpec>& probes,
                            double t_ck) {
  const std::string path = out_dir + "/probes.csv";
  const std::string text = read_text(path, "the probe series to continue (--restart)");
  const std::string header = probe_csv_header(probes);
  if (text.compare(0, header.size(), header) != 0)
    throw InputError(path + ": its header differs from this case's probes (expected '" +
                     header.substr(0, header.size() - 1) + "'); run without --restart");
  std::uint64_t keep = header.size();
  std::size_t pos = header.size();
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // a torn last line: dropped
    const std::size_t comma = text.find(',', pos);
    const std::string t = text.substr(pos, (comma < nl ? comma : nl) - pos);
    double tv = 0;
    if (!parse_number(t, tv))
      throw InputError(path + ": a row does not start with a time ('" + t.substr(0, 40) + "')");
    if (tv > t_ck) break;
    pos = nl + 1;
    keep = pos;
  }
  f_.open(path, keep);
}

}  // namespace wcf
