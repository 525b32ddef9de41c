#include "backend/cpu/solver_cpu.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/features.h"
#include "neighbour/cell_list.h"
#include "physics/absorbing_boundary.h"
#include "physics/damping.h"
#include "physics/guards.h"
#include "physics/interaction.h"
#include "physics/open_boundary.h"
#include "physics/open_boundary_setup.h"
#include "physics/physics_params.h"
#include "physics/probe.h"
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
  SolverCpu(const RunConfig& cfg, ParticleSet ps, const Phys& ph, const OpenBoundaryInputs& obc)
      : cfg_(cfg), ps_(std::move(ps)), ph_(ph), obc_in_(obc) {
    if (ps_.size() >= 0xffffffffull) throw InputError("too many particles for 32-bit indices");
    require_features(cfg);
    for (std::size_t i = 0; i < ps_.size(); ++i) {
      if (ps_.type[i] == kBoundary) {  // fixed boundary: v = 0 always
        ps_.vx[i] = 0.f;
        ps_.vz[i] = 0.f;
      }
    }
    // Cell side 2h (1 + 1e-6) / reach: the tiny margin keeps the stencil exact under rounding.
    const int reach = cell_reach_or(cfg.cell_reach, kCpuDefaultCellReach);
    cells_.configure_support(cfg.domain_xmin, cfg.domain_xmax, cfg.domain_zmin, cfg.domain_zmax,
                             2.0 * cfg.h, reach);
    probe_cells_.configure_support(cfg.domain_xmin, cfg.domain_xmax, cfg.domain_zmin,
                                   cfg.domain_zmax, 2.0 * cfg.h, reach);
    lim_ = guard_limits(cfg);
    obc_ = kHaveOpenBoundaries && cfg.open_boundaries;
    if (obc_on()) setup_open_boundaries();
    if (obc_on()) setup_absorption();
    damping_on_ = kHaveDamping && cfg.damping;
    damp_.x0 = cfg.damping_x0;
    damp_.x1 = cfg.damping_x1;
    damp_.beta = static_cast<float>(cfg.damping_beta);
    damp_.damp_x = cfg.damping_x;
    damp_.damp_z = cfg.damping_z;
    resize_work(ps_.size());
  }

  StepReport step(double dt_limit) override {
    StepReport rep;
    manage_particles();
    if (kHaveOpenBoundaries && absorbing_) update_absorption();
    const Index n = static_cast<Index>(ps_.size());

    // ---- predictor: forces at t^n (cell list built by manage_particles)
    impose_buffer_conditions(t_, false);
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
          ps_.rho_dev[a] = mdbc_clamp(symplectic_predictor_dev(dev0_[a], drho_[a], dt));
        continue;
      }
      const KinematicState s0{x0_[a], z0_[a], vx0_[a], vz0_[a], dev0_[a]};
      const KinematicState s = symplectic_predictor(s0, ax_[a], az_[a], drho_[a], dt);
      ps_.x[a] = s.x;
      ps_.z[a] = s.z;
      ps_.vx[a] = s.vx;
      ps_.vz[a] = s.vz;
      ps_.rho_dev[a] = s.rho_dev;
    }

    // ---- corrector: forces at t^{n+1/2} over the cell list of t^n (one neighbour list per
    // step, as the CUDA backend; docs/engine.md "Step structure": a pair it can miss comes
    // within 2h from beyond the stencil during the half step, at a kernel weight of
    // at most 5 (delta/h)^4 of the peak, 1e-11)
    impose_buffer_conditions(t_ + 0.5 * dt, true);
    TimestepTerms tt2;
    compute_forces(tt2, pairs, cfg_.mdbc_corrector);
