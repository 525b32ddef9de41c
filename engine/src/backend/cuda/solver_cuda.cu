// CUDA backend: the full time loop on one GPU (sm_90). Kernels loop over particles and call
// the shared __host__ __device__ physics (src/physics/): one thread per particle, gathers,
// no atomics in the pair sums (one atomic per warp for the step's reductions).
//
// One step (docs/engine.md "Step structure"), all on the device, captured once in a CUDA graph:
//   keys <- cell(x, z); CUB stable radix sort (cell, index) -> order
//   permute the state by order into the "saved" arrays (state at t^n, sorted) + cell starts
//   compact index lists of the boundary and buffer slots (valid until the next sort)
//   [mDBC boundary densities, over the boundary list]; gather (forces at t^n; max |f|^2,
//   max |mu|, max c, pairs)
//   dt kernel: CFL step (physics/timestep.h), dt collapse, dt = min(dt_cfl, t_end - t)
//   predictor -> current arrays (the same sorted slots)
//   [mDBC]; gather (forces at t^{n+1/2}, over the cell list of t^n: one list per step);
//   corrector + guards (lowest failing index)
//   finish kernel: t += dt, step++, one StepRecord; stop flag at an output time, a probe
//   time (in-run probes: the driver samples between steps), t_end, max_steps, an instability
//   or a full record buffer.
// Every kernel returns at once when the stop flag is set, so the host can enqueue a batch of
// graph launches up to the next output time and read the records back once (look-ahead).
// Positions are double on the device as on the host (pair offsets subtracted in double and
// rounded to float, exactly as the CPU backend does).
//
// Open boundaries and damping (docs/performance.md "Open boundaries on the GPU"): the arrays
// are sized to a capacity (initial particles incl. the inactive reservoir + headroom). After
// each sort the slots hold [0, n_act) the active particles in cell order, [n_act, n_live) the
// inactive buffer reservoir (sort key ncells: after every cell, in no neighbour sum) and dead
// slots (key ncells + 1); n_act and n_live live in the Control block, and every kernel
// launches over the capacity and reads them. A step with open boundaries adds, in the graph:
//   obc state at t (inlet frame interpolated on the device) -> life cycle: classify every slot
//   (obc_classify_active / _inactive, type changes in place, keys), mark refill sites taken by
//   buffer particles that stay, create the accepted new buffer particles (one thread, in slot
//   order: deterministic, ids from a device counter) -> sort/permute as above ->
//   [absorbing strips' reduction + Flather update] -> buffer_impose -> forces ... ->
//   obc state at t + dt/2 -> predictor -> buffer_impose -> forces ->
//   corrector + damping + guards + reservoir advance.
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

#include "core/features.h"
#include "neighbour/cell_list.h"
#include "physics/absorbing_boundary.h"
#include "physics/damping.h"
#include "physics/guards.h"
#include "physics/inlet_profile.h"
#include "physics/interaction.h"
#include "physics/open_boundary.h"
#include "physics/open_boundary_setup.h"
#include "physics/physics_params.h"
#include "physics/probe.h"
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
  void download(std::vector<T>& v) const { download(v, n); }
  void download(std::vector<T>& v, std::size_t count) const {  // the first `count` entries
    v.resize(count);
    if (count) check(cudaMemcpy(v.data(), ptr, count * sizeof(T), cudaMemcpyDeviceToHost), "download");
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
  int fault;         // 0 none, 1 guard fault (kind recomputed on the host), 4 dt collapse,
                     // >= kFaultObc: open-boundary capacity (host throws, see obc_fault_text)
  Accum acc;
  // Slots after the last sort: [0, n_act) active, [n_act, n_live) inactive reservoir.
  unsigned int n_act, n_live;
  // Open boundaries (cumulative since t = 0; masses are counts x mass_fluid, exact).
  unsigned int n_cand;  // refill candidates of the life cycle in progress
  unsigned int pad2;
  unsigned long long created, removed, next_id;
  unsigned long long cnt_in[2], cnt_out[2];  // particles that became fluid / stopped being fluid
  // Absorbing open boundaries (CPU: OpenBoundaryCounters; update_absorption).
  double eta_raw[2], eta_filtered[2], du[2];
  double absorb_dt;   // the step just taken (0 before the first)
  // In-run probes (look-ahead): probe j is due at j dt_probe (tolerance 1e-9 dt_probe), the
  // driver's rule; a batch stops at the step that reaches it so that the driver can sample.
  // dt_probe = 0: no probes.
  double dt_probe, tol_probe;
  unsigned long long next_p;
  // The inlet series row r1 of the last ObcState at t (0) and at t + dt/2 (1): the hints of
  // inlet_row_weight_from (0: none yet, the binary search).
  int inlet_row[2];
};

// Faults of the life cycle (the run cannot go on; the host throws).
constexpr int kFaultObc = 16;
constexpr int kFaultCapacity = kFaultObc + 0;    // more particles than the capacity
constexpr int kFaultCandidates = kFaultObc + 1;  // more refill candidates than kMaxCandidates
constexpr int kFaultIds = kFaultObc + 2;         // 32-bit ids exhausted
constexpr unsigned int kMaxCandidates = 1u << 14;

// A buffer particle that crossed into the fluid (kObcToFluid) and its refill site.
// A life-cycle operation that fills a buffer site (physics/open_boundary.h, the lattice rule:
// obc_site_of), decided in slot order by pass 3.
enum CandidateKind : int {
  kCandRefill = 0,   // kObcToFluid: a new buffer particle at the back, x - n W
  kCandEntry = 1,    // kObcToBuffer: the fluid particle becomes buffer where it is, else returned or removed
  kCandRecycle = 2,  // kObcRemove of a buffer particle: moved to x + n W, else removed
};

struct RefillCandidate {
  std::uint32_t slot;
  int zone;
  double xn, zn;  // the site
  int kind;       // CandidateKind
};

struct StepRecord {
  double t, dt, dt_cfl;
  unsigned long long step, pairs;
  int fault;
  unsigned int bad;
};

constexpr unsigned int kNoParticle = 0xffffffffu;

