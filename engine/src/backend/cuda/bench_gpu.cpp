// wcf-bench-gpu: GPU benchmark of the CUDA backend (scripts/bench-gpu runs it).
//   wcf-bench-gpu --case DIR [--steps N] [--warmup N] [--profile N]
//   wcf-bench-gpu --tank LENGTH DEPTH DP [--c0 C0] [--steps N] [--warmup N] [--profile N]
//   --gather 1|3: threads per particle in the gather (default: by size, CudaOptions::gather)
//   --ghost 1|16: threads per listed particle in the mDBC / buffer ghost-node gathers (default
//   16, CudaOptions::ghost); the phases are printed for this layout and then for the other one
//   --packed 1|2: the force gathers' neighbour loads from the SoA arrays (1) or from packed
//   16-byte records (2) (default 0: CudaOptions::packed's default)
//   --cell-reach R: neighbour-search cells of side 2h/R (default 0: the CUDA backend's default)
// --case reads a case directory written by gencase (run.conf + particles.bin, and the inlet
// series / current profile of an open-boundary case, e.g. the paper's test 3); --tank builds
// a still-water tank in process (mDBC, Morris, Fourtakas, h = 1.5 sqrt(2) dp, 5 boundary
// layers, CFL 0.2; c0 = 20 sqrt(g d) unless given). Prints the figures of docs/performance.md
// and one line "RESULT key=value ..." for scripts.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "neighbour/cell_list.h"
#include "app/simulation.h"
#include "backend/cuda/solver_cuda.h"
#include "core/run_config.h"
#include "io/inlet_series.h"
#include "physics/eos.h"

using namespace wcf;

