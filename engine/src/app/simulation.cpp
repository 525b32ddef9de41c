#include "app/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <unordered_set>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "backend/cpu/solver_cpu.h"
#ifdef WCF_HAVE_CUDA
#include "backend/cuda/solver_cuda.h"  // --backend cuda (issue 5)
#endif
#include "core/solver.h"
#include "io/inlet_series.h"
#include "io/run_log.h"
#include "io/snapshot.h"
#include "physics/guards.h"

namespace wcf {
namespace fs = std::filesystem;

ParticleSet load_particles(const RunConfig& cfg, const std::string& path) {
  Snapshot s = read_snapshot(path);
  std::vector<std::string> required = {"id", "type", "x", "z", "vx", "vz", "rho"};
  if (cfg.boundary == BoundaryKind::mdbc) {
    required.push_back("gx");
    required.push_back("gz");
  }
  for (const auto& f : required)
    if (!s.has(f))
      throw InputError(path + ": required field '" + f + "' is missing" +
                       ((f == "gx" || f == "gz") ? " (needed by boundary = mdbc)" : ""));
  ParticleSet& ps = s.particles;
  if (ps.size() == 0) throw InputError(path + ": no particles");
  GuardLimits lim{cfg.domain_xmin, cfg.domain_xmax, cfg.domain_zmin, cfg.domain_zmax,
                  static_cast<float>(cfg.rho_min), static_cast<float>(cfg.rho_max)};
  std::unordered_set<std::uint32_t> ids;
  ids.reserve(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const std::string who = path + ": particle " + std::to_string(i) + " (id " +
                            std::to_string(ps.id[i]) + ", type " + std::to_string(ps.type[i]) + ")";
    if (!ids.insert(ps.id[i]).second) throw InputError(who + ": duplicate id");
    const Fault f = check_particle(lim, ps.type[i], ps.x[i], ps.z[i], ps.vx[i], ps.vz[i], ps.rho[i]);
    if (f != Fault::none)
      throw InputError(who + " at (" + std::to_string(ps.x[i]) + ", " + std::to_string(ps.z[i]) +
                       "), rho " + std::to_string(ps.rho[i]) + ": " + fault_name(f) +
                       " in the initial state");
    if (!(ps.rho[i] > 0.f)) throw InputError(who + ": density must be > 0");
    if (ps.type[i] == kBoundary && cfg.boundary == BoundaryKind::mdbc &&
        !(finite_value(ps.gx[i]) && finite_value(ps.gz[i]) && (ps.gx[i] != 0.f || ps.gz[i] != 0.f)))
      throw InputError(who + ": mDBC ghost offset (gx, gz) must be finite and non-zero");
  }
  if (ps.size() - ps.count_by_type()[kBoundary] == 0)
    throw InputError(path + ": no fluid particles");
  return std::move(s.particles);
}

namespace {

std::string snapshot_name(const fs::path& out, std::uint64_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "snap_%05llu.bin", static_cast<unsigned long long>(k));
  return (out / buf).string();
}

const char* name_of(EosKind e) { return e == EosKind::morris ? "morris" : "tait"; }
const char* name_of(DiffusionKind d) { return d == DiffusionKind::fourtakas ? "fourtakas" : "none"; }
const char* name_of(BoundaryKind b) { return b == BoundaryKind::mdbc ? "mdbc" : "dbc"; }

}  // namespace