// Kinematic state arrays (x, z double; v, rho_dev float).
struct Kin {
  DeviceArray<double> x, z;
  DeviceArray<float> vx, vz, rho_dev;
  void allocate(std::size_t n) {
    x.allocate(n);
    z.allocate(n);
    vx.allocate(n);
    vz.allocate(n);
    rho_dev.allocate(n);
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

// The force kernels' step statistics (max |f|^2, max mu, max c, pair count) into ctl->acc: one
// warp reduction and one atomic per warp. Every lane of the warp must call it (full mask).
__device__ inline void accumulate_step_stats(Control* ctl, float acc2, float mu, float cm, unsigned int pairs) {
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

// ---------------------------------------------------------------- kernels
// Sort key of slot a: its cell when active, ncells for the inactive reservoir, ncells + 1 for
// a dead slot (the order after the sort: active by cell, reservoir, dead).
__device__ inline std::uint32_t slot_key(std::uint32_t a, const CellGridView& G, std::uint32_t ncells,
                                         double x, double z, const Control* ctl) {
  if (a < ctl->n_act) return static_cast<std::uint32_t>(G.cell_index(x, z));
  return a < ctl->n_live ? ncells : ncells + 1;
}

__global__ void keys_kernel(std::uint32_t n, std::uint32_t ncells, const double* x, const double* z,
                            CellGridView G, std::uint32_t* keys, const Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a >= n) return;
  keys[a] = slot_key(a, G, ncells, x[a], z[a], ctl);
}

// Cell starts from sorted keys, one thread per entry c = 0 .. ncells + 1 (sorted_cell_start,
// neighbour/cell_list.h: a binary search, all cells in parallel). start[ncells] is the number of
// active particles, start[ncells + 1] active + reservoir: the threads that write them store them
// in the control block (n_act, n_live). (The loop it replaces had the slot after each run of
// empty cells write all of them: one thread wrote the ~96,000 empty cells of the air above test
// 3's water at cell reach 4, 1 ms a step; docs/performance.md "One list and the cell reach
// measured; the empty-cell starts".)
__device__ inline void write_cell_start(std::uint32_t c, std::uint32_t n, std::uint32_t ncells,
                                        const std::uint32_t* skeys, std::uint32_t* start,
                                        Control* ctl) {
  if (c > ncells + 1) return;
  const std::uint32_t s = sorted_cell_start(skeys, n, c);
  start[c] = s;
  if (c == ncells) ctl->n_act = s;
  if (c == ncells + 1) ctl->n_live = s;
}

// Threads of a launch over both the n slots and the ncells + 2 cell starts.
inline std::uint32_t slots_and_starts(std::uint32_t n, std::uint32_t ncells) {
  return n > ncells + 2 ? n : ncells + 2;
}

template <class Phys>
__global__ void permute_kernel(std::uint32_t n, std::uint32_t ncells, const std::uint32_t* order,
                               const std::uint32_t* skeys, std::uint32_t* start,
                               const double* __restrict__ x, const double* __restrict__ z,
                               const float* __restrict__ vx, const float* __restrict__ vz,
                               const float* __restrict__ rho_dev, const std::uint32_t* __restrict__ id,
                               const std::uint8_t* __restrict__ type,
                               const float* __restrict__ gx, const float* __restrict__ gz,
                               double* sx, double* sz, float* svx, float* svz, float* srho_dev,
                               std::uint32_t* sid, std::uint8_t* stype, float* sgx, float* sgz,
                               float* p, float* c, Phys ph, Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  write_cell_start(i, n, ncells, skeys, start, ctl);  // (launched over slots_and_starts threads)
  if (i >= n) return;
  const std::uint32_t j = order[i];
  sx[i] = x[j];
  sz[i] = z[j];
  svx[i] = vx[j];
  svz[i] = vz[j];
  const float r = rho_dev[j];
  srho_dev[i] = r;
  sid[i] = id[j];
  stype[i] = type[j];
  sgx[i] = gx[j];
  sgz[i] = gz[j];
  p[i] = ph.eos.pressure_from_dev(r);
  c[i] = ph.eos.sound_speed_from_dev(r);
}

__global__ void cell_start_kernel(std::uint32_t n, std::uint32_t ncells, const std::uint32_t* skeys,
                                  std::uint32_t* start, Control* ctl) {
  if (ctl->stop) return;
  write_cell_start(blockIdx.x * blockDim.x + threadIdx.x, n, ncells, skeys, start, ctl);
}

template <class Phys>
__global__ void eos_kernel(std::uint32_t n, const float* rho_dev, float* p, float* c, Phys ph,
                           const Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a >= n) return;
  p[a] = ph.eos.pressure_from_dev(rho_dev[a]);
  c[a] = ph.eos.sound_speed_from_dev(rho_dev[a]);
}

// Compact index lists of the active slots [0, n_act) after a sort (docs/performance.md
// "Compact index lists"): bnd the boundary slots (mDBC), buf the buffer slots of types 2, 3
// (buffer_impose); their lengths in count[0], count[1], which must be zero at the launch (a
// memset before it). One atomic per warp and list (ballot + popc); the entries of a warp are in
// slot order, the warps' order is not fixed. That changes no result: mdbc_kernel and
// impose_kernel compute each listed particle from the state alone (they write only the listed
// particles' entries and read only other types' densities), whichever thread runs it.
// Launched with a multiple of 32 threads per block over all n slots.
__global__ void lists_kernel(std::uint32_t n, const std::uint8_t* type, std::uint32_t* bnd,
                             std::uint32_t* buf, unsigned int* count, const Control* ctl) {
  if (ctl->stop) return;  // (the same for every thread: whole warps leave)
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  const bool live = a < n && a < ctl->n_act;
  const std::uint8_t t = live ? type[a] : static_cast<std::uint8_t>(kFluid);
  const bool is_b = live && t == kBoundary;
  const bool is_o = live && is_buffer(t);
  const unsigned int mb = __ballot_sync(0xffffffffu, is_b);
  const unsigned int mo = __ballot_sync(0xffffffffu, is_o);
  const unsigned int lane = threadIdx.x & 31u;
  unsigned int base_b = 0, base_o = 0;
  if (lane == 0) {
    if (mb) base_b = atomicAdd(&count[0], static_cast<unsigned int>(__popc(mb)));
    if (mo) base_o = atomicAdd(&count[1], static_cast<unsigned int>(__popc(mo)));
  }
  base_b = __shfl_sync(0xffffffffu, base_b, 0);
  base_o = __shfl_sync(0xffffffffu, base_o, 0);
  const unsigned int below = (1u << lane) - 1u;  // the lanes before this one
  if (is_b) bnd[base_b + static_cast<unsigned int>(__popc(mb & below))] = a;
  if (is_o) buf[base_o + static_cast<unsigned int>(__popc(mo & below))] = a;
}

// mDBC: boundary densities from the ghost nodes (reads fluid-like densities only, so writing
// the boundary entries in place is race-free), and their EOS. Over the compact list of the
// boundary slots (lists_kernel): a grid-stride loop up to its device-side length *count, so
// any grid size covers it.
template <class Phys>
__global__ void mdbc_kernel(const std::uint32_t* list, const unsigned int* count, ParticleView P,
                            CellGridView G, float* rho_dev, float* p, float* c, Phys ph,
                            const Control* ctl) {
  if (ctl->stop) return;
  const unsigned int m = *count;
  for (unsigned int i = blockIdx.x * blockDim.x + threadIdx.x; i < m; i += gridDim.x * blockDim.x) {
    const std::uint32_t a = list[i];
    if (P.type[a] != kBoundary) continue;  // (never: the list holds boundary slots only)
    const float r = mdbc_boundary_density(a, P, G, ph);
    rho_dev[a] = r;
    p[a] = ph.eos.pressure_from_dev(r);
    c[a] = ph.eos.sound_speed_from_dev(r);
  }
}

// Ghost-node gathers split over threads (CudaOptions::ghost; the benchmark profiles both
// layouts). The one-thread mdbc_kernel / impose_kernel walk the ~160 candidates of the 3x3
// cells around a ghost node in one thread each, with only a few thousand threads in flight:
// latency-bound (a chain of dependent loads per candidate). The split kernels give each listed
// particle kGhostHelpers threads, in two phases:
//  1. helper j computes the terms (ghost_node_term, the per-neighbour arithmetic of
//     ghost_node_sums, physics/interaction.h) of the candidates at positions j, j + kGhostHelpers,
//     ... of the particle's candidate sequence (the order of for_each_candidate: rows z0..z1,
//     each row's slots in order) into shared memory, zeros where the candidate is not a neighbour;
//  2. helper k < 12 adds up entry k of the sums (MdbcSums::a[0..8], b[0..2]) over the whole
//     sequence, in sequence order, and helper 12 counts the neighbours; helper 0 collects them.
// Every entry of the sums is therefore the same additions in the same order as in
// ghost_node_sums (the entries are independent; adding a zero term leaves a sum unchanged), so
// the CPU parity tests keep their bounds and the result is deterministic (summing partial sums
// per cell instead was emulated on the host at 1.5e-3 kg/m^3 from the CPU's boundary densities,
// above Cuda.ForceEvaluationMatchesCpu's 1e-3). Phase 2 used to be one thread adding all twelve
// entries, candidate by candidate: about 160 serial steps of a dozen operations each. Candidates
// beyond kGhostCap positions are computed again by each adding helper, in sequence (correct for
// any count, only slower).
constexpr int kGhostHelpers = 16;
constexpr int kGhostPB = 8;     // listed particles per block of the split kernels (128 threads)
constexpr int kGhostCap = 192;  // candidate terms per particle held in shared memory
constexpr int kGhostSums = kMdbcEntries;  // entries of MdbcSums::a and ::b
static_assert(kGhostCap % kGhostHelpers == 0, "phase 1 is unrolled over kGhostCap / kGhostHelpers");
static_assert(kGhostHelpers > kGhostSums, "phase 2 needs a helper per entry and one counting");

// The candidate sequence of for_each_candidate (neighbour/cell_list.h) around (x, z): up to
// 2 reach + 1 row ranges [begin[r], begin[r] + len[r]) of sorted slots (empty where the row is
// off the grid); the same clamping as for_each_candidate.
constexpr int kMaxRows = 2 * kMaxCellReach + 1;
struct CandidateRows {
  std::uint32_t begin[kMaxRows], len[kMaxRows];
  std::uint32_t total;
  // slot index of position pos < total (unrolled: constant indices keep the ranges in registers)
  __device__ std::uint32_t at(std::uint32_t pos) const {
#pragma unroll
    for (int r = 0; r < kMaxRows - 1; ++r) {
      if (pos < len[r]) return begin[r] + pos;
      pos -= len[r];
    }
    return begin[kMaxRows - 1] + pos;
  }
};

__device__ inline CandidateRows candidate_rows(const CellGridView& G, double x, double z) {
  int cx, cz, x0, x1, z0, z1;
  G.cell_of(x, z, cx, cz);
  G.stencil_columns(cx, x0, x1);
  G.stencil_rows(cz, z0, z1);
  CandidateRows c;
  c.total = 0;
#pragma unroll
  for (int r = 0; r < kMaxRows; ++r) {
    const int row = z0 + r;
    c.begin[r] = 0;
    c.len[r] = 0;
    if (row <= z1) {
      c.begin[r] = G.cell_start[row * G.ncx + x0];
      c.len[r] = G.cell_start[row * G.ncx + x1 + 1] - c.begin[r];
    }
    c.total += c.len[r];
  }
  return c;
}

// Terms of the kPB particles of a block (plain arrays: no initialisers in shared memory), then
// their sums.
enum GhostValue { kVol, kDev, kDx, kDz, kW, kGwx, kGwz, kGhostValues };
template <int kPB>
struct GhostTerms {
  // (+1: phase 2's helpers in one warp read different rows: a row stride of 8 banks mod 32)
  float v[kGhostValues][kGhostCap + 1][kPB];
  std::uint8_t ok[kGhostCap][kPB];
  float sum[kGhostSums][kPB];
  int n[kPB];
};

// The shared-memory rows of entry k's weight and factor (mdbc_entry_weight / _factor, mdbc.h;
// factor -1: none).
__device__ inline int ghost_sum_weight(int k) { return kW + mdbc_entry_weight(k); }
__device__ inline int ghost_sum_factor(int k) {
  constexpr int rows[3] = {kDx, kDz, kDev};
  const int f = mdbc_entry_factor(k);
  return f < 0 ? -1 : rows[f];
}
__device__ inline float ghost_term_value(const GhostTerm& t, int i) {
  switch (i) {
    case kVol: return t.vol;
    case kDev: return t.dev;
    case kDx: return t.dx;
    case kDz: return t.dz;
    case kW: return t.w;
    case kGwx: return t.gwx;
    default: return t.gwz;
  }
}

// The split gather of one listed particle (slot l of the block; helper j): every thread of the
// block calls it (it holds barriers); on = the particle exists. Returns the sums in helper 0
// (empty sums elsewhere). accept: the type filter of mdbc_ghost_sums / buffer_ghost_sums.
template <int kPB, class Phys, class Accept>
__device__ inline MdbcSums split_ghost_sums(GhostTerms<kPB>& sh, bool on, double xg, double zg,
                                            const ParticleView& P, const CellGridView& G,
                                            const Phys& ph, Accept accept, int j, int l) {
  CandidateRows c;
  c.total = 0;
  if (on) c = candidate_rows(G, xg, zg);
  const std::uint32_t held = c.total < kGhostCap ? c.total : kGhostCap;
  // phase 1 (unrolled, so the candidates' loads overlap)
#pragma unroll
  for (int q = 0; q < kGhostCap / kGhostHelpers; ++q) {
    const std::uint32_t pos = j + q * kGhostHelpers;
    if (pos < held) {
      GhostTerm t{0.f, 0.f, 0.f, 0.f, 0.f, 0.f, 0.f};  // (written only where ok)
      const bool ok = ghost_node_term(xg, zg, G.slot(c.at(pos)), P, ph, accept, t);
      sh.ok[pos][l] = ok ? 1 : 0;
      sh.v[kVol][pos][l] = t.vol;
      sh.v[kDev][pos][l] = t.dev;
      sh.v[kDx][pos][l] = t.dx;
      sh.v[kDz][pos][l] = t.dz;
      sh.v[kW][pos][l] = t.w;
      sh.v[kGwx][pos][l] = t.gwx;
      sh.v[kGwz][pos][l] = t.gwz;
    }
  }
  __syncthreads();
  // phase 2: one entry of the sums per helper, in sequence order
  if (j < kGhostSums) {
    const int wi = ghost_sum_weight(j), fi = ghost_sum_factor(j);
    const int fr = fi < 0 ? kVol : fi;  // a row to read (ignored where there is no factor)
    float acc = 0.f;
    for (std::uint32_t pos = 0; pos < held; ++pos) {
      const float vp = sh.v[kVol][pos][l] * sh.v[wi][pos][l];
      const float f = fi < 0 ? 1.f : sh.v[fr][pos][l];
      acc += f * vp;  // (1 * vp is exact: the sum of MdbcSums::add for the entries without a factor)
    }
    for (std::uint32_t pos = held; pos < c.total; ++pos) {
      GhostTerm t;
      if (!ghost_node_term(xg, zg, G.slot(c.at(pos)), P, ph, accept, t)) continue;
      const float vp = t.vol * ghost_term_value(t, wi);
      acc += (fi < 0 ? 1.f : ghost_term_value(t, fi)) * vp;
    }
    sh.sum[j][l] = acc;
  } else if (j == kGhostSums) {
    int n = 0;
    for (std::uint32_t pos = 0; pos < held; ++pos) n += sh.ok[pos][l];
    for (std::uint32_t pos = held; pos < c.total; ++pos) {
      GhostTerm t;
      if (ghost_node_term(xg, zg, G.slot(c.at(pos)), P, ph, accept, t)) ++n;
    }
    sh.n[l] = n;
  }
  __syncthreads();
  MdbcSums s;
  if (j != 0 || !on) return s;
  for (int k = 0; k < 9; ++k) s.a[k] = sh.sum[k][l];
  for (int k = 0; k < 3; ++k) s.b[k] = sh.sum[9 + k][l];
  s.n = sh.n[l];
  return s;
}

// The type filters of mdbc_ghost_sums (physics/interaction.h) and buffer_ghost_sums
// (physics/open_boundary.h).
struct AcceptFluidLike {
  __device__ bool operator()(std::uint8_t t) const { return is_fluid_like(t); }
};
struct AcceptFluid {
  __device__ bool operator()(std::uint8_t t) const { return t == kFluid; }
};

// mdbc_kernel with the split gather (above): blocks of kGhostHelpers kPB threads over chunks
// of kPB list entries, a grid-stride loop up to *count (the same bound for the whole block, as
// the barriers need). Helper 0 writes rho_dev, p, c as mdbc_kernel (mdbc_density_from_sums, the
// tail of mdbc_boundary_density) at the ghost node of mdbc_ghost_sums.
template <class Phys, int kPB>
__global__ void __launch_bounds__(kGhostHelpers * kPB) mdbc_split_kernel(const std::uint32_t* list,
                                                                         const unsigned int* count,
                                                                         ParticleView P, CellGridView G,
                                                                         float* rho_dev, float* p, float* c,
                                                                         Phys ph, const Control* ctl) {
  if (ctl->stop) return;
  __shared__ GhostTerms<kPB> sh;
  const unsigned int m = *count;
  const int j = threadIdx.x / kPB, l = threadIdx.x % kPB;
  for (unsigned int base = blockIdx.x * kPB; base < m; base += gridDim.x * kPB) {
    const unsigned int i = base + l;
    const std::uint32_t a = i < m ? list[i] : kNoParticle;
    const bool on = a != kNoParticle && P.type[a] == kBoundary;  // (always, for i < m)
    const double xg = on ? P.x[a] + P.gx[a] : 0.0, zg = on ? P.z[a] + P.gz[a] : 0.0;
    const MdbcSums s = split_ghost_sums(sh, on, xg, zg, P, G, ph, AcceptFluidLike{}, j, l);
    if (j == 0 && on) {
      const float r = mdbc_density_from_sums(a, s, P, ph);
      rho_dev[a] = r;
      p[a] = ph.eos.pressure_from_dev(r);
      c[a] = ph.eos.sound_speed_from_dev(r);
    }
    __syncthreads();  // (the terms are reused by the next chunk)
  }
}

// The force gathers' packed neighbour records (CudaOptions::packed): slot i's (x, z) and
// (vx, vz, rho - rho0, type), copied after the last write before a gather (buffer impose, mDBC).
__global__ void pack_kernel(std::uint32_t n, ParticleView P, NeighbourPos* pos, NeighbourState* nb,
                            const Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) pack_neighbour(P, i, pos, nb);
}