namespace {

// Still water at rest in a tank [0, L] x [0, d]; walls of 5 layers up to 1.2 d + 2h; the
// hydrostatic density of the Morris EOS. Ghost offsets mirror boundary particles across the
// interfaces (as gencase).
void make_tank(double L, double d, double dp, double c0, RunConfig& c, ParticleSet& ps) {
  c = RunConfig{};
  c.format = "wcf-run 1";
  c.case_name = "bench_tank";
  c.particles_file = "particles.bin";
  c.gravity = 9.81;
  c.rho0 = 1000.0;
  c.c0 = c0 > 0 ? c0 : 20.0 * std::sqrt(c.gravity * d);
  c.eos = EosKind::morris;
  c.tait_gamma = 7.0;
  c.dp = dp;
  c.h = 1.5 * std::sqrt(2.0) * dp;
  c.mass_fluid = c.rho0 * dp * dp;
  c.mass_boundary = c.mass_fluid;
  c.visc_alpha = 0.01;
  c.density_diffusion = DiffusionKind::fourtakas;
  c.delta = 0.1;
  c.boundary = BoundaryKind::mdbc;
  c.mdbc_det_min = 1e-3;
  c.cfl = 0.2;
  c.still_water_level = d;
  const int layers = 5;
  const double top = 1.2 * d + 2 * c.h;
  const double pad = (layers + 5) * dp;
  c.domain_xmin = -pad;
  c.domain_xmax = L + pad;
  c.domain_zmin = -pad;
  c.domain_zmax = top + pad;
  c.rho_min = 700.0;
  c.rho_max = 1300.0;
  c.t_end = 1e30;
  c.dt_out = 1e30;
  c.output_fields = {"x", "z", "vx", "vz", "rho"};
  const EosMorris eos = EosMorris::make(c.rho0, c.c0, c.gravity);
  auto dev_at = [&](double z) {  // hydrostatic rho - rho0
    return eos.dev_from_pressure(static_cast<float>(c.rho0 * c.gravity * std::max(0.0, d - z)));
  };
  ps = ParticleSet{};
  const long nx = std::lround(L / dp), nz = std::lround(d / dp), nw = std::lround(top / dp);
  ps.reserve(static_cast<std::size_t>(nx * nz + layers * (nx + 2 * layers + 2 * nw)));
  std::uint32_t id = 0;
  for (long j = 0; j < nz; ++j)
    for (long i = 0; i < nx; ++i) {
      const double z = (j + 0.5) * dp;
      ps.push_back(id++, kFluid, (i + 0.5) * dp, z, 0.f, 0.f, dev_at(z));
    }
  auto wall = [&](double x, double z) {
    float gx = 0.f, gz = 0.f;
    if (x < 0) gx = static_cast<float>(-2.0 * x);
    if (x > L) gx = static_cast<float>(2.0 * (L - x));
    if (z < 0) gz = static_cast<float>(-2.0 * z);
    ps.push_back(id++, kBoundary, x, z, 0.f, 0.f, dev_at(z), gx, gz);
  };
  for (int k = 0; k < layers; ++k)
    for (long i = -layers; i < nx + layers; ++i) wall((i + 0.5) * dp, -(k + 0.5) * dp);
  for (int k = 0; k < layers; ++k)
    for (long j = 0; j < nw; ++j) {
      wall(-(k + 0.5) * dp, (j + 0.5) * dp);
      wall(L + (k + 0.5) * dp, (j + 0.5) * dp);
    }
}

[[noreturn]] void usage(const char* msg) {
  std::fprintf(stderr,
               "wcf-bench-gpu: %s\nusage: wcf-bench-gpu --case DIR | --tank LENGTH DEPTH DP "
               "[--c0 C0]  [--steps N] [--warmup N] [--profile N] [--gather 0|1|3] [--ghost 1|16] "
               "[--cell-reach 0..4] [--packed 0|1|2]\n",
               msg);
  std::exit(2);
}

double number(const char* s) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (*s == '\0' || *end != '\0') usage((std::string("not a number: ") + s).c_str());
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::string case_dir;
  double L = 0, d = 0, dp = 0, c0 = 0;
  long long steps = 200, warmup = 20;
  int profile = 10, gather = 0, ghost = 0, reach = 0, packed = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto need = [&](int k) {
      if (i + k >= argc) usage((a + " needs " + std::to_string(k) + " value(s)").c_str());
    };
    if (a == "--case") {
      need(1);
      case_dir = argv[++i];
    } else if (a == "--tank") {
      need(3);
      L = number(argv[++i]);
      d = number(argv[++i]);
      dp = number(argv[++i]);
    } else if (a == "--c0") {
      need(1);
      c0 = number(argv[++i]);
    } else if (a == "--steps") {
      need(1);
      steps = static_cast<long long>(number(argv[++i]));
    } else if (a == "--warmup") {
      need(1);
      warmup = static_cast<long long>(number(argv[++i]));
    } else if (a == "--gather") {
      need(1);
      gather = static_cast<int>(number(argv[++i]));
    } else if (a == "--ghost") {
      need(1);
      ghost = static_cast<int>(number(argv[++i]));
    } else if (a == "--packed") {
      need(1);
      packed = static_cast<int>(number(argv[++i]));
      if (packed < 0 || packed > 2) usage("--packed: 0, 1 or 2");
    } else if (a == "--cell-reach") {
      need(1);
      reach = static_cast<int>(number(argv[++i]));
      if (reach < 0 || reach > kMaxCellReach) usage("--cell-reach: 0 to 4");
    } else if (a == "--profile") {
      need(1);
      profile = static_cast<int>(number(argv[++i]));
    } else {
      usage(("unknown argument '" + a + "'").c_str());
    }
  }
  if (case_dir.empty() == (dp <= 0)) usage("give either --case DIR or --tank LENGTH DEPTH DP");
  if (steps < 1 || warmup < 0 || profile < 1) usage("--steps >= 1, --warmup >= 0, --profile >= 1");
  try {
    RunConfig cfg;
    ParticleSet ps;
    OpenBoundaryInputs obc;
    std::string label;
    if (!case_dir.empty()) {
      cfg = read_run_config(case_dir + "/run.conf");
      ps = load_particles(cfg, case_dir + "/" + cfg.particles_file);
      obc = read_open_boundary_inputs(cfg, case_dir);
      label = "case " + case_dir;
    } else {
      make_tank(L, d, dp, c0, cfg, ps);
      char b[160];
      std::snprintf(b, sizeof b, "tank %g m x %g m, dp %g m", L, d, dp);
      label = b;
    }
    cfg.cell_reach = reach;
    const auto cnt = ps.count_by_type();
    const cuda::BenchResult r =
        cuda::benchmark(cfg, std::move(ps), warmup, steps, profile, gather, obc, ghost, packed);
    std::printf("device: %s\n%s: %zu particles (fluid %zu, boundary %zu, inlet %zu, outlet %zu), "
                "h = %g m, c0 = %g m/s\n",
                r.device.c_str(), label.c_str(), r.particles, cnt[0], cnt[1], cnt[2], cnt[3],
                cfg.h, cfg.c0);
    if (cfg.open_boundaries || cfg.damping)
      std::printf("open boundaries %s (absorption inlet %s, outlet %s), damping %s: %zu device "
                  "slots; at the end %zu active, %zu inactive, %llu created, %llu removed\n",
                  cfg.open_boundaries ? "on" : "off", cfg.inlet_absorption ? "on" : "off",
                  cfg.outlet_absorption ? "on" : "off", cfg.damping ? "on" : "off", r.capacity,
                  r.n_active, r.n_inactive, static_cast<unsigned long long>(r.created),
                  static_cast<unsigned long long>(r.removed));
    std::printf("steps %lld (after %lld warm-up), wall %.4f s, %.1f steps/s, %.2f us/step, "
                "simulated %.4g s\n",
                r.steps, warmup, r.wall_s, r.steps_per_s, 1e6 / r.steps_per_s, r.sim_time);
    std::printf("interactions: %.4g per step, %.4g /s over whole steps; force kernel (%d thread%s "
                "per particle) %.2f us for %.4g interactions = %.4g /s; other layout (%d) %.2f us\n",
                r.pairs_per_step, r.interactions_per_s_step, r.gather, r.gather == 1 ? "" : "s",
                r.force_us, r.pairs_per_force, r.interactions_per_s_force, r.gather == 3 ? 1 : 3,
                r.force_us_other);
    std::printf("device memory: %.1f bytes/particle\n", r.bytes_per_particle);
    // per-phase times of one layout of the ghost-node gathers; the sum of all phases and of
    // the ghost-node ones (mdbc 1/2, impose 1/2)
    auto print_phases = [&](const std::vector<cuda::PhaseTime>& phases, int g, double& ghost_us) {
      std::printf("phases (un-graphed step, device events, mean of %d; ghost gathers %d thread%s "
                  "per particle):", profile, g, g == 1 ? "" : "s");
      double total = 0;
      ghost_us = 0;
      for (const auto& p : phases) {
        std::printf("  %s %.2f us", p.name.c_str(), p.us_per_step);
        total += p.us_per_step;
        if (p.name.rfind("mdbc", 0) == 0 || p.name.rfind("impose", 0) == 0) ghost_us += p.us_per_step;
      }
      std::printf("  | sum %.2f us, mdbc + impose %.2f us\n", total, ghost_us);
      return total;
    };
    double ghost_us = 0, ghost_us_other = 0;
    const double sum = print_phases(r.phases, r.ghost, ghost_us);
    print_phases(r.phases_other, r.ghost_other, ghost_us_other);
    std::printf("RESULT device=\"%s\" n=%zu steps=%lld wall_s=%.6g steps_per_s=%.6g "
                "us_per_step=%.6g ips_step=%.6g force_us=%.6g ips_force=%.6g bytes_per_particle=%.1f"
                " phase_sum_us=%.6g gather=%d force_us_other=%.6g ghost=%d ghost_us=%.6g"
                " ghost_us_other=%.6g cell_reach=%d packed=%d\n",
                r.device.c_str(), r.particles, r.steps, r.wall_s, r.steps_per_s,
                1e6 / r.steps_per_s, r.interactions_per_s_step, r.force_us,
                r.interactions_per_s_force, r.bytes_per_particle, sum, r.gather, r.force_us_other,
                r.ghost, ghost_us, ghost_us_other, cell_reach_or(reach, kCudaDefaultCellReach),
                packed == 2 ? 2 : 1);
  } catch (const InputError& e) {
    std::fprintf(stderr, "wcf-bench-gpu: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wcf-bench-gpu: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
