// Open boundaries (physics/inlet_profile.h, physics/open_boundary.h): the inlet velocity rules,
// the Liu-Liu density extrapolation into a buffer, the life-cycle decisions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "physics/absorbing_boundary.h"
#include "physics/open_boundary.h"
#include "physics_fixture.h"
#include "test_util.h"

using namespace wcf;

TEST(InletProfile, ParabolaExactAtPointsAndForAnyQuadratic) {
  const float z[3] = {0.045f, 0.93f, 1.44f};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coef(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const double a = coef(rng), b = coef(rng), c = coef(rng);
    auto q = [&](double x) { return a + b * x + c * x * x; };
    const float u[3] = {float(q(z[0])), float(q(z[1])), float(q(z[2]))};
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(parabola_through(z, u, z[i]), u[i], 1e-6);
    // inside and outside [z1, z3] (extrapolated): the same quadratic, to float rounding
    for (double zq : {0.0, 0.3, 0.7, 1.2, 1.5, 1.8})
      EXPECT_NEAR(parabola_through(z, u, float(zq)), q(float(zq)), 2e-6) << "z = " << zq;
  }
}

TEST(InletProfile, RulesForOneTwoAndManyHeights) {
  const float h[5] = {0.1f, 0.4f, 0.8f, 1.0f, 1.2f};
  const float u[5] = {0.2f, 0.5f, 0.3f, 0.1f, 0.0f};
  EXPECT_FLOAT_EQ(section_profile(1, h, u, 1.3f), 0.2f);                 // constant
  EXPECT_NEAR(section_profile(2, h, u, 0.25f), 0.35, 1e-6);               // line
  EXPECT_NEAR(section_profile(2, h, u, 0.7f), 0.8, 1e-6);                 // extrapolated line
  EXPECT_NEAR(section_profile(5, h, u, 0.6f), 0.4, 1e-6);                 // piecewise linear
  EXPECT_NEAR(section_profile(5, h, u, 1.1f), 0.05, 1e-6);
  EXPECT_FLOAT_EQ(section_profile(5, h, u, 0.0f), 0.2f);                  // held below
  EXPECT_FLOAT_EQ(section_profile(5, h, u, 1.5f), 0.0f);                  // held above
  EXPECT_NEAR(section_profile(4, h, u, 0.9f), 0.2, 1e-6);
}

TEST(InletProfile, NearestSectionAndSurfaceClamp) {
  InletFrame f;
  f.n_sections = 3;
  f.n_heights = 1;
  f.x_sections[0] = -0.6f;
  f.x_sections[1] = -0.4f;
  f.x_sections[2] = -0.1f;
  for (int s = 0; s < 3; ++s) {
    f.zs[s] = 1.0f + 0.1f * s;
    f.u[s] = 0.1f * (s + 1);
  }
  EXPECT_EQ(nearest_section(f, -0.79f), 0);
  EXPECT_EQ(nearest_section(f, -0.45f), 1);
  EXPECT_EQ(nearest_section(f, -0.2f), 2);
  EXPECT_EQ(nearest_section(f, 0.3f), 2);
  EXPECT_NEAR(inlet_velocity(f, 1, 0.5f), 0.2, 1e-7);
}

// open_boundary.inlet_vertical_velocity = continuity: w(z) = -int_0^z du/dx dz' from the two
// innermost sections. A field u = (a + b x) q(z), q quadratic, held by 3 heights: exact,
// w = -b int_0^z q.
TEST(InletProfile, VerticalVelocityFromContinuityIsExactForQuadraticProfiles) {
  InletFrame f;
  f.n_sections = 3;
  f.n_heights = 3;
  const float xs[3] = {-1.f / 3.f, -0.2f, -1.f / 15.f}, h[3] = {0.045f, 0.93f, 1.44f};
  const double a = 0.03, b = -0.4, q0 = 0.2, q1 = -0.3, q2 = 0.5;
  auto q = [&](double z) { return q0 + q1 * z + q2 * z * z; };
  for (int j = 0; j < 3; ++j) f.heights[j] = h[j];
  for (int s = 0; s < 3; ++s) {
    f.x_sections[s] = xs[s];
    f.zs[s] = 1.5f;
    for (int j = 0; j < 3; ++j) f.u[s * 3 + j] = float((a + b * xs[s]) * q(h[j]));
  }
  for (double z : {0.05, 0.4, 0.93, 1.2, 1.49}) {
    const double exact = -b * (q0 * z + q1 * z * z / 2 + q2 * z * z * z / 3);
    EXPECT_NEAR(inlet_w_continuity(f, float(z)), exact, 2e-6) << "z = " << z;
  }
  EXPECT_EQ(inlet_w_continuity(f, 0.f), 0.f);    // the bed
  EXPECT_EQ(inlet_w_continuity(f, -0.1f), 0.f);  // below it
  // what a buffer particle gets: the inlet's rule where the run asks for it, else 0
  ObcState st;
  st.inlet = f;
  EXPECT_EQ(zone_vertical_velocity(st, 0, 1.0), 0.f);  // "zero", the paper's
  st.inlet_w_continuity = 1;
  EXPECT_EQ(zone_vertical_velocity(st, 0, 1.0), inlet_w_continuity(f, 1.f));
  EXPECT_NE(zone_vertical_velocity(st, 0, 1.0), 0.f);
  EXPECT_EQ(zone_vertical_velocity(st, 1, 1.0), 0.f);  // the outlet: always 0
  f.n_sections = 1;                               // no x derivative
  EXPECT_EQ(inlet_w_continuity(f, 1.f), 0.f);
}