// The gather (Eqs. 5, 8, 9, 10) and the step's reductions (warp shuffles, one atomic per warp).
// obc: open boundaries on, so buffer particles (types 2, 3) get no forces (imposed motion; their
// sound speed still enters max c, as on the CPU); off: they are ordinary fluid.
template <class Phys>
__global__ void __launch_bounds__(128) interaction_kernel(std::uint32_t n, ParticleView P,
                                                          CellGridView G, Phys ph, float* ax,
                                                          float* az, float* drho, bool obc,
                                                          Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  float acc2 = 0.f, mu = 0.f, cm = 0.f;
  std::uint32_t pairs = 0;
  if (a < n && a < ctl->n_act) {
    const std::uint8_t ta = P.type[a];
    if (obc && ta != kFluid && ta != kBoundary) {
      ax[a] = 0.f;
      az[a] = 0.f;
      drho[a] = 0.f;
      cm = P.c[a];
    } else if (ta == kBoundary) {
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
  accumulate_step_stats(ctl, acc2, mu, cm, pairs);
}

// Row-split gather: a block of kRows kPB threads handles kPB particles; thread group r =
// 0 .. kRows - 1 gathers row cz - reach + r of the particle's (2 reach + 1)^2 cell stencil
// (kRows = 2 reach + 1), through a one-row view of the grid (ncz = 1, cell_start moved to that
// row: the view's stencil is that row's 2 reach + 1 cells), with the very same interact_fluid /
// interact_boundary_dbc (gravity left out of the partial sums and added once). The partial sums
// are added in shared memory, in row order. kRows times the threads of the plain gather: for
// sizes that do not fill the GPU with one thread per particle. One instantiation per row count
// (a loop over the rows inside one thread spilled registers under the 56-register bound).
__device__ inline CellGridView one_row(const CellGridView& G, int row) {
  CellGridView g = G;
  g.ncz = 1;
  g.cell_start = G.cell_start + static_cast<std::size_t>(row) * G.ncx;
  return g;
}

// WCF_SPLIT_MIN_BLOCKS: minimum resident blocks per SM for the 3-row split gather, 6 by default
// (192 threads each: at most 56 registers). Left to itself the compiler gave the paper's physics
// (Morris, Fourtakas, mDBC) 60 registers once the density became rho - rho0 (5 blocks per SM,
// about 10 % slower, docs/performance.md); with the bound it fits 56 with no spill (`nvcc
// -Xptxas -v`), and so do the other seven instantiations. A build switch for benchmarking register
// limits (7 was tried: 40 registers, 44 B spill, slower). The wider splits keep the same bound:
// as many blocks as fit WCF_SPLIT_MIN_BLOCKS x 192 threads per SM.
#ifndef WCF_SPLIT_MIN_BLOCKS
#define WCF_SPLIT_MIN_BLOCKS 6
#endif
constexpr int split_min_blocks(int threads) { return WCF_SPLIT_MIN_BLOCKS * 192 / threads; }
template <class Phys, int kPB, int kRows>
__global__ void __launch_bounds__(kRows * kPB, split_min_blocks(kRows * kPB))
    interaction_split_kernel(std::uint32_t n_cap, ParticleView P, CellGridView G, Phys ph, float* ax,
                             float* az, float* drho, bool obc, Control* ctl) {
  static_assert(kPB % 32 == 0, "whole warps per row group");
  static_assert(kRows % 2 == 1, "rows cz - reach .. cz + reach");
  constexpr int kReach = (kRows - 1) / 2;
  if (ctl->stop) return;
  const std::uint32_t n = n_cap < ctl->n_act ? n_cap : ctl->n_act;
  __shared__ float s_ax[kRows][kPB], s_az[kRows][kPB], s_dr[kRows][kPB], s_mu[kRows][kPB];
  __shared__ std::uint32_t s_pairs[kRows][kPB];
  const int r = threadIdx.x / kPB, l = threadIdx.x % kPB;
  const std::uint32_t a = blockIdx.x * kPB + l;
  InteractionResult res;
  const bool imposed = a < n && obc && P.type[a] != kFluid && P.type[a] != kBoundary;
  if (a < n && !imposed) {
    int cx, cz;
    G.cell_of(P.x[a], P.z[a], cx, cz);
    const int row = cz - kReach + r;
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
    float d = s_dr[0][l], fx = s_ax[0][l], fz = s_az[0][l];
    pairs = s_pairs[0][l];
    mu = s_mu[0][l];
#pragma unroll
    for (int k = 1; k < kRows; ++k) {  // row order: ((row 0 + row 1) + row 2) + ...
      d += s_dr[k][l];
      fx += s_ax[k][l];
      fz += s_az[k][l];
      pairs += s_pairs[k][l];
      mu = fmaxf(mu, s_mu[k][l]);
    }
    if (imposed) {
      ax[a] = 0.f;
      az[a] = 0.f;
      drho[a] = 0.f;
      mu = 0.f;
      cm = P.c[a];
    } else if (P.type[a] == kBoundary) {
      ax[a] = 0.f;
      az[a] = 0.f;
      drho[a] = Phys::boundary == BoundaryKind::dbc ? d : 0.f;
      mu = 0.f;
    } else {
      fz -= ph.gravity;
      ax[a] = fx;
      az[a] = fz;
      drho[a] = d;
      acc2 = __fadd_rn(__fmul_rn(fx, fx), __fmul_rn(fz, fz));
      cm = P.c[a];
    }
  }
  accumulate_step_stats(ctl, acc2, mu, cm, pairs);
}

// Particles per block of the row-split gather: 64 at 3 rows (192 threads), 32 at 5 (160) and 9
// (288).
template <int kRows>
constexpr int split_pb() { return kRows == 3 ? 64 : 32; }
// Below this many particles the row-split gather is used by default at cell reach 1 and 2
// (docs/performance.md). At reach 4 the plain gather is the default: the 9-row split measured
// slower on an H100 (test 3: 84.8 against 81.8 us; the 1.13 M tank: 902 against 625 us).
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
  const float *vx, *vz, *rho_dev;
};
struct CurView {
  double *x, *z;
  float *vx, *vz, *rho_dev;
};

// Predictor (physics/symplectic.h) into the current arrays; moves the sorted static fields
// into place; EOS of the new densities (the corrector reuses the cell list of t^n).
template <class Phys>
__global__ void predictor_kernel(std::uint32_t n, SavedView S, CurView C,
                                 const std::uint32_t* tid, const std::uint8_t* ttype,
                                 const float* tgx, const float* tgz, std::uint32_t* id,
                                 std::uint8_t* type, float* gx, float* gz, const float* ax,
                                 const float* az, const float* drho, float* p, float* c, Phys ph,
                                 const Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a >= n) return;
  const double dt = ctl->dt;
  const std::uint8_t t = ttype[a];
  id[a] = tid[a];
  type[a] = t;
  gx[a] = tgx[a];
  gz[a] = tgz[a];
  if (a >= ctl->n_act) {  // reservoir (moved in the corrector) and dead slots: copied
    C.x[a] = S.x[a];
    C.z[a] = S.z[a];
    C.vx[a] = S.vx[a];
    C.vz[a] = S.vz[a];
    C.rho_dev[a] = S.rho_dev[a];
    return;
  }
  float rho_dev;
  double x, z;
  if (t == kBoundary) {
    x = S.x[a];
    z = S.z[a];
    C.vx[a] = 0.f;
    C.vz[a] = 0.f;
    if constexpr (Phys::boundary == BoundaryKind::dbc)
      rho_dev = mdbc_clamp(symplectic_predictor_dev(S.rho_dev[a], drho[a], dt));
    else
      rho_dev = S.rho_dev[a];
  } else {
    const KinematicState s0{S.x[a], S.z[a], S.vx[a], S.vz[a], S.rho_dev[a]};
    const KinematicState s = symplectic_predictor(s0, ax[a], az[a], drho[a], dt);
    x = s.x;
    z = s.z;
    C.vx[a] = s.vx;
    C.vz[a] = s.vz;
    rho_dev = s.rho_dev;
  }
  C.x[a] = x;
  C.z[a] = z;
  C.rho_dev[a] = rho_dev;
  p[a] = ph.eos.pressure_from_dev(rho_dev);
  c[a] = ph.eos.sound_speed_from_dev(rho_dev);
}

// Damping zone of the step (physics/damping.h), off when !on.
struct DampingParams {
  DampingZone zone;
  bool on = false;
};

// Corrector (physics/symplectic.h), the damping zone (Eqs. 31-32, fluid only, after the
// corrector as on the CPU) and the guards (physics/guards.h) of the active particles; the
// inactive reservoir advances with the imposed velocity (u, w) at t + dt/2 (st_mid; obc only).
template <class Phys>
__global__ void corrector_kernel(std::uint32_t n, SavedView S, CurView C, const std::uint8_t* type,
                                 const float* ax, const float* az, const float* drho,
                                 GuardLimits lim, Phys ph, DampingParams damp,
                                 const ObcState* st_mid, Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a >= n) return;
  const double dt = ctl->dt;
  const std::uint8_t t = type[a];
  if (a >= ctl->n_act) {
    if (st_mid && a < ctl->n_live) {  // CPU advance_inactive: (x, z) += dt (u, w)(x, z; t + dt/2)
      const double x0 = S.x[a], z0 = S.z[a];
      const int k = zone_of_type(t);
      const float u = zone_velocity(*st_mid, k, x0, z0);
      const float w = zone_vertical_velocity(*st_mid, k, z0);
      C.x[a] = __dadd_rn(x0, __dmul_rn(dt, static_cast<double>(u)));
      C.z[a] = __dadd_rn(z0, __dmul_rn(dt, static_cast<double>(w)));
    }
    return;
  }
  double x, z;
  float vx, vz, rho_dev;
  if (t == kBoundary) {
    x = C.x[a];
    z = C.z[a];
    vx = 0.f;
    vz = 0.f;
    rho_dev = C.rho_dev[a];
    if constexpr (Phys::boundary == BoundaryKind::dbc) {
      rho_dev = mdbc_clamp(symplectic_corrector_dev(ph.rho0, S.rho_dev[a], drho[a], rho_dev, dt));
      C.rho_dev[a] = rho_dev;
    }
  } else {
    const KinematicState s0{S.x[a], S.z[a], S.vx[a], S.vz[a], S.rho_dev[a]};
    const KinematicState s = symplectic_corrector(s0, ax[a], az[a], drho[a], ph.rho0, C.rho_dev[a], dt);
    x = s.x;
    z = s.z;
    vx = s.vx;
    vz = s.vz;
    rho_dev = s.rho_dev;
    if (damp.on && t == kFluid) apply_damping(damp.zone, x, dt, vx, vz);
    C.x[a] = x;
    C.z[a] = z;
    C.vx[a] = vx;
    C.vz[a] = vz;
    C.rho_dev[a] = rho_dev;
  }
  if (check_particle(lim, t, x, z, vx, vz, rho_dev) != Fault::none) atomicMin(&ctl->bad, a);
}

// End of a step: advance t and the counter, write the record, decide whether to stop.
// The output rule is the driver's (app/simulation.cpp), in the same double operations
// (no FMA contraction).
__global__ void finish_kernel(Control* ctl, StepRecord* rec) {
  if (ctl->stop) return;
  const double t = __dadd_rn(ctl->t, ctl->dt);
  ctl->t = t;
  ctl->step += 1;
  ctl->absorb_dt = ctl->dt;  // the low pass of the next level measurement spans this step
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
    if (ctl->dt_probe > 0.0) {  // the driver's probe rule (app/simulation.cpp), same operations
      const double due_p = __dsub_rn(__dmul_rn(static_cast<double>(ctl->next_p), ctl->dt_probe), ctl->tol_probe);
      if (t >= due_p) {
        ctl->next_p = static_cast<unsigned long long>(floor(__ddiv_rn(__dadd_rn(t, ctl->tol_probe), ctl->dt_probe))) + 1ull;
        stop = true;
      }
    }
    if (!(t < ctl->t_stop)) stop = true;
    if (ctl->step >= ctl->max_step) stop = true;
  }
  if (stop) ctl->stop = 1;
}

// ---------------------------------------------------------------- open boundaries
// Everything the open-boundary kernels need that does not change during the run (device
// pointers for the inlet series and the current table).
struct ObcParams {
  BufferZone zone[2];
  bool has_inlet = false;
  InletSeriesView series;  // device memory
  ProfileTable current;    // device memory
  float still_water_level = 0, outlet_level = 0, det_min = 0, dev_min = 0, dev_max = 0;  // [rho_min, rho_max] - rho0
  double refill_r = 0;     // kObcRefillGap * dp
  std::uint32_t ncells = 0;
  // absorbing open boundaries (CPU setup_absorption / update_absorption)
  bool absorb[2] = {false, false};
  AbsorbingStrip strip[2];
  double h0[2] = {0, 0};
  double dp = 0, gravity = 0, depth = 0, tau[2] = {0, 0}, outlet_target = 0;
  int inlet_w_continuity = 0;  // the inlet buffer's vz rule (ObcState)
};

// ObcState at t (mid = 0) or t + dt/2 (mid = 1), with the absorbing corrections now in the
// control block: one block; thread 0 the scalar fields, every thread some values of the
// inlet frame (physics/inlet_profile.h inlet_frame_value, the host frame_at's function).
// The series rows are found once, by thread 0, from the last evaluation's row (the binary
// search of every thread was most of the kernel's ~9 us: 14 dependent loads at 8,850 rows).
__global__ void obc_state_kernel(ObcParams O, int mid, ObcState* st, Control* ctl) {
  if (ctl->stop) return;
  const double t = mid ? __dadd_rn(ctl->t, __dmul_rn(0.5, ctl->dt)) : ctl->t;  // CPU t_ + 0.5 dt
  __shared__ InletRowWeight s_rw;
  if (threadIdx.x == 0) {
    obc_state_fields(O.zone[0], O.zone[1], O.outlet_level, O.current, O.det_min, O.dev_min,
                     O.dev_max, static_cast<float>(ctl->du[0]), static_cast<float>(ctl->du[1]),
                     O.inlet_w_continuity, *st);
    if (O.has_inlet) {
      inlet_frame_header(O.series, st->inlet);
      s_rw = inlet_row_weight_from(O.series.t, O.series.n_rows, t, ctl->inlet_row[mid]);
      ctl->inlet_row[mid] = s_rw.r1;
    } else {
      still_water_frame(O.still_water_level, st->inlet);
    }
  }
  if (!O.has_inlet) return;
  __syncthreads();
  const InletRowWeight rw = s_rw;
  const int nv = inlet_frame_n_values(O.series);
  for (int k = threadIdx.x; k < nv; k += blockDim.x) inlet_frame_value(O.series, rw, k, st->inlet);
}

