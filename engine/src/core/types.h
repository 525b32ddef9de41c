// Basic types and the host/device function qualifier shared by all engine code.
#pragma once

#include <cstdint>

#if defined(__CUDACC__)
#define WCF_HD __host__ __device__
#else
#define WCF_HD
#endif

namespace wcf {

// Particle types of the WCFSNAP format (docs/formats.md, section 1).
enum ParticleType : std::uint8_t {
  kFluid = 0,
  kBoundary = 1,  // fixed wall/bed particle
  kInlet = 2,     // inlet buffer (treated as fluid until open boundaries exist)
  kOutlet = 3,    // outlet buffer (treated as fluid until open boundaries exist)
};
constexpr int kNumTypes = 4;

// Fluid-like particles move and carry the fluid equations (types 0, 2, 3).
WCF_HD inline bool is_fluid_like(std::uint8_t t) { return t != kBoundary; }
// Open-boundary buffer particles (types 2, 3): their motion is imposed.
WCF_HD inline bool is_buffer(std::uint8_t t) { return t == kInlet || t == kOutlet; }

enum class EosKind { morris, tait };
enum class DiffusionKind { none, fourtakas };
enum class BoundaryKind { dbc, mdbc };

}  // namespace wcf
