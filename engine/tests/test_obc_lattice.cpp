// The lattice rule of the open-boundary buffers (physics/open_boundary.h: zone_velocity,
// obc_site_of, kObcRefillGap; docs/engine.md "Life cycle"; docs/stability.md "Found by the
// soak"): the imposed velocity is uniform in x in each zone (rows of buffer particles translate
// rigidly), and the sites a life-cycle decision fills.
#include <gtest/gtest.h>

#include "physics/open_boundary.h"

using namespace wcf;

namespace {

// Inlet [-8 dp, 0] with three sections of different velocity (a wave's phase along the buffer),
// outlet [0.6, 0.6 + 8 dp] with a linear current.
ObcState three_section_state(double dp, float u_inner) {
  ObcState s;
  s.zone[0] = BufferZone{0.0, 1.0, 8 * dp};
  s.zone[1] = BufferZone{0.6, -1.0, 8 * dp};
  s.inlet.n_sections = 3;
  s.inlet.n_heights = 1;
  s.inlet.heights[0] = 0.1f;
  const float xs[3] = {float(-6.67 * dp), float(-4 * dp), float(-1.33 * dp)};
  const float us[3] = {-0.2f, 0.05f, u_inner};
  for (int k = 0; k < 3; ++k) {
    s.inlet.x_sections[k] = xs[k];
    s.inlet.zs[k] = 0.3f + 0.01f * k;
    s.inlet.u[k] = us[k];
  }
  static const float cz[2] = {0.f, 0.3f}, cu[2] = {0.f, 0.15f};
  s.current = ProfileTable{2, cz, cu};
  s.outlet_level = 0.3f;
  s.det_min = 1e-3f;
  s.dev_min = -100.f;  // rho in [900, 1100]
  s.dev_max = 100.f;
  return s;
}

}  // namespace

TEST(ObcLattice, InletVelocityIsTheInnermostSectionsAtEveryX) {
  const double dp = 0.02, w = 8 * dp;
  const ObcState s = three_section_state(dp, 0.3f);
  // every x of the buffer (and beyond either end) moves with the innermost section: the rows
  // translate rigidly, although the sections' series differ by 0.5 m/s
  for (double x = -w - 0.01; x <= 0.01; x += 0.1 * dp)
    EXPECT_FLOAT_EQ(zone_velocity(s, 0, x, 0.15), 0.3f) << "x = " << x;
  // the surface still comes from the nearest section
  EXPECT_FLOAT_EQ(zone_surface(s, 0, -7 * dp), 0.30f);
  EXPECT_FLOAT_EQ(zone_surface(s, 0, -0.5 * dp), 0.32f);
  // outlet: U_c(z), independent of x too
  EXPECT_FLOAT_EQ(zone_velocity(s, 1, 0.61, 0.2), zone_velocity(s, 1, 0.75, 0.2));
  EXPECT_NEAR(zone_velocity(s, 1, 0.7, 0.2), 0.1, 1e-6);
}