// Life cycle, pass 1 (CPU open_boundary_life_cycle): every live slot classified at t^n on the
// state of the last step; type changes in place; counters; sort keys of the coming sort; every
// operation that fills a buffer site (obc_site_of: refill, entry, recycling) listed as a
// candidate (in any order: pass 3 sorts them and decides them in slot order, as the CPU loop).
template <class Phys>
__global__ void obc_classify_kernel(std::uint32_t n, ObcParams O, const ObcState* st, CellGridView G,
                                    double* x, const double* z, float* vx, float* vz, float* rho_dev,
                                    std::uint8_t* type, std::uint8_t* act, std::uint32_t* keys,
                                    RefillCandidate* cand, Phys ph, Control* ctl) {
  if (ctl->stop) return;
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a >= n) return;
  const std::uint32_t n_act = ctl->n_act, n_live = ctl->n_live, ncells = O.ncells;
  if (a >= n_live) {
    act[a] = kObcKeep;
    keys[a] = ncells + 1;
    return;
  }
  const double xa = x[a], za = z[a];
  const std::uint8_t t = type[a];
  std::uint32_t key = ncells;
  ObcDecision d;
  if (a < n_act) {
    d = obc_classify_active(*st, t, xa, za);
    const int k = d.zone;
    key = static_cast<std::uint32_t>(G.cell_index(xa, za));
    switch (d.action) {
      case kObcToFluid: {
        type[a] = kFluid;
        atomicAdd(&ctl->cnt_in[k], 1ull);
        double xs = 0, zs = 0;
        obc_site_of(*st, t, d, xa, za, xs, zs);
        const unsigned int i = atomicAdd(&ctl->n_cand, 1u);
        if (i < kMaxCandidates) cand[i] = RefillCandidate{a, k, xs, zs, kCandRefill};
        break;
      }
      case kObcToBuffer: {  // mass out unless pass 3 returns it into the fluid; the type is decided there
        atomicAdd(&ctl->cnt_out[k], 1ull);
        double xs = 0, zs = 0;
        obc_site_of(*st, t, d, xa, za, xs, zs);
        const unsigned int i = atomicAdd(&ctl->n_cand, 1u);
        if (i < kMaxCandidates) cand[i] = RefillCandidate{a, k, xs, zs, kCandEntry};
        break;
      }
      case kObcRemove: {
        double xs = 0, zs = 0;
        if (obc_site_of(*st, t, d, xa, za, xs, zs)) {  // a buffer particle that may recycle
          const unsigned int i = atomicAdd(&ctl->n_cand, 1u);
          if (i < kMaxCandidates) cand[i] = RefillCandidate{a, k, xs, zs, kCandRecycle};
          break;  // (its key is decided by pass 3)
        }
        if (t == kFluid) atomicAdd(&ctl->cnt_out[k], 1ull);
        atomicAdd(&ctl->removed, 1ull);
        key = ncells + 1;
        break;
      }
      case kObcDeactivate:
        key = ncells;
        break;
      default:
        break;
    }
  } else {
    d = obc_classify_inactive(*st, t, xa, za);
    if (d.action == kObcWrap) {
      x[a] = obc_wrapped_x(st->zone[d.zone], xa);
    } else if (d.action == kObcActivate) {
      vx[a] = zone_velocity(*st, d.zone, xa, za);
      vz[a] = 0.f;
      rho_dev[a] = hydrostatic_density_dev(ph.eos, ph.rho0, ph.gravity, zone_surface(*st, d.zone, xa),
                                   static_cast<float>(za));
      key = static_cast<std::uint32_t>(G.cell_index(xa, za));
    }
  }
  act[a] = d.action;
  keys[a] = key;
}

// Life cycle, pass 2: a buffer particle that stays one through this pass (active and kept or
// deactivated, inactive, activated) marks every candidate site of its zone within
// kObcRefillGap dp as taken.
__global__ void obc_blocked_kernel(std::uint32_t n, ObcParams O, const double* x, const double* z,
                                   const std::uint8_t* type, const std::uint8_t* act,
                                   const RefillCandidate* cand, int* blocked, const Control* ctl) {
  if (ctl->stop) return;
  const unsigned int nc = ctl->n_cand < kMaxCandidates ? ctl->n_cand : kMaxCandidates;
  if (nc == 0) return;
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  if (a >= n || a >= ctl->n_live) return;
  const std::uint8_t t = type[a];
  const bool stayer = a < ctl->n_act
                          ? ((act[a] == kObcKeep || act[a] == kObcDeactivate) && is_buffer(t))
                          : true;
  if (!stayer) return;
  const int k = zone_of_type(t);
  const double xa = x[a], za = z[a];
  for (unsigned int j = 0; j < nc; ++j)
    if (cand[j].zone == k && obc_site_taken(xa - cand[j].xn, za - cand[j].zn, O.refill_r))
      blocked[j] = 1;
}

// Life cycle, pass 3 (one thread): the candidates in slot order (the CPU's loop order), each
// accepted where its site is free (not taken by a stayer, pass 2, nor by a site accepted before
// it): a refill gets a new buffer particle in the next free slot (active below the imposed
// surface, else inactive), its id from the device counter; an entry becomes a buffer particle
// with the imposed velocity (rejected: returned into the fluid where the imposed flow enters it,
// obc_entry_return, else removed); a recycled buffer particle moves to its site
// (active below the imposed surface, else inactive; rejected: removed). Removal and
// deactivation are sort keys (ncells + 1, ncells).
__global__ void obc_create_kernel(std::uint32_t cap, ObcParams O, const ObcState* st, CellGridView G,
                                  double* x, double* z, float* vx, float* vz, float* rho_dev,
                                  std::uint32_t* id, std::uint8_t* type, float* gx, float* gz,
                                  std::uint32_t* keys, RefillCandidate* cand, int* blocked,
                                  Control* ctl) {
  if (ctl->stop) return;
  const unsigned int nc = ctl->n_cand;
  if (nc == 0) return;
  if (nc > kMaxCandidates) {
    ctl->fault = kFaultCandidates;
    ctl->stop = 1;
    return;
  }
  for (unsigned int i = 1; i < nc; ++i) {  // insertion sort by slot (few candidates a step)
    const RefillCandidate c = cand[i];
    const int b = blocked[i];
    unsigned int j = i;
    for (; j > 0 && cand[j - 1].slot > c.slot; --j) {
      cand[j] = cand[j - 1];
      blocked[j] = blocked[j - 1];
    }
    cand[j] = c;
    blocked[j] = b;
  }
  const std::uint32_t ncells = O.ncells;
  std::uint32_t s = ctl->n_live;
  for (unsigned int j = 0; j < nc; ++j) {
    const RefillCandidate c = cand[j];
    bool free = blocked[j] == 0;
    for (unsigned int i = 0; free && i < j; ++i)
      if (blocked[i] == 2 && cand[i].zone == c.zone &&
          obc_site_taken(cand[i].xn - c.xn, cand[i].zn - c.zn, O.refill_r))
        free = false;
    const bool below = c.zn < zone_surface(*st, c.zone, c.xn);
    if (c.kind == kCandEntry) {
      double xb = 0;
      float vb = 0.f;
      if (free) {
        type[c.slot] = type_of_zone(c.zone);
        vx[c.slot] = zone_velocity(*st, c.zone, x[c.slot], z[c.slot]);
        vz[c.slot] = 0.f;
        blocked[j] = 2;
      } else if (obc_entry_return(*st, c.zone, x[c.slot], z[c.slot], xb, vb)) {
        x[c.slot] = xb;  // returned into the fluid: not mass out after all
        vx[c.slot] = vb;
        keys[c.slot] = static_cast<std::uint32_t>(G.cell_index(xb, z[c.slot]));
        ctl->cnt_out[c.zone] -= 1ull;
      } else {
        keys[c.slot] = ncells + 1;
        ctl->removed += 1;
      }
      continue;
    }
    if (c.kind == kCandRecycle) {
      if (free) {
        x[c.slot] = c.xn;
        keys[c.slot] = below ? static_cast<std::uint32_t>(G.cell_index(c.xn, c.zn)) : ncells;
        blocked[j] = 2;
      } else {
        keys[c.slot] = ncells + 1;
        ctl->removed += 1;
      }
      continue;
    }
    if (!free) continue;  // refill onto a taken site: none
    if (s >= cap) {
      ctl->fault = kFaultCapacity;
      ctl->stop = 1;
      return;
    }
    if (ctl->next_id > 0xffffffffull) {
      ctl->fault = kFaultIds;
      ctl->stop = 1;
      return;
    }
    id[s] = static_cast<std::uint32_t>(ctl->next_id++);
    type[s] = type_of_zone(c.zone);
    x[s] = c.xn;
    z[s] = c.zn;
    vx[s] = zone_velocity(*st, c.zone, c.xn, c.zn);
    vz[s] = 0.f;
    rho_dev[s] = rho_dev[c.slot];
    gx[s] = 0.f;
    gz[s] = 0.f;
    keys[s] = below ? static_cast<std::uint32_t>(G.cell_index(c.xn, c.zn)) : ncells;
    blocked[j] = 2;
    ++s;
    ctl->created += 1;
  }
  for (unsigned int j = 0; j < nc; ++j) blocked[j] = 0;
  ctl->n_cand = 0;
}

// Absorbing strips: weight sums over the active fluid particles, deterministic (a fixed
// shared-memory tree per block, one partial per block; absorb_kernel adds the partials in a
// fixed order), so runs repeat bit for bit.
constexpr int kStripBlock = 256;

// The two sums w0, w1 of one block of kStripBlock threads, by a shared-memory tree in a fixed
// order (bit-reproducible), left in s0[0] and s1[0] for every thread after the last barrier.
__device__ inline void block_sum2(double* s0, double* s1, double w0, double w1) {
  s0[threadIdx.x] = w0;
  s1[threadIdx.x] = w1;
  __syncthreads();
  for (int o = kStripBlock / 2; o > 0; o >>= 1) {
    if (threadIdx.x < o) {
      s0[threadIdx.x] += s0[threadIdx.x + o];
      s1[threadIdx.x] += s1[threadIdx.x + o];
    }
    __syncthreads();
  }
}

__global__ void __launch_bounds__(kStripBlock) strip_kernel(std::uint32_t n, ObcParams O,
                                                            const double* x, const std::uint8_t* type,
                                                            double2* part, const Control* ctl) {
  if (ctl->stop) return;
  __shared__ double s0[kStripBlock], s1[kStripBlock];
  const std::uint32_t a = blockIdx.x * blockDim.x + threadIdx.x;
  double w0 = 0, w1 = 0;
  if (a < n && a < ctl->n_act && type[a] == kFluid) {
    w0 = strip_weight(O.strip[0], x[a]);
    w1 = strip_weight(O.strip[1], x[a]);
  }
  block_sum2(s0, s1, w0, w1);
  if (threadIdx.x == 0) part[blockIdx.x] = make_double2(s0[0], s1[0]);
}

// Levels, low pass and Flather corrections of the step (CPU update_absorption), written into
// the control block and into the ObcState at t^n (used by both force evaluations). One block:
// the partials of strip_kernel summed in a fixed order.
__global__ void __launch_bounds__(kStripBlock) absorb_kernel(ObcParams O, const double2* part,
                                                             unsigned int nparts, ObcState* st,
                                                             Control* ctl) {
  if (ctl->stop) return;
  __shared__ double s0[kStripBlock], s1[kStripBlock];
  double w0 = 0, w1 = 0;
  for (unsigned int i = threadIdx.x; i < nparts; i += kStripBlock) {
    w0 += part[i].x;
    w1 += part[i].y;
  }
  block_sum2(s0, s1, w0, w1);
  if (threadIdx.x != 0) return;
  const double wsum[2] = {s0[0], s1[0]};
  const double target[2] = {O.has_inlet ? inlet_target_level(st->inlet, O.depth) : 0.0,
                            O.has_inlet ? outlet_target_level(st->inlet, O.depth, O.outlet_target)
                                        : O.outlet_target};
  for (int k = 0; k < 2; ++k) {
    if (!O.absorb[k]) continue;
    const double h = strip_column_height(wsum[k], O.dp);
    const double raw = (h - O.h0[k]) - target[k];  // eta = H - H(0), as the CPU
    ctl->eta_raw[k] = raw;
    ctl->eta_filtered[k] = low_pass(ctl->eta_filtered[k], raw, ctl->absorb_dt, O.tau[k]);
    ctl->du[k] = flather_correction(st->zone[k].normal, O.gravity, O.depth, ctl->eta_filtered[k], 0.0);
  }
  st->absorb_du[0] = static_cast<float>(ctl->du[0]);
  st->absorb_du[1] = static_cast<float>(ctl->du[1]);
}

// Imposed velocity and extrapolated density of the active buffer particles (buffer_impose;
// reads fluid densities only, so writing the buffer entries in place is race-free), their EOS;
// in the corrector also the state at t^n (vx0 != nullptr), as the CPU does. Over the compact
// list of the buffer slots (lists_kernel), a grid-stride loop up to *count as mdbc_kernel.
template <class Phys>
__global__ void impose_kernel(const std::uint32_t* list, const unsigned int* count, ParticleView P,
                              CellGridView G, const ObcState* st, Phys ph, float* vx, float* vz,
                              float* rho_dev, float* p, float* c, float* vx0, float* vz0, float* dev0,
                              const Control* ctl) {
  if (ctl->stop) return;
  const unsigned int m = *count;
  for (unsigned int i = blockIdx.x * blockDim.x + threadIdx.x; i < m; i += gridDim.x * blockDim.x) {
    const std::uint32_t a = list[i];
    const std::uint8_t t = P.type[a];
    if (!is_buffer(t)) continue;  // (never: the list holds buffer slots only)
    const BufferImposed r = buffer_impose(a, *st, P, G, ph);
    vx[a] = r.vx;
    vz[a] = r.vz;
    rho_dev[a] = r.rho_dev;
    p[a] = ph.eos.pressure_from_dev(r.rho_dev);
    c[a] = ph.eos.sound_speed_from_dev(r.rho_dev);
    if (vx0) {
      vx0[a] = r.vx;
      vz0[a] = r.vz;
      dev0[a] = r.rho_dev;
    }
  }
}


