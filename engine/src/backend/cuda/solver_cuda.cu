// CUDA backend: the full time loop on one GPU (sm_90). Kernels loop over particles and call
// the shared __host__ __device__ physics (src/physics/): one thread per particle, gathers,
// no atomics in the pair sums (one atomic per warp for the step's reductions).
//
// One step (docs/engine.md "Step structure"), all on the device, captured once in a CUDA graph:
//   keys <- cell(x, z); CUB stable radix sort (cell, index) -> order
//   permute the state by order into the "saved" arrays (state at t^n, sorted) + cell starts
//   [mDBC boundary densities]; gather (forces at t^n; max |f|^2, max |mu|, max c, pairs)
//   dt kernel: CFL step (physics/timestep.h), dt collapse, dt = min(dt_cfl, t_end - t)
//   predictor -> current arrays; keys of the half-step positions
//   sort again -> order2, cell starts (the cell list is rebuilt, the arrays are not moved)
//   [mDBC]; gather (forces at t^{n+1/2}); corrector + guards (lowest failing index)
//   finish kernel: t += dt, step++, one StepRecord; stop flag at an output time, t_end,
//   max_steps, an instability or a full record buffer.
// Every kernel returns at once when the stop flag is set, so the host can enqueue a batch of
// graph launches up to the next output time and read the records back once (look-ahead).
// Positions are double on the device as on the host (pair offsets subtracted in double and
// rounded to float, exactly as the CPU backend does).
#include "backend/cuda/solver_cuda.h"

#include <cuda_runtime.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <cub/device/device_radix_sort.cuh>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "neighbour/cell_list.h"
#include "physics/guards.h"
#include "physics/interaction.h"
#include "physics/physics_params.h"
#include "physics/symplectic.h"
#include "physics/timestep.h"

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
  void copy_from(const DeviceArray& o) {
    if (n) check(cudaMemcpy(ptr, o.ptr, n * sizeof(T), cudaMemcpyDeviceToDevice), "copy");
  }
};

// Reductions of one force evaluation (float maxima as the bits of non-negative floats, whose
// unsigned order is the float order; NaN sorts above +inf and so propagates into dt).
struct Accum {
  unsigned int acc2_bits;  // max |f_a|^2 over fluid-like particles
  unsigned int mu_bits;    // max |mu_ab|
  unsigned int c_bits;     // max c_a over fluid-like particles
  unsigned int pad;
  unsigned long long pairs;
};

// The time-loop control block, in device memory; the host uploads it at the start of a batch
// and reads it back at the end.
struct Control {
  double t;
  double t_end;
  double t_stop;          // the driver loops while t < t_stop = t_end (1 - 1e-12)
  double dt_out, tol_out; // output k is due at k dt_out (tolerance 1e-9 dt_out)
  double dt_collapse;     // 1e-3 CFL h / c0
  double dt_limit_fixed;  // >= 0: this step limit (one-step mode); < 0: t_end - t
  unsigned long long step, next_k, max_step;
  int stop;
  int rec_count, rec_capacity;
  int lookahead;
  double dt, dt_cfl;
  unsigned long long pairs_first;
  unsigned int bad;  // lowest particle index failing the guards (0xffffffff: none)
  int fault;         // 0 none, 1 guard fault (kind recomputed on the host), 4 dt collapse
  Accum acc;
};

struct StepRecord {
  double t, dt, dt_cfl;
  unsigned long long step, pairs;
  int fault;
  unsigned int bad;
};

constexpr unsigned int kNoParticle = 0xffffffffu;

// Kinematic state arrays (x, z double; v, rho float).
struct Kin {
  DeviceArray<double> x, z;
  DeviceArray<float> vx, vz, rho;
  void allocate(std::size_t n) {
    x.allocate(n);
    z.allocate(n);
    vx.allocate(n);
    vz.allocate(n);
    rho.allocate(n);
  }
};
// Fields that only move with the sort.
struct Static {
  DeviceArray<std::uint32_t> id;
  DeviceArray<std::uint8_t> type;
  DeviceArray<float> gx, gz;
  void allocate(std::size_t n) {
    id.allocate(n);
    type.allocate(n);
    gx.allocate(n);
    gz.allocate(n);
  }
};

__device__ inline unsigned int nonneg_bits(float v) {
  if (!(v > 0.f) && v == v) v = 0.f;  // -0, negatives -> +0; NaN kept
  return __float_as_uint(v);
}

// ---------------------------------------------------------------- kernels
__global__ void keys_kernel(std::uint32_t n, const double* x, const double* z, CellGridView G,
                            std::uint32_t* keys, const Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a >= n) return;
  keys[a] = static_cast<std::uint32_t>(G.cell_index(x[a], z[a]));
}

// Cell starts from sorted keys: slot i starts the cells (key[i-1], key[i]]; the last slot
// also closes the cells after it (start = n). O(n + ncells), no atomics.
__device__ inline void write_cell_starts(std::uint32_t i, std::uint32_t n, std::uint32_t ncells,
                                         const std::uint32_t* skeys, std::uint32_t* start) {
  const long long k = skeys[i];
  const long long kp = i > 0 ? static_cast<long long>(skeys[i - 1]) : -1;
  for (long long c = kp + 1; c <= k; ++c) start[c] = i;
  if (i == n - 1)
    for (long long c = k + 1; c <= static_cast<long long>(ncells); ++c) start[c] = n;
}

template <class Phys>
__global__ void permute_kernel(std::uint32_t n, std::uint32_t ncells, const std::uint32_t* order,
                               const std::uint32_t* skeys, std::uint32_t* start,
                               const double* __restrict__ x, const double* __restrict__ z,
                               const float* __restrict__ vx, const float* __restrict__ vz,
                               const float* __restrict__ rho, const std::uint32_t* __restrict__ id,
                               const std::uint8_t* __restrict__ type,
                               const float* __restrict__ gx, const float* __restrict__ gz,
                               double* sx, double* sz, float* svx, float* svz, float* srho,
                               std::uint32_t* sid, std::uint8_t* stype, float* sgx, float* sgz,
                               float* p, float* c, Phys ph, const Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const std::uint32_t j = order[i];
  sx[i] = x[j];
  sz[i] = z[j];
  svx[i] = vx[j];
  svz[i] = vz[j];
  const float r = rho[j];
  srho[i] = r;
  sid[i] = id[j];
  stype[i] = type[j];
  sgx[i] = gx[j];
  sgz[i] = gz[j];
  p[i] = ph.eos.pressure(r);
  c[i] = ph.eos.sound_speed(r);
  write_cell_starts(i, n, ncells, skeys, start);
}