// Against linear wave theory (d = 1.5 m, T = 2 s; z from the bed): u = a w cosh(kz)/sinh(kd)
// cos(kx - wt), w = a w sinh(kz)/sinh(kd) sin(kx - wt). Sampled as gencase does (3 sections of
// a dp = 0.05 buffer, the parabola through 3 heights), the continuity w at the sections'
// midpoint is within 1 % of the amplitude at every depth and phase.
TEST(InletProfile, VerticalVelocityFromContinuityMatchesLinearWaveTheory) {
  const double g = 9.81, d = 1.5, om = 2 * M_PI / 2.0, amp = 0.05;
  double k = om * om / g;
  for (int it = 0; it < 100; ++it) k = om * om / (g * std::tanh(k * d));
  InletFrame f;
  f.n_sections = 3;
  f.n_heights = 3;
  const float xs[3] = {-1.f / 3.f, -0.2f, -1.f / 15.f}, h[3] = {0.045f, 0.93f, 1.44f};
  for (int j = 0; j < 3; ++j) f.heights[j] = h[j];
  const double wmax = amp * om;  // |w| at the surface
  for (double t : {0.0, 0.3, 0.7, 1.1, 1.6}) {
    for (int s = 0; s < 3; ++s) {
      f.x_sections[s] = xs[s];
      f.zs[s] = 1.5f;
      for (int j = 0; j < 3; ++j)
        f.u[s * 3 + j] = float(amp * om * std::cosh(k * h[j]) / std::sinh(k * d) * std::cos(k * xs[s] - om * t));
    }
    const double xm = 0.5 * (xs[1] + xs[2]);
    for (double z : {0.2, 0.6, 1.0, 1.4}) {
      const double w = amp * om * std::sinh(k * z) / std::sinh(k * d) * std::sin(k * xm - om * t);
      EXPECT_NEAR(inlet_w_continuity(f, float(z)), w, 0.01 * wmax) << "t = " << t << ", z = " << z;
    }
  }
}

namespace {

// A linear density field as rho - rho0 (the engine's density variable, eos.h).
double linear_field(double x, double z) { return 5.0 + 40.0 * x - 25.0 * z; }

ObcState inlet_state(double dp, float zs) {
  ObcState s;
  s.zone[0] = BufferZone{0.0, 1.0, 8 * dp};
  s.zone[1] = BufferZone{0.6, -1.0, 8 * dp};
  s.inlet.n_sections = 1;
  s.inlet.n_heights = 1;
  s.inlet.zs[0] = zs;
  s.inlet.u[0] = 0.1f;
  s.outlet_level = zs;
  s.current = ProfileTable{};
  s.det_min = 1e-3f;
  s.dev_min = -100.f;  // rho in [900, 1100]
  s.dev_max = 100.f;
  return s;
}

}  // namespace

