/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    The lane types the contact kernels are written for: a kernel is a
    template on its lane type, so that one text gives the one-pair path
    (double, its masks bool) and the several-pairs-at-a-time paths (Lane2,
    an SSE2 register of two doubles, its masks Mask2; Lane4, an AVX2
    register of four, its masks Mask4; Lane8, an AVX-512 register of
    eight, its masks Mask8) with the same operations in the same order:
    bitwise the same results by construction.

    A lane type has +, -, *, / and the comparisons > and <= (a mask), and
    the functions select(mask, a, b), absL, copysignL, sqrtL, maxL. A
    kernel keeps every lane's operations valid (no square root of a
    negative number, no division by zero): OpenFOAM traps floating-point
    exceptions (FOAM_SIGFPE), also in the lanes whose results are dropped.

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demLanes_H
#define aeolianDEM_demLanes_H

#include <cmath>

#if defined(__SSE2__) && !defined(AEOLIAN_DEM_NO_SSE2)
    // (GCC 12's AVX-512 intrinsics start some results from an undefined
    // register, which it then reports as (maybe) uninitialised where they
    // are inlined: a false report, kept out for the header's lines)
    #if defined(__GNUC__) && !defined(__clang__)
        #pragma GCC diagnostic push
        #pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
        #pragma GCC diagnostic ignored "-Wuninitialized"
    #endif
    #include <immintrin.h>
    #if defined(__GNUC__) && !defined(__clang__)
        #pragma GCC diagnostic pop
    #endif
    #define AEOLIAN_DEM_SSE2
#endif

