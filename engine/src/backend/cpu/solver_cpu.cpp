#include "backend/cpu/solver_cpu.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "neighbour/cell_list.h"
#include "physics/guards.h"
#include "physics/interaction.h"
#include "physics/physics_params.h"
#include "physics/symplectic.h"
#include "physics/timestep.h"

namespace wcf {
namespace {

using Index = long long;  // OpenMP loop index

template <class T>
void parallel_copy(const std::vector<T>& src, std::vector<T>& dst) {
  dst.resize(src.size());
  const Index n = static_cast<Index>(src.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) dst[i] = src[i];
}

template <class T>
void parallel_permute(std::vector<T>& v, const std::vector<std::uint32_t>& order,
                      std::vector<T>& scratch) {
  scratch.resize(v.size());
  const Index n = static_cast<Index>(v.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) scratch[i] = v[order[i]];
  v.swap(scratch);
}

template <class Phys>
class SolverCpu final : public Solver {
 public:
  SolverCpu(const RunConfig& cfg, ParticleSet ps, const Phys& ph)
      : cfg_(cfg), ps_(std::move(ps)), ph_(ph) {
    if (ps_.size() >= 0xffffffffull) throw InputError("too many particles for 32-bit indices");
    for (std::size_t i = 0; i < ps_.size(); ++i) {
      if (ps_.type[i] == kBoundary) {  // fixed boundary: v = 0 always
        ps_.vx[i] = 0.f;
        ps_.vz[i] = 0.f;
      }
    }
    // Cell side 2h (1 + 1e-6): the tiny margin keeps the 3x3 stencil exact under rounding.
    cells_.configure(cfg.domain_xmin, cfg.domain_xmax, cfg.domain_zmin, cfg.domain_zmax,
                     2.0 * cfg.h * (1.0 + 1e-6));
    lim_.xmin = cfg.domain_xmin;
    lim_.xmax = cfg.domain_xmax;
    lim_.zmin = cfg.domain_zmin;
    lim_.zmax = cfg.domain_zmax;
    lim_.rho_min = static_cast<float>(cfg.rho_min);
    lim_.rho_max = static_cast<float>(cfg.rho_max);
    resize_work(ps_.size());
  }

  StepReport step(double dt_limit) override {
    StepReport rep;
    manage_particles();
    const Index n = static_cast<Index>(ps_.size());

    // ---- predictor: forces at t^n (cell list built by manage_particles)
    impose_buffer_conditions();
    TimestepTerms tt;
    std::uint64_t pairs = 0;
    compute_forces(tt, pairs);
    const double dt_cfl = cfl_timestep(cfg_.cfl, cfg_.h, tt);
    rep.dt_cfl = dt_cfl;
    if (!(dt_cfl >= kDtCollapseFraction * cfg_.cfl * cfg_.h / cfg_.c0)) {
      report_dt_collapse(rep, dt_cfl);
      return rep;
    }
    const double dt = std::min(dt_cfl, dt_limit);
    save_state();
#pragma omp parallel for schedule(static)
    for (Index a = 0; a < n; ++a) {
      if (ps_.type[a] == kBoundary) {
        if constexpr (Phys::boundary == BoundaryKind::dbc)
          ps_.rho[a] = mdbc_clamp(symplectic_predictor_rho(rho0_[a], drho_[a], dt), ph_.rho0);
        continue;
      }
      const KinematicState s0{x0_[a], z0_[a], vx0_[a], vz0_[a], rho0_[a]};
      const KinematicState s = symplectic_predictor(s0, ax_[a], az_[a], drho_[a], dt);
      ps_.x[a] = s.x;
      ps_.z[a] = s.z;
      ps_.vx[a] = s.vx;
      ps_.vz[a] = s.vz;
      ps_.rho[a] = s.rho;
    }

    // ---- corrector: forces at t^{n+1/2}; cell list rebuilt (particles moved)
    cells_.build(ps_.x.data(), ps_.z.data(), ps_.size());
    impose_buffer_conditions();
    TimestepTerms tt2;
    compute_forces(tt2, pairs);
#pragma omp parallel for schedule(static)
    for (Index a = 0; a < n; ++a) {
      if (ps_.type[a] == kBoundary) {
        if constexpr (Phys::boundary == BoundaryKind::dbc)
          ps_.rho[a] = mdbc_clamp(
              symplectic_corrector_rho(rho0_[a], drho_[a], ps_.rho[a], dt), ph_.rho0);
        continue;
      }
      const KinematicState s0{x0_[a], z0_[a], vx0_[a], vz0_[a], rho0_[a]};
      const KinematicState s =
          symplectic_corrector(s0, ax_[a], az_[a], drho_[a], ps_.rho[a], dt);
      ps_.x[a] = s.x;
      ps_.z[a] = s.z;
      ps_.vx[a] = s.vx;
      ps_.vz[a] = s.vz;
      ps_.rho[a] = s.rho;
    }
    // (later issue: damping zones act on the velocities here)
    t_ += dt;
    ++step_;
    rep.dt = dt;
    rep.pairs = pairs;
    check_state(rep);
    return rep;
  }

