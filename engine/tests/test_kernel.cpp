// Quintic Wendland kernel, Eq. (3): normalisation and gradient.
#include <gtest/gtest.h>

#include <cmath>

#include "physics/kernel_wendland.h"

using wcf::WendlandKernel2D;

// Sum of W over a fine square lattice (spacing h/40) times the cell area must be 1
// (the kernel integrates to one), to 1e-4 as required; lattice offset so it is not symmetric.
TEST(Kernel, NormalisationOnFineLattice) {
  for (double h : {0.01, 0.0424, 1.0}) {
    const auto k = WendlandKernel2D::make(h);
    const double s = h / 40.0;
    double sum = 0;
    const int m = 100;
    for (int i = -m; i <= m; ++i)
      for (int j = -m; j <= m; ++j) {
        const double x = (i + 0.3) * s, z = (j + 0.1) * s;
        sum += k.w(static_cast<float>(std::sqrt(x * x + z * z))) * s * s;
      }
    EXPECT_NEAR(sum, 1.0, 1e-4) << "h = " << h;
  }
}

TEST(Kernel, CompactSupportAndValueAtZero) {
  const double h = 0.05;
  const auto k = WendlandKernel2D::make(h);
  EXPECT_NEAR(k.w(0.f), 7.0 / (4.0 * M_PI * h * h), 1e-3);
  EXPECT_EQ(k.w(static_cast<float>(2.0 * h)), 0.f);
  EXPECT_EQ(k.w(static_cast<float>(2.5 * h)), 0.f);
  EXPECT_EQ(k.grad_factor(static_cast<float>(2.0 * h)), 0.f);
  EXPECT_GT(k.w(static_cast<float>(1.99 * h)), 0.f);
}

// grad_a W_ab = F(r) r_ab against central finite differences of W in x and z.
TEST(Kernel, GradientMatchesFiniteDifferences) {
  const double h = 0.1;
  const auto k = WendlandKernel2D::make(h);
  auto W = [&](double x, double z) { return double(k.w(float(std::sqrt(x * x + z * z)))); };
  const double eps = 1e-3 * h;
  for (double q : {0.1, 0.5, 0.9, 1.3, 1.7, 1.95}) {
    for (double ang : {0.0, 0.7, 2.0, 4.0}) {
      const double x = q * h * std::cos(ang), z = q * h * std::sin(ang);
      const double f = k.grad_factor(float(q * h));
      const double gx_fd = (W(x + eps, z) - W(x - eps, z)) / (2 * eps);
      const double gz_fd = (W(x, z + eps) - W(x, z - eps)) / (2 * eps);
      const double scale = k.alpha_d / h;  // typical gradient magnitude
      EXPECT_NEAR(f * x, gx_fd, 2e-3 * scale) << "q " << q << " angle " << ang;
      EXPECT_NEAR(f * z, gz_fd, 2e-3 * scale) << "q " << q << " angle " << ang;
    }
  }
}
