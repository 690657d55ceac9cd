/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    exp and log of doubles, one at a time and four at a time (AVX2), by
    the same operations in the same order: the four-lane results are
    bitwise those of the one-lane functions (the drag law's vector path and
    its one-grain path give the same drag). Within a few units in the last
    place of the exact values (testCloud fastMathAgainstLibm).

    exp: x = k ln2 + r (Cody-Waite: ln2 in two parts, k ln2_hi exact),
    |r| <= ln2/2, exp(r) by its Taylor polynomial to r^13 (truncation
    below 1e-17 relative; Estrin's scheme), times 2^k built in the
    exponent bits. Arguments
    outside [-700, 700] and not-a-number go to std::exp.

    log: x = m 2^e with m in [sqrt(1/2), sqrt(2)) from the bits,
    log(m) = 2 atanh(s), s = (m - 1)/(m + 1), by its series to s^23
    (truncation below 1e-18 relative; Estrin's scheme), plus e ln2 in two
    parts. Arguments
    that are not positive normal finite numbers go to std::log.

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demFastMath_H
#define aeolianDEM_demFastMath_H

#include "demLanes.H"
#include <cmath>
#include <cstdint>
#include <cstring>

namespace aeolian
{
namespace dem
{
namespace fastMath
{

// Constants (fdlibm's split of ln 2: ln2Hi has trailing zero bits, so
// k ln2Hi is exact for |k| < 2^20)
static constexpr double log2e = 1.44269504088896338700e+00;
static constexpr double ln2Hi = 6.93147180369123816490e-01;
static constexpr double ln2Lo = 1.90821492927058770002e-10;
static constexpr double sqrt2 = 1.41421356237309504880e+00;
static constexpr double expMax = 700;
// 1/n!, n = 0 .. 13
static constexpr double expC[14] =
{
    1.0, 1.0, 0.5, 1.0/6.0, 1.0/24.0, 1.0/120.0, 1.0/720.0, 1.0/5040.0,
    1.0/40320.0, 1.0/362880.0, 1.0/3628800.0, 1.0/39916800.0,
    1.0/479001600.0, 1.0/6227020800.0
};
// 1/(2j + 3), j = 0 .. 10
static constexpr double logC[11] =
{
    1.0/3, 1.0/5, 1.0/7, 1.0/9, 1.0/11, 1.0/13, 1.0/15, 1.0/17, 1.0/19,
    1.0/21, 1.0/23
};

inline std::uint64_t bitsOf(const double x)
{
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

inline double fromBits(const std::uint64_t b)
{
    double x;
    std::memcpy(&x, &b, sizeof x);
    return x;
}


//- exp(x), one at a time
inline double exp(const double x)
{
    if (!(std::abs(x) <= expMax)) return std::exp(x);
    const double k = std::nearbyint(x*log2e);
    const double r = (x - k*ln2Hi) - k*ln2Lo;
    // (Estrin's scheme: a short chain of operations)
    const double r2 = r*r, r4 = r2*r2, r8 = r4*r4;
    const double w0 = (expC[0] + expC[1]*r) + (expC[2] + expC[3]*r)*r2;
    const double w1 = (expC[4] + expC[5]*r) + (expC[6] + expC[7]*r)*r2;
    const double w2 = (expC[8] + expC[9]*r) + (expC[10] + expC[11]*r)*r2;
    const double w3 = expC[12] + expC[13]*r;
    const double p = (w0 + w1*r4) + (w2 + w3*r4)*r8;
    const std::int64_t n = std::int64_t(k);
    return p*fromBits(std::uint64_t(n + 1023) << 52);
}


//- log(x), one at a time
inline double log(const double x)
{
    const std::uint64_t b = bitsOf(x);
    const std::uint64_t ef = b >> 52;
    // (positive, normal, finite: the exponent field 1..2046, no sign)
    if (ef == 0 || ef >= 2047) return std::log(x);
    double e = double(std::int64_t(ef)) - 1023.0;
    double m = fromBits((b & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull);
    if (m > sqrt2)
    {
        m = 0.5*m;
        e = e + 1.0;
    }
    const double f = m - 1.0;
    const double s = f/(2.0 + f);
    const double z = s*s;
    // (Estrin's scheme, as exp)
    const double z2 = z*z, z4 = z2*z2, z8 = z4*z4;
    const double w0 = (logC[0] + logC[1]*z) + (logC[2] + logC[3]*z)*z2;
    const double w1 = (logC[4] + logC[5]*z) + (logC[6] + logC[7]*z)*z2;
    const double w2 = (logC[8] + logC[9]*z) + logC[10]*z2;
    const double R = ((w0 + w1*z4) + w2*z8)*z;
    const double hs = s + s;
    const double lm = hs + hs*R;
    return e*ln2Hi + (lm + e*ln2Lo);
}


#ifdef AEOLIAN_DEM_AVX2

//- a + b t of four lanes (the polynomials' step: add(a, mul(b, t)), as
//  the one-lane functions' a + b*t)
inline __m256d lin4(const __m256d a, const __m256d b, const __m256d t)
{
    return _mm256_add_pd(a, _mm256_mul_pd(b, t));
}


//- exp of four lanes: each lane's operations those of exp()
inline __m256d exp4(const __m256d x)
{
    const __m256d absX = _mm256_andnot_pd(_mm256_set1_pd(-0.0), x);
    const int inRange = _mm256_movemask_pd
    (
        _mm256_cmp_pd(absX, _mm256_set1_pd(expMax), _CMP_LE_OQ)
    );
    // (a lane outside: std::exp for it, after the others)
    const __m256d xs = inRange == 0xF
        ? x
        : _mm256_blendv_pd
          (
              _mm256_setzero_pd(), x,
              _mm256_cmp_pd(absX, _mm256_set1_pd(expMax), _CMP_LE_OQ)
          );
    const __m256d k = _mm256_round_pd
    (
        _mm256_mul_pd(xs, _mm256_set1_pd(log2e)),
        _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC
    );
    const __m256d r = _mm256_sub_pd
    (
        _mm256_sub_pd(xs, _mm256_mul_pd(k, _mm256_set1_pd(ln2Hi))),
        _mm256_mul_pd(k, _mm256_set1_pd(ln2Lo))
    );
    auto c = [](const int i) { return _mm256_set1_pd(expC[i]); };
    const __m256d r2 = _mm256_mul_pd(r, r);
    const __m256d r4 = _mm256_mul_pd(r2, r2);
    const __m256d r8 = _mm256_mul_pd(r4, r4);
    const __m256d w0 = lin4(lin4(c(0), c(1), r), lin4(c(2), c(3), r), r2);
    const __m256d w1 = lin4(lin4(c(4), c(5), r), lin4(c(6), c(7), r), r2);
    const __m256d w2 = lin4(lin4(c(8), c(9), r), lin4(c(10), c(11), r), r2);
    const __m256d w3 = lin4(c(12), c(13), r);
    const __m256d p = lin4(lin4(w0, w1, r4), lin4(w2, w3, r4), r8);
    // (k as a 64-bit integer: k + 1.5 2^52 holds it in its low bits)
    const __m256d magic = _mm256_set1_pd(6755399441055744.0);
    const __m256i n = _mm256_sub_epi64
    (
        _mm256_castpd_si256(_mm256_add_pd(k, magic)),
        _mm256_castpd_si256(magic)
    );
    const __m256d two = _mm256_castsi256_pd
    (
        _mm256_slli_epi64(_mm256_add_epi64(n, _mm256_set1_epi64x(1023)), 52)
    );
    __m256d y = _mm256_mul_pd(p, two);
    if (inRange != 0xF)
    {
        double X[4], Y[4];
        _mm256_storeu_pd(X, x);
        _mm256_storeu_pd(Y, y);
        for (int l = 0; l < 4; ++l)
        {
            if (!((inRange >> l) & 1)) Y[l] = std::exp(X[l]);
        }
        y = _mm256_loadu_pd(Y);
    }
    return y;
}


//- log of four lanes: each lane's operations those of log()
inline __m256d log4(const __m256d x)
{
    const __m256i b = _mm256_castpd_si256(x);
    const __m256i ef = _mm256_srli_epi64(b, 52);
    // (exponent field 1..2046: positive normal finite)
    const __m256i bad = _mm256_or_si256
    (
        _mm256_cmpeq_epi64(ef, _mm256_setzero_si256()),
        _mm256_cmpgt_epi64(ef, _mm256_set1_epi64x(2046))
    );
    const int nBad = _mm256_movemask_pd(_mm256_castsi256_pd(bad));
    // (the field as a double: OR-ed into the mantissa of 2^52)
    const __m256d two52 = _mm256_set1_pd(4503599627370496.0);
    __m256d e = _mm256_sub_pd
    (
        _mm256_sub_pd
        (
            _mm256_castsi256_pd
            (
                _mm256_or_si256(ef, _mm256_castpd_si256(two52))
            ),
            two52
        ),
        _mm256_set1_pd(1023.0)
    );
    __m256d m = _mm256_castsi256_pd
    (
        _mm256_or_si256
        (
            _mm256_and_si256(b, _mm256_set1_epi64x(0x000FFFFFFFFFFFFFll)),
            _mm256_set1_epi64x(0x3FF0000000000000ll)
        )
    );
    const __m256d big = _mm256_cmp_pd(m, _mm256_set1_pd(sqrt2), _CMP_GT_OQ);
    m = _mm256_blendv_pd(m, _mm256_mul_pd(_mm256_set1_pd(0.5), m), big);
    e = _mm256_blendv_pd(e, _mm256_add_pd(e, _mm256_set1_pd(1.0)), big);
    const __m256d f = _mm256_sub_pd(m, _mm256_set1_pd(1.0));
    const __m256d s = _mm256_div_pd(f, _mm256_add_pd(_mm256_set1_pd(2.0), f));
    const __m256d z = _mm256_mul_pd(s, s);
    auto c = [](const int i) { return _mm256_set1_pd(logC[i]); };
    const __m256d z2 = _mm256_mul_pd(z, z);
    const __m256d z4 = _mm256_mul_pd(z2, z2);
    const __m256d z8 = _mm256_mul_pd(z4, z4);
    const __m256d w0 = lin4(lin4(c(0), c(1), z), lin4(c(2), c(3), z), z2);
    const __m256d w1 = lin4(lin4(c(4), c(5), z), lin4(c(6), c(7), z), z2);
    const __m256d w2 =
        _mm256_add_pd(lin4(c(8), c(9), z), _mm256_mul_pd(c(10), z2));
    const __m256d R = _mm256_mul_pd(lin4(lin4(w0, w1, z4), w2, z8), z);
    const __m256d hs = _mm256_add_pd(s, s);
    const __m256d lm = _mm256_add_pd(hs, _mm256_mul_pd(hs, R));
    __m256d y = _mm256_add_pd
    (
        _mm256_mul_pd(e, _mm256_set1_pd(ln2Hi)),
        _mm256_add_pd(lm, _mm256_mul_pd(e, _mm256_set1_pd(ln2Lo)))
    );
    if (nBad)
    {
        double X[4], Y[4];
        _mm256_storeu_pd(X, x);
        _mm256_storeu_pd(Y, y);
        for (int l = 0; l < 4; ++l)
        {
            if ((nBad >> l) & 1) Y[l] = std::log(X[l]);
        }
        y = _mm256_loadu_pd(Y);
    }
    return y;
}

#endif

} // End namespace fastMath
} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
