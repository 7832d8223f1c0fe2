#pragma once
// Fixed-width lanes of doubles for the pair kernel: one lane per particle of a block, so a block of
// kLanes particles advances through its neighbour slots together. Written with GCC vector
// extensions, which lower to one AVX-512 register where the build host has it and to pairs or
// quadruples of AVX/SSE2 registers elsewhere (the portable build). Every operation is a correctly
// rounded IEEE operation applied lane by lane, so results do not depend on the vector width.
#include <cstdint>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace dem::simd {

inline constexpr int kLanes = 8;

using VecD = double __attribute__((vector_size(kLanes * sizeof(double))));
/// Result of comparing two VecD: all bits set in a lane where the comparison holds.
using Mask = std::int64_t __attribute__((vector_size(kLanes * sizeof(std::int64_t))));

inline VecD broadcast(double v) {
    return VecD{} + v;
}
inline VecD select(Mask m, VecD yes, VecD no) {
    return m ? yes : no;
}
inline VecD zeroUnless(Mask m, VecD v) {
    return m ? v : VecD{};
}

inline bool any(Mask m) {
#if defined(__AVX512F__)
    const __m512i bits = reinterpret_cast<__m512i>(m);
    return _mm512_test_epi64_mask(bits, bits) != 0;
#else
    std::int64_t r = 0;
    for (int k = 0; k < kLanes; ++k)
        r |= m[k];
    return r != 0;
#endif
}

/// Lane-wise square root; with -fno-math-errno (set for libdem) this is one vector instruction.
inline VecD sqrt(VecD a) {
    VecD r;
    for (int k = 0; k < kLanes; ++k)
        r[k] = __builtin_sqrt(a[k]);
    return r;
}

/// |a| by clearing the sign bit (as std::fabs: -0.0 becomes +0.0).
inline VecD abs(VecD a) {
    const Mask magnitude = Mask{} + 0x7fffffffffffffffLL;
    return reinterpret_cast<VecD>(reinterpret_cast<Mask>(a) & magnitude);
}

inline VecD load(const double* p) {
    VecD v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}
inline void store(double* p, VecD v) {
    __builtin_memcpy(p, &v, sizeof v);
}

/// What the pair kernel reads of a particle, in one 64-byte record: a block's particles and each
/// neighbour slot are loaded as kLanes records and transposed in registers (no gathers).
struct alignas(64) ParticleRecord {
    double x, y, vx, vy, omega, radius, mass, unused;
};
static_assert(sizeof(ParticleRecord) == kLanes * sizeof(double));

/// Records of kLanes particles, transposed: one field per vector.
struct RecordLanes {
    VecD x, y, vx, vy, omega, radius, mass;
};

/// Records rec[idx[0]], ..., rec[idx[kLanes - 1]] transposed: an 8 x 8 transpose in registers
/// (three rounds of two-source shuffles, which the compiler maps to the host's instructions).
inline RecordLanes loadTransposed(const ParticleRecord* rec, const std::uint32_t* idx) {
    static_assert(kLanes == 8, "the transpose below is written for 8 lanes");
    VecD r[kLanes];
    for (int k = 0; k < kLanes; ++k)
        r[k] = load(&rec[idx[k]].x);
    VecD t[kLanes];
    for (int k = 0; k < kLanes; k += 2) {
        t[k] = __builtin_shufflevector(r[k], r[k + 1], 0, 8, 2, 10, 4, 12, 6, 14);
        t[k + 1] = __builtin_shufflevector(r[k], r[k + 1], 1, 9, 3, 11, 5, 13, 7, 15);
    }
    // Pairs of 128-bit halves: u0 holds fields 0 and 4 of rows 0-3, u1 fields 2 and 6, u2 fields
    // 1 and 5, u3 fields 3 and 7; u4-u7 the same for rows 4-7.
#define DEM_EVEN_HALVES(a, b) __builtin_shufflevector(a, b, 0, 1, 4, 5, 8, 9, 12, 13)
#define DEM_ODD_HALVES(a, b) __builtin_shufflevector(a, b, 2, 3, 6, 7, 10, 11, 14, 15)
    const VecD u0 = DEM_EVEN_HALVES(t[0], t[2]), u1 = DEM_ODD_HALVES(t[0], t[2]);
    const VecD u2 = DEM_EVEN_HALVES(t[1], t[3]), u3 = DEM_ODD_HALVES(t[1], t[3]);
    const VecD u4 = DEM_EVEN_HALVES(t[4], t[6]), u5 = DEM_ODD_HALVES(t[4], t[6]);
    const VecD u6 = DEM_EVEN_HALVES(t[5], t[7]), u7 = DEM_ODD_HALVES(t[5], t[7]);
    RecordLanes out;
    out.x = DEM_EVEN_HALVES(u0, u4);
    out.omega = DEM_ODD_HALVES(u0, u4);
    out.vx = DEM_EVEN_HALVES(u1, u5);
    out.mass = DEM_ODD_HALVES(u1, u5);
    out.y = DEM_EVEN_HALVES(u2, u6);
    out.radius = DEM_ODD_HALVES(u2, u6);
    out.vy = DEM_EVEN_HALVES(u3, u7);
#undef DEM_EVEN_HALVES
#undef DEM_ODD_HALVES
    return out;
}

} // namespace dem::simd