// impose_kernel with the split gather (mdbc_split_kernel's layout) at the ghost node of
// buffer_density_unclamped (buffer_ghost_x(x_a), z_a) with buffer_ghost_sums' filter; helper 0
// writes what impose_kernel writes.
template <class Phys, int kPB>
__global__ void __launch_bounds__(kGhostHelpers * kPB) impose_split_kernel(
    const std::uint32_t* list, const unsigned int* count, ParticleView P, CellGridView G,
    const ObcState* st, Phys ph, float* vx, float* vz, float* rho_dev, float* p, float* c, float* vx0,
    float* vz0, float* dev0, const Control* ctl) {
  if (ctl->stop) return;
  __shared__ GhostTerms<kPB> sh;
  const ObcState& S = *st;
  const unsigned int m = *count;
  const int j = threadIdx.x / kPB, l = threadIdx.x % kPB;
  for (unsigned int base = blockIdx.x * kPB; base < m; base += gridDim.x * kPB) {
    const unsigned int i = base + l;
    const std::uint32_t a = i < m ? list[i] : kNoParticle;
    const std::uint8_t t = a != kNoParticle ? P.type[a] : static_cast<std::uint8_t>(kFluid);
    const bool on = is_buffer(t);  // (always, for i < m)
    const double xg = on ? buffer_ghost_x(S.zone[zone_of_type(t)], P.x[a]) : 0.0;
    const double zg = on ? P.z[a] : 0.0;
    const MdbcSums s = split_ghost_sums(sh, on, xg, zg, P, G, ph, AcceptFluid{}, j, l);
    if (j == 0 && on) {
      const BufferImposed r = buffer_impose_from_sums(a, S, P, ph, s);
      vx[a] = r.vx;
      vz[a] = r.vz;
      rho_dev[a] = r.rho_dev;
      p[a] = ph.eos.pressure_from_dev(r.rho_dev);
      c[a] = ph.eos.sound_speed_from_dev(r.rho_dev);
      if (vx0) {
        vx0[a] = r.vx;
        vz0[a] = r.vz;
        dev0[a] = r.rho_dev;
      }
    }
    __syncthreads();  // (the terms are reused by the next chunk)
  }
}

// ---------------------------------------------------------------- in-run probes
// One probe (core/solver.h ProbeSpec) on the device: position, kind, its first value in out.
struct ProbeDev {
  double x, z;
  int velocity;          // 0: eta (one value), 1: velocity (u, w)
  std::uint32_t offset;  // index of its first value in out
};

// The CPU backend's sample_probes (physics/probe.h) on the current state (cell list of the
// current positions in c.grid), one block per probe. A velocity probe: thread 0 calls
// probe_velocity. An eta probe: probe_surface in pieces (probe.h, "in parallel pieces"): the
// column extent with the grid rows split over the threads (min / max: exact in any order), the
// mass sums of the scan heights split over the threads into sig (nz_max values per probe), then
// thread 0 finds the down-crossing over them with probe_first_downcrossing; a scan longer than
// nz_max (not expected: particles stay inside the domain) falls back to probe_surface itself.
constexpr int kProbeBlock = 128;

__global__ void __launch_bounds__(kProbeBlock) probe_kernel(const ProbeDev* pr, ProbeCloud c,
                                                            WendlandKernel2D k, double dp, double rho0,
                                                            double still_water_level, ProbeMethod pm,
                                                            double* sig_all, int nz_max, double* out) {
  const ProbeDev p = pr[blockIdx.x];
  const int tid = threadIdx.x;
  if (p.velocity) {  // (the same for the whole block)
    if (tid == 0) {
      const ProbeVelocity v = probe_velocity(c, k, p.x, p.z, pm.det_min);
      out[p.offset] = v.u;
      out[p.offset + 1] = v.w;
    }
    return;
  }
  __shared__ double s_lo[kProbeBlock], s_hi[kProbeBlock];
  __shared__ int s_any[kProbeBlock];
  const double two_h = 2.0 * static_cast<double>(k.h);
  double lo = 0, hi = 0;
  bool any = false;
  for (int row = tid; row < c.grid.ncz; row += kProbeBlock) {
    double a = 0, b = 0;
    if (probe_column_extent_rows(c, p.x, two_h, row, row + 1, a, b)) {
      if (!any || a < lo) lo = a;
      if (!any || b > hi) hi = b;
      any = true;
    }
  }
  s_lo[tid] = lo;
  s_hi[tid] = hi;
  s_any[tid] = any ? 1 : 0;
  __syncthreads();
  for (int o = kProbeBlock / 2; o > 0; o >>= 1) {
    if (tid < o && s_any[tid + o]) {
      if (!s_any[tid] || s_lo[tid + o] < s_lo[tid]) s_lo[tid] = s_lo[tid + o];
      if (!s_any[tid] || s_hi[tid + o] > s_hi[tid]) s_hi[tid] = s_hi[tid + o];
      s_any[tid] = 1;
    }
    __syncthreads();
  }
  if (!s_any[0]) {  // no fluid in the column (the same for the whole block)
    if (tid == 0) out[p.offset] = NAN;
    return;
  }
  const double zlo = s_lo[0], dz = pm.dz_over_dp * dp;
  const int nz = probe_scan_count(zlo, s_hi[0], two_h, dz);
  if (nz > nz_max) {
    if (tid == 0) out[p.offset] = probe_surface(c, k, p.x, dp, rho0, pm) - still_water_level;
    return;
  }
  double* sig = sig_all + static_cast<std::size_t>(blockIdx.x) * nz_max;
  for (int i = tid; i < nz; i += kProbeBlock) sig[i] = probe_mass_sum(c, k, p.x, zlo + dz * i);
  __syncthreads();  // (global writes of this block, seen by thread 0 after the barrier)
  if (tid == 0) {
    const double zs = probe_first_downcrossing(zlo, dz, nz, pm.fraction * rho0, [&](double zk) {
      const long long i = llround((zk - zlo) / dz);  // zk = zlo + dz i
      return sig[i < 0 ? 0 : (i >= nz ? nz - 1 : i)];
    });
    out[p.offset] = zs - still_water_level;
  }
}

unsigned grid_of(std::uint32_t n, unsigned block) { return (n + block - 1) / block; }

// ---------------------------------------------------------------- the solver
template <class Phys>
class SolverCuda final : public Solver {
 public:
  SolverCuda(const RunConfig& cfg, ParticleSet ps, const Phys& ph, const CudaOptions& opt,
             const OpenBoundaryInputs& obc)
      : cfg_(cfg), ph_(ph), opt_(opt), ps_(std::move(ps)) {
    if (ps_.size() == 0) throw InputError("no particles");
    if (ps_.size() >= 0xffffffffull) throw InputError("too many particles for 32-bit indices");
    require_features(cfg);
    if (!device_available()) throw std::runtime_error("--backend cuda: no CUDA device available");
    for (std::size_t i = 0; i < ps_.size(); ++i)
      if (ps_.type[i] == kBoundary) ps_.vx[i] = ps_.vz[i] = 0.f;  // fixed boundary: v = 0

    CellList cells;
    cells.configure_support(cfg.domain_xmin, cfg.domain_xmax, cfg.domain_zmin, cfg.domain_zmax,
                            2.0 * cfg.h, cell_reach_or(cfg.cell_reach, kCudaDefaultCellReach));
    grid_ = cells.view();
    ncells_ = static_cast<std::uint32_t>(cells.ncx()) * static_cast<std::uint32_t>(cells.ncz());
    obc_ = kHaveOpenBoundaries && cfg.open_boundaries;
    damp_.on = kHaveDamping && cfg.damping;
    damp_.zone.x0 = cfg.damping_x0;
    damp_.zone.x1 = cfg.damping_x1;
    damp_.zone.beta = static_cast<float>(cfg.damping_beta);
    damp_.zone.damp_x = cfg.damping_x;
    damp_.zone.damp_z = cfg.damping_z;
    // Keys: cells [0, ncells); with open boundaries also ncells (reservoir), ncells + 1 (dead).
    key_bits_ = 1;
    const unsigned long long max_key = obc_ ? ncells_ + 1ull : ncells_ - 1ull;
    while ((1ull << key_bits_) <= max_key) ++key_bits_;
    ParticleSet all;  // the slots: active, reservoir, free
    std::uint32_t n_act = 0, n_live = 0;
    if (obc_) {
      ObcSetup su = setup_open_boundary_particles(cfg, obc, ph.eos, ph.rho0, ph.gravity, ps_);
      n_act = static_cast<std::uint32_t>(ps_.size());
      n_live = static_cast<std::uint32_t>(ps_.size() + su.inactive.size());
      const std::size_t cap = n_live + std::max<std::size_t>(n_live / 4, 4096);
      if (cap >= 0xffffffffull) throw InputError("too many particles for 32-bit indices");
      all = ps_;
      for (std::size_t i = 0; i < su.inactive.size(); ++i) all.append_from(su.inactive, i);
      all.resize(cap);  // free slots: zeros (key ncells + 1 until used)
      setup_obc_device(cfg, obc, su);
    } else {
      n_act = n_live = static_cast<std::uint32_t>(ps_.size());
    }
    n_ = obc_ ? static_cast<std::uint32_t>(all.size()) : n_act;
    gather_ = opt.gather == 1 || opt.gather == 3
                  ? opt.gather
                  : (ps_.size() < kSplitBelow && grid_.reach <= 2 ? 3 : 1);
    if (grid_.reach == 3) gather_ = 1;  // the row split covers cell reach 1, 2 and 4
    ghost_ = opt.ghost == 1 ? 1 : kGhostHelpers;
    packed_ = opt.packed == 2;
    lim_ = guard_limits(cfg);

    check(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking), "stream");
    cur_.allocate(n_);
    saved_.allocate(n_);
    stat_.allocate(n_);
    tmp_.allocate(n_);
    for (auto* a : {&p_, &c_, &ax_, &az_, &drho_}) a->allocate(n_);
    if (packed_) {
      npos_.allocate(n_);
      nstate_.allocate(n_);
    }
    keys_.allocate(n_);
    skeys_.allocate(n_);
    order1_.allocate(n_);
    order2_.allocate(n_);
    start1_.allocate(ncells_ + 2);
    start2_.allocate(ncells_ + 2);
    {
      std::vector<std::uint32_t> ident(n_);
      for (std::uint32_t i = 0; i < n_; ++i) ident[i] = i;
      ident_.upload(ident);
    }
    // Compact index lists (lists_kernel): boundary slots for mDBC, buffer slots for
    // buffer_impose. Launch sizes from the slots at start: the boundary count never changes
    // (boundary particles are never created, removed or retyped); the buffer count moves
    // around its initial value, so twice that many threads (the grid-stride loops cover any
    // count, these only size the launches).
    {
      const ParticleSet& slots = obc_ ? all : ps_;
      std::size_t nb = 0, nbuf = 0;
      for (std::size_t i = 0; i < slots.size(); ++i) {
        nb += slots.type[i] == kBoundary;
        nbuf += slots.type[i] == kInlet || slots.type[i] == kOutlet;
      }
      list_bnd_.allocate(n_);
      list_buf_.allocate(n_);
      list_n_.allocate(2);
      check(cudaMemset(list_n_.ptr, 0, 2 * sizeof(unsigned int)), "memset");
      list_threads_bnd_ = static_cast<std::uint32_t>(std::max<std::size_t>(nb, 1));
      list_threads_buf_ = static_cast<std::uint32_t>(std::min<std::size_t>(std::max<std::size_t>(2 * nbuf, 1), n_));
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
    // probes (look-ahead stops; the driver samples at t = 0 first, then probe 1 is due)
    ctl_h_->dt_probe = cfg.probe_dt > 0 ? cfg.probe_dt : 0.0;
    ctl_h_->tol_probe = 1e-9 * ctl_h_->dt_probe;
    ctl_h_->next_p = 1;
    ctl_h_->max_step = opt_.max_steps >= 0 ? static_cast<unsigned long long>(opt_.max_steps) : ~0ull;
    ctl_h_->lookahead = opt_.lookahead ? 1 : 0;
    ctl_h_->bad = kNoParticle;
    ctl_h_->n_act = n_act;
    ctl_h_->n_live = n_live;
    ctl_h_->created = obc_created_;
    ctl_h_->next_id = obc_next_id_;
    if (obc_) {
      act_.allocate(n_);
      cand_.allocate(kMaxCandidates);
      blocked_.allocate(kMaxCandidates);
      check(cudaMemset(blocked_.ptr, 0, kMaxCandidates * sizeof(int)), "memset");
      st_t_.allocate(1);
      st_mid_.allocate(1);
      strip_part_.allocate(grid_of(n_, kStripBlock));
      check(cudaMemset(st_t_.ptr, 0, sizeof(ObcState)), "memset");
      check(cudaMemset(st_mid_.ptr, 0, sizeof(ObcState)), "memset");
    }

    std::size_t bytes = 0;
    check(cub::DeviceRadixSort::SortPairs(nullptr, bytes, keys_.ptr, skeys_.ptr, ident_.ptr,
                                          order1_.ptr, static_cast<int>(n_), 0, key_bits_),
          "sort size");
    sort_tmp_.allocate(std::max<std::size_t>(bytes, 1));
    upload_state(obc_ ? all : ps_);
    build_graph();
  }