__global__ void cell_start_kernel(std::uint32_t n, std::uint32_t ncells, const std::uint32_t* skeys,
                                  std::uint32_t* start, const Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  write_cell_starts(i, n, ncells, skeys, start);
}

template <class Phys>
__global__ void eos_kernel(std::uint32_t n, const float* rho, float* p, float* c, Phys ph,
                           const Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a >= n) return;
  p[a] = ph.eos.pressure(rho[a]);
  c[a] = ph.eos.sound_speed(rho[a]);
}

// mDBC: boundary densities from the ghost nodes (reads fluid-like densities only, so writing
// the boundary entries in place is race-free), and their EOS.
template <class Phys>
__global__ void mdbc_kernel(std::uint32_t n, ParticleView P, CellGridView G, float* rho, float* p,
                            float* c, Phys ph, const Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a >= n || P.type[a] != kBoundary) return;
  const float r = mdbc_boundary_density(a, P, G, ph);
  rho[a] = r;
  p[a] = ph.eos.pressure(r);
  c[a] = ph.eos.sound_speed(r);
}

// The gather (Eqs. 5, 8, 9, 10) and the step's reductions (warp shuffles, one atomic per warp).
template <class Phys>
__global__ void __launch_bounds__(128) interaction_kernel(std::uint32_t n, ParticleView P,
                                                          CellGridView G, Phys ph, float* ax,
                                                          float* az, float* drho, Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  float acc2 = 0.f, mu = 0.f, cm = 0.f;
  std::uint32_t pairs = 0;
  if (a < n) {
    const std::uint8_t ta = P.type[a];
    if (ta == kBoundary) {
      float d = 0.f;
      if constexpr (Phys::boundary == BoundaryKind::dbc) {
        const InteractionResult r = interact_boundary_dbc(a, P, G, ph);
        d = r.drho;
        pairs = r.pairs;
      }
      ax[a] = 0.f;
      az[a] = 0.f;
      drho[a] = d;
    } else {
      const InteractionResult r = interact_fluid(a, P, G, ph);
      ax[a] = r.ax;
      az[a] = r.az;
      drho[a] = r.drho;
      pairs = r.pairs;
      mu = r.mu_max;
      acc2 = __fadd_rn(__fmul_rn(r.ax, r.ax), __fmul_rn(r.az, r.az));  // as the CPU, no FMA
      cm = P.c[a];
    }
  }
  const unsigned int b_acc = __reduce_max_sync(0xffffffffu, nonneg_bits(acc2));
  const unsigned int b_mu = __reduce_max_sync(0xffffffffu, nonneg_bits(mu));
  const unsigned int b_c = __reduce_max_sync(0xffffffffu, nonneg_bits(cm));
  const unsigned int sp = __reduce_add_sync(0xffffffffu, pairs);
  if ((threadIdx.x & 31) == 0) {
    atomicMax(&ctl->acc.acc2_bits, b_acc);
    atomicMax(&ctl->acc.mu_bits, b_mu);
    atomicMax(&ctl->acc.c_bits, b_c);
    atomicAdd(&ctl->acc.pairs, static_cast<unsigned long long>(sp));
  }
}

// Row-split gather: a block of 3 kPB threads handles kPB particles; thread group r = 0, 1, 2
// gathers row cz - 1 + r of the particle's 3x3 cell stencil, through a one-row view of the grid
// (ncz = 1, cell_start moved to that row), with the very same interact_fluid /
// interact_boundary_dbc (gravity left out of the partial sums and added once). The three
// partial sums are added in shared memory. Three times the threads of the plain gather: for
// sizes that do not fill the GPU with one thread per particle.
__device__ inline CellGridView one_row(const CellGridView& G, int row) {
  CellGridView g = G;
  g.ncz = 1;
  g.cell_start = G.cell_start + static_cast<std::size_t>(row) * G.ncx;
  return g;
}

template <class Phys, int kPB>
__global__ void __launch_bounds__(3 * kPB) interaction_split_kernel(std::uint32_t n, ParticleView P,
                                                                    CellGridView G, Phys ph,
                                                                    float* ax, float* az,
                                                                    float* drho, Control* ctl) {
  static_assert(kPB % 32 == 0, "whole warps per row group");
  if (ctl->stop) return;
  __shared__ float s_ax[3][kPB], s_az[3][kPB], s_dr[3][kPB], s_mu[3][kPB];
  __shared__ std::uint32_t s_pairs[3][kPB];
  const int r = threadIdx.x / kPB, l = threadIdx.x % kPB;
  const std::uint32_t a = blockIdx.x * kPB + l;
  InteractionResult res;
  if (a < n) {
    int cx, cz;
    G.cell_of(P.x[a], P.z[a], cx, cz);
    const int row = cz - 1 + r;
    if (row >= 0 && row < G.ncz) {
      Phys ph0 = ph;
      ph0.gravity = 0.f;
      const CellGridView g1 = one_row(G, row);
      if (P.type[a] == kBoundary) {
        if constexpr (Phys::boundary == BoundaryKind::dbc) res = interact_boundary_dbc(a, P, g1, ph0);
      } else {
        res = interact_fluid(a, P, g1, ph0);
      }
    }
  }
  s_ax[r][l] = res.ax;
  s_az[r][l] = res.az;
  s_dr[r][l] = res.drho;
  s_mu[r][l] = res.mu_max;
  s_pairs[r][l] = res.pairs;
  __syncthreads();
  if (r != 0) return;  // whole warps leave
  float acc2 = 0.f, mu = 0.f, cm = 0.f;
  std::uint32_t pairs = 0;
  if (a < n) {
    pairs = s_pairs[0][l] + s_pairs[1][l] + s_pairs[2][l];
    const float d = (s_dr[0][l] + s_dr[1][l]) + s_dr[2][l];
    if (P.type[a] == kBoundary) {
      ax[a] = 0.f;
      az[a] = 0.f;
      drho[a] = Phys::boundary == BoundaryKind::dbc ? d : 0.f;
    } else {
      const float fx = (s_ax[0][l] + s_ax[1][l]) + s_ax[2][l];
      const float fz = ((s_az[0][l] + s_az[1][l]) + s_az[2][l]) - ph.gravity;
      ax[a] = fx;
      az[a] = fz;
      drho[a] = d;
      mu = fmaxf(fmaxf(s_mu[0][l], s_mu[1][l]), s_mu[2][l]);
      acc2 = __fadd_rn(__fmul_rn(fx, fx), __fmul_rn(fz, fz));
      cm = P.c[a];
    }
  }
  const unsigned int b_acc = __reduce_max_sync(0xffffffffu, nonneg_bits(acc2));
  const unsigned int b_mu = __reduce_max_sync(0xffffffffu, nonneg_bits(mu));
  const unsigned int b_c = __reduce_max_sync(0xffffffffu, nonneg_bits(cm));
  const unsigned int sp = __reduce_add_sync(0xffffffffu, pairs);
  if ((threadIdx.x & 31) == 0) {
    atomicMax(&ctl->acc.acc2_bits, b_acc);
    atomicMax(&ctl->acc.mu_bits, b_mu);
    atomicMax(&ctl->acc.c_bits, b_c);
    atomicAdd(&ctl->acc.pairs, static_cast<unsigned long long>(sp));
  }
}

