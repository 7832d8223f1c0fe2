#pragma once
// Fixed-width lanes of doubles for the pair kernel: one lane per particle of a block, so a block of
// kLanes particles advances through its neighbour slots together. A block's lanes are two
// registers of 8 doubles (GCC vector extensions), which lower to one AVX-512 register each where
// the build host has it and to pairs or quadruples of AVX/SSE2 registers elsewhere (the portable
// build). Every operation is a correctly rounded IEEE operation applied lane by lane, so results
// do not depend on the vector width.
#include <cstdint>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace dem::simd {

// Every helper here is a few instructions that must melt into the kernel's loop (always_inline):
// a call would pass a block's registers through memory.

/// One register of the host's natural width for doubles (a zmm with AVX-512).
using Reg = double __attribute__((vector_size(8 * sizeof(double))));
using RegMask = std::int64_t __attribute__((vector_size(8 * sizeof(std::int64_t))));

/// Lanes per block: two registers' worth. The pair law is a long chain of dependent operations
/// (from the neighbour index through the loads, the square root and the divisions to the
/// accumulated force), so one register's worth of pairs leaves the core waiting; two independent
/// halves evaluated side by side keep it busy.
inline constexpr int kLanes = 16;

/// Result of comparing two VecD: all bits set in a lane where the comparison holds.
struct Mask {
    RegMask lo{}, hi{};
    [[gnu::always_inline]] friend Mask operator&(Mask a, Mask b) {
        return {a.lo & b.lo, a.hi & b.hi};
    }
    [[gnu::always_inline]] friend Mask operator|(Mask a, Mask b) {
        return {a.lo | b.lo, a.hi | b.hi};
    }
    [[gnu::always_inline]] friend Mask operator~(Mask a) { return {~a.lo, ~a.hi}; }
    [[gnu::always_inline]] Mask& operator|=(Mask b) { return *this = *this | b; }
    [[gnu::always_inline]] Mask& operator&=(Mask b) { return *this = *this & b; }
};

/// kLanes doubles as two registers; every operation applies to both halves, so the compiler emits
/// two independent instructions for each.
struct VecD {
    Reg lo{}, hi{};
    VecD() = default;
    [[gnu::always_inline]] VecD(Reg l, Reg h) : lo(l), hi(h) {}
    [[gnu::always_inline]] VecD(double s)
        : lo(Reg{} + s), hi(Reg{} + s) {} // NOLINT: scalars broadcast implicitly
    [[gnu::always_inline]] double operator[](int l) const { return l < 8 ? lo[l] : hi[l - 8]; }

    [[gnu::always_inline]] friend VecD operator+(VecD a, VecD b) {
        return {a.lo + b.lo, a.hi + b.hi};
    }
    [[gnu::always_inline]] friend VecD operator-(VecD a, VecD b) {
        return {a.lo - b.lo, a.hi - b.hi};
    }
    [[gnu::always_inline]] friend VecD operator*(VecD a, VecD b) {
        return {a.lo * b.lo, a.hi * b.hi};
    }
    [[gnu::always_inline]] friend VecD operator/(VecD a, VecD b) {
        return {a.lo / b.lo, a.hi / b.hi};
    }
    [[gnu::always_inline]] friend VecD operator-(VecD a) { return {-a.lo, -a.hi}; }
    [[gnu::always_inline]] VecD& operator+=(VecD b) { return *this = *this + b; }
    [[gnu::always_inline]] VecD& operator-=(VecD b) { return *this = *this - b; }
    [[gnu::always_inline]] friend Mask operator<(VecD a, VecD b) {
        return {a.lo < b.lo, a.hi < b.hi};
    }
    [[gnu::always_inline]] friend Mask operator>(VecD a, VecD b) {
        return {a.lo > b.lo, a.hi > b.hi};
    }
    [[gnu::always_inline]] friend Mask operator!=(VecD a, VecD b) {
        return {a.lo != b.lo, a.hi != b.hi};
    }
};

