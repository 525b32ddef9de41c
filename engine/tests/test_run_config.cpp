// run.conf parser: all keys required; unknown, duplicate, missing, unparsable -> file:line.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "core/run_config.h"

using namespace wcf;

namespace {

const char* kValid = R"(# resolved by gencase
format = wcf-run 1
case_name = still_water
particles_file = particles.bin
gravity = 9.81
rho0 = 1000
c0 = 22.1
eos = morris
tait_gamma = 7
dp = 0.02
h = 0.0424264
mass_fluid = 0.4
mass_boundary = 0.4
visc_alpha = 0.01
density_diffusion = fourtakas
delta = 0.1
boundary = mdbc
mdbc_det_min = 0.001
cfl = 0.2
still_water_level = 0.5
domain_xmin = -0.2
domain_xmax = 2.2
domain_zmin = -0.2
domain_zmax = 1.0
rho_min = 900
rho_max = 1100   # trailing comment
t_end = 2
dt_out = 0.05
output_fields = x, z, vx, vz, rho, p
threads = 0
open_boundaries = off
inlet_x = 0
outlet_x = 0
buffer_layers = 0
inlet_file = none
current_file = none
outlet_level = 0.5
obc_det_min = 0.001
inlet_vertical_velocity = zero
damping = off
damping_x0 = 0
damping_x1 = 0
damping_beta = 10
damping_components = xz
visc_boundary_factor = 1
outlet_absorption = none
inlet_absorption = none
absorption_strip = 0
absorption_tau = 0
outlet_strip_end = 0
outlet_absorption_tau = 0
probes_file = none
probe_dt = 0
wall_guard = 0.1
mdbc_corrector = off
pressure_reference_top = none
pressure_reference_blend = none
)";