constexpr int kSplitPB = 64;  // particles per block of the row-split gather (192 threads)
// Below this many particles the row-split gather is used by default (docs/performance.md).
constexpr std::size_t kSplitBelow = 2000000;

__device__ inline void reset_accum(Accum& a) {
  a.acc2_bits = 0;
  a.mu_bits = 0;
  a.c_bits = 0;
  a.pairs = 0;
}

// CFL step from the predictor's forces (physics/timestep.h), dt collapse, dt limit.
__global__ void dt_kernel(Control* ctl, double cfl, double h, double c0, StepRecord* rec) {
  if (ctl->stop) return;
  TimestepTerms tt;
  tt.acc_max = sqrt(static_cast<double>(__uint_as_float(ctl->acc.acc2_bits)));
  tt.mu_max = __uint_as_float(ctl->acc.mu_bits);
  const double cmax = __uint_as_float(ctl->acc.c_bits);
  tt.c_max = cmax > c0 ? cmax : c0;
  const double dt_cfl = cfl_timestep(cfl, h, tt);
  ctl->dt_cfl = dt_cfl;
  ctl->pairs_first = ctl->acc.pairs;
  reset_accum(ctl->acc);
  if (!(dt_cfl >= ctl->dt_collapse)) {  // the state is not advanced
    ctl->fault = static_cast<int>(Fault::dt_collapse);
    ctl->stop = 1;
    StepRecord& r = rec[ctl->rec_count++];
    r.t = ctl->t;
    r.dt = dt_cfl;
    r.dt_cfl = dt_cfl;
    r.step = ctl->step;
    r.pairs = ctl->pairs_first;
    r.fault = ctl->fault;
    r.bad = kNoParticle;
    return;
  }
  const double limit = ctl->dt_limit_fixed >= 0.0 ? ctl->dt_limit_fixed : __dsub_rn(ctl->t_end, ctl->t);
  ctl->dt = limit < dt_cfl ? limit : dt_cfl;  // std::min(dt_cfl, limit)
}

struct SavedView {
  const double *x, *z;
  const float *vx, *vz, *rho;
};
struct CurView {
  double *x, *z;
  float *vx, *vz, *rho;
};

// Predictor (physics/symplectic.h) into the current arrays; moves the sorted static fields
// into place; EOS of the new densities; cell keys of the half-step positions.
template <class Phys>
__global__ void predictor_kernel(std::uint32_t n, SavedView S, CurView C,
                                 const std::uint32_t* tid, const std::uint8_t* ttype,
                                 const float* tgx, const float* tgz, std::uint32_t* id,
                                 std::uint8_t* type, float* gx, float* gz, const float* ax,
                                 const float* az, const float* drho, float* p, float* c,
                                 CellGridView G, std::uint32_t* keys, Phys ph, const Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a >= n) return;
  const double dt = ctl->dt;
  const std::uint8_t t = ttype[a];
  id[a] = tid[a];
  type[a] = t;
  gx[a] = tgx[a];
  gz[a] = tgz[a];
  float rho;
  double x, z;
  if (t == kBoundary) {
    x = S.x[a];
    z = S.z[a];
    C.vx[a] = 0.f;
    C.vz[a] = 0.f;
    if constexpr (Phys::boundary == BoundaryKind::dbc)
      rho = mdbc_clamp(symplectic_predictor_rho(S.rho[a], drho[a], dt), ph.rho0);
    else
      rho = S.rho[a];
  } else {
    const KinematicState s0{S.x[a], S.z[a], S.vx[a], S.vz[a], S.rho[a]};
    const KinematicState s = symplectic_predictor(s0, ax[a], az[a], drho[a], dt);
    x = s.x;
    z = s.z;
    C.vx[a] = s.vx;
    C.vz[a] = s.vz;
    rho = s.rho;
  }
  C.x[a] = x;
  C.z[a] = z;
  C.rho[a] = rho;
  p[a] = ph.eos.pressure(rho);
  c[a] = ph.eos.sound_speed(rho);
  keys[a] = static_cast<std::uint32_t>(G.cell_index(x, z));
}

// Corrector (physics/symplectic.h) and the guards (physics/guards.h).
template <class Phys>
__global__ void corrector_kernel(std::uint32_t n, SavedView S, CurView C, const std::uint8_t* type,
                                 const float* ax, const float* az, const float* drho,
                                 GuardLimits lim, Phys ph, Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a >= n) return;
  const double dt = ctl->dt;
  const std::uint8_t t = type[a];
  double x, z;
  float vx, vz, rho;
  if (t == kBoundary) {
    x = C.x[a];
    z = C.z[a];
    vx = 0.f;
    vz = 0.f;
    rho = C.rho[a];
    if constexpr (Phys::boundary == BoundaryKind::dbc) {
      rho = mdbc_clamp(symplectic_corrector_rho(S.rho[a], drho[a], rho, dt), ph.rho0);
      C.rho[a] = rho;
    }
  } else {
    const KinematicState s0{S.x[a], S.z[a], S.vx[a], S.vz[a], S.rho[a]};
    const KinematicState s = symplectic_corrector(s0, ax[a], az[a], drho[a], C.rho[a], dt);
    x = s.x;
    z = s.z;
    vx = s.vx;
    vz = s.vz;
    rho = s.rho;
    C.x[a] = x;
    C.z[a] = z;
    C.vx[a] = vx;
    C.vz[a] = vz;
    C.rho[a] = rho;
  }
  if (check_particle(lim, t, x, z, vx, vz, rho) != Fault::none) atomicMin(&ctl->bad, a);
}