[[gnu::always_inline]] inline VecD broadcast(double v) {
    return VecD(v);
}
[[gnu::always_inline]] inline VecD select(Mask m, VecD yes, VecD no) {
    return {m.lo ? yes.lo : no.lo, m.hi ? yes.hi : no.hi};
}
/// Lane-wise larger of a and b (vmaxpd; no NaN reaches it).
[[gnu::always_inline]] inline VecD max(VecD a, VecD b) {
    return {a.lo > b.lo ? a.lo : b.lo, a.hi > b.hi ? a.hi : b.hi};
}
[[gnu::always_inline]] inline VecD zeroUnless(Mask m, VecD v) {
    return {m.lo ? v.lo : Reg{}, m.hi ? v.hi : Reg{}};
}

[[gnu::always_inline]] inline bool any(RegMask m) {
#if defined(__AVX512F__)
    const __m512i bits = reinterpret_cast<__m512i>(m);
    return _mm512_test_epi64_mask(bits, bits) != 0;
#else
    std::int64_t r = 0;
    for (int k = 0; k < 8; ++k)
        r |= m[k];
    return r != 0;
#endif
}
[[gnu::always_inline]] inline bool any(Mask m) {
    return any(m.lo | m.hi);
}
/// Whether any lane of a or b has any bit set (-0.0 counts: bits, not values).
[[gnu::always_inline]] inline bool anyBitSet(VecD a, VecD b) {
    return any(reinterpret_cast<RegMask>(a.lo) | reinterpret_cast<RegMask>(a.hi) |
               reinterpret_cast<RegMask>(b.lo) | reinterpret_cast<RegMask>(b.hi));
}

/// Lane-wise square root; with -fno-math-errno (set for libdem) this is one vector instruction.
[[gnu::always_inline]] inline Reg sqrt(Reg a) {
    Reg r;
    for (int k = 0; k < 8; ++k)
        r[k] = __builtin_sqrt(a[k]);
    return r;
}
[[gnu::always_inline]] inline VecD sqrt(VecD a) {
    return {sqrt(a.lo), sqrt(a.hi)};
}

/// |a| by clearing the sign bit (as std::fabs: -0.0 becomes +0.0).
[[gnu::always_inline]] inline Reg abs(Reg a) {
    const RegMask magnitude = RegMask{} + 0x7fffffffffffffffLL;
    return reinterpret_cast<Reg>(reinterpret_cast<RegMask>(a) & magnitude);
}
[[gnu::always_inline]] inline VecD abs(VecD a) {
    return {abs(a.lo), abs(a.hi)};
}

/// One register of doubles from p (unaligned).
[[gnu::always_inline]] inline Reg loadReg(const double* p) {
    Reg v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}
[[gnu::always_inline]] inline VecD load(const double* p) {
    VecD v;
    __builtin_memcpy(&v.lo, p, sizeof v.lo);
    __builtin_memcpy(&v.hi, p + 8, sizeof v.hi);
    return v;
}
[[gnu::always_inline]] inline void store(double* p, VecD v) {
    __builtin_memcpy(p, &v.lo, sizeof v.lo);
    __builtin_memcpy(p + 8, &v.hi, sizeof v.hi);
}

/// What the pair kernel reads of a particle, in one 64-byte record: a block's particles and each
/// neighbour slot are loaded as kLanes records and transposed in registers (no gathers).
struct alignas(64) ParticleRecord {
    // The order matters: the fields the kernel does not read (omega, and mass unless it computes
    // eta_n per pair) are the pair the transpose's last round takes together, so two of its
    // shuffles are never needed.
    double x, y, omega, vy, vx, radius, mass;
    double radius_omega; ///< radius * omega (LAMMPS's product), kept by whoever writes omega
};
static_assert(sizeof(ParticleRecord) == sizeof(Reg));

/// Records of kLanes particles, transposed: one field per vector (a kernel that reads no mass
/// leaves its shuffles unused, and the compiler drops them).
struct RecordLanes {
    VecD x, y, vx, vy, radius, radius_omega, mass;
};