  const ParticleSet& particles() override { return ps_; }

  void pressure(std::vector<float>& p) override {
    p.resize(ps_.size());
    const Index n = static_cast<Index>(ps_.size());
#pragma omp parallel for schedule(static)
    for (Index a = 0; a < n; ++a) p[a] = ph_.eos.pressure(ps_.rho[a]);
  }

  void evaluate_forces(InteractionFields& out) override {
    cells_.build(ps_.x.data(), ps_.z.data(), ps_.size());
    impose_buffer_conditions();
    TimestepTerms tt;
    std::uint64_t pairs = 0;
    compute_forces(tt, pairs);
    out.ax = ax_;
    out.az = az_;
    out.drho = drho_;
    out.rho = ps_.rho;
    out.pairs = pairs;
    out.mu_max = tt.mu_max;
    out.acc_max = tt.acc_max;
    out.c_max = tt.c_max;
  }

  double time() const override { return t_; }
  std::uint64_t step_count() const override { return step_; }
  std::uint64_t created() const override { return created_; }
  std::uint64_t removed() const override { return removed_; }
  std::string name() const override { return "cpu"; }

 private:
  ParticleView view() const {
    return ParticleView{ps_.type.data(), ps_.x.data(), ps_.z.data(), ps_.vx.data(),
                        ps_.vz.data(),   ps_.rho.data(), p_.data(), c_.data(),
                        ps_.gx.data(),   ps_.gz.data()};
  }

  void resize_work(std::size_t n) {
    for (auto* v : {&vx0_, &vz0_, &rho0_, &p_, &c_, &ax_, &az_, &drho_}) v->resize(n);
    x0_.resize(n);
    z0_.resize(n);
  }

  // Between steps. The place where open boundaries (a later issue) change particle types,
  // create particles at the back of inlet buffers and remove particles leaving outlets:
  // they update created_/removed_, resize ps_ and call resize_work(). Then the particles are
  // binned and reordered by cell (cache locality; the order becomes the identity).
  void manage_particles() {
    cells_.build(ps_.x.data(), ps_.z.data(), ps_.size());
    const auto& order = cells_.order();
    parallel_permute(ps_.id, order, s_u32_);
    parallel_permute(ps_.type, order, s_u8_);
    parallel_permute(ps_.x, order, s_f64_);
    parallel_permute(ps_.z, order, s_f64_);
    parallel_permute(ps_.vx, order, s_f32_);
    parallel_permute(ps_.vz, order, s_f32_);
    parallel_permute(ps_.rho, order, s_f32_);
    parallel_permute(ps_.gx, order, s_f32_);
    parallel_permute(ps_.gz, order, s_f32_);
    cells_.set_identity_order();
  }

  // Before each force evaluation: the place where buffer particles (types 2, 3) get their
  // imposed or extrapolated velocity and density (a later issue). Now: treated as fluid.
  void impose_buffer_conditions() {}

