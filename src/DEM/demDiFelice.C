/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

\*---------------------------------------------------------------------------*/

#include "demDiFelice.H"
#include "demFastMath.H"
#include <algorithm>
#include <cmath>

namespace aeolian
{
namespace dem
{

namespace
{
    const double pi = 3.14159265358979323846;
    const double ln10 = std::log(10.0);
}


double DiFeliceLaw::beta
(
    double d, double alpha, double magUr, double* slope
) const
{
    // Cd0 |ur| pi d^2 rho/8 = CdRe mu pi d/(8 alpha); one logarithm of Re
    // serves Re^0.687 and log10(Re)
    const double Re0 = alpha*rho_*d*magUr/mu_;
    const double Re = std::max(Re0, 1e-12);
    const double lnRe = fastMath::log(Re);
    double CdRe, dlnCdRe;
    if (Re < 1000)
    {
        const double c = 0.15*fastMath::exp(0.687*lnRe);
        CdRe = 24*(1 + c);
        dlnCdRe = 0.687*c/(1 + c);
    }
    else
    {
        CdRe = 0.44*Re;
        dlnCdRe = 1;
    }
    const double l = 1.5 - lnRe/ln10;
    const double g = 0.65*fastMath::exp(-0.5*l*l);
    const double chi = 3.7 - g;
    const double lnAlpha = alpha == 1 ? 0 : fastMath::log(alpha);
    const double alphaPow =
        alpha == 1 ? 1 : fastMath::exp((2 - chi)*lnAlpha);
    const double b = CdRe*mu_*pi*d/(8*alpha)*alphaPow;
    if (slope)
    {
        // dbeta/d|ur| = beta/|ur| dln(beta)/dln(Re) (Re is proportional to
        // |ur|), dln(beta)/dln(Re) = dln(Cd0 Re)/dln(Re) - ln(alpha)
        // dchi/dln(Re), dchi/dln(Re) = -g l/ln(10)
        *slope = Re0 > 1e-12 ? b/magUr*(dlnCdRe + lnAlpha*g*l/ln10) : 0;
    }
    return b;
}


bool DiFeliceLaw::hasLanes()
{
#ifdef AEOLIAN_DEM_AVX2
    return true;
#else
    return false;
#endif
}


void DiFeliceLaw::beta4
(
    const double* d, const double* alpha, const double* magUr,
    double* beta, double* slope
) const
{
#ifdef AEOLIAN_DEM_AVX2
    // beta() on each lane, its branches as selections (a lane's unused
    // branch is finite: no division by zero, no overflow)
    const __m256d D = _mm256_loadu_pd(d);
    const __m256d A = _mm256_loadu_pd(alpha);
    const __m256d U = _mm256_loadu_pd(magUr);
    const __m256d one = _mm256_set1_pd(1.0);
    const __m256d tiny = _mm256_set1_pd(1e-12);
    const __m256d Re0 = _mm256_div_pd
    (
        _mm256_mul_pd
        (
            _mm256_mul_pd(_mm256_mul_pd(A, _mm256_set1_pd(rho_)), D), U
        ),
        _mm256_set1_pd(mu_)
    );
    // (std::max(Re0, 1e-12): Re0 unless 1e-12 is larger)
    const __m256d Re = _mm256_blendv_pd
    (
        Re0, tiny, _mm256_cmp_pd(Re0, tiny, _CMP_LT_OQ)
    );
    const __m256d lnRe = fastMath::log4(Re);
    const __m256d below = _mm256_cmp_pd(Re, _mm256_set1_pd(1000.0), _CMP_LT_OQ);
    const __m256d c = _mm256_mul_pd
    (
        _mm256_set1_pd(0.15),
        fastMath::exp4(_mm256_mul_pd(_mm256_set1_pd(0.687), lnRe))
    );
    const __m256d CdRe = _mm256_blendv_pd
    (
        _mm256_mul_pd(_mm256_set1_pd(0.44), Re),
        _mm256_mul_pd(_mm256_set1_pd(24.0), _mm256_add_pd(one, c)),
        below
    );
    const __m256d dlnCdRe = _mm256_blendv_pd
    (
        one,
        _mm256_div_pd
        (
            _mm256_mul_pd(_mm256_set1_pd(0.687), c), _mm256_add_pd(one, c)
        ),
        below
    );
    const __m256d L10 = _mm256_set1_pd(ln10);
    const __m256d l = _mm256_sub_pd(_mm256_set1_pd(1.5), _mm256_div_pd(lnRe, L10));
    const __m256d g = _mm256_mul_pd
    (
        _mm256_set1_pd(0.65),
        fastMath::exp4
        (
            _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(-0.5), l), l)
        )
    );
    const __m256d chi = _mm256_sub_pd(_mm256_set1_pd(3.7), g);
    const __m256d isOne = _mm256_cmp_pd(A, one, _CMP_EQ_OQ);
    const __m256d lnAlpha = _mm256_blendv_pd
    (
        fastMath::log4(A), _mm256_setzero_pd(), isOne
    );
    const __m256d alphaPow = _mm256_blendv_pd
    (
        fastMath::exp4
        (
            _mm256_mul_pd(_mm256_sub_pd(_mm256_set1_pd(2.0), chi), lnAlpha)
        ),
        one, isOne
    );
    const __m256d b = _mm256_mul_pd
    (
        _mm256_div_pd
        (
            _mm256_mul_pd
            (
                _mm256_mul_pd
                (
                    _mm256_mul_pd(CdRe, _mm256_set1_pd(mu_)),
                    _mm256_set1_pd(pi)
                ),
                D
            ),
            _mm256_mul_pd(_mm256_set1_pd(8.0), A)
        ),
        alphaPow
    );
    _mm256_storeu_pd(beta, b);
    if (slope)
    {
        const __m256d moving = _mm256_cmp_pd(Re0, tiny, _CMP_GT_OQ);
        // (a lane at rest divides by one, and takes zero)
        const __m256d Us = _mm256_blendv_pd(one, U, moving);
        const __m256d s = _mm256_mul_pd
        (
            _mm256_div_pd(b, Us),
            _mm256_add_pd
            (
                dlnCdRe,
                _mm256_div_pd
                (
                    _mm256_mul_pd(_mm256_mul_pd(lnAlpha, g), l), L10
                )
            )
        );
        _mm256_storeu_pd(slope, _mm256_blendv_pd(_mm256_setzero_pd(), s, moving));
    }
#else
    for (int k = 0; k < 4; ++k)
    {
        beta[k] = this->beta(d[k], alpha[k], magUr[k], slope ? slope + k : nullptr);
    }
#endif
}

} // End namespace dem
} // End namespace aeolian

// ************************************************************************* //