TEST(ObcLattice, SitesFilledByEachDecision) {
  const double dp = 0.02, w = 8 * dp;
  double xs = 0, zs = 0;
  // receding flow at the inlet (u < 0: fluid leaves through it)
  const ObcState back = three_section_state(dp, -0.1f);
  // kept particles fill nothing
  ObcDecision d = obc_classify_active(back, kInlet, -0.5 * dp, 0.1);
  EXPECT_EQ(d.action, kObcKeep);
  EXPECT_FALSE(obc_site_of(back, kInlet, d, -0.5 * dp, 0.1, xs, zs));
  // refill: one buffer width behind the particle that crossed into the fluid
  d = obc_classify_active(back, kInlet, 0.003, 0.1);
  ASSERT_EQ(d.action, kObcToFluid);
  ASSERT_TRUE(obc_site_of(back, kInlet, d, 0.003, 0.1, xs, zs));
  EXPECT_NEAR(xs, 0.003 - w, 1e-12);
  EXPECT_EQ(zs, 0.1);
  // entry: the fluid particle's own position
  d = obc_classify_active(back, kFluid, -0.004, 0.12);
  ASSERT_EQ(d.action, kObcToBuffer);
  ASSERT_TRUE(obc_site_of(back, kFluid, d, -0.004, 0.12, xs, zs));
  EXPECT_EQ(xs, -0.004);
  EXPECT_EQ(zs, 0.12);
  // recycling: beyond the far side, one width forward (next to the interface), where the flow
  // leaves the fluid
  d = obc_classify_active(back, kInlet, -w - 0.002, 0.1);
  ASSERT_EQ(d.action, kObcRemove);
  ASSERT_TRUE(obc_site_of(back, kInlet, d, -w - 0.002, 0.1, xs, zs));
  EXPECT_NEAR(xs, -0.002, 1e-12);
  // ... but not into an entering flow (u > 0 at the inlet): removed
  const ObcState in = three_section_state(dp, 0.1f);
  d = obc_classify_active(in, kInlet, -w - 0.002, 0.1);
  ASSERT_EQ(d.action, kObcRemove);
  EXPECT_FALSE(obc_site_of(in, kInlet, d, -w - 0.002, 0.1, xs, zs));
  // fluid above the surface is removed and fills no site
  d = obc_classify_active(back, kFluid, -0.004, 0.35);
  ASSERT_EQ(d.action, kObcRemove);
  EXPECT_FALSE(obc_site_of(back, kFluid, d, -0.004, 0.35, xs, zs));
  // outlet, following current (u > 0 leaves the fluid there): recycled to 0.6 + (s - W)
  d = obc_classify_active(back, kOutlet, 0.6 + w + 0.001, 0.2);
  ASSERT_EQ(d.action, kObcRemove);
  ASSERT_TRUE(obc_site_of(back, kOutlet, d, 0.6 + w + 0.001, 0.2, xs, zs));
  EXPECT_NEAR(xs, 0.601, 1e-12);
  // outlet refill (opposing flow crossing into the fluid): x + W
  d = obc_classify_active(back, kOutlet, 0.599, 0.2);
  ASSERT_EQ(d.action, kObcToFluid);
  ASSERT_TRUE(obc_site_of(back, kOutlet, d, 0.599, 0.2, xs, zs));
  EXPECT_NEAR(xs, 0.599 + w, 1e-12);
}

TEST(ObcLattice, SiteTakenWithinTheRefillGap) {
  const double dp = 0.02, r = kObcRefillGap * dp;
  // a lattice neighbour (dp away) leaves the site free; a particle at 0.7 dp takes it
  EXPECT_FALSE(obc_site_taken(dp, 0.0, r));
  EXPECT_FALSE(obc_site_taken(0.0, dp, r));
  EXPECT_TRUE(obc_site_taken(0.7 * dp, 0.0, r));
  EXPECT_TRUE(obc_site_taken(0.5 * dp, 0.5 * dp, r));  // 0.707 dp: the farthest point of a lattice cell
}

TEST(ObcLattice, EntryOntoATakenSiteReturnsOnlyIntoAnEnteringFlow) {
  const double dp = 0.02;
  double xb = 0;
  float vb = 0.f;
  // inflow at the inlet (u > 0 enters the fluid): mirrored across the interface x = 0 with the
  // imposed velocity
  const ObcState in = three_section_state(dp, 0.1f);
  ASSERT_TRUE(obc_entry_return(in, 0, -0.004, 0.12, xb, vb));
  EXPECT_DOUBLE_EQ(xb, 0.004);
  EXPECT_FLOAT_EQ(vb, 0.1f);
  // outflow at the inlet: removed
  const ObcState back = three_section_state(dp, -0.1f);
  EXPECT_FALSE(obc_entry_return(back, 0, -0.004, 0.12, xb, vb));
  // no flow: removed (nothing carries it back)
  const ObcState still = three_section_state(dp, 0.0f);
  EXPECT_FALSE(obc_entry_return(still, 0, -0.004, 0.12, xb, vb));
  // outlet (interface 0.6, normal -1) with a following current u > 0: the flow leaves the fluid
  EXPECT_FALSE(obc_entry_return(in, 1, 0.603, 0.2, xb, vb));
  // ... and with an opposing one it enters the fluid: mirrored to 0.597
  ObcState opp = in;
  static const float cz[2] = {0.f, 0.3f}, cu[2] = {-0.05f, -0.05f};
  opp.current = ProfileTable{2, cz, cu};
  ASSERT_TRUE(obc_entry_return(opp, 1, 0.603, 0.2, xb, vb));
  EXPECT_NEAR(xb, 0.597, 1e-12);
  EXPECT_FLOAT_EQ(vb, -0.05f);
}