  // Open boundaries: the inlet series and current table in device memory, the constant
  // parameters of the kernels, the absorbing strips' levels at t = 0 (CPU setup_absorption).
  void setup_obc_device(const RunConfig& cfg, const OpenBoundaryInputs& in, const ObcSetup& su) {
    ObcParams& O = obc_p_;
    O.zone[0] = su.zones[0];
    O.zone[1] = su.zones[1];
    O.has_inlet = in.has_inlet;
    if (in.has_inlet) {
      series_xs_.upload(in.inlet.x_sections);
      series_h_.upload(in.inlet.heights);
      series_t_.upload(in.inlet.t);
      series_zs_.upload(in.inlet.zs);
      series_u_.upload(in.inlet.u);
      if (!in.inlet.zs_strip.empty()) series_zs_strip_.upload(in.inlet.zs_strip);
      if (!in.inlet.zs_outlet_strip.empty()) series_zs_outlet_strip_.upload(in.inlet.zs_outlet_strip);
      O.series = in.inlet.view();
      O.series.x_sections = series_xs_.ptr;
      O.series.heights = series_h_.ptr;
      O.series.t = series_t_.ptr;
      O.series.zs = series_zs_.ptr;
      O.series.u = series_u_.ptr;
      O.series.zs_strip = in.inlet.zs_strip.empty() ? nullptr : series_zs_strip_.ptr;
      O.series.zs_outlet_strip = in.inlet.zs_outlet_strip.empty() ? nullptr : series_zs_outlet_strip_.ptr;
    }
    if (in.has_current) {
      current_z_.upload(in.current.z);
      current_u_.upload(in.current.u);
      O.current = ProfileTable{static_cast<int>(in.current.z.size()), current_z_.ptr, current_u_.ptr};
    }
    O.still_water_level = static_cast<float>(cfg.still_water_level);
    O.outlet_level = static_cast<float>(cfg.outlet_level);
    O.det_min = static_cast<float>(cfg.obc_det_min);
    O.inlet_w_continuity = cfg.inlet_w_continuity ? 1 : 0;
    const GuardLimits lim = guard_limits(cfg);
    O.dev_min = lim.dev_min;
    O.dev_max = lim.dev_max;
    O.refill_r = kObcRefillGap * cfg.dp;
    O.ncells = ncells_;
    O.absorb[0] = cfg.inlet_absorption;
    O.absorb[1] = cfg.outlet_absorption;
    absorbing_ = O.absorb[0] || O.absorb[1];
    O.dp = cfg.dp;
    O.gravity = cfg.gravity;
    O.depth = cfg.still_water_level;
    O.tau[0] = cfg.absorption_tau;
    O.tau[1] = cfg.outlet_absorption_tau;
    O.outlet_target = cfg.outlet_level - cfg.still_water_level;
    if (absorbing_) {
      O.strip[0] = AbsorbingStrip{cfg.inlet_x, 1.0, cfg.absorption_strip};
      O.strip[1] = AbsorbingStrip{cfg.outlet_strip_end, -1.0, cfg.absorption_strip};
      strip_heights_host(ps_, O.strip, cfg.dp, O.h0);
      // the flume starts at rest: H(0) is the still level (the CPU's setup_absorption says why)
    }
    obc_created_ = su.created;
    obc_next_id_ = su.next_id;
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
    for (std::size_t a = 0; a < ps.size(); ++a) p[a] = ph_.eos.pressure_from_dev(ps.rho_dev[a]);
  }

  void evaluate_forces(InteractionFields& out) override {
    require_current("evaluate_forces()");
    reset_control(0, -1.0);
    check(cudaMemcpyAsync(ctl_.ptr, ctl_h_, sizeof(Control), cudaMemcpyHostToDevice, stream_), "ctl");
    const ParticleView P = cur_view();
    const CellGridView G = grid(start2_.ptr, order2_.ptr);
    eos_kernel<<<grid_of(n_, 256), 256, 0, stream_>>>(n_, cur_.rho_dev.ptr, p_.ptr, c_.ptr, ph_, ctl_.ptr);
    enqueue_cells(cur_.x.ptr, cur_.z.ptr, stream_);
    if (need_lists()) enqueue_lists(stat_.type.ptr, stream_);
    if (obc_) {  // as the CPU: buffer conditions imposed at t before the evaluation
      obc_state_kernel<<<1, 256, 0, stream_>>>(obc_p_, 0, st_t_.ptr, ctl_.ptr);
      launch_impose(P, G, st_t_.ptr, cur_.vx.ptr, cur_.vz.ptr, cur_.rho_dev.ptr, nullptr, nullptr,
                    nullptr, stream_, ghost_);
    }
    if constexpr (Phys::boundary == BoundaryKind::mdbc)
      launch_mdbc(P, G, cur_.rho_dev.ptr, stream_, ghost_);
    launch_gather(gather_view(P, stream_), G, stream_, gather_);
    check(cudaGetLastError(), "force kernels");
    check(cudaMemcpyAsync(ctl_h_, ctl_.ptr, sizeof(Control), cudaMemcpyDeviceToHost, stream_), "ctl");
    check(cudaStreamSynchronize(stream_), "force evaluation");
    host_valid_ = false;
    const std::size_t na = ctl_h_->n_act;
    ax_.download(out.ax, na);
    az_.download(out.az, na);
    drho_.download(out.drho, na);
    cur_.rho_dev.download(out.rho_dev, na);
    const Accum& acc = ctl_h_->acc;
    out.pairs = acc.pairs;
    out.mu_max = bits_float(acc.mu_bits);
    out.acc_max = std::sqrt(static_cast<double>(bits_float(acc.acc2_bits)));
    out.c_max = std::max<double>(bits_float(acc.c_bits), cfg_.c0);
  }

  double time() const override { return t_; }
  std::uint64_t step_count() const override { return step_; }
  // Counters as of the last batch (read them when no step is pending, as the state).
  std::uint64_t created() const override { return ctl_h_->created; }
  std::uint64_t removed() const override { return ctl_h_->removed; }
  OpenBoundaryCounters open_boundary_counters() const override {
    OpenBoundaryCounters c;
    if (!obc_) return c;
    const Control& k = *ctl_h_;
    c.n_inactive = k.n_live - k.n_act;
    for (int z = 0; z < 2; ++z) {
      c.mass_in[z] = static_cast<double>(k.cnt_in[z]) * cfg_.mass_fluid;
      c.mass_out[z] = static_cast<double>(k.cnt_out[z]) * cfg_.mass_fluid;
      c.eta_raw[z] = k.eta_raw[z];
      c.eta_filtered[z] = k.eta_filtered[z];
      c.du[z] = k.du[z];
    }
    return c;
  }
  std::string name() const override { return "cuda"; }

  // ---- in-run probes (core/solver.h; the CPU's sample_probes): between steps, when no
  // look-ahead step is pending (look-ahead batches stop at every probe time, finish_kernel).
  // A cell list of the current positions (as the CPU builds one: the step's list is from t^n)
  // into start2_/order2_, which no step reads (the step's list is start1_ in sorted order), so
  // sampling changes nothing in the run; then one block per probe; only the values come back.
  bool supports_probes() const override { return true; }

  void sample_probes(const std::vector<ProbeSpec>& probes, std::vector<double>& out) override {
    require_current("sample_probes()");
    std::vector<ProbeDev> spec(probes.size());
    std::size_t nv = 0;
    for (std::size_t i = 0; i < probes.size(); ++i) {
      const ProbeSpec& p = probes[i];
      spec[i] = ProbeDev{p.x, p.z, p.kind == ProbeSpec::Kind::velocity ? 1 : 0,
                         static_cast<std::uint32_t>(nv)};
      nv += static_cast<std::size_t>(p.values());
    }
    out.assign(nv, 0.0);
    if (probes.empty()) return;
    if (probe_specs_.n != spec.size()) probe_specs_.allocate(spec.size());
    if (probe_out_.n != nv) probe_out_.allocate(nv);
    check(cudaMemcpyAsync(probe_specs_.ptr, spec.data(), spec.size() * sizeof(ProbeDev),
                          cudaMemcpyHostToDevice, stream_), "probe upload");
    reset_control(0, -1.0);  // stop = 0 for the cell-list kernels
    check(cudaMemcpyAsync(ctl_.ptr, ctl_h_, sizeof(Control), cudaMemcpyHostToDevice, stream_), "ctl");
    enqueue_cells(cur_.x.ptr, cur_.z.ptr, stream_);
    ProbeCloud c;
    c.type = stat_.type.ptr;
    c.x = cur_.x.ptr;
    c.z = cur_.z.ptr;
    c.vx = cur_.vx.ptr;
    c.vz = cur_.vz.ptr;
    c.rho_dev = cur_.rho_dev.ptr;
    c.mass = cfg_.mass_fluid;
    c.rho0 = cfg_.rho0;
    c.grid = grid(start2_.ptr, order2_.ptr);
    const WendlandKernel2D k = WendlandKernel2D::make(cfg_.h);
    // scan heights per eta probe at most: the domain height + 2h over dz, with margin
    const ProbeMethod pm;
    const int nz_max = static_cast<int>(std::ceil((cfg_.domain_zmax - cfg_.domain_zmin + 4.0 * cfg_.h) /
                                                  (pm.dz_over_dp * cfg_.dp))) + 8;
    const std::size_t sig_n = probes.size() * static_cast<std::size_t>(nz_max);
    if (probe_sig_.n != sig_n) probe_sig_.allocate(sig_n);
    probe_kernel<<<static_cast<unsigned>(probes.size()), kProbeBlock, 0, stream_>>>(
        probe_specs_.ptr, c, k, cfg_.dp, cfg_.rho0, cfg_.still_water_level, pm, probe_sig_.ptr,
        nz_max, probe_out_.ptr);
    check(cudaGetLastError(), "probe kernel");
    check(cudaMemcpyAsync(out.data(), probe_out_.ptr, nv * sizeof(double), cudaMemcpyDeviceToHost,
                          stream_), "probe download");
    check(cudaStreamSynchronize(stream_), "probes");
  }

  // ---- checkpoint / restart (core/solver.h SolverState; docs/engine.md "Restart").
  // The state between steps is the live slots [0, n_live) in the device's order (active by the
  // last sort, then the inactive reservoir) and the control block's counters: the life cycle
  // and the stable radix sort at the start of the next step depend only on these (dead slots
  // are never read: every kernel skips a >= n_live and the creation of a buffer particle
  // writes all its fields), so restoring them continues bit for bit on the same card.
  bool supports_restart() const override { return true; }

  void save(SolverState& s) override {
    require_current("save()");  // no look-ahead step pending: t, step and the arrays agree
    const Control& k = *ctl_h_;
    const std::size_t na = k.n_act, nl = k.n_live;
    download_slots(s.active, 0, na);
    download_slots(s.inactive, na, nl);
    s.t = t_;
    s.step = step_;
    s.created = k.created;
    s.removed = k.removed;
    s.next_id = k.next_id;
    s.counters = open_boundary_counters();
    s.last_dt = k.absorb_dt;
    for (int z = 0; z < 2; ++z) {
      s.absorb_h0[z] = obc_p_.h0[z];
    }
  }

  void restore(const SolverState& s) override {
    auto fail = [](const std::string& what) { throw InputError("restart state: " + what); };
    require_current("restore()");
    check_restorable(s, obc_);
    const std::size_t live = s.active.size() + s.inactive.size();
    if (!obc_ && s.active.size() != n_)
      fail(std::to_string(s.active.size()) + " particles, but the case has " + std::to_string(n_) +
           " (open_boundaries = off: the CUDA backend holds exactly the case's particles)");
    if (live > n_)
      fail(std::to_string(live) + " particles (active + inactive reservoir), more than the " +
           std::to_string(n_) + " slots of the CUDA backend for this case");
    if (obc_ && s.next_id > 0x100000000ull) fail("next id " + std::to_string(s.next_id) + " exceeds 32 bits");
    // The mass counters are whole numbers of fluid particles on the device (exact counts).
    std::uint64_t cnt[2][2] = {{0, 0}, {0, 0}};
    for (int z = 0; z < 2; ++z)
      for (int io = 0; io < 2; ++io) {
        const double m = io == 0 ? s.counters.mass_in[z] : s.counters.mass_out[z];
        const double c = cfg_.mass_fluid > 0 ? m / cfg_.mass_fluid : 0.0;
        if (!(std::isfinite(c) && c >= 0 && c < 9.0e15 &&
              std::fabs(c - std::nearbyint(c)) <= 1e-3))
          fail(std::string(io == 0 ? "mass_in" : "mass_out") + "[" + std::to_string(z) + "] = " +
               std::to_string(m) + " kg/m is not a whole number of fluid particle masses (" +
               std::to_string(cfg_.mass_fluid) + " kg/m)");
        cnt[z][io] = static_cast<std::uint64_t>(std::llround(c));
      }

    ParticleSet all = s.active;  // the slots: active, reservoir, free (zeros)
    for (std::size_t i = 0; i < s.inactive.size(); ++i) all.append_from(s.inactive, i);
    all.resize(n_);
    for (std::size_t i = 0; i < all.size(); ++i)
      if (all.type[i] == kBoundary) all.vx[i] = all.vz[i] = 0.f;  // as the constructor
    upload_state(all);
    ps_ = s.active;
    for (std::size_t i = 0; i < ps_.size(); ++i)
      if (ps_.type[i] == kBoundary) ps_.vx[i] = ps_.vz[i] = 0.f;
    if (obc_) check(cudaMemset(blocked_.ptr, 0, kMaxCandidates * sizeof(int)), "memset");

    t_ = s.t;
    step_ = s.step;
    dt_last_ = s.last_dt;  // (batch length estimate only)
    count_ = pos_ = 0;
    Control& k = *ctl_h_;
    k.t = s.t;
    k.step = s.step;
    k.n_act = static_cast<unsigned int>(s.active.size());
    k.n_live = static_cast<unsigned int>(live);
    k.n_cand = 0;
    if (obc_) {
      k.created = s.created;
      k.removed = s.removed;
      k.next_id = s.next_id;
    }
    for (int z = 0; z < 2; ++z) {
      k.cnt_in[z] = cnt[z][0];
      k.cnt_out[z] = cnt[z][1];
      k.eta_raw[z] = s.counters.eta_raw[z];
      k.eta_filtered[z] = s.counters.eta_filtered[z];
      k.du[z] = s.counters.du[z];
    }
    k.absorb_dt = s.last_dt;
    k.next_k = next_output_after(s.t);
    if (k.dt_probe > 0)  // the driver's next probe after a restart: probe_index_after(t)
      k.next_p = static_cast<unsigned long long>(std::floor((s.t + k.tol_probe) / k.dt_probe)) + 1;
    if (absorbing_) {  // reference levels: kernel parameters, so the graph is captured again
      for (int z = 0; z < 2; ++z) {
        obc_p_.h0[z] = s.absorb_h0[z];
      }
      if (exec_) cudaGraphExecDestroy(exec_);
      if (graph_) cudaGraphDestroy(graph_);
      exec_ = nullptr;
      graph_ = nullptr;
      build_graph();
    }
  }
  std::size_t capacity() const { return n_; }