namespace aeolian
{
namespace dem
{

// * * * * * * * * * * * * * * * Scalar lane  * * * * * * * * * * * * * * * //

inline double select(const bool m, const double a, const double b)
{
    return m ? a : b;
}
inline double absL(const double a) { return std::abs(a); }
inline double copysignL(const double mag, const double s)
{
    return std::copysign(mag, s);
}
inline double sqrtL(const double a) { return std::sqrt(a); }
inline double maxL(const double a, const double b) { return a > b ? a : b; }


// * * * * * * * * * * * * * * * SSE2 lanes * * * * * * * * * * * * * * * * //

#ifdef AEOLIAN_DEM_SSE2

//- Two doubles, one per pair
struct Lane2
{
    __m128d v;
    Lane2() {}
    explicit Lane2(const __m128d a) : v(a) {}
    //- The same value in both lanes
    Lane2(const double a) : v(_mm_set1_pd(a)) {}
};

//- A comparison's result: all bits set in a lane where it holds
struct Mask2
{
    __m128d v;
    //- Bit k set where lane k holds
    int bits() const { return _mm_movemask_pd(v); }
};

inline Lane2 operator+(const Lane2 a, const Lane2 b)
{
    return Lane2(_mm_add_pd(a.v, b.v));
}
inline Lane2 operator-(const Lane2 a, const Lane2 b)
{
    return Lane2(_mm_sub_pd(a.v, b.v));
}
inline Lane2 operator*(const Lane2 a, const Lane2 b)
{
    return Lane2(_mm_mul_pd(a.v, b.v));
}
inline Lane2 operator/(const Lane2 a, const Lane2 b)
{
    return Lane2(_mm_div_pd(a.v, b.v));
}
inline Lane2 operator-(const Lane2 a)
{
    return Lane2(_mm_xor_pd(a.v, _mm_set1_pd(-0.0)));
}
inline Mask2 operator>(const Lane2 a, const Lane2 b)
{
    return Mask2{_mm_cmpgt_pd(a.v, b.v)};
}
inline Mask2 operator<=(const Lane2 a, const Lane2 b)
{
    return Mask2{_mm_cmple_pd(a.v, b.v)};
}
inline Mask2 operator&&(const Mask2 a, const Mask2 b)
{
    return Mask2{_mm_and_pd(a.v, b.v)};
}
inline Mask2 operator!(const Mask2 a)
{
    return Mask2{_mm_xor_pd(a.v, _mm_castsi128_pd(_mm_set1_epi32(-1)))};
}
inline Lane2 select(const Mask2 m, const Lane2 a, const Lane2 b)
{
    return Lane2(_mm_or_pd(_mm_and_pd(m.v, a.v), _mm_andnot_pd(m.v, b.v)));
}
inline Lane2 absL(const Lane2 a)
{
    return Lane2(_mm_andnot_pd(_mm_set1_pd(-0.0), a.v));
}
inline Lane2 copysignL(const Lane2 mag, const Lane2 s)
{
    const __m128d sign = _mm_set1_pd(-0.0);
    return Lane2
    (
        _mm_or_pd(_mm_andnot_pd(sign, mag.v), _mm_and_pd(sign, s.v))
    );
}
inline Lane2 sqrtL(const Lane2 a) { return Lane2(_mm_sqrt_pd(a.v)); }
inline Lane2 maxL(const Lane2 a, const Lane2 b)
{
    return Lane2(_mm_max_pd(a.v, b.v));
}

#endif


// * * * * * * * * * * * * * * * AVX2 lanes * * * * * * * * * * * * * * * * //

// (a build for a CPU with AVX2, -mavx2: etc/bashrc sets it where the build
// machine has it; without FMA and with -ffp-contract=off the lanes do the
// scalar path's IEEE operations, so the results stay bitwise the same)
#if defined(AEOLIAN_DEM_SSE2) && defined(__AVX2__) && !defined(AEOLIAN_DEM_NO_AVX2)

#define AEOLIAN_DEM_AVX2

//- Four doubles, one per pair
struct Lane4
{
    __m256d v;
    Lane4() {}
    explicit Lane4(const __m256d a) : v(a) {}
    //- The same value in all lanes
    Lane4(const double a) : v(_mm256_set1_pd(a)) {}
};

//- A comparison's result: all bits set in a lane where it holds
struct Mask4
{
    __m256d v;
    //- Bit k set where lane k holds
    int bits() const { return _mm256_movemask_pd(v); }
};

inline Lane4 operator+(const Lane4 a, const Lane4 b)
{
    return Lane4(_mm256_add_pd(a.v, b.v));
}
inline Lane4 operator-(const Lane4 a, const Lane4 b)
{
    return Lane4(_mm256_sub_pd(a.v, b.v));
}
inline Lane4 operator*(const Lane4 a, const Lane4 b)
{
    return Lane4(_mm256_mul_pd(a.v, b.v));
}
inline Lane4 operator/(const Lane4 a, const Lane4 b)
{
    return Lane4(_mm256_div_pd(a.v, b.v));
}
inline Lane4 operator-(const Lane4 a)
{
    return Lane4(_mm256_xor_pd(a.v, _mm256_set1_pd(-0.0)));
}
inline Mask4 operator>(const Lane4 a, const Lane4 b)
{
    return Mask4{_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)};
}
inline Mask4 operator<=(const Lane4 a, const Lane4 b)
{
    return Mask4{_mm256_cmp_pd(a.v, b.v, _CMP_LE_OQ)};
}
inline Mask4 operator&&(const Mask4 a, const Mask4 b)
{
    return Mask4{_mm256_and_pd(a.v, b.v)};
}
inline Mask4 operator!(const Mask4 a)
{
    return Mask4{_mm256_xor_pd(a.v, _mm256_castsi256_pd(_mm256_set1_epi32(-1)))};
}
inline Lane4 select(const Mask4 m, const Lane4 a, const Lane4 b)
{
    return Lane4(_mm256_blendv_pd(b.v, a.v, m.v));
}
inline Lane4 absL(const Lane4 a)
{
    return Lane4(_mm256_andnot_pd(_mm256_set1_pd(-0.0), a.v));
}
inline Lane4 copysignL(const Lane4 mag, const Lane4 s)
{
    const __m256d sign = _mm256_set1_pd(-0.0);
    return Lane4
    (
        _mm256_or_pd(_mm256_andnot_pd(sign, mag.v), _mm256_and_pd(sign, s.v))
    );
}
inline Lane4 sqrtL(const Lane4 a) { return Lane4(_mm256_sqrt_pd(a.v)); }
inline Lane4 maxL(const Lane4 a, const Lane4 b)
{
    return Lane4(_mm256_max_pd(a.v, b.v));
}

#endif


// * * * * * * * * * * * * * * * AVX-512 lanes  * * * * * * * * * * * * * * //

// (a build for a CPU with AVX-512 F, DQ and VL, -mavx512f -mavx512dq
// -mavx512vl: etc/bashrc sets them where the build machine has them; the
// same IEEE operations as the scalar path, without FMA; VL for the masked
// loads of the 3D grains' vectors)
#if defined(AEOLIAN_DEM_AVX2) && defined(__AVX512F__) && defined(__AVX512DQ__) \
 && defined(__AVX512VL__) && !defined(AEOLIAN_DEM_NO_AVX512)

#define AEOLIAN_DEM_AVX512

//- Eight doubles, one per pair
struct Lane8
{
    __m512d v;
    Lane8() {}
    explicit Lane8(const __m512d a) : v(a) {}
    //- The same value in all lanes
    Lane8(const double a) : v(_mm512_set1_pd(a)) {}
};

//- A comparison's result: bit k set where lane k holds
struct Mask8
{
    __mmask8 m;
    int bits() const { return int(m); }
};

inline Lane8 operator+(const Lane8 a, const Lane8 b)
{
    return Lane8(_mm512_add_pd(a.v, b.v));
}
inline Lane8 operator-(const Lane8 a, const Lane8 b)
{
    return Lane8(_mm512_sub_pd(a.v, b.v));
}
inline Lane8 operator*(const Lane8 a, const Lane8 b)
{
    return Lane8(_mm512_mul_pd(a.v, b.v));
}
inline Lane8 operator/(const Lane8 a, const Lane8 b)
{
    return Lane8(_mm512_div_pd(a.v, b.v));
}
inline Lane8 operator-(const Lane8 a)
{
    return Lane8(_mm512_xor_pd(a.v, _mm512_set1_pd(-0.0)));
}
inline Mask8 operator>(const Lane8 a, const Lane8 b)
{
    return Mask8{_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)};
}
inline Mask8 operator<=(const Lane8 a, const Lane8 b)
{
    return Mask8{_mm512_cmp_pd_mask(a.v, b.v, _CMP_LE_OQ)};
}
inline Mask8 operator&&(const Mask8 a, const Mask8 b)
{
    return Mask8{__mmask8(a.m & b.m)};
}
inline Mask8 operator!(const Mask8 a)
{
    return Mask8{__mmask8(~a.m)};
}
inline Lane8 select(const Mask8 m, const Lane8 a, const Lane8 b)
{
    return Lane8(_mm512_mask_blend_pd(m.m, b.v, a.v));
}
inline Lane8 absL(const Lane8 a)
{
    return Lane8(_mm512_andnot_pd(_mm512_set1_pd(-0.0), a.v));
}
inline Lane8 copysignL(const Lane8 mag, const Lane8 s)
{
    const __m512d sign = _mm512_set1_pd(-0.0);
    return Lane8
    (
        _mm512_or_pd(_mm512_andnot_pd(sign, mag.v), _mm512_and_pd(sign, s.v))
    );
}
inline Lane8 sqrtL(const Lane8 a) { return Lane8(_mm512_sqrt_pd(a.v)); }
inline Lane8 maxL(const Lane8 a, const Lane8 b)
{
    return Lane8(_mm512_max_pd(a.v, b.v));
}

