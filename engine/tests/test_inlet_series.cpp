// Readers of inlet.dat (wcf-inlet 1 and 2) and current.dat (wcf-current 1), docs/formats.md 4-5.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "io/inlet_series.h"
#include "physics/open_boundary_setup.h"

using namespace wcf;

namespace {

// 2 sections, 3 heights, 3 rows.
std::string inlet_text(int n_rows_key = 3, const std::string& row2 = "",
                       const std::string& drop_key = "") {
  std::string h;
  auto key = [&](const std::string& k, const std::string& v) {
    if (k != drop_key) h += "# " + k + " = " + v + "\n";
  };
  key("format", "wcf-inlet 1");
  key("still_water_level", "1.5");
  key("n_sections", "2");
  key("x_sections", "-0.12, -0.04");
  key("n_heights", "3");
  key("heights", "0.1, 0.7, 1.4");
  key("n_rows", std::to_string(n_rows_key));
  key("t_end", "2");
  key("columns", "t zs_0 u_0_0 u_0_1 u_0_2 zs_1 u_1_0 u_1_1 u_1_2");
  key("units", "s m m/s m/s m/s m m/s m/s m/s");
  h += "0 1.50 0.1 0.2 0.3 1.50 0.4 0.5 0.6\n";
  h += "1 1.60 0.3 0.4 0.5 1.40 0.6 0.7 0.8\n";
  h += row2.empty() ? "2 1.70 0.5 0.6 0.7 1.30 0.8 0.9 1.0\n" : row2 + "\n";
  return h;
}

// The same series in format 2: strip_width and the strip-averaged surface as the last column.
std::string inlet2_text(bool with_width = true, const std::string& format = "wcf-inlet 2") {
  std::string t = inlet_text();
  t.replace(t.find("wcf-inlet 1"), 11, format);
  if (with_width) t.replace(t.find("# columns"), 0, "# strip_width = 1.6\n");
  t.replace(t.find("u_1_2\n"), 6, "u_1_2 zs_strip\n");
  t.replace(t.find("m/s m/s\n"), 8, "m/s m/s m\n");
  t.replace(t.find("0.6\n1 "), 4, "0.6 1.45\n");
  t.replace(t.find("0.8\n2 "), 4, "0.8 1.55\n");
  t.replace(t.find("1.0\n"), 4, "1.0 1.65\n");
  return t;
}

std::string current_text(const std::string& rows = "0 0.1\n0.75 0.15\n1.5 0.2\n",
                         const std::string& n = "3") {
  return "# format = wcf-current 1\n# still_water_level = 1.5\n# kind = linear\n# n_points = " + n +
         "\n# columns = z u\n# units = m m/s\n" + rows;
}

// Expects InputError with a message containing `what`.
void expect_error(const std::string& text, const std::string& what, bool inlet = true) {
  try {
    if (inlet)
      parse_inlet_series(text, "case/inlet.dat");
    else
      parse_current_profile(text, "case/current.dat");
    FAIL() << "no error, expected: " << what;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(InletSeries, ParsesAndInterpolatesLinearlyInTime) {
  const InletSeries s = parse_inlet_series(inlet_text(), "inlet.dat");
  EXPECT_EQ(s.n_sections, 2);
  EXPECT_EQ(s.n_heights, 3);
  EXPECT_EQ(s.n_rows, 3);
  EXPECT_DOUBLE_EQ(s.x_sections[1], -0.04);
  EXPECT_NEAR(s.max_surface(), 1.7, 1e-6);
  const InletFrame f = s.frame_at(0.25);  // a quarter of the way from row 0 to row 1
  EXPECT_NEAR(f.zs[0], 1.525, 1e-6);
  EXPECT_NEAR(f.zs[1], 1.475, 1e-6);
  EXPECT_NEAR(f.u[0 * 3 + 1], 0.25, 1e-6);
  EXPECT_NEAR(f.u[1 * 3 + 2], 0.65, 1e-6);
  EXPECT_NEAR(s.frame_at(1.5).u[0], 0.4, 1e-6);
  EXPECT_NEAR(s.frame_at(-1.0).u[0], 0.1, 1e-6);  // held before t = 0
  EXPECT_NEAR(s.frame_at(9.0).zs[0], 1.7, 1e-6);  // last row held beyond t_end
  EXPECT_NEAR(f.heights[2], 1.4, 1e-6);
}

TEST(InletSeries, RejectsBadInputNamingFileAndLine) {
  expect_error(inlet_text(3, "", "t_end"), "case/inlet.dat:10: missing header key 't_end'");
  expect_error(inlet_text(3, "2 1.70 0.5 0.6 0.7 1.30 0.8 0.9"),
               "case/inlet.dat:13: expected 9 values (columns), found 8");
  expect_error(inlet_text(3, "1 1.70 0.5 0.6 0.7 1.30 0.8 0.9 1.0"),
               "case/inlet.dat:13: t is not increasing");
  expect_error(inlet_text(4), "case/inlet.dat:13: expected n_rows = 4 data rows, found 3");
  expect_error(inlet_text() + "# bogus = 1\n", "case/inlet.dat:14: header line after the data");
  expect_error("# extra = 3\n" + inlet_text(), "case/inlet.dat:1: unknown key 'extra'");
  expect_error("# format = wcf-inlet 1\n" + inlet_text(), "case/inlet.dat:2: duplicate key 'format'");
  std::string wrong_cols = inlet_text();
  wrong_cols.replace(wrong_cols.find("u_1_2"), 5, "u_1_3");
  expect_error(wrong_cols, "case/inlet.dat:9: key 'columns': expected 't zs_0");
  std::string bad_heights = inlet_text();
  bad_heights.replace(bad_heights.find("0.1, 0.7, 1.4"), 13, "0.1, 0.7, 0.5");
  expect_error(bad_heights, "case/inlet.dat:6: key 'heights': expected strictly increasing");
}

TEST(InletSeries, Format2CarriesTheStripTargetOfTheAbsorbingInlet) {
  const InletSeries s = parse_inlet_series(inlet2_text(), "inlet.dat");
  EXPECT_DOUBLE_EQ(s.strip_width, 1.6);
  ASSERT_EQ(s.zs_strip.size(), 3u);
  const InletFrame f = s.frame_at(0.25);
  EXPECT_EQ(f.has_strip, 1);
  EXPECT_NEAR(f.zs_strip, 1.475, 1e-6);
  EXPECT_NEAR(f.zs[1], 1.475, 1e-6);  // the other columns unchanged
  EXPECT_NEAR(f.u[1 * 3 + 2], 0.65, 1e-6);
  // the Flather target: the strip average, not the innermost section (zs_1 = 1.475 here too, so
  // compare at a time where they differ)
  const InletFrame g = s.frame_at(1.0);
  EXPECT_NEAR(inlet_target_level(g, 1.5), 1.55 - 1.5, 1e-6);
  const InletFrame g1 = parse_inlet_series(inlet_text(), "inlet.dat").frame_at(1.0);
  EXPECT_EQ(g1.has_strip, 0);
  EXPECT_NEAR(inlet_target_level(g1, 1.5), 1.40 - 1.5, 1e-6);  // format 1: innermost section (x = -0.04)

  expect_error(inlet2_text(false), "case/inlet.dat:10: missing header key 'strip_width' (format wcf-inlet 2)");
  expect_error(inlet2_text(true, "wcf-inlet 1"), "key 'strip_width': not a key of format wcf-inlet 1");
  expect_error(inlet2_text(true, "wcf-inlet 3"), "key 'format': expected 'wcf-inlet 1' or 'wcf-inlet 2'");
  std::string neg = inlet2_text();
  neg.replace(neg.find("0.6 1.45"), 8, "0.6 -1.0");
  expect_error(neg, "case/inlet.dat:12: zs_strip must be > 0");
}

TEST(InletSeries, Format2MayCarryTheOutletStripTarget) {
  std::string t = inlet2_text();
  t.replace(t.find("# columns"), 0, "# outlet_strip_end = 11\n");
  t.replace(t.find("zs_strip\n"), 9, "zs_strip zs_outlet_strip\n");
  t.replace(t.find("m/s m\n"), 6, "m/s m m\n");
  t.replace(t.find("1.45\n"), 5, "1.45 1.52\n");
  t.replace(t.find("1.55\n"), 5, "1.55 1.48\n");
  t.replace(t.find("1.65\n"), 5, "1.65 1.50\n");
  const InletSeries s = parse_inlet_series(t, "inlet.dat");
  EXPECT_DOUBLE_EQ(s.outlet_strip_end, 11.0);
  ASSERT_EQ(s.zs_outlet_strip.size(), 3u);
  const InletFrame f = s.frame_at(0.5);
  EXPECT_EQ(f.has_strip, 1);
  EXPECT_EQ(f.has_outlet_strip, 1);
  EXPECT_NEAR(f.zs_strip, 1.50, 1e-6);
  EXPECT_NEAR(f.zs_outlet_strip, 1.50, 1e-6);
  EXPECT_NEAR(outlet_target_level(s.frame_at(1.0), 1.5, 0.0), 1.48 - 1.5, 1e-6);
  // without the column: the still target
  EXPECT_NEAR(outlet_target_level(parse_inlet_series(inlet2_text(), "inlet.dat").frame_at(1.0), 1.5, 0.0), 0.0, 0.0);
  std::string bad = t;
  bad.replace(bad.find("1.55 1.48"), 9, "1.55 -1.0");
  expect_error(bad, "case/inlet.dat:14: zs_outlet_strip must be > 0");
  std::string v1 = t;
  v1.replace(v1.find("wcf-inlet 2"), 11, "wcf-inlet 1");
  v1.erase(v1.find("# strip_width"), std::string("# strip_width = 1.6\n").size());
  expect_error(v1, "key 'outlet_strip_end': not a key of format wcf-inlet 1");
}

TEST(InletSeries, StripWidthMustBeTheAbsorbingInletsStrip) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("wcf_strip_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "inlet.dat") << inlet2_text();
  RunConfig cfg;
  cfg.open_boundaries = true;
  cfg.inlet_file = "inlet.dat";
  cfg.still_water_level = 1.5;
  cfg.dp = 0.02;
  cfg.buffer_layers = 40;  // the buffer spans the sections (x >= -0.8 m)
  cfg.absorption_strip = 1.2;
  EXPECT_NO_THROW(read_open_boundary_inputs(cfg, dir.string()));  // no absorbing inlet: unused
  cfg.inlet_absorption = true;
  try {
    read_open_boundary_inputs(cfg, dir.string());
    ADD_FAILURE() << "no error for strip_width 1.6 against absorption_strip 1.2";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inlet.dat: strip_width 1.6"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("absorption_strip 1.2"), std::string::npos) << e.what();
  }
  cfg.absorption_strip = 1.6;
  EXPECT_NEAR(read_open_boundary_inputs(cfg, dir.string()).inlet.zs_strip[2], 1.65, 1e-6);
  // an outlet strip ahead of the outlet needs its target column, which this file lacks
  cfg.outlet_absorption = true;
  cfg.outlet_x = 22;
  cfg.outlet_strip_end = 22;
  EXPECT_NO_THROW(read_open_boundary_inputs(cfg, dir.string()));
  cfg.outlet_strip_end = 11;
  try {
    read_open_boundary_inputs(cfg, dir.string());
    ADD_FAILURE() << "no error for an outlet strip ahead of the outlet without zs_outlet_strip";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inlet.dat: no zs_outlet_strip column"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(CurrentProfile, ParsesAndInterpolatesLinearlyInZ) {
  const CurrentProfile c = parse_current_profile(current_text(), "current.dat");
  ASSERT_EQ(c.z.size(), 3u);
  const ProfileTable t = c.table();
  EXPECT_NEAR(profile_linear(t, 0.375f), 0.125, 1e-6);
  EXPECT_NEAR(profile_linear(t, 1.125f), 0.175, 1e-6);
  EXPECT_NEAR(profile_linear(t, 1.9f), 0.2, 1e-6);  // held above d
  EXPECT_NEAR(profile_linear(t, -0.1f), 0.1, 1e-6);
  EXPECT_EQ(profile_linear(ProfileTable{}, 0.5f), 0.f);  // current_file = none
}

TEST(CurrentProfile, RejectsBadInputNamingFileAndLine) {
  expect_error(current_text("0 0.1\n0.75 0.15 7\n1.5 0.2\n"),
               "case/current.dat:8: expected 2 values (z u), found 3", false);
  expect_error(current_text("0 0.1\n0.75 0.15\n0.5 0.2\n"), "case/current.dat:9: z is not increasing",
               false);
  expect_error(current_text("0 0.1\n1.5 0.2\n"),
               "case/current.dat:8: expected n_points = 3 data rows, found 2", false);
  expect_error("# format = wcf-current 1\n# still_water_level = 1.5\n# kind = linear\n"
               "# columns = z u\n# units = m m/s\n0 0.1\n1.5 0.2\n",
               "case/current.dat:6: missing header key 'n_points'", false);
  expect_error(current_text("0 0.1\n0.75 abc\n1.5 0.2\n"), "case/current.dat:8: expected a finite real",
               false);
}

// inlet_row_weight_from (the CUDA state kernel's search from the last row) gives the rows and
// the weight of the binary search, bit for bit, for any hint: good ones (at or a few rows before
// the answer), hints past the answer, far-behind hints (the scan gives up), 0 and out-of-range
// ones, and times before, on and after the series' rows. Uneven row times, so a wrong row
// shows in w.
TEST(InletSeries, RowSearchFromAHintEqualsTheBinarySearch) {
  std::vector<double> t(500);
  t[0] = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) t[i] = t[i - 1] + 0.004 + 0.001 * std::sin(0.7 * double(i));
  const int n = static_cast<int>(t.size());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ut(-0.1, t.back() + 0.1);
  std::uniform_int_distribution<int> uh(-3, n + 3);
  int checked = 0, hinted = 0;
  auto check = [&](double time, int hint) {
    const InletRowWeight a = inlet_row_weight(t.data(), n, time);
    const InletRowWeight b = inlet_row_weight_from(t.data(), n, time, hint);
    ASSERT_EQ(a.r0, b.r0) << "time " << time << " hint " << hint;
    ASSERT_EQ(a.r1, b.r1) << "time " << time << " hint " << hint;
    ASSERT_EQ(std::memcmp(&a.w, &b.w, sizeof(double)), 0) << "time " << time << " hint " << hint;
    ++checked;
  };
  for (int k = 0; k < 20000; ++k) {
    const double time = ut(rng);
    check(time, uh(rng));  // any hint
    const int r1 = inlet_row_weight(t.data(), n, time).r1;
    for (int back = 0; back <= kInletRowScan + 2; ++back) {  // hints at and before the answer
      check(time, r1 - back);
      ++hinted;
    }
    check(time, r1 + 1);  // past it
  }
  for (int i = 0; i < n; ++i)
    for (int hint : {0, i - 1, i, i + 1}) check(t[i], hint);  // on the rows themselves
  // a run's sequence of times t, t + dt/2, ... with the hint carried
  int hint = 0;
  for (double time = 0.0; time < t.back() + 0.05; time += 1.3e-4) {
    check(time, hint);
    hint = inlet_row_weight_from(t.data(), n, time, hint).r1;
  }
  EXPECT_GT(checked, 200000);
  EXPECT_GT(hinted, 200000);
}