std::string error_of(const std::string& text) {
  try {
    parse_run_config(text, "case/run.conf");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replace_line(const std::string& text, const std::string& key, const std::string& line) {
  const std::regex re("(^|\\n)" + key + " = [^\\n]*");
  return std::regex_replace(text, re, "$1" + line, std::regex_constants::format_first_only);
}

}  // namespace

TEST(RunConfig, ParsesValidFile) {
  const RunConfig c = parse_run_config(kValid, "run.conf");
  EXPECT_EQ(c.case_name, "still_water");
  EXPECT_EQ(c.eos, EosKind::morris);
  EXPECT_EQ(c.boundary, BoundaryKind::mdbc);
  EXPECT_EQ(c.density_diffusion, DiffusionKind::fourtakas);
  EXPECT_DOUBLE_EQ(c.h, 0.0424264);
  EXPECT_DOUBLE_EQ(c.rho_max, 1100);
  EXPECT_EQ(c.output_fields, (std::vector<std::string>{"x", "z", "vx", "vz", "rho", "p"}));
  EXPECT_EQ(c.threads, 0);
  EXPECT_FALSE(c.mdbc_corrector);
  EXPECT_FALSE(c.pressure_reference);
}

// The hydrostatic pressure reference (physics/hydrostatic_reference.h): 'none' for both keys, or
// a level and a join height > 0; one 'none' without the other is an error naming the key.
TEST(RunConfig, PressureReferenceKeys) {
  std::string t = replace_line(kValid, "pressure_reference_top", "pressure_reference_top = 1.288");
  t = replace_line(t, "pressure_reference_blend", "pressure_reference_blend = 0.212");
  const RunConfig c = parse_run_config(t, "run.conf");
  EXPECT_TRUE(c.pressure_reference);
  EXPECT_DOUBLE_EQ(c.pressure_reference_top, 1.288);
  EXPECT_DOUBLE_EQ(c.pressure_reference_blend, 0.212);
  const std::string zero = replace_line(t, "pressure_reference_blend", "pressure_reference_blend = 0");
  EXPECT_NE(error_of(zero).find("case/run.conf:57: key 'pressure_reference_blend'"), std::string::npos)
      << error_of(zero);
  const std::string half = replace_line(kValid, "pressure_reference_blend", "pressure_reference_blend = 0.2");
  const std::string e = error_of(half);
  EXPECT_NE(e.find("key 'pressure_reference_blend'"), std::string::npos) << e;
  EXPECT_NE(e.find("'none' when pressure_reference_top is 'none'"), std::string::npos) << e;
  const std::string word = replace_line(kValid, "pressure_reference_top", "pressure_reference_top = auto");
  EXPECT_NE(error_of(word).find("case/run.conf:56: key 'pressure_reference_top'"), std::string::npos)
      << error_of(word);
}

TEST(RunConfig, RejectsMissingKey) {
  const std::string t = replace_line(kValid, "cfl", "");
  const std::string e = error_of(t);
  EXPECT_NE(e.find("case/run.conf"), std::string::npos) << e;
  EXPECT_NE(e.find("missing key 'cfl'"), std::string::npos) << e;
}

TEST(RunConfig, RejectsUnknownKeyWithLine) {
  const std::string e = error_of(std::string(kValid) + "viscosity = 0.1\n");
  EXPECT_NE(e.find("case/run.conf:58:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'viscosity'"), std::string::npos) << e;
}

TEST(RunConfig, RejectsDuplicateKeyWithLine) {
  const std::string e = error_of(std::string(kValid) + "cfl = 0.1\n");
  EXPECT_NE(e.find("case/run.conf:58:"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate key 'cfl'"), std::string::npos) << e;
  EXPECT_NE(e.find("line 19"), std::string::npos) << e;
}

TEST(RunConfig, RejectsUnparsableValuesWithLine) {
  struct Case {
    std::string key, line, expect;
  };
  const Case cases[] = {
      {"gravity", "gravity = 9.81 m/s2", "case/run.conf:5: key 'gravity'"},
      {"eos", "eos = ideal", "case/run.conf:8: key 'eos'"},
      {"threads", "threads = two", "case/run.conf:30: key 'threads'"},
      {"h", "h = -1", "case/run.conf:11: key 'h'"},
      {"output_fields", "output_fields = x, pressure", "case/run.conf:29: key 'output_fields'"},
      {"format", "format = wcf-run 2", "case/run.conf:2: key 'format'"},
      {"rho_max", "rho_max = 990", "case/run.conf:26: key 'rho_max'"},
      {"dt_out", "dt_out = nan", "case/run.conf:28: key 'dt_out'"},
      {"mdbc_corrector", "mdbc_corrector = yes", "case/run.conf:55: key 'mdbc_corrector'"},
      {"inlet_vertical_velocity", "inlet_vertical_velocity = theory", "case/run.conf:39: key 'inlet_vertical_velocity'"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(replace_line(kValid, c.key, c.line));
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.key << ": " << e;
  }
  const std::string e = error_of(std::string(kValid) + "just text\n");
  EXPECT_NE(e.find("case/run.conf:58:"), std::string::npos) << e;
}

TEST(RunConfig, MissingFileIsInputError) {
  EXPECT_THROW(read_run_config("/nonexistent/run.conf"), InputError);
}

TEST(RunConfig, ParsesAbsorptionKeys) {
  std::string t = replace_line(kValid, "outlet_absorption", "outlet_absorption = flather");
  t = replace_line(t, "absorption_strip", "absorption_strip = 0.4");
  t = replace_line(t, "absorption_tau", "absorption_tau = 0.3");
  const RunConfig c = parse_run_config(t, "run.conf");
  EXPECT_TRUE(c.outlet_absorption);
  EXPECT_FALSE(c.inlet_absorption);
  EXPECT_DOUBLE_EQ(c.absorption_strip, 0.4);
  EXPECT_DOUBLE_EQ(c.absorption_tau, 0.3);
  const std::string e = error_of(replace_line(kValid, "inlet_absorption", "inlet_absorption = sommerfeld"));
  EXPECT_NE(e.find("case/run.conf:47: key 'inlet_absorption'"), std::string::npos) << e;
  EXPECT_NE(e.find("'flather' or 'none'"), std::string::npos) << e;
  const std::string e2 = error_of(replace_line(kValid, "absorption_tau", "absorption_tau = -1"));
  EXPECT_NE(e2.find("case/run.conf:49: key 'absorption_tau'"), std::string::npos) << e2;
}

TEST(RunConfig, RejectsAbsorptionStripOutsideItsBounds) {
  std::string t = replace_line(kValid, "open_boundaries", "open_boundaries = on");
  t = replace_line(t, "outlet_x", "outlet_x = 1");
  t = replace_line(t, "buffer_layers", "buffer_layers = 8");
  t = replace_line(t, "outlet_level", "outlet_level = 0.3");
  t = replace_line(t, "outlet_absorption", "outlet_absorption = flather");
  t = replace_line(t, "outlet_strip_end", "outlet_strip_end = 1");
  // dp = 0.02: the strip must be >= 2 dp = 0.04 and <= (outlet_strip_end - inlet_x) / 2 = 0.5
  const std::string narrow = error_of(replace_line(t, "absorption_strip", "absorption_strip = 0.03"));
  EXPECT_NE(narrow.find("case/run.conf:48: key 'absorption_strip'"), std::string::npos) << narrow;
  EXPECT_NE(narrow.find(">= 2 dp"), std::string::npos) << narrow;
  const std::string wide = error_of(replace_line(t, "absorption_strip", "absorption_strip = 0.6"));
  EXPECT_NE(wide.find("not to overlap"), std::string::npos) << wide;
  EXPECT_EQ(error_of(replace_line(t, "absorption_strip", "absorption_strip = 0.5")), "");
  // the outlet's strip ending ahead of the outlet (at a damping zone's start) narrows the room
  const std::string ahead = replace_line(t, "outlet_strip_end", "outlet_strip_end = 0.6");
  const std::string e = error_of(replace_line(ahead, "absorption_strip", "absorption_strip = 0.5"));
  EXPECT_NE(e.find("2 absorption_strip <= outlet_strip_end - inlet_x"), std::string::npos) << e;
  EXPECT_EQ(error_of(replace_line(ahead, "absorption_strip", "absorption_strip = 0.3")), "");
  const std::string ok = replace_line(t, "absorption_strip", "absorption_strip = 0.3");
  const std::string past = error_of(replace_line(ok, "outlet_strip_end", "outlet_strip_end = 1.2"));
  EXPECT_NE(past.find("key 'outlet_strip_end'"), std::string::npos) << past;
  EXPECT_NE(past.find("outlet_strip_end <= outlet_x"), std::string::npos) << past;
  const std::string neg = error_of(replace_line(ok, "outlet_absorption_tau", "outlet_absorption_tau = -1"));
  EXPECT_NE(neg.find("key 'outlet_absorption_tau'"), std::string::npos) << neg;
}

TEST(RunConfig, FormatRoundTripsEveryKey) {
  RunConfig c = parse_run_config(kValid, "valid");
  c.open_boundaries = true;
  c.inlet_x = 0;
  c.outlet_x = 11;
  c.buffer_layers = 8;
  c.inlet_file = "inlet.dat";
  c.damping = true;
  c.damping_x0 = 1;
  c.damping_x1 = 2;
  c.damping_x = false;
  c.damping_z = true;
  c.outlet_absorption = true;
  c.absorption_strip = 0.1;
  c.outlet_strip_end = 0.9;
  c.outlet_absorption_tau = 3;
  c.visc_boundary_factor = 0.25;
  c.wall_guard = 0.3;
  c.mdbc_corrector = true;
  c.pressure_reference = true;
  c.pressure_reference_top = 1.25;
  c.pressure_reference_blend = 0.125;
  c.inlet_w_continuity = true;
  const RunConfig r = parse_run_config(format_run_config(c), "formatted");
  EXPECT_EQ(format_run_config(r), format_run_config(c));
  EXPECT_TRUE(r.open_boundaries && r.damping && r.outlet_absorption && !r.inlet_absorption);
  EXPECT_EQ(r.inlet_file, "inlet.dat");
  EXPECT_TRUE(r.current_file.empty());
  EXPECT_TRUE(r.damping_z && !r.damping_x);
  EXPECT_DOUBLE_EQ(r.visc_boundary_factor, 0.25);
  EXPECT_DOUBLE_EQ(r.wall_guard, 0.3);
  EXPECT_TRUE(r.mdbc_corrector);
  EXPECT_TRUE(r.inlet_w_continuity);
  EXPECT_FALSE(parse_run_config(kValid, "valid").inlet_w_continuity);  // "zero"
  EXPECT_TRUE(r.pressure_reference);
  EXPECT_DOUBLE_EQ(r.pressure_reference_top, 1.25);
  EXPECT_DOUBLE_EQ(r.pressure_reference_blend, 0.125);
  EXPECT_DOUBLE_EQ(r.h, c.h);
  EXPECT_EQ(r.output_fields, c.output_fields);
}
