#include "app/simulation.h"
#include "neighbour/cell_list.h"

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
#include "io/atomic_file.h"
#include "io/checkpoint.h"
#include "io/inlet_series.h"
#include "io/probes.h"
#include "io/run_log.h"
#include "io/snapshot.h"
#include "physics/guards.h"

namespace wcf {
namespace fs = std::filesystem;

namespace {

// Failures of one input file: all are reported, one line each (the first kMaxListed listed).
class Failures {
 public:
  explicit Failures(std::string path) : path_(std::move(path)) {}
  void add(const std::string& what) {
    if (lines_.size() < kMaxListed) lines_.push_back(what);
    ++count_;
  }
  void throw_if_any() const {
    if (count_ == 0) return;
    std::string msg = path_ + ": " + std::to_string(count_) + " problem" + (count_ > 1 ? "s" : "");
    for (const auto& l : lines_) msg += "\n  " + path_ + ": " + l;
    if (count_ > lines_.size())
      msg += "\n  ... and " + std::to_string(count_ - lines_.size()) + " more";
    throw InputError(msg);
  }

 private:
  static constexpr std::size_t kMaxListed = 20;
  std::string path_;
  std::vector<std::string> lines_;
  std::size_t count_ = 0;
};

}  // namespace

ParticleSet load_particles(const RunConfig& cfg, const std::string& path) {
  Snapshot s = read_snapshot(path, cfg.rho0);  // header, sizes, field table, types (before allocating)
  std::vector<std::string> required = {"id", "type", "x", "z", "vx", "vz", "rho"};
  if (cfg.boundary == BoundaryKind::mdbc) {
    required.push_back("gx");
    required.push_back("gz");
  }
  Failures fields(path);
  for (const auto& f : required)
    if (!s.has(f))
      fields.add("required field '" + f + "' is missing" +
                 ((f == "gx" || f == "gz") ? " (needed by boundary = mdbc)" : ""));
  fields.throw_if_any();
  ParticleSet& ps = s.particles;
  if (ps.size() == 0) throw InputError(path + ": no particles");
  if (ps.size() >= 0xffffffffull)
    throw InputError(path + ": " + std::to_string(ps.size()) + " particles: too many for 32-bit indices");
  const GuardLimits lim = guard_limits(cfg);
  std::unordered_set<std::uint32_t> ids;
  ids.reserve(ps.size());
  Failures bad(path);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const std::string who = "particle " + std::to_string(i) + " (id " +
                            std::to_string(ps.id[i]) + ", type " + std::to_string(ps.type[i]) + ")";
    if (!ids.insert(ps.id[i]).second) bad.add(who + ": duplicate id");
    const double rho = cfg.rho0 + ps.rho_dev[i];
    const Fault f = check_particle(lim, ps.type[i], ps.x[i], ps.z[i], ps.vx[i], ps.vz[i], ps.rho_dev[i]);
    if (f != Fault::none)
      bad.add(who + " at (" + std::to_string(ps.x[i]) + ", " + std::to_string(ps.z[i]) +
              "), v (" + std::to_string(ps.vx[i]) + ", " + std::to_string(ps.vz[i]) + "), rho " +
              std::to_string(rho) + ": " + fault_name(f) +
              " in the initial state (run.conf domain_* [m], rho_min/rho_max [kg/m^3])");
    else if (!(rho > 0.0))
      bad.add(who + ": density " + std::to_string(rho) + " kg/m^3 must be > 0");
    if (ps.type[i] == kBoundary && cfg.boundary == BoundaryKind::mdbc &&
        !(finite_value(ps.gx[i]) && finite_value(ps.gz[i]) && (ps.gx[i] != 0.f || ps.gz[i] != 0.f)))
      bad.add(who + ": mDBC ghost offset (gx, gz) = (" + std::to_string(ps.gx[i]) + ", " +
              std::to_string(ps.gz[i]) + ") m must be finite and non-zero");
  }
  bad.throw_if_any();
  if (ps.size() - ps.count_by_type()[kBoundary] == 0)
    throw InputError(path + ": no fluid particles");
  return std::move(s.particles);
}