/// An 8 x 8 transpose in registers: out[c][r] = in[r][c] (three rounds of two-source shuffles,
/// which the compiler maps to the host's instructions). Records to fields and fields to records.
[[gnu::always_inline]] inline void transpose8(const Reg (&in)[8], Reg (&out)[8]) {
    Reg t[8];
    for (int k = 0; k < 8; k += 2) {
        t[k] = __builtin_shufflevector(in[k], in[k + 1], 0, 8, 2, 10, 4, 12, 6, 14);
        t[k + 1] = __builtin_shufflevector(in[k], in[k + 1], 1, 9, 3, 11, 5, 13, 7, 15);
    }
    // Pairs of 128-bit halves: u0 holds columns 0 and 4 of rows 0-3, u1 columns 2 and 6, u2
    // columns 1 and 5, u3 columns 3 and 7; u4-u7 the same for rows 4-7.
    const auto even = [](Reg a, Reg b) {
        return __builtin_shufflevector(a, b, 0, 1, 4, 5, 8, 9, 12, 13);
    };
    const auto odd = [](Reg a, Reg b) {
        return __builtin_shufflevector(a, b, 2, 3, 6, 7, 10, 11, 14, 15);
    };
    const Reg u0 = even(t[0], t[2]), u1 = odd(t[0], t[2]);
    const Reg u2 = even(t[1], t[3]), u3 = odd(t[1], t[3]);
    const Reg u4 = even(t[4], t[6]), u5 = odd(t[4], t[6]);
    const Reg u6 = even(t[5], t[7]), u7 = odd(t[5], t[7]);
    out[0] = even(u0, u4);
    out[4] = odd(u0, u4);
    out[2] = even(u1, u5);
    out[6] = odd(u1, u5);
    out[1] = even(u2, u6);
    out[5] = odd(u2, u6);
    out[3] = even(u3, u7);
    out[7] = odd(u3, u7);
}

/// Records rec[idx[0]], ..., rec[idx[7]], one field per register.
struct RecordRegs {
    Reg x, y, vx, vy, radius, radius_omega, mass;
};
[[gnu::always_inline]] inline RecordRegs loadTransposedHalf(const ParticleRecord* rec,
                                                            const std::uint32_t* idx) {
    Reg rows[8];
    for (int k = 0; k < 8; ++k)
        __builtin_memcpy(&rows[k], &rec[idx[k]].x, sizeof(Reg));
    Reg f[8];
    transpose8(rows, f);
    return {f[0], f[1], f[4], f[3], f[5], f[7], f[6]}; // x, y, vx, vy, radius, radius_omega, mass
}

/// The 8 fields of 8 consecutive records, one field per register (in ParticleRecord's order:
/// x, y, omega, vy, vx, radius, mass, radius_omega), and back.
[[gnu::always_inline]] inline void loadFields(const ParticleRecord* rec, Reg (&fields)[8]) {
    Reg rows[8];
    for (int k = 0; k < 8; ++k)
        __builtin_memcpy(&rows[k], &rec[k].x, sizeof(Reg));
    transpose8(rows, fields);
}
[[gnu::always_inline]] inline void storeFields(ParticleRecord* rec, const Reg (&fields)[8]) {
    Reg rows[8];
    transpose8(fields, rows);
    for (int k = 0; k < 8; ++k)
        __builtin_memcpy(&rec[k].x, &rows[k], sizeof(Reg));
}

/// Records rec[idx[0]], ..., rec[idx[kLanes - 1]] transposed, one 8 x 8 transpose per half.
[[gnu::always_inline]] inline RecordLanes loadTransposed(const ParticleRecord* rec,
                                                         const std::uint32_t* idx) {
    static_assert(kLanes == 16, "two halves of 8 records");
    const RecordRegs a = loadTransposedHalf(rec, idx), b = loadTransposedHalf(rec, idx + 8);
    return {{a.x, b.x},      {a.y, b.y},           {a.vx, b.vx},
            {a.vy, b.vy},    {a.radius, b.radius}, {a.radius_omega, b.radius_omega},
            {a.mass, b.mass}};
}

} // namespace dem::simd