// End of a step: advance t and the counter, write the record, decide whether to stop.
// The output rule is the driver's (app/simulation.cpp), in the same double operations
// (no FMA contraction).
__global__ void finish_kernel(Control* ctl, StepRecord* rec) {
  if (ctl->stop) return;
  const double t = __dadd_rn(ctl->t, ctl->dt);
  ctl->t = t;
  ctl->step += 1;
  const unsigned long long pairs = ctl->pairs_first + ctl->acc.pairs;
  reset_accum(ctl->acc);
  const bool fault = ctl->bad != kNoParticle;
  if (fault) ctl->fault = 1;
  StepRecord& r = rec[ctl->rec_count++];
  r.t = t;
  r.dt = ctl->dt;
  r.dt_cfl = ctl->dt_cfl;
  r.step = ctl->step;
  r.pairs = pairs;
  r.fault = ctl->fault;
  r.bad = ctl->bad;
  bool stop = fault || ctl->rec_count >= ctl->rec_capacity;
  if (ctl->lookahead) {
    const double due = __dsub_rn(__dmul_rn(static_cast<double>(ctl->next_k), ctl->dt_out), ctl->tol_out);
    if (t >= due) {
      ctl->next_k = static_cast<unsigned long long>(floor(__ddiv_rn(__dadd_rn(t, ctl->tol_out), ctl->dt_out))) + 1ull;
      stop = true;
    }
    if (!(t < ctl->t_stop)) stop = true;
    if (ctl->step >= ctl->max_step) stop = true;
  }
  if (stop) ctl->stop = 1;
}

unsigned grid_of(std::uint32_t n, unsigned block) { return (n + block - 1) / block; }

// ---------------------------------------------------------------- the solver
template <class Phys>
class SolverCuda final : public Solver {
 public:
  SolverCuda(const RunConfig& cfg, ParticleSet ps, const Phys& ph, const CudaOptions& opt)
      : cfg_(cfg), ph_(ph), opt_(opt), ps_(std::move(ps)) {
    if (ps_.size() == 0) throw InputError("no particles");
    if (ps_.size() >= 0xffffffffull) throw InputError("too many particles for 32-bit indices");
    if (!device_available()) throw std::runtime_error("--backend cuda: no CUDA device available");
    n_ = static_cast<std::uint32_t>(ps_.size());
    for (std::size_t i = 0; i < ps_.size(); ++i)
      if (ps_.type[i] == kBoundary) ps_.vx[i] = ps_.vz[i] = 0.f;  // fixed boundary: v = 0

    CellList cells;
    cells.configure(cfg.domain_xmin, cfg.domain_xmax, cfg.domain_zmin, cfg.domain_zmax,
                    2.0 * cfg.h * (1.0 + 1e-6));
    grid_ = cells.view();
    ncells_ = static_cast<std::uint32_t>(cells.ncx()) * static_cast<std::uint32_t>(cells.ncz());
    key_bits_ = 1;
    while ((1ull << key_bits_) < ncells_) ++key_bits_;
    gather_ = opt.gather == 1 || opt.gather == 3 ? opt.gather
                                                 : (ps_.size() < kSplitBelow ? 3 : 1);
    lim_ = GuardLimits{cfg.domain_xmin, cfg.domain_xmax, cfg.domain_zmin, cfg.domain_zmax,
                       static_cast<float>(cfg.rho_min), static_cast<float>(cfg.rho_max)};

    check(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking), "stream");
    cur_.allocate(n_);
    saved_.allocate(n_);
    stat_.allocate(n_);
    tmp_.allocate(n_);
    for (auto* a : {&p_, &c_, &ax_, &az_, &drho_}) a->allocate(n_);
    keys_.allocate(n_);
    skeys_.allocate(n_);
    order1_.allocate(n_);
    order2_.allocate(n_);
    start1_.allocate(ncells_ + 1);
    start2_.allocate(ncells_ + 1);
    {
      std::vector<std::uint32_t> ident(n_);
      for (std::uint32_t i = 0; i < n_; ++i) ident[i] = i;
      ident_.upload(ident);
    }
    ctl_.allocate(1);
    records_.allocate(std::max(1, opt_.max_batch));
    check(cudaMallocHost(reinterpret_cast<void**>(&records_h_),
                         records_.n * sizeof(StepRecord)), "cudaMallocHost");
    check(cudaMallocHost(reinterpret_cast<void**>(&ctl_h_), sizeof(Control)), "cudaMallocHost");
    *ctl_h_ = Control{};
    ctl_h_->t_end = cfg.t_end;
    ctl_h_->t_stop = cfg.t_end * (1.0 - 1e-12);
    ctl_h_->dt_out = cfg.dt_out;
    ctl_h_->tol_out = 1e-9 * cfg.dt_out;
    ctl_h_->dt_collapse = kDtCollapseFraction * cfg.cfl * cfg.h / cfg.c0;
    ctl_h_->next_k = 1;
    ctl_h_->max_step = opt_.max_steps >= 0 ? static_cast<unsigned long long>(opt_.max_steps) : ~0ull;
    ctl_h_->lookahead = opt_.lookahead ? 1 : 0;
    ctl_h_->bad = kNoParticle;