// Fluid on [0, 0.6] x [0, 0.3] (linear density field), an 8-layer inlet buffer on [-8 dp, 0]
// and an outlet buffer on [0.6, 0.6 + 8 dp]: the mirrored ghost nodes extrapolate the field
// to the buffer particles exactly (first order), unlike the Shepard value.
TEST(OpenBoundary, BufferExtrapolationReproducesLinearFieldExactly) {
  for (double jitter : {0.0, 0.2}) {
    test::TankGeometry g;
    g.length = 0.6;
    g.depth = 0.3;
    RunConfig cfg = test::tank_config(g);
    cfg.domain_xmin = -0.5;
    cfg.domain_xmax = 1.1;
    const double dp = g.dp;
    ParticleSet ps;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-jitter * dp, jitter * dp);
    std::uint32_t id = 0;
    for (int j = 0; j < 15; ++j)
      for (int i = 0; i < 30; ++i) {
        const double x = (i + 0.5) * dp + u(rng), z = (j + 0.5) * dp + u(rng);
        ps.push_back(id++, kFluid, x, z, 0.f, 0.f, float(linear_field(x, z)));
      }
    std::vector<std::uint32_t> buf;
    for (int k = 0; k < 8; ++k)
      for (int j = 5; j < 10; ++j) {  // rows with full support of their ghost nodes
        buf.push_back(id);
        ps.push_back(id++, kInlet, -(k + 0.5) * dp, (j + 0.5) * dp, 0.f, 0.f, 0.f);
        buf.push_back(id);
        ps.push_back(id++, kOutlet, 0.6 + (k + 0.5) * dp, (j + 0.5) * dp, 0.f, 0.f, 0.f);
      }
    const auto ph = test::physics_of(cfg, EosMorris::make(1000, 20, 9.81), NoDensityDiffusion{});
    test::PhysicsFixture<decltype(ph)> f(cfg, ph, ps);
    const ObcState st = inlet_state(dp, 0.3f);
    for (std::uint32_t a : buf) {
      const int k = zone_of_type(f.ps.type[a]);
      const MdbcResult r = buffer_density_unclamped(a, k, st, f.view(), f.cells.view(), f.ph);
      ASSERT_EQ(r.mode, 2) << "particle " << a;
      const double exact = linear_field(f.ps.x[a], f.ps.z[a]);
      // float sums of rho - rho0, offsets up to 16 dp: 2e-5 kg/m^3 (with rho ~ 1000 in the
      // sums it was 5e-3)
      EXPECT_NEAR(r.rho_dev, exact, 2e-5) << "buffer particle " << a << " jitter " << jitter;
      // the buffer particles themselves are not neighbours of the ghost nodes
      const double xg = buffer_ghost_x(st.zone[k], f.ps.x[a]);
      const MdbcSums sums = buffer_ghost_sums(xg, f.ps.z[a], f.view(), f.cells.view(), f.ph);
      EXPECT_GT(std::fabs(sums.b[0] / sums.a[0] - exact), 0.05);  // Shepard misses the gradient
      // Shepard fallback when the determinant limit is above any determinant
      ObcState big = st;
      big.det_min = 1e30f;
      const MdbcResult sh = buffer_density_unclamped(a, k, big, f.view(), f.cells.view(), f.ph);
      EXPECT_EQ(sh.mode, 1);
      EXPECT_FLOAT_EQ(sh.rho_dev, sums.b[0] / sums.a[0]);
    }
  }
}

TEST(OpenBoundary, NoFluidNeighbourGivesHydrostaticAndClamp) {
  test::TankGeometry g;
  RunConfig cfg = test::tank_config(g);
  cfg.domain_xmin = -1.0;
  ParticleSet ps;
  ps.push_back(0, kInlet, -0.05, 0.1, 0.f, 0.f, 0.f);
  ps.push_back(1, kFluid, 1.5, 0.1, 0.f, 0.f, 0.f);  // far away
  const EosMorris eos = EosMorris::make(1000, 20, 9.81);
  const auto ph = test::physics_of(cfg, eos, NoDensityDiffusion{});
  test::PhysicsFixture<decltype(ph)> f(cfg, ph, ps);
  const ObcState st = inlet_state(g.dp, 0.5f);
  const MdbcResult r = buffer_density_unclamped(0, 0, st, f.view(), f.cells.view(), f.ph);
  EXPECT_EQ(r.mode, 0);
  EXPECT_NEAR(r.rho_dev, 1000.0 * 9.81 * 0.4 / 400.0, 1e-6);  // Morris, head 0.4 m
  EXPECT_FLOAT_EQ(clamp_density(1000.f, -100.f, 100.f), 100.f);
  EXPECT_FLOAT_EQ(clamp_density(-990.f, -100.f, 100.f), -100.f);
}