int run_case(const std::string& case_dir, const RunOptions& opt, std::ostream& err) {
  RunConfig cfg;
  ParticleSet ps;
  OpenBoundaryInputs obc;
  const fs::path dir(case_dir);
  try {
    if (!fs::is_directory(dir)) throw InputError(case_dir + ": not a directory");
    cfg = read_run_config((dir / "run.conf").string());
    ps = load_particles(cfg, (dir / cfg.particles_file).string());
    obc = read_open_boundary_inputs(cfg, case_dir);
    if (opt.backend != "cpu" && opt.backend != "cuda")
      throw InputError("--backend: expected 'cpu' or 'cuda', got '" + opt.backend + "'");
#ifndef WCF_HAVE_CUDA
    if (opt.backend == "cuda")
      throw InputError(
          "--backend cuda: this wcf-engine was built without the CUDA backend (no nvcc when "
          "it was configured). Use --backend cpu.");
#endif
    if (opt.backend == "cuda" && (cfg.open_boundaries || cfg.damping))
      throw InputError(
          "--backend cuda: open boundaries and damping zones are not on the GPU yet (issue 5, "
          "second part); this case has " +
          std::string(cfg.open_boundaries ? "open_boundaries = on" : "damping = on") +
          ". Use --backend cpu.");
  } catch (const InputError& e) {
    err << "wcf-engine: error: " << e.what() << '\n';
    return kExitBadInput;
  }

  const int threads = opt.threads >= 0 ? opt.threads : cfg.threads;
#ifdef _OPENMP
  if (threads > 0) omp_set_num_threads(threads);
  const int used_threads = omp_get_max_threads();
#else
  const int used_threads = 1;
#endif

  const fs::path out = dir / "out";
  std::unique_ptr<RunLog> log;
  std::unique_ptr<Solver> solver;
  try {
    fs::create_directories(out);
    for (const auto& e : fs::directory_iterator(out)) {  // stale snapshots of an earlier run
      const std::string n = e.path().filename().string();
      if (n.rfind("snap_", 0) == 0 && (n.size() > 4) &&
          (n.compare(n.size() - 4, 4, ".bin") == 0 || n.compare(n.size() - 4, 4, ".tmp") == 0))
        fs::remove(e.path());
    }
    log = std::make_unique<RunLog>(out.string());
#ifdef WCF_HAVE_CUDA
    if (opt.backend == "cuda") {  // look-ahead: batches of device steps between output times
      cuda::CudaOptions co;
      co.lookahead = true;
      co.max_steps = opt.max_steps;
      solver = cuda::make_cuda_solver(cfg, std::move(ps), co);
    } else
#endif
      solver = make_cpu_solver(cfg, std::move(ps), obc);
  } catch (const InputError& e) {
    err << "wcf-engine: error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "wcf-engine: error: " << e.what() << '\n';
    return kExitFailure;
  }

  {
    const auto c = solver->particles().count_by_type();
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "wcf-engine: case '%s', backend %s, %d threads; %zu particles (fluid %zu, "
                  "boundary %zu, inlet %zu, outlet %zu); eos %s, density diffusion %s, boundary "
                  "%s; h = %g m, c0 = %g m/s, cfl = %g, t_end = %g s, dt_out = %g s",
                  cfg.case_name.c_str(), solver->name().c_str(), used_threads,
                  solver->particles().size(), c[0], c[1], c[2], c[3], name_of(cfg.eos),
                  name_of(cfg.density_diffusion), name_of(cfg.boundary), cfg.h, cfg.c0, cfg.cfl,
                  cfg.t_end, cfg.dt_out);
    log->message(buf);
    if (cfg.open_boundaries) {
      std::snprintf(buf, sizeof buf,
                    "open boundaries: inlet x = %g m, outlet x = %g m, %d layers (W = %g m); inlet "
                    "%s, current %s, outlet level %g m, obc_det_min %g; %zu inactive buffer "
                    "particles (above the imposed surface), %llu created at start",
                    cfg.inlet_x, cfg.outlet_x, cfg.buffer_layers, cfg.buffer_layers * cfg.dp,
                    obc.has_inlet ? cfg.inlet_file.c_str() : "none (still water)",
                    obc.has_current ? cfg.current_file.c_str() : "none (zero)", cfg.outlet_level,
                    cfg.obc_det_min,
                    static_cast<std::size_t>(solver->open_boundary_counters().n_inactive),
                    static_cast<unsigned long long>(solver->created()));
      log->message(buf);
    }
    if (cfg.open_boundaries && (cfg.inlet_absorption || cfg.outlet_absorption)) {
      std::snprintf(buf, sizeof buf,
                    "absorbing open boundaries (Flather): inlet %s, outlet %s; level strip %g m, "
                    "low pass tau %g s, sqrt(g/d) = %g 1/s",
                    cfg.inlet_absorption ? "flather" : "none",
                    cfg.outlet_absorption ? "flather" : "none", cfg.absorption_strip,
                    cfg.absorption_tau, std::sqrt(cfg.gravity / cfg.still_water_level));
      log->message(buf);
    }
    if (cfg.damping) {
      std::snprintf(buf, sizeof buf, "damping zone: x0 = %g m, x1 = %g m, beta = %g 1/s, components %s",
                    cfg.damping_x0, cfg.damping_x1, cfg.damping_beta,
                    cfg.damping_x ? (cfg.damping_z ? "xz" : "x") : "z");
      log->message(buf);
    }
  }

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto wall = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  std::vector<float> pbuf;
  const bool want_p =
      std::find(cfg.output_fields.begin(), cfg.output_fields.end(), "p") != cfg.output_fields.end();
  std::uint64_t n_snap = 0, pairs_total = 0, pairs_since = 0, steps_since = 0;
  double wall_last = 0, last_dt = 0;
  std::uint64_t last_row_step = ~0ull;

  auto write_row = [&]() {
    const auto c = solver->particles().count_by_type();
    LogRow r;
    r.time = solver->time();
    r.step = solver->step_count();
    r.dt = last_dt;
    r.n_fluid = c[0];
    r.n_boundary = c[1];
    r.n_inlet = c[2];
    r.n_outlet = c[3];
    r.wall_s = wall();
    const double span = r.wall_s - wall_last;
    r.steps_per_s = span > 0 ? steps_since / span : 0;
    r.interactions_per_s = span > 0 ? pairs_since / span : 0;
    r.interactions = pairs_total;
    r.n_created = solver->created();
    r.n_removed = solver->removed();
    const OpenBoundaryCounters oc = solver->open_boundary_counters();
    r.n_inactive = oc.n_inactive;
    r.mass_in_inlet = oc.mass_in[0];
    r.mass_out_inlet = oc.mass_out[0];
    r.mass_in_outlet = oc.mass_in[1];
    r.mass_out_outlet = oc.mass_out[1];
    r.mass_fluid = static_cast<double>(c[0]) * cfg.mass_fluid;
    log->row(r);
    if (cfg.open_boundaries && (cfg.inlet_absorption || cfg.outlet_absorption)) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "  absorption t = %.4f: inlet eta-eta_th %+.5f m (filtered %+.5f), du %+.5f "
                    "m/s; outlet eta-eta_target %+.5f m (filtered %+.5f), du %+.5f m/s",
                    r.time, oc.eta_raw[0], oc.eta_filtered[0], oc.du[0], oc.eta_raw[1],
                    oc.eta_filtered[1], oc.du[1]);
      log->message(buf);
    }
    wall_last = r.wall_s;
    steps_since = 0;
    pairs_since = 0;
    last_row_step = r.step;
  };
  auto write_snap = [&]() {
    const ParticleSet& cur = solver->particles();
    if (want_p) solver->pressure(pbuf);
    write_snapshot(snapshot_name(out, n_snap++), cur, want_p ? &pbuf : nullptr, cfg.output_fields,
                   solver->time(), solver->step_count());
  };

  try {
    write_snap();
    write_row();
    // Output k is due at k * dt_out; the step that reaches or crosses it writes its state.
    std::uint64_t next_k = 1;
    const double tol_out = 1e-9 * cfg.dt_out;
    const double t_stop = cfg.t_end * (1.0 - 1e-12);
    while (solver->time() < t_stop &&
           (opt.max_steps < 0 || static_cast<long long>(solver->step_count()) < opt.max_steps)) {
      const StepReport rep = solver->step(cfg.t_end - solver->time());
      pairs_total += rep.pairs;
      pairs_since += rep.pairs;
      ++steps_since;
      if (rep.failed) {
        const std::string msg = "wcf-engine: " + rep.instability.describe() +
                                "; snapshots written so far are kept (" +
                                std::to_string(n_snap) + ")";
        err << msg << '\n';
        log->message(msg);
        return kExitInstability;
      }
      last_dt = rep.dt;
      const double t = solver->time();
      if (t >= next_k * cfg.dt_out - tol_out) {
        write_snap();
        write_row();
        next_k = static_cast<std::uint64_t>(std::floor((t + tol_out) / cfg.dt_out)) + 1;
      }
    }
    if (last_row_step != solver->step_count()) write_row();
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "wcf-engine: finished at t = %.6f s after %llu steps, %.2f s wall, %llu "
                  "snapshots, %.3e interactions/s overall",
                  solver->time(), static_cast<unsigned long long>(solver->step_count()), wall(),
                  static_cast<unsigned long long>(n_snap), wall() > 0 ? pairs_total / wall() : 0.0);
    log->message(buf);
  } catch (const std::exception& e) {
    err << "wcf-engine: error: " << e.what() << '\n';
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace wcf
