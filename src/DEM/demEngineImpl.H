/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    Internal to the engine's source files (demEngine*.C): the includes
    they share, the SSE2 switch, and the free-flight bound that the
    neighbour list and the contact test both use.

\*---------------------------------------------------------------------------*/

#ifndef demEngineImpl_H
#define demEngineImpl_H

#include "demEngine.H"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <limits>
#include <initializer_list>

// (demLanes.H: AEOLIAN_DEM_SSE2 and, in a build with -mavx2,
// AEOLIAN_DEM_AVX2: the pair loops' vector lanes; x86-64 always has SSE2;
// -DAEOLIAN_DEM_NO_SSE2 keeps the plain loop, -DAEOLIAN_DEM_NO_AVX2 SSE2)
#include "demLanes.H"

namespace aeolian
{
namespace dem
{

namespace detail
{
    //- A bound of how far a pair can close within a step dt in free
    //  flight, from its relative velocity dv, relative acceleration da
    //  and the acceleration aFn of its own force of the last step (the
    //  approach dot(dv, n) dt + (dot(da, n) + aFn) dt^2/2 of the contact
    //  test, bounded for any normal n: L1 norms bound the Euclidean ones,
    //  no square roots). Grains of a bed move together: their relative
    //  motion is far smaller than the travel of each
    template<int D>
    inline double relativeTravel
    (
        const Vec<D>& dv, const Vec<D>& da, const double aFn, const double dt
    )
    {
        double vs = 0, as = 0;
        for (int k = 0; k < D; ++k)
        {
            vs += std::abs(dv[k]);
            as += std::abs(da[k]);
        }
        as += std::abs(aFn);
        return (vs + (0.5*dt)*as)*dt;
    }
}

#ifdef AEOLIAN_DEM_SSE2
namespace detail
{
    //- The first and second lanes of an SSE2 register
    inline double lane0(__m128d a) { return _mm_cvtsd_f64(a); }
    inline double lane1(__m128d a)
    {
        return _mm_cvtsd_f64(_mm_unpackhi_pd(a, a));
    }
}
using detail::lane0;
using detail::lane1;
#endif

using detail::relativeTravel;

} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
