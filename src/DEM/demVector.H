/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    Small fixed-size vectors for the DEM engine. The dimension is a template
    parameter so that a 2D scene (motion in x-y, spin about z) pays nothing
    for the third dimension: in 2D a spin and a torque are scalars, and the
    tangential displacement of a contact is a scalar along the in-plane
    tangent.

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demVector_H
#define aeolianDEM_demVector_H

#include <cmath>

namespace aeolian
{
namespace dem
{

//- A D-dimensional vector of doubles
template<int D>
struct Vec
{
    double c[D];

    double& operator[](int i) { return c[i]; }
    double operator[](int i) const { return c[i]; }

    static Vec zero()
    {
        Vec r;
        for (int i = 0; i < D; ++i) r.c[i] = 0;
        return r;
    }

    Vec& operator+=(const Vec& b)
    {
        for (int i = 0; i < D; ++i) c[i] += b.c[i];
        return *this;
    }
    Vec& operator-=(const Vec& b)
    {
        for (int i = 0; i < D; ++i) c[i] -= b.c[i];
        return *this;
    }
    Vec& operator*=(double s)
    {
        for (int i = 0; i < D; ++i) c[i] *= s;
        return *this;
    }
};

template<int D>
inline Vec<D> operator+(Vec<D> a, const Vec<D>& b) { return a += b; }

template<int D>
inline Vec<D> operator-(Vec<D> a, const Vec<D>& b) { return a -= b; }

template<int D>
inline Vec<D> operator-(Vec<D> a)
{
    for (int i = 0; i < D; ++i) a.c[i] = -a.c[i];
    return a;
}

template<int D>
inline Vec<D> operator*(double s, Vec<D> a) { return a *= s; }

template<int D>
inline Vec<D> operator*(Vec<D> a, double s) { return a *= s; }

template<int D>
inline double dot(const Vec<D>& a, const Vec<D>& b)
{
    double s = 0;
    for (int i = 0; i < D; ++i) s += a.c[i]*b.c[i];
    return s;
}

template<int D>
inline double magSqr(const Vec<D>& a) { return dot(a, a); }

template<int D>
inline double mag(const Vec<D>& a) { return std::sqrt(dot(a, a)); }


//- Rotational and tangential quantities: scalar in 2D, vector in 3D
template<int D> struct Rot;

template<> struct Rot<2>
{
    //- Spin, torque (about z)
    typedef double type;
    //- Tangential displacement/force of a contact (along the in-plane tangent)
    typedef double tangent;

    static double zero() { return 0; }
};

template<> struct Rot<3>
{
    typedef Vec<3> type;
    typedef Vec<3> tangent;

    static Vec<3> zero() { return Vec<3>::zero(); }
};


//- Contact-point kinematics and torques, specialised per dimension.
//  n is the unit normal from particle a to particle b; la, lb the lever arms.
template<int D> struct Kinematics;

template<> struct Kinematics<2>
{
    typedef double Spin;
    typedef double Tangent;

    //- In-plane tangent t = z x n
    static Vec<2> tangentDir(const Vec<2>& n)
    {
        Vec<2> t; t.c[0] = -n.c[1]; t.c[1] = n.c[0];
        return t;
    }

    //- Tangential slip velocity of a's contact point relative to b's,
    //  as a component along t = z x n
    static double slip
    (
        const Vec<2>& dv, const Vec<2>& n,
        double wa, double la, double wb, double lb
    )
    {
        return dot(dv, tangentDir(n)) + wa*la + wb*lb;
    }

    static Vec<2> vector(double ft, const Vec<2>& n)
    {
        return ft*tangentDir(n);
    }

    //- Torque of tangential force ft (on a) about a's centre, lever l along n
    static double torque(double l, const Vec<2>&, double ft) { return l*ft; }

    static double magT(double t) { return std::abs(t); }
};

template<> struct Kinematics<3>
{
    typedef Vec<3> Spin;
    typedef Vec<3> Tangent;

    static Vec<3> cross(const Vec<3>& a, const Vec<3>& b)
    {
        Vec<3> r;
        r.c[0] = a.c[1]*b.c[2] - a.c[2]*b.c[1];
        r.c[1] = a.c[2]*b.c[0] - a.c[0]*b.c[2];
        r.c[2] = a.c[0]*b.c[1] - a.c[1]*b.c[0];
        return r;
    }

    static Vec<3> vector(const Vec<3>& ft, const Vec<3>&) { return ft; }

    static Vec<3> torque(double l, const Vec<3>& n, const Vec<3>& ft)
    {
        return cross(l*n, ft);
    }

    static double magT(const Vec<3>& t) { return mag(t); }
};

} // End namespace dem
} // End namespace aeolian

#endif
