// CUDA backend skeleton: device SoA, kernels that loop over particles and call the shared
// __host__ __device__ physics (interaction.h). One thread per particle, gather, no atomics.
#include "backend/cuda/solver_cuda.h"

#include <cuda_runtime.h>

#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "neighbour/cell_list.h"
#include "physics/interaction.h"
#include "physics/physics_params.h"

namespace wcf {
namespace cuda {
namespace {

void check(cudaError_t e, const char* what) {
  if (e != cudaSuccess)
    throw std::runtime_error(std::string("CUDA error in ") + what + ": " + cudaGetErrorString(e));
}

template <class T>
struct DeviceArray {
  T* ptr = nullptr;
  std::size_t n = 0;
  DeviceArray() = default;
  DeviceArray(const DeviceArray&) = delete;
  DeviceArray& operator=(const DeviceArray&) = delete;
  ~DeviceArray() {
    if (ptr) cudaFree(ptr);
  }
  void allocate(std::size_t count) {
    if (ptr) cudaFree(ptr);
    ptr = nullptr;
    n = count;
    if (count) check(cudaMalloc(reinterpret_cast<void**>(&ptr), count * sizeof(T)), "cudaMalloc");
  }
  void upload(const std::vector<T>& v) {
    allocate(v.size());
    if (n) check(cudaMemcpy(ptr, v.data(), n * sizeof(T), cudaMemcpyHostToDevice), "upload");
  }
  void download(std::vector<T>& v) const {
    v.resize(n);
    if (n) check(cudaMemcpy(v.data(), ptr, n * sizeof(T), cudaMemcpyDeviceToHost), "download");
  }
};

// Structure-of-arrays particle data on the device.
struct DeviceParticles {
  DeviceArray<std::uint8_t> type;
  DeviceArray<double> x, z;
  DeviceArray<float> vx, vz, rho, gx, gz;
  DeviceArray<float> p, c, ax, az, drho, mu;
  DeviceArray<std::uint32_t> pairs, cell_start, order;

  ParticleView view() const {
    return ParticleView{type.ptr, x.ptr, z.ptr, vx.ptr, vz.ptr, rho.ptr,
                        p.ptr,    c.ptr, gx.ptr, gz.ptr};
  }
};

template <class Phys>
__global__ void mdbc_kernel(std::uint32_t n, ParticleView P, float* rho, CellGridView G, Phys ph) {
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a >= n || P.type[a] != kBoundary) return;
  rho[a] = mdbc_boundary_density(a, P, G, ph);
}

template <class Phys>
__global__ void eos_kernel(std::uint32_t n, const float* rho, float* p, float* c, Phys ph) {
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a >= n) return;
  p[a] = ph.eos.pressure(rho[a]);
  c[a] = ph.eos.sound_speed(rho[a]);
}

template <class Phys>
__global__ void interaction_kernel(std::uint32_t n, ParticleView P, CellGridView G, Phys ph,
                                   float* ax, float* az, float* drho, float* mu,
                                   std::uint32_t* pairs) {
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a >= n) return;
  InteractionResult r;
  if (P.type[a] == kBoundary) {
    if constexpr (Phys::boundary == BoundaryKind::dbc) r = interact_boundary_dbc(a, P, G, ph);
  } else {
    r = interact_fluid(a, P, G, ph);
  }
  ax[a] = r.ax;
  az[a] = r.az;
  drho[a] = r.drho;
  mu[a] = r.mu_max;
  pairs[a] = r.pairs;
}

template <class Phys>
InteractionFields run(const RunConfig& cfg, const ParticleSet& ps, const Phys& ph) {
  const std::uint32_t n = static_cast<std::uint32_t>(ps.size());
  CellList cells;
  cells.configure(cfg.domain_xmin, cfg.domain_xmax, cfg.domain_zmin, cfg.domain_zmax,
                  2.0 * cfg.h * (1.0 + 1e-6));
  cells.build(ps.x.data(), ps.z.data(), ps.size());

  DeviceParticles d;
  d.type.upload(ps.type);
  d.x.upload(ps.x);
  d.z.upload(ps.z);
  std::vector<float> vx = ps.vx, vz = ps.vz;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.type[i] == kBoundary) vx[i] = vz[i] = 0.f;
  d.vx.upload(vx);
  d.vz.upload(vz);
  d.rho.upload(ps.rho);
  d.gx.upload(ps.gx);
  d.gz.upload(ps.gz);
  for (auto* a : {&d.p, &d.c, &d.ax, &d.az, &d.drho, &d.mu}) a->allocate(n);
  d.pairs.allocate(n);
  d.cell_start.upload(cells.cell_start());
  d.order.upload(cells.order());

  CellGridView G = cells.view();
  G.cell_start = d.cell_start.ptr;
  G.order = d.order.ptr;
  const ParticleView P = d.view();
  const unsigned block = 128, grid = (n + block - 1) / block;
  if constexpr (Phys::boundary == BoundaryKind::mdbc)
    mdbc_kernel<<<grid, block>>>(n, P, d.rho.ptr, G, ph);
  eos_kernel<<<grid, block>>>(n, d.rho.ptr, d.p.ptr, d.c.ptr, ph);
  interaction_kernel<<<grid, block>>>(n, P, G, ph, d.ax.ptr, d.az.ptr, d.drho.ptr, d.mu.ptr,
                                      d.pairs.ptr);
  check(cudaGetLastError(), "kernel launch");
  check(cudaDeviceSynchronize(), "kernel execution");

  InteractionFields out;
  d.ax.download(out.ax);
  d.az.download(out.az);
  d.drho.download(out.drho);
  d.rho.download(out.rho);
  std::vector<float> mu;
  std::vector<std::uint32_t> pairs;
  d.mu.download(mu);
  d.pairs.download(pairs);
  for (std::uint32_t a = 0; a < n; ++a) {
    out.pairs += pairs[a];
    if (ps.type[a] != kBoundary) {
      out.mu_max = std::max<double>(out.mu_max, mu[a]);
      const double a2 = double(out.ax[a]) * out.ax[a] + double(out.az[a]) * out.az[a];
      out.acc_max = std::max(out.acc_max, std::sqrt(a2));
    }
  }
  return out;
}

}  // namespace

bool device_available() {
  int count = 0;
  return cudaGetDeviceCount(&count) == cudaSuccess && count > 0;
}

InteractionFields evaluate_forces(const RunConfig& cfg, const ParticleSet& ps) {
  InteractionFields out;
  dispatch_physics(cfg, [&](const auto& ph) { out = run(cfg, ps, ph); });
  return out;
}

}  // namespace cuda
}  // namespace wcf
