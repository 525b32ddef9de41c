// Readers of the inlet series `inlet.dat` (formats `wcf-inlet 1` and `2`, docs/formats.md section
// 4) and of the current profile `current.dat` (`wcf-current 1`, section 5), and the open-boundary
// inputs of a case. Errors: InputError "FILE:LINE: ..." (missing/unknown/duplicate key, a row
// of the wrong length, non-increasing t or z, a row count different from n_rows/n_points).
#pragma once

#include <string>
#include <vector>

#include "core/run_config.h"
#include "physics/inlet_profile.h"

namespace wcf {

// The highest surface an inlet.dat may give, in still-water depths (formats.md section 4).
constexpr double kInletMaxSurfaceDepths = 10.0;

struct InletSeries {
  std::string source;
  double still_water_level = 0;
  int n_sections = 0, n_heights = 0, n_rows = 0;
  double t_end = 0;
  std::vector<double> x_sections;  // relative to the inlet interface
  std::vector<double> heights;     // engine frame
  std::vector<double> t;           // n_rows, strictly increasing from 0
  std::vector<float> zs;           // [row * n_sections + s]
  std::vector<float> u;            // [(row * n_sections + s) * n_heights + j]
  // format 2: the theory surface averaged over the inlet's absorbing strip [0, strip_width]
  // (engine frame, one per row); empty for format 1
  double strip_width = 0;
  std::vector<float> zs_strip;
  // format 2, where written: the theory over the outlet's strip [outlet_strip_end - strip_width,
  // outlet_strip_end] (the outlet's Flather target when that strip lies ahead of the damping zone)
  double outlet_strip_end = 0;
  std::vector<float> zs_outlet_strip;

  // The series at time `time`: linear in time between rows, the first/last row held outside.
  // (physics/inlet_profile.h inlet_frame_at: the same function the CUDA backend runs).
  InletFrame frame_at(double time) const;
  // The arrays as a plain view (pointers into this object).
  InletSeriesView view() const;
  // Highest surface of the series (all rows and sections).
  double max_surface() const;
};

struct CurrentProfile {
  std::string source;
  std::string kind;
  double still_water_level = 0;
  std::vector<float> z, u;  // strictly increasing z

  ProfileTable table() const {
    return ProfileTable{static_cast<int>(z.size()), z.data(), u.data()};
  }
};

InletSeries parse_inlet_series(const std::string& text, const std::string& source);
InletSeries read_inlet_series(const std::string& path);
CurrentProfile parse_current_profile(const std::string& text, const std::string& source);
CurrentProfile read_current_profile(const std::string& path);

// What the open boundaries of a case read besides run.conf.
struct OpenBoundaryInputs {
  bool has_inlet = false;  // inlet_file != none
  InletSeries inlet;
  bool has_current = false;  // current_file != none
  CurrentProfile current;
};

// Reads the files named by cfg (relative to case_dir) when open_boundaries = on and checks
// them against run.conf (still-water level, sections inside the inlet buffer). Throws
// InputError.
OpenBoundaryInputs read_open_boundary_inputs(const RunConfig& cfg, const std::string& case_dir);

}  // namespace wcf
