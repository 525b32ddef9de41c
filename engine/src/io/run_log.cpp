#include "io/run_log.h"

#include <cstdio>
#include <stdexcept>

namespace wcf {

const char* log_csv_header() {
  return "time,step,dt,n_fluid,n_boundary,n_inlet,n_outlet,wall_s,steps_per_s,"
         "interactions_per_s,interactions,n_created,n_removed,n_inactive,mass_in_inlet,"
         "mass_out_inlet,mass_in_outlet,mass_out_outlet,mass_fluid";
}

RunLog::RunLog(const std::string& out_dir) {
  log_.open(out_dir + "/run.log", 0);
  csv_.open(out_dir + "/log.csv", 0);
  csv_.append(std::string(log_csv_header()) + '\n');
}

RunLog::RunLog(const std::string& out_dir, const LogSizes& keep) {
  log_.open(out_dir + "/run.log", keep.run_log);
  csv_.open(out_dir + "/log.csv", keep.log_csv);
}

void RunLog::message(const std::string& line) { log_.append(line + '\n'); }

void RunLog::sync() {
  log_.sync();
  csv_.sync();
}

void RunLog::row(const LogRow& r) {
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "t = %.6f s  step %llu  dt = %.4e s  particles fluid %llu boundary %llu inlet "
                "%llu outlet %llu  wall %.2f s  %.1f steps/s  %.3e interactions/s  created %llu "
                "removed %llu  inactive %llu  mass in/out inlet %.6g/%.6g outlet %.6g/%.6g "
                "fluid %.9g kg/m",
                r.time, static_cast<unsigned long long>(r.step), r.dt,
                static_cast<unsigned long long>(r.n_fluid),
                static_cast<unsigned long long>(r.n_boundary),
                static_cast<unsigned long long>(r.n_inlet),
                static_cast<unsigned long long>(r.n_outlet), r.wall_s, r.steps_per_s,
                r.interactions_per_s, static_cast<unsigned long long>(r.n_created),
                static_cast<unsigned long long>(r.n_removed),
                static_cast<unsigned long long>(r.n_inactive), r.mass_in_inlet, r.mass_out_inlet,
                r.mass_in_outlet, r.mass_out_outlet, r.mass_fluid);
  log_.append(std::string(buf) + '\n');
  std::snprintf(buf, sizeof buf,
                "%.9g,%llu,%.9g,%llu,%llu,%llu,%llu,%.6f,%.6g,%.6g,%llu,%llu,%llu,%llu,%.9g,%.9g,"
                "%.9g,%.9g,%.9g",
                r.time, static_cast<unsigned long long>(r.step), r.dt,
                static_cast<unsigned long long>(r.n_fluid),
                static_cast<unsigned long long>(r.n_boundary),
                static_cast<unsigned long long>(r.n_inlet),
                static_cast<unsigned long long>(r.n_outlet), r.wall_s, r.steps_per_s,
                r.interactions_per_s, static_cast<unsigned long long>(r.interactions),
                static_cast<unsigned long long>(r.n_created),
                static_cast<unsigned long long>(r.n_removed),
                static_cast<unsigned long long>(r.n_inactive), r.mass_in_inlet, r.mass_out_inlet,
                r.mass_in_outlet, r.mass_out_outlet, r.mass_fluid);
  csv_.append(std::string(buf) + '\n');
}

}  // namespace wcf