TEST(OpenBoundary, LifeCycleDecisions) {
  const double dp = 0.02, w = 8 * dp;
  const ObcState st = inlet_state(dp, 0.3f);  // inlet [-0.16, 0], outlet [0.6, 0.76], zs 0.3
  auto act = [&](std::uint8_t t, double x, double z) { return obc_classify_active(st, t, x, z); };
  auto ina = [&](std::uint8_t t, double x, double z) { return obc_classify_inactive(st, t, x, z); };
  EXPECT_EQ(act(kFluid, 0.3, 0.1).action, kObcKeep);
  EXPECT_EQ(act(kBoundary, -0.1, -0.01).action, kObcKeep);
  EXPECT_EQ(act(kInlet, -0.05, 0.1).action, kObcKeep);
  EXPECT_EQ(act(kInlet, 0.001, 0.1).action, kObcToFluid);   // crossed into the fluid
  EXPECT_EQ(act(kInlet, -w - 0.001, 0.1).action, kObcRemove);  // left the far side
  EXPECT_EQ(act(kInlet, -0.05, 0.31).action, kObcDeactivate);  // above the surface
  EXPECT_EQ(act(kFluid, -0.001, 0.1).action, kObcToBuffer);    // opposing flow at the inlet
  EXPECT_EQ(act(kFluid, -0.001, 0.1).zone, 0);
  EXPECT_EQ(act(kFluid, -0.001, 0.35).action, kObcRemove);     // above the surface
  EXPECT_EQ(act(kFluid, 0.601, 0.1).action, kObcToBuffer);     // following flow at the outlet
  EXPECT_EQ(act(kFluid, 0.601, 0.1).zone, 1);
  EXPECT_EQ(act(kOutlet, 0.599, 0.1).action, kObcToFluid);
  EXPECT_EQ(act(kOutlet, 0.6 + w + 0.001, 0.1).action, kObcRemove);
  EXPECT_EQ(ina(kInlet, 0.001, 0.35).action, kObcWrap);
  EXPECT_NEAR(obc_wrapped_x(st.zone[0], 0.001), 0.001 - w, 1e-12);
  EXPECT_NEAR(obc_wrapped_x(st.zone[0], -w - 0.002), -0.002, 1e-12);
  EXPECT_NEAR(obc_wrapped_x(st.zone[1], 0.6 + w + 0.003), 0.603, 1e-12);
  EXPECT_EQ(ina(kInlet, -0.05, 0.29).action, kObcActivate);
  EXPECT_EQ(ina(kInlet, -0.05, 0.35).action, kObcKeep);
  EXPECT_EQ(ina(kOutlet, 0.599, 0.35).action, kObcWrap);
}

// ------------------------------------------------------------ absorbing (Flather) boundaries
// (physics/absorbing_boundary.h; docs/engine.md "Absorbing open boundaries")

namespace {

// Column height dp^2 sum w(x_i) of a lattice of `rows` rows (spacing dp) whose columns sit at
// x = x_iface + n (i + shift) dp, i = -4 ... ncol (columns outside the strip included).
double lattice_level(const AbsorbingStrip& s, double dp, int rows, int ncol, double shift,
                     double jitter_amp = 0.0, std::mt19937* rng = nullptr) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double w = 0;
  for (int i = -4; i <= ncol; ++i)
    for (int j = 0; j < rows; ++j) {
      const double jit = rng ? jitter_amp * u(*rng) : 0.0;
      w += strip_weight(s, s.x_iface + s.normal * (i + shift + jit) * dp);
    }
  return strip_column_height(w, dp);
}

}  // namespace

// The triangular weight integrates to 1 and, with Ws / 2 a multiple of dp, sums exactly to one
// column per row for any shift of the lattice: the level of a still lattice is rows * dp to
// rounding, at the inlet and the outlet, for any position of the columns.
TEST(AbsorbingBoundary, LevelFromWeightedCountIsExactForAnyLatticeShift) {
  const double dp = 0.1;
  const int rows = 15;  // d = 1.5
  for (double normal : {1.0, -1.0}) {
    const AbsorbingStrip s{11.0, normal, 16 * dp};
    double integral = 0;  // midpoint rule, 1e5 cells
    for (int i = 0; i < 100000; ++i)
      integral += strip_weight(s, s.x_iface + normal * (i + 0.5) * 1.6e-5) * 1.6e-5;
    EXPECT_NEAR(integral, 1.0, 1e-9);
    EXPECT_EQ(strip_weight(s, s.x_iface - normal * 0.05), 0.0);  // buffer side: not counted
    for (double shift : {0.0, 0.13, 0.5, 0.77, 0.999}) {
      EXPECT_NEAR(lattice_level(s, dp, rows, 24, shift), rows * dp, 1e-12) << "shift " << shift;
      // one more row everywhere: the level rises by exactly dp
      EXPECT_NEAR(lattice_level(s, dp, rows + 1, 24, shift), (rows + 1) * dp, 1e-12);
    }
  }
}