#endif


// * * * * * * * * * * * * * Two lanes side by side  * * * * * * * * * * * * //

//- Two registers of a lane type L (of W lanes each) as one of 2 W lanes:
//  two independent chains of operations per step of a loop, for the
//  processor to overlap (the latencies of the square root and the
//  division); each lane's operations are those of L
template<class L, int W>
struct Twin
{
    L a, b;
    Twin() {}
    Twin(const L x, const L y) : a(x), b(y) {}
    Twin(const double s) : a(s), b(s) {}
};

template<class M, int W>
struct TwinMask
{
    M a, b;
    int bits() const { return a.bits() | (b.bits() << W); }
};

template<class L, int W>
inline Twin<L, W> operator+(const Twin<L, W>& x, const Twin<L, W>& y)
{
    return Twin<L, W>(x.a + y.a, x.b + y.b);
}
template<class L, int W>
inline Twin<L, W> operator-(const Twin<L, W>& x, const Twin<L, W>& y)
{
    return Twin<L, W>(x.a - y.a, x.b - y.b);
}
template<class L, int W>
inline Twin<L, W> operator*(const Twin<L, W>& x, const Twin<L, W>& y)
{
    return Twin<L, W>(x.a*y.a, x.b*y.b);
}
template<class L, int W>
inline Twin<L, W> operator/(const Twin<L, W>& x, const Twin<L, W>& y)
{
    return Twin<L, W>(x.a/y.a, x.b/y.b);
}
template<class L, int W>
inline Twin<L, W> operator-(const Twin<L, W>& x)
{
    return Twin<L, W>(-x.a, -x.b);
}
template<class L, int W>
inline auto operator>(const Twin<L, W>& x, const Twin<L, W>& y)
    -> TwinMask<decltype(x.a > y.a), W>
{
    return {x.a > y.a, x.b > y.b};
}
template<class L, int W>
inline auto operator<=(const Twin<L, W>& x, const Twin<L, W>& y)
    -> TwinMask<decltype(x.a <= y.a), W>
{
    return {x.a <= y.a, x.b <= y.b};
}
template<class M, int W>
inline TwinMask<M, W> operator&&(const TwinMask<M, W>& x, const TwinMask<M, W>& y)
{
    return {x.a && y.a, x.b && y.b};
}
template<class M, int W>
inline TwinMask<M, W> operator!(const TwinMask<M, W>& x)
{
    return {!x.a, !x.b};
}
template<class M, class L, int W>
inline Twin<L, W> select
(
    const TwinMask<M, W>& m, const Twin<L, W>& x, const Twin<L, W>& y
)
{
    return Twin<L, W>(select(m.a, x.a, y.a), select(m.b, x.b, y.b));
}
template<class L, int W>
inline Twin<L, W> absL(const Twin<L, W>& x)
{
    return Twin<L, W>(absL(x.a), absL(x.b));
}
template<class L, int W>
inline Twin<L, W> copysignL(const Twin<L, W>& mag, const Twin<L, W>& s)
{
    return Twin<L, W>(copysignL(mag.a, s.a), copysignL(mag.b, s.b));
}
template<class L, int W>
inline Twin<L, W> sqrtL(const Twin<L, W>& x)
{
    return Twin<L, W>(sqrtL(x.a), sqrtL(x.b));
}
template<class L, int W>
inline Twin<L, W> maxL(const Twin<L, W>& x, const Twin<L, W>& y)
{
    return Twin<L, W>(maxL(x.a, y.a), maxL(x.b, y.b));
}

} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