    std::size_t bytes = 0;
    check(cub::DeviceRadixSort::SortPairs(nullptr, bytes, keys_.ptr, skeys_.ptr, ident_.ptr,
                                          order1_.ptr, static_cast<int>(n_), 0, key_bits_),
          "sort size");
    sort_tmp_.allocate(std::max<std::size_t>(bytes, 1));
    upload_state();
    build_graph();
  }

  ~SolverCuda() override {
    if (exec_) cudaGraphExecDestroy(exec_);
    if (graph_) cudaGraphDestroy(graph_);
    if (records_h_) cudaFreeHost(records_h_);
    if (ctl_h_) cudaFreeHost(ctl_h_);
    if (stream_) cudaStreamDestroy(stream_);
  }

  StepReport step(double dt_limit) override {
    if (pos_ == count_) {
      if (opt_.lookahead) {
        const double expect = cfg_.t_end - t_;
        if (!(std::fabs(dt_limit - expect) <= 1e-12 * std::max(1.0, std::fabs(cfg_.t_end))))
          throw std::logic_error("CUDA solver (look-ahead): dt_limit must be t_end - time()");
        run_batch(batch_length(), -1.0);
      } else {
        run_batch(1, dt_limit);
      }
    }
    const StepRecord& r = records_h_[pos_++];
    t_ = r.t;
    step_ = r.step;
    StepReport rep;
    rep.dt = r.dt;
    rep.dt_cfl = r.dt_cfl;
    rep.pairs = r.pairs;
    if (r.fault) {
      rep.failed = true;
      report_fault(rep, r);
    } else {
      dt_last_ = r.dt;
    }
    return rep;
  }

  const ParticleSet& particles() override {
    require_current("particles()");
    if (!host_valid_) download_state();
    return ps_;
  }

  void pressure(std::vector<float>& p) override {
    const ParticleSet& ps = particles();
    p.resize(ps.size());
    for (std::size_t a = 0; a < ps.size(); ++a) p[a] = ph_.eos.pressure(ps.rho[a]);
  }

  void evaluate_forces(InteractionFields& out) override {
    require_current("evaluate_forces()");
    reset_control(0, -1.0);
    check(cudaMemcpyAsync(ctl_.ptr, ctl_h_, sizeof(Control), cudaMemcpyHostToDevice, stream_), "ctl");
    const ParticleView P = cur_view();
    const CellGridView G = grid(start2_.ptr, order2_.ptr);
    eos_kernel<<<grid_of(n_, 256), 256, 0, stream_>>>(n_, cur_.rho.ptr, p_.ptr, c_.ptr, ph_, ctl_.ptr);
    enqueue_cells(cur_.x.ptr, cur_.z.ptr, stream_);
    if constexpr (Phys::boundary == BoundaryKind::mdbc)
      mdbc_kernel<<<grid_of(n_, 128), 128, 0, stream_>>>(n_, P, G, cur_.rho.ptr, p_.ptr, c_.ptr, ph_, ctl_.ptr);
    launch_gather(P, G, stream_, gather_);
    check(cudaGetLastError(), "force kernels");
    check(cudaMemcpyAsync(ctl_h_, ctl_.ptr, sizeof(Control), cudaMemcpyDeviceToHost, stream_), "ctl");
    check(cudaStreamSynchronize(stream_), "force evaluation");
    host_valid_ = false;
    ax_.download(out.ax);
    az_.download(out.az);
    drho_.download(out.drho);
    cur_.rho.download(out.rho);
    const Accum& acc = ctl_h_->acc;
    out.pairs = acc.pairs;
    out.mu_max = bits_float(acc.mu_bits);
    out.acc_max = std::sqrt(static_cast<double>(bits_float(acc.acc2_bits)));
    out.c_max = std::max<double>(bits_float(acc.c_bits), cfg_.c0);
  }

  double time() const override { return t_; }
  std::uint64_t step_count() const override { return step_; }
  std::uint64_t created() const override { return 0; }
  std::uint64_t removed() const override { return 0; }
  std::string name() const override { return "cuda"; }

  std::size_t pending() const { return count_ - pos_; }
  int gather_mode() const { return gather_; }

  // ---- benchmark support
  // Runs exactly `steps` steps through the graph (look-ahead control, no outputs expected).
  void run_steps_unchecked(long long steps) {
    while (steps > 0) {
      const int b = static_cast<int>(std::min<long long>(steps, records_.n));
      run_batch(b, -1.0);
      if (count_ != static_cast<std::size_t>(b) || records_h_[count_ - 1].fault)
        throw std::runtime_error("benchmark: the run stopped early (instability or output time)");
      pos_ = count_;
      t_ = records_h_[count_ - 1].t;
      step_ = records_h_[count_ - 1].step;
      for (int i = 0; i < b; ++i) pairs_run_ += records_h_[i].pairs;
      steps -= b;
    }
  }
  unsigned long long pairs_run() const { return pairs_run_; }

  // One step, not graphed, with events between its phases; adds the times (ms) to acc.
  void profile_step(std::vector<PhaseTime>& acc) {
    reset_control(1, -1.0);
    check(cudaMemcpyAsync(ctl_.ptr, ctl_h_, sizeof(Control), cudaMemcpyHostToDevice, stream_), "ctl");
    std::vector<cudaEvent_t> ev;
    std::vector<std::string> names;
    auto mark = [&](const char* name) {
      cudaEvent_t e;
      check(cudaEventCreate(&e), "event");
      check(cudaEventRecord(e, stream_), "event record");
      ev.push_back(e);
      names.push_back(name);
    };
    mark("");
    enqueue_step(stream_, mark);
    check(cudaMemcpyAsync(ctl_h_, ctl_.ptr, sizeof(Control), cudaMemcpyDeviceToHost, stream_), "ctl");
    check(cudaStreamSynchronize(stream_), "profile step");
    if (ctl_h_->fault || ctl_h_->rec_count != 1) throw std::runtime_error("profile: step failed");
    t_ = ctl_h_->t;
    step_ = ctl_h_->step;
    host_valid_ = false;
    if (acc.empty())
      for (std::size_t i = 1; i < ev.size(); ++i) acc.push_back(PhaseTime{names[i], 0.0});
    for (std::size_t i = 1; i < ev.size(); ++i) {
      float ms = 0;
      check(cudaEventElapsedTime(&ms, ev[i - 1], ev[i]), "elapsed");
      acc[i - 1].us_per_step += 1e3 * ms;
    }
    for (auto e : ev) cudaEventDestroy(e);
  }

  // Mean time (us) of the gather kernel over `reps` launches at the current state (cell list
  // of the last half step) and its interactions.
  double time_force_kernel(int reps, double& pairs_per_launch, int mode) {
    reset_control(0, -1.0);
    check(cudaMemcpyAsync(ctl_.ptr, ctl_h_, sizeof(Control), cudaMemcpyHostToDevice, stream_), "ctl");
    const ParticleView P = cur_view();
    const CellGridView G = grid(start2_.ptr, order2_.ptr);
    eos_kernel<<<grid_of(n_, 256), 256, 0, stream_>>>(n_, cur_.rho.ptr, p_.ptr, c_.ptr, ph_, ctl_.ptr);
    enqueue_cells(cur_.x.ptr, cur_.z.ptr, stream_);
    launch_gather(P, G, stream_, mode);  // warm
    cudaEvent_t e0, e1;
    check(cudaEventCreate(&e0), "event");
    check(cudaEventCreate(&e1), "event");
    check(cudaEventRecord(e0, stream_), "event");
    for (int i = 0; i < reps; ++i) launch_gather(P, G, stream_, mode);
    check(cudaEventRecord(e1, stream_), "event");
    check(cudaMemcpyAsync(ctl_h_, ctl_.ptr, sizeof(Control), cudaMemcpyDeviceToHost, stream_), "ctl");
    check(cudaStreamSynchronize(stream_), "force timing");
    float ms = 0;
    check(cudaEventElapsedTime(&ms, e0, e1), "elapsed");
    cudaEventDestroy(e0);
    cudaEventDestroy(e1);
    pairs_per_launch = static_cast<double>(ctl_h_->acc.pairs) / (reps + 1);
    host_valid_ = false;
    return 1e3 * ms / reps;
  }

 private:
  static float bits_float(unsigned int b) {
    float f;
    std::memcpy(&f, &b, sizeof f);
    return f;
  }

  void require_current(const char* what) const {
    if (pos_ != count_)
      throw std::logic_error(std::string("CUDA solver: ") + what +
                             " called while look-ahead steps are pending");
  }

  ParticleView saved_view() const {
    return ParticleView{tmp_.type.ptr, saved_.x.ptr, saved_.z.ptr, saved_.vx.ptr, saved_.vz.ptr,
                        saved_.rho.ptr, p_.ptr, c_.ptr, tmp_.gx.ptr, tmp_.gz.ptr};
  }
  ParticleView cur_view() const {
    return ParticleView{stat_.type.ptr, cur_.x.ptr, cur_.z.ptr, cur_.vx.ptr, cur_.vz.ptr,
                        cur_.rho.ptr, p_.ptr, c_.ptr, stat_.gx.ptr, stat_.gz.ptr};
  }
  CellGridView grid(const std::uint32_t* start, const std::uint32_t* order) const {
    CellGridView g = grid_;
    g.cell_start = start;
    g.order = order;
    return g;
  }

  void upload_state() {
    check(cudaMemcpy(cur_.x.ptr, ps_.x.data(), n_ * sizeof(double), cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(cur_.z.ptr, ps_.z.data(), n_ * sizeof(double), cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(cur_.vx.ptr, ps_.vx.data(), n_ * sizeof(float), cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(cur_.vz.ptr, ps_.vz.data(), n_ * sizeof(float), cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(cur_.rho.ptr, ps_.rho.data(), n_ * sizeof(float), cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(stat_.id.ptr, ps_.id.data(), n_ * sizeof(std::uint32_t), cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(stat_.type.ptr, ps_.type.data(), n_, cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(stat_.gx.ptr, ps_.gx.data(), n_ * sizeof(float), cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(stat_.gz.ptr, ps_.gz.data(), n_ * sizeof(float), cudaMemcpyHostToDevice), "up");
    host_valid_ = true;
  }

  void download_state() {
    ps_.resize(n_);
    cur_.x.download(ps_.x);
    cur_.z.download(ps_.z);
    cur_.vx.download(ps_.vx);
    cur_.vz.download(ps_.vz);
    cur_.rho.download(ps_.rho);
    stat_.id.download(ps_.id);
    stat_.type.download(ps_.type);
    stat_.gx.download(ps_.gx);
    stat_.gz.download(ps_.gz);
    host_valid_ = true;
  }

  // The gather of one force evaluation, in the selected layout (1 or 3 threads per particle).
  void launch_gather(const ParticleView& P, const CellGridView& G, cudaStream_t s, int mode) {
    if (mode == 3)
      interaction_split_kernel<Phys, kSplitPB><<<grid_of(n_, kSplitPB), 3 * kSplitPB, 0, s>>>(
          n_, P, G, ph_, ax_.ptr, az_.ptr, drho_.ptr, ctl_.ptr);
    else
      interaction_kernel<<<grid_of(n_, 128), 128, 0, s>>>(n_, P, G, ph_, ax_.ptr, az_.ptr,
                                                         drho_.ptr, ctl_.ptr);
  }

  // keys of (x, z), sort -> order2, cell starts 2.
  void enqueue_cells(const double* x, const double* z, cudaStream_t s) {
    keys_kernel<<<grid_of(n_, 256), 256, 0, s>>>(n_, x, z, grid_, keys_.ptr, ctl_.ptr);
    sort(order2_.ptr, s);
    cell_start_kernel<<<grid_of(n_, 256), 256, 0, s>>>(n_, ncells_, skeys_.ptr, start2_.ptr, ctl_.ptr);
  }

  void sort(std::uint32_t* order_out, cudaStream_t s) {
    std::size_t bytes = sort_tmp_.n;
    check(cub::DeviceRadixSort::SortPairs(sort_tmp_.ptr, bytes, keys_.ptr, skeys_.ptr, ident_.ptr,
                                          order_out, static_cast<int>(n_), 0, key_bits_, s),
          "radix sort");
  }

  // The kernels of one step, in stream order; mark(name) after each phase (profiling) or a
  // no-op (graph capture).
  template <class Mark>
  void enqueue_step(cudaStream_t s, Mark&& mark) {
    const unsigned g256 = grid_of(n_, 256), g128 = grid_of(n_, 128);
    Control* ctl = ctl_.ptr;
    // ---- between steps: sort by cell and reorder (manage_particles)
    keys_kernel<<<g256, 256, 0, s>>>(n_, cur_.x.ptr, cur_.z.ptr, grid_, keys_.ptr, ctl);
    sort(order1_.ptr, s);
    permute_kernel<<<g256, 256, 0, s>>>(
        n_, ncells_, order1_.ptr, skeys_.ptr, start1_.ptr, cur_.x.ptr, cur_.z.ptr, cur_.vx.ptr,
        cur_.vz.ptr, cur_.rho.ptr, stat_.id.ptr, stat_.type.ptr, stat_.gx.ptr, stat_.gz.ptr,
        saved_.x.ptr, saved_.z.ptr, saved_.vx.ptr, saved_.vz.ptr, saved_.rho.ptr, tmp_.id.ptr,
        tmp_.type.ptr, tmp_.gx.ptr, tmp_.gz.ptr, p_.ptr, c_.ptr, ph_, ctl);
    mark("sort + reorder");
    // ---- predictor: forces at t^n on the sorted state (order = identity)
    const ParticleView P1 = saved_view();
    const CellGridView G1 = grid(start1_.ptr, ident_.ptr);
    if constexpr (Phys::boundary == BoundaryKind::mdbc) {
      mdbc_kernel<<<g128, 128, 0, s>>>(n_, P1, G1, saved_.rho.ptr, p_.ptr, c_.ptr, ph_, ctl);
      mark("mdbc 1");
    }
    launch_gather(P1, G1, s, gather_);
    mark("forces 1");
    dt_kernel<<<1, 1, 0, s>>>(ctl, cfg_.cfl, cfg_.h, cfg_.c0, records_.ptr);
    mark("dt");
    const SavedView S{saved_.x.ptr, saved_.z.ptr, saved_.vx.ptr, saved_.vz.ptr, saved_.rho.ptr};
    const CurView C{cur_.x.ptr, cur_.z.ptr, cur_.vx.ptr, cur_.vz.ptr, cur_.rho.ptr};
    predictor_kernel<<<g256, 256, 0, s>>>(n_, S, C, tmp_.id.ptr, tmp_.type.ptr, tmp_.gx.ptr,
                                          tmp_.gz.ptr, stat_.id.ptr, stat_.type.ptr, stat_.gx.ptr,
                                          stat_.gz.ptr, ax_.ptr, az_.ptr, drho_.ptr, p_.ptr,
                                          c_.ptr, grid_, keys_.ptr, ph_, ctl);
    mark("predictor");
    // ---- corrector: cell list rebuilt at the half step (the arrays stay in place)
    sort(order2_.ptr, s);
    cell_start_kernel<<<g256, 256, 0, s>>>(n_, ncells_, skeys_.ptr, start2_.ptr, ctl);
    mark("cell list 2");
    const ParticleView P2 = cur_view();
    const CellGridView G2 = grid(start2_.ptr, order2_.ptr);
    if constexpr (Phys::boundary == BoundaryKind::mdbc) {
      mdbc_kernel<<<g128, 128, 0, s>>>(n_, P2, G2, cur_.rho.ptr, p_.ptr, c_.ptr, ph_, ctl);
      mark("mdbc 2");
    }
    launch_gather(P2, G2, s, gather_);
    mark("forces 2");
    corrector_kernel<<<g256, 256, 0, s>>>(n_, S, C, stat_.type.ptr, ax_.ptr, az_.ptr, drho_.ptr,
                                          lim_, ph_, ctl);
    finish_kernel<<<1, 1, 0, s>>>(ctl, records_.ptr);
    mark("corrector + guards");
    check(cudaGetLastError(), "step kernels");
  }

  void build_graph() {
    check(cudaStreamBeginCapture(stream_, cudaStreamCaptureModeThreadLocal), "capture begin");
    enqueue_step(stream_, [](const char*) {});
    check(cudaStreamEndCapture(stream_, &graph_), "capture end");
    check(cudaGraphInstantiate(&exec_, graph_, 0), "graph instantiate");
  }

  void reset_control(int capacity, double dt_limit_fixed) {
    Control& c = *ctl_h_;
    c.t = t_;
    c.step = step_;
    c.stop = 0;
    c.rec_count = 0;
    c.rec_capacity = capacity;
    c.dt_limit_fixed = dt_limit_fixed;
    c.bad = kNoParticle;
    c.fault = 0;
    c.acc = Accum{0, 0, 0, 0, 0};
  }

  // Launches `steps` graph replays (the device stops early at an output time, t_end,
  // max_steps or an instability) and reads the records back once.
  void run_batch(int steps, double dt_limit_fixed) {
    steps = std::max(1, std::min<int>(steps, static_cast<int>(records_.n)));
    reset_control(steps, dt_limit_fixed);
    check(cudaMemcpyAsync(ctl_.ptr, ctl_h_, sizeof(Control), cudaMemcpyHostToDevice, stream_), "ctl");
    for (int i = 0; i < steps; ++i) check(cudaGraphLaunch(exec_, stream_), "graph launch");
    check(cudaMemcpyAsync(ctl_h_, ctl_.ptr, sizeof(Control), cudaMemcpyDeviceToHost, stream_), "ctl");
    check(cudaMemcpyAsync(records_h_, records_.ptr, steps * sizeof(StepRecord),
                          cudaMemcpyDeviceToHost, stream_), "records");
    check(cudaStreamSynchronize(stream_), "time steps");
    count_ = static_cast<std::size_t>(ctl_h_->rec_count);
    pos_ = 0;
    host_valid_ = false;
    if (count_ == 0) throw std::runtime_error("CUDA solver: a batch ran no step");
  }

  // Steps up to the next stop (output time, t_end, max_steps), from the last dt; a little
  // more, since the device stops exactly where it must and extra launches return at once.
  int batch_length() const {
    if (!(dt_last_ > 0)) return 1;
    const double due = ctl_h_->next_k * cfg_.dt_out - ctl_h_->tol_out;
    double left = std::min(due, cfg_.t_end) - t_;
    double est = std::ceil(std::max(0.0, left) / dt_last_ * 1.02) + 2.0;
    if (opt_.max_steps >= 0)
      est = std::min(est, static_cast<double>(opt_.max_steps) - static_cast<double>(step_));
    est = std::min(est, static_cast<double>(records_.n));
    return std::max(1, static_cast<int>(est));
  }

  void report_fault(StepReport& rep, const StepRecord& r) {
    Instability& in = rep.instability;
    if (r.fault == static_cast<int>(Fault::dt_collapse)) {
      // The CPU reports the sorted, not advanced state with its mDBC densities: copy the
      // saved arrays back as the current state.
      cur_.x.copy_from(saved_.x);
      cur_.z.copy_from(saved_.z);
      cur_.vx.copy_from(saved_.vx);
      cur_.vz.copy_from(saved_.vz);
      cur_.rho.copy_from(saved_.rho);
      stat_.id.copy_from(tmp_.id);
      stat_.type.copy_from(tmp_.type);
      stat_.gx.copy_from(tmp_.gx);
      stat_.gz.copy_from(tmp_.gz);
      download_state();
      std::vector<float> ax, az;
      ax_.download(ax);
      az_.download(az);
      std::size_t worst = 0;
      float worst_a2 = -1.f;
      for (std::size_t a = 0; a < ps_.size(); ++a) {  // as the CPU backend
        if (!is_fluid_like(ps_.type[a])) continue;
        const float a2 = ax[a] * ax[a] + az[a] * az[a];
        if (!(a2 <= worst_a2)) {
          worst_a2 = a2;
          worst = a;
        }
      }
      fill(in, worst, Fault::dt_collapse, r.dt_cfl);
      return;
    }
    download_state();
    const std::size_t a = r.bad;
    const Fault f = check_particle(lim_, ps_.type[a], ps_.x[a], ps_.z[a], ps_.vx[a], ps_.vz[a],
                                   ps_.rho[a]);
    fill(in, a, f == Fault::none ? Fault::not_finite : f, r.dt);
  }

  void fill(Instability& in, std::size_t a, Fault f, double dt) const {
    in = instability_of(ps_, a, f, t_, step_, dt);
  }

  RunConfig cfg_;
  Phys ph_;
  CudaOptions opt_;
  ParticleSet ps_;  // host copy of the state (valid when host_valid_)
  bool host_valid_ = false;
  std::uint32_t n_ = 0, ncells_ = 0;
  int key_bits_ = 1;
  int gather_ = 1;  // threads per particle in the gather: 1 or 3 (row split)
  CellGridView grid_;
  GuardLimits lim_{};
  double t_ = 0, dt_last_ = 0;
  std::uint64_t step_ = 0;
  unsigned long long pairs_run_ = 0;

  cudaStream_t stream_ = nullptr;
  cudaGraph_t graph_ = nullptr;
  cudaGraphExec_t exec_ = nullptr;
  Kin cur_, saved_;
  Static stat_, tmp_;
  DeviceArray<float> p_, c_, ax_, az_, drho_;
  DeviceArray<std::uint32_t> keys_, skeys_, ident_, order1_, order2_, start1_, start2_;
  DeviceArray<unsigned char> sort_tmp_;
  DeviceArray<Control> ctl_;
  DeviceArray<StepRecord> records_;
  StepRecord* records_h_ = nullptr;  // pinned
  Control* ctl_h_ = nullptr;         // pinned
  std::size_t count_ = 0, pos_ = 0;  // records of the last batch, next one to hand out
};

}  // namespace

bool device_available() {
  int count = 0;
  return cudaGetDeviceCount(&count) == cudaSuccess && count > 0;
}

std::string device_name() {
  if (!device_available()) return "";
  cudaDeviceProp prop{};
  if (cudaGetDeviceProperties(&prop, 0) != cudaSuccess) return "";
  return prop.name;
}

std::unique_ptr<Solver> make_cuda_solver(const RunConfig& cfg, ParticleSet particles,
                                         const CudaOptions& opt) {
  std::unique_ptr<Solver> solver;
  dispatch_physics(cfg, [&](const auto& ph) {
    using Phys = std::decay_t<decltype(ph)>;
    solver = std::make_unique<SolverCuda<Phys>>(cfg, std::move(particles), ph, opt);
  });
  return solver;
}

InteractionFields evaluate_forces(const RunConfig& cfg, const ParticleSet& ps) {
  InteractionFields out;
  auto s = make_cuda_solver(cfg, ps);
  s->evaluate_forces(out);
  return out;
}

BenchResult benchmark(const RunConfig& cfg_in, ParticleSet particles, long long warmup,
                      long long steps, int profile_steps, int gather) {
  RunConfig cfg = cfg_in;
  cfg.t_end = 1e30;  // no output times, no end inside the benchmark
  cfg.dt_out = 1e30;
  BenchResult res;
  res.device = device_name();
  res.particles = particles.size();
  check(cudaFree(nullptr), "context");
  check(cudaDeviceSynchronize(), "sync");
  std::size_t free0 = 0, total = 0, free1 = 0;
  check(cudaMemGetInfo(&free0, &total), "meminfo");
  dispatch_physics(cfg, [&](const auto& ph) {
    using Phys = std::decay_t<decltype(ph)>;
    CudaOptions opt;
    opt.lookahead = true;
    opt.max_batch = 4096;
    opt.gather = gather;
    SolverCuda<Phys> s(cfg, std::move(particles), ph, opt);
    check(cudaMemGetInfo(&free1, &total), "meminfo");
    s.run_steps_unchecked(warmup);
    const unsigned long long p0 = s.pairs_run();
    const auto t0 = std::chrono::steady_clock::now();
    s.run_steps_unchecked(steps);
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res.steps = steps;
    res.steps_per_s = steps / res.wall_s;
    res.pairs_per_step = static_cast<double>(s.pairs_run() - p0) / steps;
    res.interactions_per_s_step = res.pairs_per_step * res.steps_per_s;
    for (int i = 0; i < profile_steps; ++i) s.profile_step(res.phases);
    for (auto& ph_t : res.phases) ph_t.us_per_step /= std::max(1, profile_steps);
    double pairs_force = 0, pairs_other = 0;
    res.gather = s.gather_mode();
    res.force_us = s.time_force_kernel(20, pairs_force, res.gather);
    res.pairs_per_force = pairs_force;
    res.interactions_per_s_force = pairs_force / (res.force_us * 1e-6);
    res.force_us_other = s.time_force_kernel(20, pairs_other, res.gather == 3 ? 1 : 3);
    if (pairs_other != pairs_force)
      throw std::runtime_error("benchmark: the two gather layouts count different pairs");
    res.sim_time = s.time();
  });
  res.bytes_per_particle = static_cast<double>(free0 - free1) / res.particles;
  return res;
}

}  // namespace cuda
}  // namespace wcf