  std::size_t pending() const { return count_ - pos_; }
  int gather_mode() const { return gather_; }
  int ghost_mode() const { return ghost_; }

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
  // ghost: the layout of the mDBC / buffer ghost-node gathers (1 or kGhostHelpers) for this step.
  void profile_step(std::vector<PhaseTime>& acc, int ghost) {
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
    enqueue_step(stream_, mark, ghost);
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

  // Mean time (us) of the gather kernel over `reps` launches at the current state (a cell list
  // of the current positions) and its interactions.
  double time_force_kernel(int reps, double& pairs_per_launch, int mode) {
    reset_control(0, -1.0);
    check(cudaMemcpyAsync(ctl_.ptr, ctl_h_, sizeof(Control), cudaMemcpyHostToDevice, stream_), "ctl");
    const ParticleView P = cur_view();
    const CellGridView G = grid(start2_.ptr, order2_.ptr);
    eos_kernel<<<grid_of(n_, 256), 256, 0, stream_>>>(n_, cur_.rho_dev.ptr, p_.ptr, c_.ptr, ph_, ctl_.ptr);
    enqueue_cells(cur_.x.ptr, cur_.z.ptr, stream_);
    const ParticleView Pg = gather_view(P, stream_);
    launch_gather(Pg, G, stream_, mode);  // warm
    cudaEvent_t e0, e1;
    check(cudaEventCreate(&e0), "event");
    check(cudaEventCreate(&e1), "event");
    check(cudaEventRecord(e0, stream_), "event");
    for (int i = 0; i < reps; ++i) launch_gather(Pg, G, stream_, mode);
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
                        saved_.rho_dev.ptr, p_.ptr, c_.ptr, tmp_.gx.ptr, tmp_.gz.ptr};
  }
  ParticleView cur_view() const {
    return ParticleView{stat_.type.ptr, cur_.x.ptr, cur_.z.ptr, cur_.vx.ptr, cur_.vz.ptr,
                        cur_.rho_dev.ptr, p_.ptr, c_.ptr, stat_.gx.ptr, stat_.gz.ptr};
  }
  CellGridView grid(const std::uint32_t* start, const std::uint32_t* order) const {
    CellGridView g = grid_;
    g.cell_start = start;
    g.order = order;
    return g;
  }