// Disordered particles (each column jittered independently by up to +-dp/2): the level is
// unbiased, and its scatter is that of ~N = rows Ws/dp independent weights: std ~ sqrt(N)
// (dp/sqrt(3)) dp^2 / (Ws/2)^2 = 0.07 dp for Ws = 16 dp, 15 rows. Bounds: |mean| < 0.02 dp
// (4 standard errors over 400 samples), std < 0.1 dp.
TEST(AbsorbingBoundary, LevelOfJitteredParticlesIsUnbiasedWithSmallScatter) {
  const double dp = 0.1;
  const int rows = 15;
  const AbsorbingStrip s{11.0, -1.0, 16 * dp};
  std::mt19937 rng(7);
  double sum = 0, sum2 = 0;
  const int n = 400;
  for (int k = 0; k < n; ++k) {
    const double e = (lattice_level(s, dp, rows, 24, std::fmod(0.37 * k, 1.0), 0.5, &rng) - rows * dp) / dp;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::fabs(mean), 0.02) << "mean error / dp";
  EXPECT_LT(sd, 0.1) << "std / dp";
  EXPECT_GT(sd, 0.02) << "std / dp (the test must see the scatter it bounds)";
}

// A synthetic outlet strip whose surface stands 2 dp above the target: the imposed outlet
// velocity is U_c(z) + sqrt(g/d) * 2 dp at every height; at the inlet a level 2 dp above the
// theory gives u_theory - sqrt(g/d) * 2 dp (a long wave leaving through the inlet travels in -x).
TEST(AbsorbingBoundary, ImposedVelocityIsTargetPlusCharacteristic) {
  const double dp = 0.1, d = 1.5, g = 9.81;
  const int rows = 15;
  ObcState st{};
  st.zone[0] = BufferZone{0.0, 1.0, 0.8};
  st.zone[1] = BufferZone{11.0, -1.0, 0.8};
  st.inlet.n_sections = 1;
  st.inlet.n_heights = 2;
  st.inlet.x_sections[0] = -0.4f;
  st.inlet.heights[0] = 0.5f;
  st.inlet.heights[1] = 1.0f;
  st.inlet.zs[0] = float(d);
  st.inlet.u[0] = 0.05f;
  st.inlet.u[1] = 0.10f;
  const float cz[2] = {0.f, float(d)}, cu[2] = {0.f, 0.15f};  // linear shear current
  st.current = ProfileTable{2, cz, cu};
  st.outlet_level = float(d);
  const AbsorbingStrip out{11.0, -1.0, 16 * dp}, in{0.0, 1.0, 16 * dp};
  const double eta_out = lattice_level(out, dp, rows + 2, 24, 0.3) - d;  // 2 dp above target
  const double eta_in = lattice_level(in, dp, rows + 2, 24, 0.6) - d;
  ASSERT_NEAR(eta_out, 2 * dp, 1e-12);
  const double c_over_d = std::sqrt(g / d);
  st.absorb_du[1] = float(flather_correction(out.normal, g, d, eta_out, 0.0));
  st.absorb_du[0] = float(flather_correction(in.normal, g, d, eta_in, 0.0));
  EXPECT_NEAR(st.absorb_du[1], c_over_d * 2 * dp, 1e-6);
  EXPECT_NEAR(st.absorb_du[0], -c_over_d * 2 * dp, 1e-6);
  for (double z : {0.05, 0.5, 0.95, 1.45}) {
    const double uc = 0.15 * z / d;
    EXPECT_NEAR(zone_velocity(st, 1, 11.3, z), uc + c_over_d * 2 * dp, 2e-6) << "z " << z;
    const double uth = 0.05 + 0.1 * (z - 0.5);  // the straight line through both heights
    EXPECT_NEAR(zone_velocity(st, 0, -0.3, z), uth - c_over_d * 2 * dp, 2e-6) << "z " << z;
  }
  // no correction: the target velocities exactly
  st.absorb_du[0] = st.absorb_du[1] = 0.f;
  EXPECT_EQ(zone_velocity(st, 1, 11.3, 0.75), profile_linear(st.current, 0.75f));
}

// First-order low pass: exact step response 1 - exp(-t/tau), independent of the step size;
// tau = 0 passes the input through.
TEST(AbsorbingBoundary, LowPassStepResponse) {
  const double tau = 0.3;
  for (double dt : {1e-4, 1e-3, 0.05}) {
    double y = 0, t = 0;
    while (t < 0.6 - 1e-12) {
      y = low_pass(y, 1.0, dt, tau);
      t += dt;
    }
    EXPECT_NEAR(y, 1.0 - std::exp(-t / tau), 1e-12) << "dt " << dt;
  }
  EXPECT_EQ(low_pass(0.2, 0.7, 1e-3, 0.0), 0.7);
}
