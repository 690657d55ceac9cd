/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Namespace
    Foam::aeolianDim

Description
    The engine's D-dimensional values and OpenFOAM's vectors, both ways,
    for the cloud, its exchange and its samplers. In 2D the motion is in
    x-y, a spin is about z (a scalar) and a contact's tangential
    displacement is a scalar along the in-plane tangent; in 3D all three
    are vectors.

    A contact history entry is stored (parcels, messages) as its tangential
    displacement's nTangent<D> scalars and then the previous normal force.

\*---------------------------------------------------------------------------*/

#ifndef aeolianDim_H
#define aeolianDim_H

#include "vector.H"
#include "DynamicList.H"
#include "demVector.H"
#include "demHistoryEntry.H"

namespace Foam
{
namespace aeolianDim
{

template<int D> using Vec = aeolian::dem::Vec<D>;
template<int D> using Spin = typename aeolian::dem::Kinematics<D>::Spin;
template<int D> using Tangent = typename aeolian::dem::Kinematics<D>::Tangent;

//- Scalars of a spin and of a tangential displacement
template<int D> struct Sizes;
template<> struct Sizes<2> { static const int spin = 1, tangent = 1; };
template<> struct Sizes<3> { static const int spin = 3, tangent = 3; };

//- The first D components
template<int D>
inline Vec<D> toVec(const vector& v)
{
    Vec<D> r;
    for (int k = 0; k < D; ++k) r[k] = v[k];
    return r;
}

//- As a vector (z = 0 in 2D)
inline vector toVector(const Vec<2>& v) { return vector(v[0], v[1], 0); }
inline vector toVector(const Vec<3>& v) { return vector(v[0], v[1], v[2]); }

//- A spin as a vector (about z in 2D)
inline vector spinVector(const double w) { return vector(0, 0, w); }
inline vector spinVector(const Vec<3>& w) { return toVector(w); }

//- A vector spin as the engine's (its z component in 2D)
template<int D> Spin<D> toSpin(const vector& w);
template<> inline double toSpin<2>(const vector& w) { return w.z(); }
template<> inline Vec<3> toSpin<3>(const vector& w) { return toVec<3>(w); }

//- Append a spin's or a tangent's scalars
inline void append(DynamicList<scalar>& s, const double t) { s.append(t); }
inline void append(DynamicList<scalar>& s, const Vec<3>& t)
{
    s.append(t[0]); s.append(t[1]); s.append(t[2]);
}

//- Write a spin's or a tangent's scalars at p; returns the end
inline scalar* put(scalar* p, const double t) { *p = t; return p + 1; }
inline scalar* put(scalar* p, const Vec<3>& t)
{
    p[0] = t[0]; p[1] = t[1]; p[2] = t[2];
    return p + 3;
}

//- Read a spin or a tangent (Sizes<D> scalars) from p
template<int D> Tangent<D> readTangent(const scalar* p);
template<> inline double readTangent<2>(const scalar* p) { return p[0]; }
template<> inline Vec<3> readTangent<3>(const scalar* p)
{
    Vec<3> r; r[0] = p[0]; r[1] = p[1]; r[2] = p[2];
    return r;
}

} // End namespace aeolianDim
} // End namespace Foam

#endif

// ************************************************************************* //