  // All n_ slots (active, reservoir, free); ps_ keeps the active ones.
  void upload_state(const ParticleSet& all) {
    check(cudaMemcpy(cur_.x.ptr, all.x.data(), n_ * sizeof(double), cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(cur_.z.ptr, all.z.data(), n_ * sizeof(double), cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(cur_.vx.ptr, all.vx.data(), n_ * sizeof(float), cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(cur_.vz.ptr, all.vz.data(), n_ * sizeof(float), cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(cur_.rho_dev.ptr, all.rho_dev.data(), n_ * sizeof(float), cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(stat_.id.ptr, all.id.data(), n_ * sizeof(std::uint32_t), cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(stat_.type.ptr, all.type.data(), n_, cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(stat_.gx.ptr, all.gx.data(), n_ * sizeof(float), cudaMemcpyHostToDevice), "up");
    check(cudaMemcpy(stat_.gz.ptr, all.gz.data(), n_ * sizeof(float), cudaMemcpyHostToDevice), "up");
    host_valid_ = true;
  }

  // The active particles [0, n_act) (the reservoir is not in particles(), as on the CPU).
  void download_state() {
    const std::size_t na = ctl_h_->n_act;
    cur_.x.download(ps_.x, na);
    cur_.z.download(ps_.z, na);
    cur_.vx.download(ps_.vx, na);
    cur_.vz.download(ps_.vz, na);
    cur_.rho_dev.download(ps_.rho_dev, na);
    stat_.id.download(ps_.id, na);
    stat_.type.download(ps_.type, na);
    stat_.gx.download(ps_.gx, na);
    stat_.gz.download(ps_.gz, na);
    host_valid_ = true;
  }

  // Slots [from, to) of the current state (all fields, as ParticleSet).
  void download_slots(ParticleSet& out, std::size_t from, std::size_t to) const {
    const std::size_t m = to - from;
    out.resize(m);
    auto get = [&](void* dst, const void* src, std::size_t elem) {
      if (m) check(cudaMemcpy(dst, static_cast<const char*>(src) + from * elem, m * elem,
                              cudaMemcpyDeviceToHost), "download");
    };
    get(out.x.data(), cur_.x.ptr, sizeof(double));
    get(out.z.data(), cur_.z.ptr, sizeof(double));
    get(out.vx.data(), cur_.vx.ptr, sizeof(float));
    get(out.vz.data(), cur_.vz.ptr, sizeof(float));
    get(out.rho_dev.data(), cur_.rho_dev.ptr, sizeof(float));
    get(out.id.data(), stat_.id.ptr, sizeof(std::uint32_t));
    get(out.type.data(), stat_.type.ptr, 1);
    get(out.gx.data(), stat_.gx.ptr, sizeof(float));
    get(out.gz.data(), stat_.gz.ptr, sizeof(float));
  }

  // Index k of the next output time after t, for the device's stop rule: the smallest k >= 1
  // with t < k dt_out - tol (the driver's and finish_kernel's due test) at most
  // finish_kernel's floor((t + tol) / dt_out) + 1. (Should the two differ by round-off, the
  // smaller only makes a batch stop one step early, which changes no result.)
  unsigned long long next_output_after(double t) const {
    const double dt_out = ctl_h_->dt_out, tol = ctl_h_->tol_out;
    if (!(dt_out > 0) || !(dt_out < 1e300)) return 1;
    const double f = std::floor((t + tol) / dt_out) + 1.0;
    if (!(f < 1.8e19)) return ~0ull;
    const unsigned long long by_floor = std::max(1ull, static_cast<unsigned long long>(f));
    unsigned long long k = by_floor;
    while (k > 1 && t < static_cast<double>(k - 1) * dt_out - tol) --k;
    return k;
  }

  template <int kRows>
  void launch_split(const ParticleView& P, const CellGridView& G, cudaStream_t s) {
    constexpr int pb = split_pb<kRows>();
    interaction_split_kernel<Phys, pb, kRows><<<grid_of(n_, pb), kRows * pb, 0, s>>>(
        n_, P, G, ph_, ax_.ptr, az_.ptr, drho_.ptr, obc_, ctl_.ptr);
  }

  // The view a force gather reads: P itself, or with CudaOptions::packed P with its packed
  // neighbour records, filled here from P's arrays (after the impose and mDBC writes).
  ParticleView gather_view(const ParticleView& P, cudaStream_t s) {
    if (!packed_) return P;
    pack_kernel<<<grid_of(n_, 256), 256, 0, s>>>(n_, P, npos_.ptr, nstate_.ptr, ctl_.ptr);
    ParticleView q = P;
    q.pos = npos_.ptr;
    q.nb = nstate_.ptr;
    return q;
  }

  // The gather of one force evaluation, in the selected layout (one thread per particle, or
  // the row split: 2 reach + 1 threads per particle at cell reach 1, 2 and 4).
  void launch_gather(const ParticleView& P, const CellGridView& G, cudaStream_t s, int mode) {
    if (mode == 3 && G.reach == 1)
      launch_split<3>(P, G, s);
    else if (mode == 3 && G.reach == 2)
      launch_split<5>(P, G, s);
    else if (mode == 3 && G.reach == 4)
      launch_split<9>(P, G, s);
    else  // (cell reach 3: the plain gather)
      interaction_kernel<<<grid_of(n_, 128), 128, 0, s>>>(n_, P, G, ph_, ax_.ptr, az_.ptr,
                                                         drho_.ptr, obc_, ctl_.ptr);
  }

  // Buffer conditions (impose_kernel) over the buffer list, in the selected layout (1 thread or
  // kGhostHelpers threads per listed particle); vx0 != nullptr: also the state at t^n.
  void launch_impose(const ParticleView& P, const CellGridView& G, const ObcState* st, float* vx,
                     float* vz, float* rho_dev, float* vx0, float* vz0, float* dev0, cudaStream_t s,
                     int mode) {
    if (mode == kGhostHelpers)
      impose_split_kernel<Phys, kGhostPB><<<grid_of(list_threads_buf_, kGhostPB), kGhostHelpers * kGhostPB, 0, s>>>(
          list_buf_.ptr, list_n_.ptr + 1, P, G, st, ph_, vx, vz, rho_dev, p_.ptr, c_.ptr, vx0, vz0, dev0,
          ctl_.ptr);
    else
      impose_kernel<<<grid_of(list_threads_buf_, 128), 128, 0, s>>>(
          list_buf_.ptr, list_n_.ptr + 1, P, G, st, ph_, vx, vz, rho_dev, p_.ptr, c_.ptr, vx0, vz0, dev0,
          ctl_.ptr);
  }

  // mDBC boundary densities (mdbc_kernel) over the boundary list, in the selected layout.
  void launch_mdbc(const ParticleView& P, const CellGridView& G, float* rho_dev, cudaStream_t s, int mode) {
    if (mode == kGhostHelpers)
      mdbc_split_kernel<Phys, kGhostPB><<<grid_of(list_threads_bnd_, kGhostPB), kGhostHelpers * kGhostPB, 0, s>>>(
          list_bnd_.ptr, list_n_.ptr, P, G, rho_dev, p_.ptr, c_.ptr, ph_, ctl_.ptr);
    else
      mdbc_kernel<<<grid_of(list_threads_bnd_, 128), 128, 0, s>>>(list_bnd_.ptr, list_n_.ptr, P, G, rho_dev,
                                                                  p_.ptr, c_.ptr, ph_, ctl_.ptr);
  }

  // keys of (x, z), sort -> order2, cell starts 2.
  void enqueue_cells(const double* x, const double* z, cudaStream_t s) {
    keys_kernel<<<grid_of(n_, 256), 256, 0, s>>>(n_, ncells_, x, z, grid_, keys_.ptr, ctl_.ptr);
    sort(order2_.ptr, s);
    cell_start_kernel<<<grid_of(ncells_ + 2, 256), 256, 0, s>>>(n_, ncells_, skeys_.ptr, start2_.ptr,
                                                                 ctl_.ptr);
  }

  // The compact index lists need building when a kernel reads them (mDBC, open boundaries).
  static constexpr bool kMdbc = Phys::boundary == BoundaryKind::mdbc;
  bool need_lists() const { return obc_ || kMdbc; }

  // Compact lists of the boundary and buffer slots among [0, n_act) by `type` (lists_kernel).
  void enqueue_lists(const std::uint8_t* type, cudaStream_t s) {
    check(cudaMemsetAsync(list_n_.ptr, 0, 2 * sizeof(unsigned int), s), "memset lists");
    lists_kernel<<<grid_of(n_, 256), 256, 0, s>>>(n_, type, list_bnd_.ptr, list_buf_.ptr, list_n_.ptr,
                                                  ctl_.ptr);
  }

  void sort(std::uint32_t* order_out, cudaStream_t s) {
    std::size_t bytes = sort_tmp_.n;
    check(cub::DeviceRadixSort::SortPairs(sort_tmp_.ptr, bytes, keys_.ptr, skeys_.ptr, ident_.ptr,
                                          order_out, static_cast<int>(n_), 0, key_bits_, s),
          "radix sort");
  }

  // The kernels of one step, in stream order; mark(name) after each phase (profiling) or a
  // no-op (graph capture); ghost: the layout of the mDBC / buffer gathers (ghost_ but when
  // profiling the other one).
  template <class Mark>
  void enqueue_step(cudaStream_t s, Mark&& mark, int ghost) {
    const unsigned g256 = grid_of(n_, 256);
    Control* ctl = ctl_.ptr;
    // ---- between steps: [open-boundary life cycle], sort by cell and reorder (manage_particles)
    if (obc_) {
      obc_state_kernel<<<1, 256, 0, s>>>(obc_p_, 0, st_t_.ptr, ctl);
      obc_classify_kernel<<<g256, 256, 0, s>>>(n_, obc_p_, st_t_.ptr, grid_, cur_.x.ptr, cur_.z.ptr,
                                               cur_.vx.ptr, cur_.vz.ptr, cur_.rho_dev.ptr, stat_.type.ptr,
                                               act_.ptr, keys_.ptr, cand_.ptr, ph_, ctl);
      obc_blocked_kernel<<<g256, 256, 0, s>>>(n_, obc_p_, cur_.x.ptr, cur_.z.ptr, stat_.type.ptr,
                                              act_.ptr, cand_.ptr, blocked_.ptr, ctl);
      obc_create_kernel<<<1, 1, 0, s>>>(n_, obc_p_, st_t_.ptr, grid_, cur_.x.ptr, cur_.z.ptr,
                                        cur_.vx.ptr, cur_.vz.ptr, cur_.rho_dev.ptr, stat_.id.ptr,
                                        stat_.type.ptr, stat_.gx.ptr, stat_.gz.ptr, keys_.ptr,
                                        cand_.ptr, blocked_.ptr, ctl);
      mark("obc life cycle");
    } else {
      keys_kernel<<<g256, 256, 0, s>>>(n_, ncells_, cur_.x.ptr, cur_.z.ptr, grid_, keys_.ptr, ctl);
    }
    sort(order1_.ptr, s);
    permute_kernel<<<grid_of(slots_and_starts(n_, ncells_), 256), 256, 0, s>>>(
        n_, ncells_, order1_.ptr, skeys_.ptr, start1_.ptr, cur_.x.ptr, cur_.z.ptr, cur_.vx.ptr,
        cur_.vz.ptr, cur_.rho_dev.ptr, stat_.id.ptr, stat_.type.ptr, stat_.gx.ptr, stat_.gz.ptr,
        saved_.x.ptr, saved_.z.ptr, saved_.vx.ptr, saved_.vz.ptr, saved_.rho_dev.ptr, tmp_.id.ptr,
        tmp_.type.ptr, tmp_.gx.ptr, tmp_.gz.ptr, p_.ptr, c_.ptr, ph_, ctl);
    mark("sort + reorder");
    // compact lists of the boundary and buffer slots: valid for the whole step (the slots do
    // not move until the next sort; the predictor copies the sorted types into stat_ as they are)
    if (need_lists()) {
      enqueue_lists(tmp_.type.ptr, s);
      mark("index lists");
    }
    // ---- predictor: forces at t^n on the sorted state (order = identity)
    const ParticleView P1 = saved_view();
    const CellGridView G1 = grid(start1_.ptr, nullptr);  // cell order: no order array
    if (obc_) {
      if (absorbing_) {  // levels at t^n after the life cycle; corrections for this step
        strip_kernel<<<grid_of(n_, kStripBlock), kStripBlock, 0, s>>>(
            n_, obc_p_, saved_.x.ptr, tmp_.type.ptr, strip_part_.ptr, ctl);
        absorb_kernel<<<1, kStripBlock, 0, s>>>(obc_p_, strip_part_.ptr, grid_of(n_, kStripBlock),
                                                st_t_.ptr, ctl);
        mark("absorption");
      }
      launch_impose(P1, G1, st_t_.ptr, saved_.vx.ptr, saved_.vz.ptr, saved_.rho_dev.ptr, nullptr, nullptr,
                    nullptr, s, ghost);
      mark("impose 1");
    }
    if constexpr (Phys::boundary == BoundaryKind::mdbc) {
      launch_mdbc(P1, G1, saved_.rho_dev.ptr, s, ghost);
      mark("mdbc 1");
    }
    launch_gather(gather_view(P1, s), G1, s, gather_);
    mark("forces 1");
    dt_kernel<<<1, 1, 0, s>>>(ctl, cfg_.cfl, cfg_.h, cfg_.c0, records_.ptr);
    if (obc_) obc_state_kernel<<<1, 256, 0, s>>>(obc_p_, 1, st_mid_.ptr, ctl);  // at t + dt/2
    mark("dt");
    const SavedView S{saved_.x.ptr, saved_.z.ptr, saved_.vx.ptr, saved_.vz.ptr, saved_.rho_dev.ptr};
    const CurView C{cur_.x.ptr, cur_.z.ptr, cur_.vx.ptr, cur_.vz.ptr, cur_.rho_dev.ptr};
    predictor_kernel<<<g256, 256, 0, s>>>(n_, S, C, tmp_.id.ptr, tmp_.type.ptr, tmp_.gx.ptr,
                                          tmp_.gz.ptr, stat_.id.ptr, stat_.type.ptr, stat_.gx.ptr,
                                          stat_.gz.ptr, ax_.ptr, az_.ptr, drho_.ptr, p_.ptr,
                                          c_.ptr, ph_, ctl);
    mark("predictor");
    // ---- corrector: the cell list of t^n again (one neighbour list per step; the predictor
    // wrote the half-step state into the same sorted slots). docs/engine.md "Step structure":
    // a pair it can miss comes within 2h from beyond the stencil during the half step, at a
    // kernel weight of at most 5 (delta/h)^4 of the peak (1e-11).
    const ParticleView P2 = cur_view();
    const CellGridView G2 = G1;
    if (obc_) {  // imposed at t + dt/2, also the state at t^n of the buffer (CPU: corrector = true)
      launch_impose(P2, G2, st_mid_.ptr, cur_.vx.ptr, cur_.vz.ptr, cur_.rho_dev.ptr, saved_.vx.ptr,
                    saved_.vz.ptr, saved_.rho_dev.ptr, s, ghost);
      mark("impose 2");
    }
    if constexpr (Phys::boundary == BoundaryKind::mdbc) {
      if (cfg_.mdbc_corrector) {  // else the predictor's densities (copied into cur_) stand
        launch_mdbc(P2, G2, cur_.rho_dev.ptr, s, ghost);
        mark("mdbc 2");
      }
    }
    launch_gather(gather_view(P2, s), G2, s, gather_);
    mark("forces 2");
    corrector_kernel<<<g256, 256, 0, s>>>(n_, S, C, stat_.type.ptr, ax_.ptr, az_.ptr, drho_.ptr,
                                          lim_, ph_, damp_, obc_ ? st_mid_.ptr : nullptr, ctl);
    finish_kernel<<<1, 1, 0, s>>>(ctl, records_.ptr);
    mark(damp_.on ? "corrector + damping + guards" : "corrector + guards");
    check(cudaGetLastError(), "step kernels");
  }

  void build_graph() {
    check(cudaStreamBeginCapture(stream_, cudaStreamCaptureModeThreadLocal), "capture begin");
    enqueue_step(stream_, [](const char*) {}, ghost_);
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
    if (ctl_h_->fault >= kFaultObc) {
      pos_ = count_;
      throw std::runtime_error(obc_fault_text(ctl_h_->fault));
    }
    if (count_ == 0) throw std::runtime_error("CUDA solver: a batch ran no step");
  }

  // Steps up to the next stop (output time, t_end, max_steps), from the last dt; a little
  // more, since the device stops exactly where it must and extra launches return at once.
  int batch_length() const {
    if (!(dt_last_ > 0)) return 1;
    double due = ctl_h_->next_k * cfg_.dt_out - ctl_h_->tol_out;
    if (ctl_h_->dt_probe > 0)  // the next probe time stops the batch too
      due = std::min(due, static_cast<double>(ctl_h_->next_p) * ctl_h_->dt_probe - ctl_h_->tol_probe);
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
      cur_.rho_dev.copy_from(saved_.rho_dev);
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
                                   ps_.rho_dev[a]);
    fill(in, a, f == Fault::none ? Fault::not_finite : f, r.dt);
  }

  std::string obc_fault_text(int f) const {
    const std::string at = " (open boundaries, at t = " + std::to_string(ctl_h_->t) + " s, step " +
                           std::to_string(ctl_h_->step) + ")";
    if (f == kFaultCapacity)
      return "CUDA solver: more particles than the device capacity of " + std::to_string(n_) +
             " slots (initial particles incl. the inactive reservoir + 25 %)" + at;
    if (f == kFaultCandidates)
      return "CUDA solver: more than " + std::to_string(kMaxCandidates) +
             " buffer particles crossed into the fluid in one step" + at;
    return "CUDA solver: particle ids exhausted (32 bits)" + at;
  }

  void fill(Instability& in, std::size_t a, Fault f, double dt) const {
    in = instability_of(ps_, a, f, cfg_.rho0, t_, step_, dt);
  }

  RunConfig cfg_;
  Phys ph_;
  CudaOptions opt_;
  ParticleSet ps_;  // host copy of the active particles (valid when host_valid_)
  // open boundaries and damping
  bool obc_ = false, absorbing_ = false;
  DampingParams damp_;
  ObcParams obc_p_;
  std::uint64_t obc_created_ = 0, obc_next_id_ = 0;
  DeviceArray<double> series_xs_, series_h_, series_t_;
  DeviceArray<float> series_zs_, series_u_, series_zs_strip_, series_zs_outlet_strip_, current_z_, current_u_;
  DeviceArray<ObcState> st_t_, st_mid_;  // ObcState at t^n and t^n + dt/2 (device-built)
  DeviceArray<std::uint8_t> act_;        // life-cycle action per slot
  DeviceArray<RefillCandidate> cand_;
  DeviceArray<int> blocked_;
  DeviceArray<double2> strip_part_;      // per-block strip weight sums
  // compact index lists (lists_kernel): boundary slots, buffer slots, their two lengths
  DeviceArray<std::uint32_t> list_bnd_, list_buf_;
  DeviceArray<unsigned int> list_n_;
  // threads (one-thread layout) or listed particles (split) that the mDBC / buffer launches
  // are sized for (the grid-stride loops cover any list length)
  std::uint32_t list_threads_bnd_ = 1, list_threads_buf_ = 1;
  // in-run probes (sample_probes)
  DeviceArray<ProbeDev> probe_specs_;
  DeviceArray<double> probe_out_, probe_sig_;  // values; mass sums of the scan heights
  bool host_valid_ = false;
  std::uint32_t n_ = 0, ncells_ = 0;
  int key_bits_ = 1;
  int gather_ = 1;  // the gather's layout: 1 (one thread per particle) or 3 (row split)
  bool packed_ = false;  // CudaOptions::packed == 2: the gathers read npos_ / nstate_
  DeviceArray<NeighbourPos> npos_;
  DeviceArray<NeighbourState> nstate_;
  int ghost_ = kGhostHelpers;  // threads per listed particle in the mDBC / buffer gathers: 1 or 16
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
                                         const CudaOptions& opt, const OpenBoundaryInputs& obc) {
  std::unique_ptr<Solver> solver;
  dispatch_physics(cfg, [&](const auto& ph) {
    using Phys = std::decay_t<decltype(ph)>;
    solver = std::make_unique<SolverCuda<Phys>>(cfg, std::move(particles), ph, opt, obc);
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
                      long long steps, int profile_steps, int gather,
                      const OpenBoundaryInputs& obc, int ghost, int packed) {
  RunConfig cfg = cfg_in;
  cfg.t_end = 1e30;  // no output times, no end inside the benchmark
  cfg.dt_out = 1e30;
  cfg.probes_file.clear();  // no probe stops either
  cfg.probe_dt = 0;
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
    opt.packed = packed;
    opt.ghost = ghost;
    SolverCuda<Phys> s(cfg, std::move(particles), ph, opt, obc);
    check(cudaMemGetInfo(&free1, &total), "meminfo");
    res.capacity = s.capacity();
    s.run_steps_unchecked(warmup);
    const unsigned long long p0 = s.pairs_run();
    const auto t0 = std::chrono::steady_clock::now();
    s.run_steps_unchecked(steps);
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res.steps = steps;
    res.steps_per_s = steps / res.wall_s;
    res.pairs_per_step = static_cast<double>(s.pairs_run() - p0) / steps;
    res.interactions_per_s_step = res.pairs_per_step * res.steps_per_s;
    res.ghost = s.ghost_mode();
    res.ghost_other = res.ghost == 1 ? kGhostHelpers : 1;
    for (int i = 0; i < profile_steps; ++i) s.profile_step(res.phases, res.ghost);
    for (auto& ph_t : res.phases) ph_t.us_per_step /= std::max(1, profile_steps);
    for (int i = 0; i < profile_steps; ++i) s.profile_step(res.phases_other, res.ghost_other);
    for (auto& ph_t : res.phases_other) ph_t.us_per_step /= std::max(1, profile_steps);
    double pairs_force = 0, pairs_other = 0;
    res.gather = s.gather_mode();
    res.force_us = s.time_force_kernel(20, pairs_force, res.gather);
    res.pairs_per_force = pairs_force;
    res.interactions_per_s_force = pairs_force / (res.force_us * 1e-6);
    res.force_us_other = s.time_force_kernel(20, pairs_other, res.gather == 3 ? 1 : 3);
    if (pairs_other != pairs_force)
      throw std::runtime_error("benchmark: the two gather layouts count different pairs");
    res.sim_time = s.time();
    res.created = s.created();
    res.removed = s.removed();
    res.n_active = s.particles().size();
    res.n_inactive = s.open_boundary_counters().n_inactive;
  });
  res.bytes_per_particle = static_cast<double>(free0 - free1) / res.particles;
  return res;
}

}  // namespace cuda
}  // namespace wcf