#pragma omp parallel for schedule(static)
    for (Index a = 0; a < n; ++a) {
      if (ps_.type[a] == kBoundary) {
        if constexpr (Phys::boundary == BoundaryKind::dbc)
          ps_.rho_dev[a] = mdbc_clamp(
              symplectic_corrector_dev(ph_.rho0, dev0_[a], drho_[a], ps_.rho_dev[a], dt));
        continue;
      }
      const KinematicState s0{x0_[a], z0_[a], vx0_[a], vz0_[a], dev0_[a]};
      const KinematicState s =
          symplectic_corrector(s0, ax_[a], az_[a], drho_[a], ph_.rho0, ps_.rho_dev[a], dt);
      ps_.x[a] = s.x;
      ps_.z[a] = s.z;
      ps_.vx[a] = s.vx;
      ps_.vz[a] = s.vz;
      ps_.rho_dev[a] = s.rho_dev;
    }
    if (kHaveDamping && damping_on_) apply_damping_zone(dt);  // Eqs. (31)-(32)
    if (obc_on()) advance_inactive(t_ + 0.5 * dt, dt);
    t_ += dt;
    absorb_dt_ = dt;  // the low pass of the next level measurement spans this step
    ++step_;
    rep.dt = dt;
    rep.pairs = pairs;
    check_state(rep);
    return rep;
  }

  const ParticleSet& particles() override { return ps_; }

  // In-run probes (physics/probe.h) at the state between steps: a cell list of the current
  // positions of its own (the step's list is from before the corrector moved the particles).
  bool supports_probes() const override { return true; }
  void sample_probes(const std::vector<ProbeSpec>& probes, std::vector<double>& out) override {
    probe_cells_.build(ps_.x.data(), ps_.z.data(), ps_.size());
    const ProbeCloud c = probe_cloud(ps_, cfg_.mass_fluid, cfg_.rho0, probe_cells_.view());
    const WendlandKernel2D k = WendlandKernel2D::make(cfg_.h);
    const ProbeMethod pm;
    std::vector<std::size_t> offset(probes.size() + 1, 0);
    for (std::size_t i = 0; i < probes.size(); ++i) offset[i + 1] = offset[i] + probes[i].values();
    out.assign(offset.back(), 0.0);
    const long long np = static_cast<long long>(probes.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (long long i = 0; i < np; ++i) {
      const ProbeSpec& p = probes[i];
      if (p.kind == ProbeSpec::Kind::eta) {
        out[offset[i]] =
            probe_surface(c, k, p.x, cfg_.dp, cfg_.rho0, pm) - cfg_.still_water_level;
      } else {
        const ProbeVelocity v = probe_velocity(c, k, p.x, p.z, pm.det_min);
        out[offset[i]] = v.u;
        out[offset[i] + 1] = v.w;
      }
    }
  }

  void pressure(std::vector<float>& p) override {
    p.resize(ps_.size());
    const Index n = static_cast<Index>(ps_.size());
#pragma omp parallel for schedule(static)
    for (Index a = 0; a < n; ++a) p[a] = ph_.eos.pressure_from_dev(ps_.rho_dev[a]);
  }

  void evaluate_forces(InteractionFields& out) override {
    cells_.build(ps_.x.data(), ps_.z.data(), ps_.size());
    impose_buffer_conditions(t_, false);
    TimestepTerms tt;
    std::uint64_t pairs = 0;
    compute_forces(tt, pairs);
    out.ax = ax_;
    out.az = az_;
    out.drho = drho_;
    out.rho_dev = ps_.rho_dev;
    out.pairs = pairs;
    out.mu_max = tt.mu_max;
    out.acc_max = tt.acc_max;
    out.c_max = tt.c_max;
  }

  double time() const override { return t_; }
  std::uint64_t step_count() const override { return step_; }
  std::uint64_t created() const override { return created_; }
  std::uint64_t removed() const override { return removed_; }
  OpenBoundaryCounters open_boundary_counters() const override {
    OpenBoundaryCounters c = counters_;
    c.n_inactive = inactive_.size();
    return c;
  }
  std::string name() const override { return "cpu"; }

  // Checkpoint / restart (core/solver.h SolverState): the arrays in memory order, so the
  // continuation is bit-identical with the same thread count.
  bool supports_restart() const override { return true; }

  void save(SolverState& s) override {
    s.active = ps_;
    s.inactive = inactive_;
    s.t = t_;
    s.step = step_;
    s.created = created_;
    s.removed = removed_;
    s.next_id = next_id_;
    s.counters = open_boundary_counters();
    s.last_dt = absorb_dt_;
    for (int k = 0; k < 2; ++k) {
      s.absorb_h0[k] = h0_[k];
    }
  }

  void restore(const SolverState& s) override {
    check_restorable(s, obc_on());
    ps_ = s.active;
    ps_.reserve(ps_.size() + ps_.size() / 8 + 1024);
    inactive_ = s.inactive;
    t_ = s.t;
    step_ = s.step;
    created_ = s.created;
    removed_ = s.removed;
    next_id_ = s.next_id;
    counters_ = s.counters;
    counters_.n_inactive = 0;  // (open_boundary_counters() reports inactive_.size())
    absorb_dt_ = s.last_dt;
    for (int k = 0; k < 2; ++k) {
      h0_[k] = s.absorb_h0[k];
    }
    resize_work(ps_.size());
    if (obc_on()) index_buffers();
  }

 private:
  // Open boundaries on (a constant false in a build without them: core/features.h).
  bool obc_on() const { return kHaveOpenBoundaries && obc_; }

  ParticleView view() const {
    return ParticleView{ps_.type.data(), ps_.x.data(), ps_.z.data(), ps_.vx.data(),
                        ps_.vz.data(),   ps_.rho_dev.data(), p_.data(), c_.data(),
                        ps_.gx.data(),   ps_.gz.data()};
  }

  void resize_work(std::size_t n) {
    for (auto* v : {&vx0_, &vz0_, &dev0_, &p_, &c_, &ax_, &az_, &drho_}) v->resize(n);
    x0_.resize(n);
    z0_.resize(n);
  }

  // Between steps. The place where open boundaries (a later issue) change particle types,
  // create particles at the back of inlet buffers and remove particles leaving outlets:
  // they update created_/removed_, resize ps_ and call resize_work(). Then the particles are
  // binned and reordered by cell (cache locality; the order becomes the identity).
  void manage_particles() {
    if (obc_on()) open_boundary_life_cycle();
    cells_.build(ps_.x.data(), ps_.z.data(), ps_.size());
    const auto& order = cells_.order();
    parallel_permute(ps_.id, order, s_u32_);
    parallel_permute(ps_.type, order, s_u8_);
    parallel_permute(ps_.x, order, s_f64_);
    parallel_permute(ps_.z, order, s_f64_);
    parallel_permute(ps_.vx, order, s_f32_);
    parallel_permute(ps_.vz, order, s_f32_);
    parallel_permute(ps_.rho_dev, order, s_f32_);
    parallel_permute(ps_.gx, order, s_f32_);
    parallel_permute(ps_.gz, order, s_f32_);
    cells_.set_identity_order();
    if (obc_on()) index_buffers();
  }

  // ---------------------------------------------------------------- open boundaries
  // (physics/open_boundary.h; docs/engine.md "Open boundaries and damping")

  ObcState obc_state(double t) const {
    return obc_state_host(cfg_, zones_, obc_in_, t, counters_.du);
  }

  // ------------------------------------------------ absorbing open boundaries
  // (physics/absorbing_boundary.h; docs/engine.md "Absorbing open boundaries")

  // Inlet target level eta_theory - d (innermost section of the series).
  // Targets of both absorbing zones at t, from one inlet frame (physics/open_boundary_setup.h).
  void absorption_targets(double t, double target[2]) const {
    const double still = cfg_.outlet_level - cfg_.still_water_level;
    if (!obc_in_.has_inlet) {
      target[0] = 0.0;
      target[1] = still;
      return;
    }
    const InletFrame f = obc_in_.inlet.frame_at(t);
    target[0] = inlet_target_level(f, cfg_.still_water_level);
    target[1] = outlet_target_level(f, cfg_.still_water_level, still);
  }

  // Column heights of both strips: a reduction of strip_weight over fluid particles.
  void strip_heights(double h[2]) const {
    const Index n = static_cast<Index>(ps_.size());
    const AbsorbingStrip s0 = strips_[0], s1 = strips_[1];
    double w0 = 0, w1 = 0;
#pragma omp parallel for schedule(static) reduction(+ : w0, w1)
    for (Index a = 0; a < n; ++a) {
      if (ps_.type[a] != kFluid) continue;
      w0 += strip_weight(s0, ps_.x[a]);
      w1 += strip_weight(s1, ps_.x[a]);
    }
    h[0] = strip_column_height(w0, cfg_.dp);
    h[1] = strip_column_height(w1, cfg_.dp);
  }

  // At start: the strips and their column heights at t = 0, which represent the still level
  // (this takes out the lattice's representation of d, off by up to dp/2 when d/dp is not an
  // integer; a bias of dp/2 would otherwise impose sqrt(g/d) dp/2 at the buffer).
  void setup_absorption() {
    absorb_[0] = cfg_.inlet_absorption;
    absorb_[1] = cfg_.outlet_absorption;
    absorbing_ = absorb_[0] || absorb_[1];
    if (!absorbing_) return;
    strips_[0] = AbsorbingStrip{cfg_.inlet_x, 1.0, cfg_.absorption_strip};
    strips_[1] = AbsorbingStrip{cfg_.outlet_strip_end, -1.0, cfg_.absorption_strip};
    strip_heights(h0_);
    // The flume starts at rest: H(0) is the still level whatever the theory has over the strip at
    // t = 0 (a regular wave fills the theory's flume from t = 0), so eta is measured from H(0) and
    // compared with eta_target itself. (Taking the theory's eta_target(0) as the reference biased a
    // strip ahead of the outlet by that value for the whole run: -4 cm and a reversed outlet flow
    // under a regular wave, tests/integration/test_inlet_reversal.py.)
  }

  // Before each step (after the life cycle): measure both levels, low-pass them over the step
  // just taken, and set the Flather corrections used by every imposed velocity of this step.
  void update_absorption() {
    double h[2];
    strip_heights(h);
    double target[2];
    absorption_targets(t_, target);
    const double tau[2] = {cfg_.absorption_tau, cfg_.outlet_absorption_tau};
    for (int k = 0; k < 2; ++k) {
      if (!absorb_[k]) continue;
      // eta - eta_target, with eta = H - H(0) (the still level at t = 0)
      const double raw = (h[k] - h0_[k]) - target[k];
      counters_.eta_raw[k] = raw;
      counters_.eta_filtered[k] =
          low_pass(counters_.eta_filtered[k], raw, absorb_dt_, tau[k]);
      counters_.du[k] = flather_correction(zones_[k].normal, cfg_.gravity, cfg_.still_water_level,
                                           counters_.eta_filtered[k], 0.0);
    }
  }


  float hydrostatic(float zs, double z) const {  // rho - rho0
    return hydrostatic_density_dev(ph_.eos, ph_.rho0, ph_.gravity, zs, static_cast<float>(z));
  }

  // At start (physics/open_boundary_setup.h, shared with the CUDA backend): zone geometry and
  // checks, the full lattice column of each buffer up to its highest surface + 2 dp (missing
  // sites created), buffer particles above the surface made inactive.
  void setup_open_boundaries() {
    ObcSetup su = setup_open_boundary_particles(cfg_, obc_in_, ph_.eos, ph_.rho0, ph_.gravity, ps_);
    zones_[0] = su.zones[0];
    zones_[1] = su.zones[1];
    inactive_ = std::move(su.inactive);
    created_ += su.created;
    next_id_ = su.next_id;
    ps_.reserve(ps_.size() + ps_.size() / 8 + 1024);  // headroom: no reallocation per step
    index_buffers();
  }

  struct Site {
    double x, z;
    int zone;
  };

  // No buffer particle of zone k closer than obc_refill_gap * dp to (x, z).
  bool site_free(int k, double x, double z) const {
    const double r = kObcRefillGap * cfg_.dp;
    for (const Site& o : occupied_)
      if (o.zone == k && obc_site_taken(o.x - x, o.z - z, r)) return false;
    return true;
  }

  std::uint32_t new_id() {
    if (next_id_ > 0xffffffffull) throw std::runtime_error("particle ids exhausted (32 bits)");
    return static_cast<std::uint32_t>(next_id_++);
  }

  // Indices of the (active) buffer particles, rebuilt after every reordering.
  void index_buffers() {
    buffer_idx_.clear();
    for (std::size_t a = 0; a < ps_.size(); ++a)
      if (is_buffer(ps_.type[a])) buffer_idx_.push_back(static_cast<std::uint32_t>(a));
  }

  // Between steps: the particle life cycle (obc_classify_active / obc_classify_inactive).
  void open_boundary_life_cycle() {
    const ObcState st = obc_state(t_);
    const Index n = static_cast<Index>(ps_.size());
    act_.resize(n);
    Index changes = 0;
#pragma omp parallel for schedule(static) reduction(+ : changes)
    for (Index a = 0; a < n; ++a) {
      const ObcDecision d = obc_classify_active(st, ps_.type[a], ps_.x[a], ps_.z[a]);
      act_[a] = d;
      if (d.action != kObcKeep) ++changes;
    }
    // Inactive particles: recycled at either end, activated below the surface.
    pending_.resize(0);
    std::size_t w = 0;
    for (std::size_t r = 0; r < inactive_.size(); ++r) {
      const ObcDecision d = obc_classify_inactive(st, inactive_.type[r], inactive_.x[r], inactive_.z[r]);
      if (d.action == kObcWrap) {
        inactive_.x[r] = obc_wrapped_x(zones_[d.zone], inactive_.x[r]);
      } else if (d.action == kObcActivate) {
        inactive_.vx[r] = zone_velocity(st, d.zone, inactive_.x[r], inactive_.z[r]);
        inactive_.vz[r] = 0.f;
        inactive_.rho_dev[r] = hydrostatic(zone_surface(st, d.zone, inactive_.x[r]), inactive_.z[r]);
        pending_.append_from(inactive_, r);
        continue;
      }
      inactive_.copy_within(r, w++);
    }
    inactive_.resize(w);
    if (changes == 0 && pending_.size() == 0) return;
    const double m = cfg_.mass_fluid;
    // The lattice rule (physics/open_boundary.h, kObcRefillGap): a refill at the back, a fluid
    // particle entering a buffer and a buffer particle recycled from the far side to the front
    // each fill a buffer site, allowed only where no buffer particle of the zone is within
    // kObcRefillGap dp. Taken at the start: every particle that stays a buffer particle through
    // this pass (active and kept or deactivated, inactive, activated); then, in index order,
    // each site filled here.
    occupied_.clear();
    for (Index a = 0; a < n; ++a)
      if (is_buffer(ps_.type[a]) &&
          (act_[a].action == kObcKeep || act_[a].action == kObcDeactivate))
        occupied_.push_back({ps_.x[a], ps_.z[a], zone_of_type(ps_.type[a])});
    for (std::size_t r = 0; r < inactive_.size(); ++r)
      occupied_.push_back({inactive_.x[r], inactive_.z[r], zone_of_type(inactive_.type[r])});
    for (std::size_t r = 0; r < pending_.size(); ++r)
      occupied_.push_back({pending_.x[r], pending_.z[r], zone_of_type(pending_.type[r])});
    w = 0;
    for (Index a = 0; a < n; ++a) {
      const ObcDecision d = act_[a];
      const int k = d.zone;
      double xs = 0, zs = 0;
      const bool fills = obc_site_of(st, ps_.type[a], d, ps_.x[a], ps_.z[a], xs, zs);
      switch (d.action) {
        case kObcToFluid: {
          // the particle becomes fluid; a new buffer particle takes its place at the back
          ps_.type[a] = kFluid;
          counters_.mass_in[k] += m;
          if (!site_free(k, xs, zs)) break;
          ParticleSet& dst = zs < zone_surface(st, k, xs) ? pending_ : inactive_;
          dst.push_back(new_id(), type_of_zone(k), xs, zs, zone_velocity(st, k, xs, zs), 0.f,
                        ps_.rho_dev[a]);
          occupied_.push_back({xs, zs, k});
          ++created_;
          break;
        }
        case kObcToBuffer:
          if (!site_free(k, xs, zs)) {  // entry onto a taken site: returned or removed
            double xb = 0;
            float vb = 0.f;
            if (obc_entry_return(st, k, ps_.x[a], ps_.z[a], xb, vb)) {
              ps_.x[a] = xb;
              ps_.vx[a] = vb;
              break;
            }
            counters_.mass_out[k] += m;
            ++removed_;
            continue;
          }
          counters_.mass_out[k] += m;
          occupied_.push_back({xs, zs, k});
          ps_.type[a] = type_of_zone(k);
          ps_.vx[a] = zone_velocity(st, k, ps_.x[a], ps_.z[a]);
          ps_.vz[a] = 0.f;
          break;
        case kObcRemove:
          if (fills && site_free(k, xs, zs)) {  // buffer particle recycled to the front
            occupied_.push_back({xs, zs, k});
            ps_.x[a] = xs;
            if (zs >= zone_surface(st, k, xs)) {
              inactive_.append_from(ps_, a);
              continue;
            }
            break;
          }
          if (ps_.type[a] == kFluid) counters_.mass_out[k] += m;
          ++removed_;
          continue;
        case kObcDeactivate:
          inactive_.append_from(ps_, a);
          continue;
        default:
          break;
      }
      if (static_cast<Index>(w) != a) ps_.copy_within(a, w);
      ++w;
    }
    ps_.resize(w);
    for (std::size_t i = 0; i < pending_.size(); ++i) ps_.append_from(pending_, i);
    resize_work(ps_.size());
  }

  // Before each force evaluation: imposed velocity (vz: zone_vertical_velocity) and extrapolated
  // density of every active buffer particle at time t. The density reads fluid (type 0)
  // neighbours only, so the buffer values can be written in place. In the corrector the imposed
  // velocity is also the velocity of the step (midpoint rule for the buffer positions:
  // x^{n+1} = x^n + dt u, z^{n+1} = z^n + dt w).
  void impose_buffer_conditions(double t, bool corrector) {
    if (!obc_on()) return;
    const ObcState st = obc_state(t);
    const ParticleView P = view();
    const CellGridView G = cells_.view();
    const Index nb = static_cast<Index>(buffer_idx_.size());
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < nb; ++i) {
      const std::uint32_t a = buffer_idx_[i];
      const BufferImposed r = buffer_impose(a, st, P, G, ph_);
      ps_.vx[a] = r.vx;
      ps_.vz[a] = r.vz;
      ps_.rho_dev[a] = r.rho_dev;
      if (corrector) {
        vx0_[a] = r.vx;
        vz0_[a] = r.vz;
        dev0_[a] = r.rho_dev;
      }
    }
  }

  // Inactive particles move with the imposed velocity too (midpoint time), w included
  // (zone_vertical_velocity: 0 but under continuity at the inlet), so the buffer's rows stay
  // rows above the surface as below it (physics/open_boundary.h zone_vertical_velocity).
  void advance_inactive(double t_mid, double dt) {
    if (inactive_.size() == 0) return;
    const ObcState st = obc_state(t_mid);
    for (std::size_t r = 0; r < inactive_.size(); ++r) {
      const int k = zone_of_type(inactive_.type[r]);
      const double x = inactive_.x[r], z = inactive_.z[r];
      inactive_.x[r] = x + dt * zone_velocity(st, k, x, z);
      inactive_.z[r] = z + dt * zone_vertical_velocity(st, k, z);
    }
  }

  // Eqs. (31)-(32) on fluid particles after the step.
  void apply_damping_zone(double dt) {
    const Index n = static_cast<Index>(ps_.size());
#pragma omp parallel for schedule(static)
    for (Index a = 0; a < n; ++a)
      if (ps_.type[a] == kFluid) apply_damping(damp_, ps_.x[a], dt, ps_.vx[a], ps_.vz[a]);
  }

  // [mDBC boundary densities], EOS, then the gather over neighbours. mdbc = false (the
  // corrector with cfg_.mdbc_corrector off): the boundary keeps the densities of the
  // predictor's pass (docs/engine.md "Step structure").
  void compute_forces(TimestepTerms& tt, std::uint64_t& pairs_total, bool mdbc = true) {
    const Index n = static_cast<Index>(ps_.size());
    const ParticleView P = view();
    const CellGridView G = cells_.view();
    if (Phys::boundary == BoundaryKind::mdbc && mdbc) {
#pragma omp parallel for schedule(dynamic, 512)
      for (Index a = 0; a < n; ++a) {
        if (ps_.type[a] == kBoundary)
          ps_.rho_dev[a] = mdbc_boundary_density(static_cast<std::uint32_t>(a), P, G, ph_);
      }
    }
    float c_max = 0.f;
#pragma omp parallel for schedule(static) reduction(max : c_max)
    for (Index a = 0; a < n; ++a) {
      const float dev = ps_.rho_dev[a];
      p_[a] = ph_.eos.pressure_from_dev(dev);
      const float c = ph_.eos.sound_speed_from_dev(dev);
      c_[a] = c;
      if (is_fluid_like(ps_.type[a]) && c > c_max) c_max = c;
    }
    std::uint64_t pairs = 0;
    float mu_max = 0.f, acc2_max = 0.f;
    const bool obc = obc_on();
#pragma omp parallel for schedule(dynamic, 512) reduction(+ : pairs) \
    reduction(max : mu_max, acc2_max)
    for (Index a = 0; a < n; ++a) {
      const auto ua = static_cast<std::uint32_t>(a);
      const std::uint8_t ta = ps_.type[a];
      if (ta != kFluid) {  // (one test for fluid particles, as before open boundaries)
        if (ta == kBoundary) {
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
        if (obc) {  // buffer particle: imposed motion, no forces
          ax_[a] = 0.f;
          az_[a] = 0.f;
          drho_[a] = 0.f;
          continue;
        }
        // open_boundaries = off: buffer particles are ordinary fluid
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
    parallel_copy(ps_.rho_dev, dev0_);
  }

  void fill_instability(Instability& in, std::size_t a, Fault f, double dt) const {
    in = instability_of(ps_, a, f, cfg_.rho0, t_, step_, dt);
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
                         ps_.rho_dev[a]) != Fault::none &&
          a < bad)
        bad = a;
    }
    if (bad == n) return;
    const auto a = static_cast<std::size_t>(bad);
    rep.failed = true;
    fill_instability(rep.instability, a,
                     check_particle(lim_, ps_.type[a], ps_.x[a], ps_.z[a], ps_.vx[a],
                                    ps_.vz[a], ps_.rho_dev[a]),
                     rep.dt);
  }

  RunConfig cfg_;
  ParticleSet ps_;
  Phys ph_;
  CellList cells_;
  CellList probe_cells_;  // sample_probes only
  GuardLimits lim_{};
  double t_ = 0;
  std::uint64_t step_ = 0;
  std::uint64_t created_ = 0, removed_ = 0;
  std::vector<Site> occupied_;  // buffer sites during the life-cycle pass (reused)
  // open boundaries and damping
  OpenBoundaryInputs obc_in_;
  bool obc_ = false, damping_on_ = false;
  BufferZone zones_[2];
  DampingZone damp_;
  ParticleSet inactive_;  // inactive buffer particles (above the imposed surface)
  ParticleSet pending_;   // scratch: particles joining the active set
  std::vector<std::uint32_t> buffer_idx_;
  std::vector<ObcDecision> act_;
  std::uint64_t next_id_ = 0;
  OpenBoundaryCounters counters_;
  bool absorbing_ = false, absorb_[2] = {false, false};
  AbsorbingStrip strips_[2];
  double h0_[2] = {0, 0};
  double absorb_dt_ = 0;  // step just taken (0 before the first)
  // state at t^n (symplectic scheme) and per-evaluation work arrays
  std::vector<double> x0_, z0_;
  std::vector<float> vx0_, vz0_, dev0_, p_, c_, ax_, az_, drho_;
  // reorder scratch (reused; no allocation in the time loop)
  std::vector<std::uint32_t> s_u32_;
  std::vector<std::uint8_t> s_u8_;
  std::vector<double> s_f64_;
  std::vector<float> s_f32_;
};

}  // namespace

std::unique_ptr<Solver> make_cpu_solver(const RunConfig& cfg, ParticleSet particles,
                                        const OpenBoundaryInputs& obc) {
  std::unique_ptr<Solver> solver;
  dispatch_physics(cfg, [&](const auto& ph) {
    using Phys = std::decay_t<decltype(ph)>;
    solver = std::make_unique<SolverCpu<Phys>>(cfg, std::move(particles), ph, obc);
  });
  return solver;
}

}  // namespace wcf