std::uint64_t case_hash(const std::string& case_dir, const RunConfig& cfg) {
  const fs::path dir(case_dir);
  std::vector<std::string> files = {(dir / "run.conf").string(), (dir / cfg.particles_file).string()};
  if (cfg.open_boundaries) {
    if (!cfg.inlet_file.empty()) files.push_back((dir / cfg.inlet_file).string());
    if (!cfg.current_file.empty()) files.push_back((dir / cfg.current_file).string());
  }
  if (!cfg.probes_file.empty()) files.push_back((dir / cfg.probes_file).string());
  return hash_files(files);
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

std::string format_duration(double s) {
  const long long t = static_cast<long long>(std::llround(std::max(0.0, s)));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

// out/ must be a directory we can create (a file in the way is an output error).
void prepare_output_directory(const fs::path& out) {
  std::error_code ec;
  const auto st = fs::status(out, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw OutputError(out.string() + ": exists and is not a directory (cannot write the outputs)");
  fs::create_directories(out, ec);
  if (ec) throw OutputError(out.string() + ": cannot create the output directory: " + ec.message());
}

// Snapshot index N of "snap_NNNNN.bin", or -1.
long long snapshot_index(const std::string& n) {
  if (n.size() < 14 || n.rfind("snap_", 0) != 0 || n.compare(n.size() - 4, 4, ".bin") != 0) return -1;
  long long k = 0;
  for (std::size_t i = 5; i + 4 < n.size(); ++i) {
    if (n[i] < '0' || n[i] > '9') return -1;
    k = 10 * k + (n[i] - '0');
  }
  return k;
}

// Outputs not covered by the state a run starts from: snapshots with index >= first, every
// temporary file (*.tmp) and, for a fresh start (first == 0), the checkpoint.
void remove_outputs_after(const fs::path& out, std::uint64_t first) {
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string n = e.path().filename().string();
    const long long k = snapshot_index(n);
    const bool tmp = n.size() > 4 && n.compare(n.size() - 4, 4, ".tmp") == 0 &&
                     (n.rfind("snap_", 0) == 0 || n.rfind("checkpoint", 0) == 0);
    if ((k >= 0 && static_cast<std::uint64_t>(k) >= first) || tmp ||
        (first == 0 && n == "checkpoint.bin"))
      fs::remove(e.path());
  }
}

}  // namespace

int run_case(const std::string& case_dir, const RunOptions& opt, std::ostream& err) {
  RunConfig cfg;
  ParticleSet ps;
  OpenBoundaryInputs obc;
  const fs::path dir(case_dir);
  std::uint64_t chash = 0;
  std::vector<ProbeSpec> probes;  // empty: no probes (probes_file = none)
  try {
    if (!fs::is_directory(dir)) throw InputError(case_dir + ": not a directory");
    cfg = read_run_config((dir / "run.conf").string());
    cfg.cell_reach = opt.cell_reach;
    ps = load_particles(cfg, (dir / cfg.particles_file).string());
    obc = read_open_boundary_inputs(cfg, case_dir);
    if (!cfg.probes_file.empty()) probes = read_probes((dir / cfg.probes_file).string());
    if (opt.backend != "cpu" && opt.backend != "cuda")
      throw InputError("--backend: expected 'cpu' or 'cuda', got '" + opt.backend + "'");
#ifndef WCF_HAVE_CUDA
    if (opt.backend == "cuda")
      throw InputError(
          "--backend cuda: this wcf-engine was built without the CUDA backend (no nvcc when "
          "it was configured). Use --backend cpu.");
#endif
    chash = case_hash(case_dir, cfg);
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
  ProbeLog probe_log;
  const std::string ck_path = (out / "checkpoint.bin").string();
  Checkpoint ck;
  const bool resumed = opt.restart;
  try {
    prepare_output_directory(out);
    if (resumed) {
      ck = read_checkpoint(ck_path);
      if (ck.case_hash != chash)
        throw InputError(ck_path +
                         ": written for a different case (run.conf, the particle file or the "
                         "inlet/current files changed since); run without --restart to start over");
      remove_outputs_after(out, ck.driver.n_snapshots);
      log = std::make_unique<RunLog>(out.string(), ck.driver.logs);
    } else {
      remove_outputs_after(out, 0);
      log = std::make_unique<RunLog>(out.string());
    }
#ifdef WCF_HAVE_CUDA
    if (opt.backend == "cuda") {  // look-ahead: batches of device steps between output times
      cuda::CudaOptions co;
      co.lookahead = true;
      co.max_steps = opt.max_steps;
      solver = cuda::make_cuda_solver(cfg, std::move(ps), co, obc);  // open boundaries too
    } else
#endif
      solver = make_cpu_solver(cfg, std::move(ps), obc);
    if (resumed) {
      if (!solver->supports_restart())
        throw InputError("--restart: restart is not supported by backend " + solver->name());
      solver->restore(ck.solver);
    }
    if (!probes.empty() && !solver->supports_probes())
      throw InputError("run.conf: probes_file = " + cfg.probes_file +
                       ": in-run probes are not supported by backend " + solver->name() +
                       " (yet); run with --backend cpu, or regenerate the case with "
                       "<run probe_dt=\"0\"/> and gauge the snapshots with postproc");
    if (!probes.empty()) {
      if (resumed) probe_log.open_resumed(out.string(), probes, solver->time());
      else probe_log.open(out.string(), probes);
    } else if (!resumed) {
      std::error_code ec;
      fs::remove(out / "probes.csv", ec);  // a series of an earlier run with probes
    }
  } catch (const InputError& e) {
    err << "wcf-engine: error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const OutputError& e) {
    err << "wcf-engine: error: " << e.what() << '\n';
    return kExitOutput;
  } catch (const std::exception& e) {
    err << "wcf-engine: error: " << e.what() << '\n';
    return kExitFailure;
  }

  if (resumed) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "wcf-engine: restart %u of case '%s' from %s: t = %.6f s, step %llu, next "
                  "snapshot snap_%05llu.bin; backend %s, %d threads (the checkpoint: %s, %d "
                  "threads)%s",
                  ck.driver.restarts + 1, cfg.case_name.c_str(), ck_path.c_str(), solver->time(),
                  static_cast<unsigned long long>(solver->step_count()),
                  static_cast<unsigned long long>(ck.driver.n_snapshots), solver->name().c_str(),
                  used_threads, ck.backend.c_str(), ck.threads,
                  ck.backend != solver->name() ||
                          (solver->name() == "cpu" && ck.threads != used_threads)
                      ? "; not bit-identical to an uninterrupted run (another thread count or "
                        "backend): equal within round-off only"
                      : solver->name() == "cuda"
                            ? "; bit-identical to an uninterrupted run on the same GPU model"
                            : "");
    try {
      log->message(buf);
    } catch (const OutputError& e) {
      err << "wcf-engine: error: " << e.what() << '\n';
      return kExitOutput;
    }
  } else try {  // a fresh run: the header of run.log
    const auto c = solver->particles().count_by_type();
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "wcf-engine: case '%s', backend %s, %d threads, cell reach %d; %zu particles "
                  "(fluid %zu, boundary %zu, inlet %zu, outlet %zu); eos %s, density diffusion "
                  "%s, boundary %s; h = %g m, c0 = %g m/s, cfl = %g, t_end = %g s, dt_out = %g s",
                  cfg.case_name.c_str(), solver->name().c_str(), used_threads,
                  cell_reach_or(cfg.cell_reach, solver->name() == "cuda" ? kCudaDefaultCellReach
                                                                         : kCpuDefaultCellReach),
                  solver->particles().size(), c[0], c[1], c[2], c[3], name_of(cfg.eos),
                  name_of(cfg.density_diffusion), name_of(cfg.boundary), cfg.h, cfg.c0, cfg.cfl,
                  cfg.t_end, cfg.dt_out);
    log->message(buf);
    if (cfg.open_boundaries) {
      std::snprintf(buf, sizeof buf,
                    "open boundaries: inlet x = %g m, outlet x = %g m, %d layers (W = %g m); inlet "
                    "%s (vz %s), current %s, outlet level %g m, obc_det_min %g; %zu inactive "
                    "buffer particles (above the imposed surface), %llu created at start",
                    cfg.inlet_x, cfg.outlet_x, cfg.buffer_layers, cfg.buffer_layers * cfg.dp,
                    obc.has_inlet ? cfg.inlet_file.c_str() : "none (still water)",
                    cfg.inlet_w_continuity ? "from continuity" : "0",
                    obc.has_current ? cfg.current_file.c_str() : "none (zero)", cfg.outlet_level,
                    cfg.obc_det_min,
                    static_cast<std::size_t>(solver->open_boundary_counters().n_inactive),
                    static_cast<unsigned long long>(solver->created()));
      log->message(buf);
    }
    if (cfg.open_boundaries && (cfg.inlet_absorption || cfg.outlet_absorption)) {
      std::snprintf(buf, sizeof buf,
                    "absorbing open boundaries (Flather): inlet %s, outlet %s; level strips %g m "
                    "wide (the outlet's ends at x = %g m), low pass tau %g s (outlet %g s), "
                    "sqrt(g/d) = %g 1/s",
                    cfg.inlet_absorption ? "flather" : "none",
                    cfg.outlet_absorption ? "flather" : "none", cfg.absorption_strip,
                    cfg.outlet_strip_end, cfg.absorption_tau, cfg.outlet_absorption_tau,
                    std::sqrt(cfg.gravity / cfg.still_water_level));
      log->message(buf);
    }
    if (!probes.empty()) {
      std::snprintf(buf, sizeof buf,
                    "probes: %zu from %s sampled every %g s into out/probes.csv (the step that "
                    "reaches or crosses each k * probe_dt)",
                    probes.size(), cfg.probes_file.c_str(), cfg.probe_dt);
      log->message(buf);
    }
    if (cfg.damping) {
      std::snprintf(buf, sizeof buf, "damping zone: x0 = %g m, x1 = %g m, beta = %g 1/s, components %s",
                    cfg.damping_x0, cfg.damping_x1, cfg.damping_beta,
                    cfg.damping_x ? (cfg.damping_z ? "xz" : "x") : "z");
      log->message(buf);
    }
    if (!solver->supports_restart())
      log->message("checkpoints: backend " + solver->name() +
                   " does not support restart; no out/checkpoint.bin is written");
  } catch (const OutputError& e) {
    err << "wcf-engine: error: " << e.what() << '\n';
    return kExitOutput;
  }

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const double wall_before = resumed ? ck.driver.wall_s : 0.0;  // earlier runs of this case
  auto since_start = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  auto wall = [&] { return wall_before + since_start(); };
  std::vector<float> pbuf;
  const bool want_p =
      std::find(cfg.output_fields.begin(), cfg.output_fields.end(), "p") != cfg.output_fields.end();
  std::uint64_t n_snap = 0, pairs_total = 0, pairs_since = 0, steps_since = 0;
  double wall_last = wall_before, last_dt = 0;
  std::uint64_t last_row_step = ~0ull;
  // Output k is due at k * dt_out; the step that reaches or crosses it writes its state.
  std::uint64_t next_k = 1;
  std::uint32_t restarts = 0;
  if (resumed) {
    n_snap = ck.driver.n_snapshots;
    pairs_total = ck.driver.interactions;
    last_dt = ck.driver.last_dt;
    last_row_step = ck.driver.last_row_step;
    next_k = ck.driver.next_output;
    restarts = ck.driver.restarts + 1;
    ck = Checkpoint{};  // (free the particle copies)
  }
  std::uint64_t ck_step = resumed ? solver->step_count() : ~0ull;  // step of the last checkpoint
  // Probe j is due at j * probe_dt; the step that reaches or crosses it samples (as outputs).
  const double tol_probe = 1e-9 * cfg.probe_dt;
  auto probe_index_after = [&](double t) {
    return static_cast<std::uint64_t>(std::floor((t + tol_probe) / cfg.probe_dt)) + 1;
  };
  std::uint64_t next_probe = probes.empty() ? 0 : (resumed ? probe_index_after(solver->time()) : 0);
  std::vector<double> probe_values;
  auto sample = [&]() {
    if (probes.empty()) return;
    const double t = solver->time();
    if (t < next_probe * cfg.probe_dt - tol_probe) return;
    solver->sample_probes(probes, probe_values);
    probe_log.row(t, probe_values);
    next_probe = probe_index_after(t);
  };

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
  // The current state in the snapshot format (the output times' snapshots, the failure state).
  auto write_state = [&](const fs::path& path) {
    const ParticleSet& cur = solver->particles();
    if (want_p) solver->pressure(pbuf);
    write_snapshot(path.string(), cur, want_p ? &pbuf : nullptr, cfg.output_fields, cfg.rho0,
                   solver->time(), solver->step_count(), opt.fsync);
  };
  auto write_snap = [&]() {
    write_state(snapshot_name(out, n_snap));
    ++n_snap;
  };
  // After the snapshot and the row of an output time (and at the end): the logs are synced
  // first, so the sizes the checkpoint records are on disk.
  // checkpoint_every_s > 0: at an output time only once that much wall time has passed since
  // the last one (a full state copy and an fsync'd write per output otherwise write more than
  // the snapshot does: docs/performance.md "Checkpoints"); the t = 0 and final ones always.
  double ck_wall = wall_before;  // a restart's own checkpoint counts as the last one
  std::uint64_t n_ckpt = 0;      // written by this process (the finished line)
  auto write_ckpt = [&](bool always) {
    if (!solver->supports_restart() || ck_step == solver->step_count()) return;
    if (!always && opt.checkpoint_every_s > 0 && wall() - ck_wall < opt.checkpoint_every_s) return;
    if (opt.fsync) log->sync();
    if (opt.fsync && !probes.empty()) probe_log.sync();
    Checkpoint c;
    c.case_hash = chash;
    c.backend = solver->name();
    c.threads = used_threads;
    solver->save(c.solver);
    c.driver.next_output = next_k;
    c.driver.n_snapshots = n_snap;
    c.driver.interactions = pairs_total;
    c.driver.last_row_step = last_row_step;
    c.driver.last_dt = last_dt;
    c.driver.wall_s = wall();
    c.driver.logs = log->sizes();
    c.driver.restarts = restarts;
    write_checkpoint(ck_path, c, opt.fsync);
    ck_step = solver->step_count();
    ck_wall = wall();
    ++n_ckpt;
  };

  // Progress line (stderr and run.log) every progress_s of wall time.
  const double t_first = solver->time();
  double next_progress = opt.progress_s, progress_wall = 0;
  std::uint64_t progress_step = solver->step_count();
  auto progress = [&]() {
    if (!(opt.progress_s > 0)) return;
    const double w = since_start();
    if (w < next_progress) return;
    const double t = solver->time();
    const double rate = (t - t_first) / w;  // simulated s per wall s, this process
    const double eta = rate > 0 ? (cfg.t_end - t) / rate : -1;
    const double sps = (solver->step_count() - progress_step) / std::max(w - progress_wall, 1e-9);
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "progress: t = %.4f of %g s (%.1f %%), step %llu, %.1f steps/s, wall %s, ETA %s",
                  t, cfg.t_end, 100.0 * t / cfg.t_end,
                  static_cast<unsigned long long>(solver->step_count()), sps,
                  format_duration(wall()).c_str(), eta >= 0 ? format_duration(eta).c_str() : "?");
    err << buf << '\n';
    log->message(buf);
    progress_wall = w;
    progress_step = solver->step_count();
    next_progress = w + opt.progress_s;
  };

  try {
    if (!resumed) {
      sample();
      write_snap();
      write_row();
      write_ckpt(true);
    }
    const double tol_out = 1e-9 * cfg.dt_out;
    const double t_stop = cfg.t_end * (1.0 - 1e-12);
    while (solver->time() < t_stop &&
           (opt.max_steps < 0 || static_cast<long long>(solver->step_count()) < opt.max_steps)) {
      const StepReport rep = solver->step(cfg.t_end - solver->time());
      pairs_total += rep.pairs;
      pairs_since += rep.pairs;
      ++steps_since;
      if (rep.failed) {
        // The state at the failing step goes to out/failure.bin (snapshot format, not a
        // snap_ name: restart and the gauges never read it), for the post-mortem: where the
        // particle came from and what surrounded it. A failure to write it is reported, the
        // exit status stays the instability's.
        std::string dump = "; the state at the failure: " + (out / "failure.bin").string();
        try {
          write_state(out / "failure.bin");
        } catch (const std::exception& e) {
          dump = std::string("; the state at the failure could not be written: ") + e.what();
        }
        const std::string msg = "wcf-engine: " + rep.instability.describe() +
                                "; snapshots written so far are kept (" +
                                std::to_string(n_snap) + ")" + dump;
        err << msg << '\n';
        log->message(msg);
        return kExitInstability;
      }
      last_dt = rep.dt;
      const double t = solver->time();
      sample();  // before the snapshot and checkpoint of this step
      if (t >= next_k * cfg.dt_out - tol_out) {
        write_snap();
        write_row();
        next_k = static_cast<std::uint64_t>(std::floor((t + tol_out) / cfg.dt_out)) + 1;
        write_ckpt(false);
      }
      progress();
    }
    if (last_row_step != solver->step_count()) write_row();
    write_ckpt(true);
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "wcf-engine: finished at t = %.6f s after %llu steps, %.2f s wall, %llu "
                  "snapshots, %.3e interactions/s overall, %llu checkpoints",
                  solver->time(), static_cast<unsigned long long>(solver->step_count()), wall(),
                  static_cast<unsigned long long>(n_snap), wall() > 0 ? pairs_total / wall() : 0.0,
                  static_cast<unsigned long long>(n_ckpt));
    log->message(buf);
  } catch (const OutputError& e) {
    const std::string msg = std::string("wcf-engine: error: ") + e.what() +
                            "; the files written before are complete (" + std::to_string(n_snap) +
                            " snapshots" +
                            (ck_step != ~0ull ? ", a checkpoint at step " + std::to_string(ck_step) +
                                                    ": free space and run again with --restart"
                                              : "") +
                            ")";
    err << msg << '\n';
    try {
      log->message(msg);
    } catch (const std::exception&) {
    }
    return kExitOutput;
  } catch (const std::exception& e) {
    err << "wcf-engine: error: " << e.what() << '\n';
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace wcf