  // EOS, mDBC boundary densities, then the gather over neighbours.
  void compute_forces(TimestepTerms& tt, std::uint64_t& pairs_total) {
    const Index n = static_cast<Index>(ps_.size());
    const ParticleView P = view();
    const CellGridView G = cells_.view();
    if constexpr (Phys::boundary == BoundaryKind::mdbc) {
#pragma omp parallel for schedule(dynamic, 512)
      for (Index a = 0; a < n; ++a) {
        if (ps_.type[a] == kBoundary)
          ps_.rho[a] = mdbc_boundary_density(static_cast<std::uint32_t>(a), P, G, ph_);
      }
    }
    float c_max = 0.f;
#pragma omp parallel for schedule(static) reduction(max : c_max)
    for (Index a = 0; a < n; ++a) {
      const float rho = ps_.rho[a];
      p_[a] = ph_.eos.pressure(rho);
      const float c = ph_.eos.sound_speed(rho);
      c_[a] = c;
      if (is_fluid_like(ps_.type[a]) && c > c_max) c_max = c;
    }
    std::uint64_t pairs = 0;
    float mu_max = 0.f, acc2_max = 0.f;
#pragma omp parallel for schedule(dynamic, 512) reduction(+ : pairs) \
    reduction(max : mu_max, acc2_max)
    for (Index a = 0; a < n; ++a) {
      const auto ua = static_cast<std::uint32_t>(a);
      if (ps_.type[a] == kBoundary) {
        ax_[a] = 0.f;
        az_[a] = 0.f;
        if constexpr (Phys::boundary == BoundaryKind::dbc) {
          const InteractionResult r = interact_boundary_dbc(ua, P, G, ph_);
          drho_[a] = r.drho;
          pairs += r.pairs;
        } else {
          drho_[a] = 0.f;
        }
        continue;
      }
      const InteractionResult r = interact_fluid(ua, P, G, ph_);
      ax_[a] = r.ax;
      az_[a] = r.az;
      drho_[a] = r.drho;
      pairs += r.pairs;
      if (r.mu_max > mu_max) mu_max = r.mu_max;
      const float acc2 = r.ax * r.ax + r.az * r.az;
      if (acc2 > acc2_max) acc2_max = acc2;
    }
    tt.acc_max = std::sqrt(static_cast<double>(acc2_max));
    tt.mu_max = mu_max;
    tt.c_max = std::max<double>(c_max, cfg_.c0);
    pairs_total += pairs;
  }

  void save_state() {
    parallel_copy(ps_.x, x0_);
    parallel_copy(ps_.z, z0_);
    parallel_copy(ps_.vx, vx0_);
    parallel_copy(ps_.vz, vz0_);
    parallel_copy(ps_.rho, rho0_);
  }

  void fill_instability(Instability& in, std::size_t a, Fault f, double dt) const {
    in.fault = f;
    in.id = ps_.id[a];
    in.type = ps_.type[a];
    in.x = ps_.x[a];
    in.z = ps_.z[a];
    in.vx = ps_.vx[a];
    in.vz = ps_.vz[a];
    in.rho = ps_.rho[a];
    in.t = t_;
    in.step = step_;
    in.dt = dt;
  }

  // The particle with the largest acceleration limits dt: report it.
  void report_dt_collapse(StepReport& rep, double dt_cfl) const {
    std::size_t worst = 0;
    float worst_a2 = -1.f;
    for (std::size_t a = 0; a < ps_.size(); ++a) {
      if (!is_fluid_like(ps_.type[a])) continue;
      const float a2 = ax_[a] * ax_[a] + az_[a] * az_[a];
      if (!(a2 <= worst_a2)) {  // also picks NaN
        worst_a2 = a2;
        worst = a;
      }
    }
    rep.failed = true;
    fill_instability(rep.instability, worst, Fault::dt_collapse, dt_cfl);
  }

  void check_state(StepReport& rep) const {
    const Index n = static_cast<Index>(ps_.size());
    Index bad = n;
#pragma omp parallel for schedule(static) reduction(min : bad)
    for (Index a = 0; a < n; ++a) {
      if (check_particle(lim_, ps_.type[a], ps_.x[a], ps_.z[a], ps_.vx[a], ps_.vz[a],
                         ps_.rho[a]) != Fault::none &&
          a < bad)
        bad = a;
    }
    if (bad == n) return;
    const auto a = static_cast<std::size_t>(bad);
    rep.failed = true;
    fill_instability(rep.instability, a,
                     check_particle(lim_, ps_.type[a], ps_.x[a], ps_.z[a], ps_.vx[a],
                                    ps_.vz[a], ps_.rho[a]),
                     rep.dt);
  }

  RunConfig cfg_;
  ParticleSet ps_;
  Phys ph_;
  CellList cells_;
  GuardLimits lim_{};
  double t_ = 0;
  std::uint64_t step_ = 0;
  std::uint64_t created_ = 0, removed_ = 0;
  // state at t^n (symplectic scheme) and per-evaluation work arrays
  std::vector<double> x0_, z0_;
  std::vector<float> vx0_, vz0_, rho0_, p_, c_, ax_, az_, drho_;
  // reorder scratch (reused; no allocation in the time loop)
  std::vector<std::uint32_t> s_u32_;
  std::vector<std::uint8_t> s_u8_;
  std::vector<double> s_f64_;
  std::vector<float> s_f32_;
};

}  // namespace

std::unique_ptr<Solver> make_cpu_solver(const RunConfig& cfg, ParticleSet particles) {
  std::unique_ptr<Solver> solver;
  dispatch_physics(cfg, [&](const auto& ph) {
    using Phys = std::decay_t<decltype(ph)>;
    solver = std::make_unique<SolverCpu<Phys>>(cfg, std::move(particles), ph);
  });
  return solver;
}

}  // namespace wcf
