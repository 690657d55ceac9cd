/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Class
    aeolian::dem::NormalOscillator

Description
    Exact step of the linear spring-dashpot normal contact (SPEC eq. 12).

    Over one DEM step the overlap delta of a contact obeys
        m* delta'' + eta delta' + k delta = Fe,
    where m* is the effective mass and Fe = m* a_o the part of the relative
    normal acceleration caused by every other force on the two bodies
    (gravity, drag, the other contacts), predicted from the previous step
    and held constant over the step. This is a linear ODE with a closed-form
    solution, so the contact force is integrated exactly over the step,
    including a contact onset (free flight up to delta = 0) and release
    (delta back to 0, or f_n back to 0 for the clamped variant) that fall
    inside the step. For an isolated binary collision the result is exact
    at any step size; in a packing it is exact for each contact with the
    others frozen over the step, and a static packing is an exact fixed
    point (delta = Fe/k).

    The result of a step is the impulse J = int f_n dt and the position
    moment P = int (dt - t) f_n dt of the repulsive normal force, which the
    engine applies to the velocities and positions of both bodies.

    The propagator over a whole step is precomputed (a 2x2 matrix), so a
    contact that lasts the whole step costs a few multiply-adds. The steps
    with an onset or a release need the propagator at other times of the
    step: it is precomputed at nodes 1.9e-2/(w0 + 2 gamma) apart, and at
    any time it is the nearest node's composed with the Taylor
    polynomials of the short time from it, exact to round-off with no
    exponential or trigonometric function.

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demNormalOscillator_H
#define aeolianDEM_demNormalOscillator_H

#include "demLanes.H"

#include <cmath>
#include <algorithm>
#include <vector>

namespace aeolian
{
namespace dem
{

class NormalOscillator
{
    // Parameters
    double k_, eta_, meff_, dt_, invK_;
    bool clamp_;

    // Derived
    double gamma_;      // eta/(2 m*)
    double w0sqr_;      // k/m*
    int regime_;        // +1 under-, 0 critically, -1 over-damped
    double wd_;         // damped frequency (under) or sqrt(gamma^2-w0^2)

    // Whole-step and half-step propagators of u = delta - Fe/k
    double M00_, M01_, M10_, M11_;
    double H00_, H01_, H10_, H11_;

    // The propagator's Taylor coefficients (Near): over a time h, A(h),
    // B(h), C(h) and D(h) are polynomials of degree 7 in h, exact to
    // round-off for |h| <= hShort_ = 1e-2/(w0 + 2 gamma) (the n-th
    // derivative of the motion is at most C (w0 + 2 gamma)^n: the first
    // term left out is below 1e-20 of the state's scale)
    double pA_[8], pB_[8], pC_[8], pD_[8];
    double hShort_;

    // The propagator at the nodes t_j = j tabStep_ of [0, dt], spaced
    // under 2 hShort_: at any time t of the step the propagator is the
    // nearest node's composed with shortPropagator() of the time from it
    // (exact to round-off, no exponential or trigonometric function).
    // Empty where the nodes would be too many (a step of very many
    // damping times): propagator() then evaluates the functions
    std::vector<double> tab_;   // A, B, C, D of each node
    double tabStep_, invTabStep_;
    int tabN_;

    //- The oscillation's modes over time t: cosine c, sine/frequency s,
    //  decay e (or their hyperbolic and critical counterparts)
    void modes(double t, double& c, double& s, double& e) const;

    //- Evolve u from (u0, v0) over time t with the exponential and
    //  trigonometric functions (the whole-step and half-step propagators)
    void evolveDirect
    (
        double u0, double v0, double t, double& u, double& v
    ) const;

    //- Evolve u from (u0, v0) over time t (through propagator())
    void evolve(double u0, double v0, double t, double& u, double& v) const
    {
        double A, B, C, D;
        propagator(t, A, B, C, D);
        u = A*u0 + B*v0;
        v = C*u0 + D*v0;
    }

    //- The propagator over time t from the exponential and trigonometric
    //  functions
    void propagatorDirect
    (
        double t, double& A, double& B, double& C, double& D
    ) const;

    //- First root in (0, tEnd] of the release function, given the state at
    //  0 (overlap d0, its rate v0) and at tEnd (d1, v1); the state there,
    //  (ur, vr) of u = delta - Fe/k
    double releaseTime
    (
        double d0, double v0, double Fe, double tEnd, double d1, double v1,
        double& ur, double& vr
    ) const;

    //- Release function: delta, or the normal force for the clamped variant
    double releaseFunction(double d, double v) const
    {
        return clamp_ ? k_*d + eta_*v : d;
    }


public:

    //- Result of one step of one contact
    struct Result
    {
        double J;       // impulse of the repulsive normal force
        double P;       // int_0^dt (dt - t) f_n dt
        bool active;    // in contact at the end of the step
        double tIn;     // time in contact during the step
        // The contact's path within the step: from time ta (0, or the
        // onset) with overlap da and rate va to time ta + tIn with
        // overlap d1 and rate v1 (for the tangential oscillator)
        double ta, da, va, d1, v1;
    };

    NormalOscillator()
    :
        k_(0), eta_(0), meff_(1), dt_(0), invK_(0), clamp_(false),
        gamma_(0), w0sqr_(0), regime_(1), wd_(0),
        M00_(1), M01_(0), M10_(0), M11_(1),
        H00_(1), H01_(0), H10_(0), H11_(1),
        pA_{1}, pB_{0, 1}, pC_{0}, pD_{1}, hShort_(0),
        tabStep_(0), invTabStep_(0), tabN_(0)
    {}

    NormalOscillator(double k, double eta, double meff, double dt, bool clamp);

    //- Step a contact from overlap d0 (>0 overlapping) and overlap rate v0
    //  with the predicted external relative force Fe = m* a_o
    Result step(double d0, double v0, double Fe) const;

    double meff() const { return meff_; }
    double k() const { return k_; }
    double eta() const { return eta_; }
    double dt() const { return dt_; }

    //- The propagator of u = delta - Fe/k over time t: u(t) = A u0 + B v0,
    //  v(t) = C u0 + D v0. The whole step's is the precomputed one; within
    //  the step, the nearest node's composed with the short propagator
    inline void propagator
    (
        double t, double& A, double& B, double& C, double& D
    ) const
    {
        if (t == dt_) { A = M00_; B = M01_; C = M10_; D = M11_; return; }
        if (tabN_ > 0 && t >= 0 && t <= dt_)
        {
            const int j = int(t*invTabStep_ + 0.5);
            const double h = t - j*tabStep_;
            if (j < tabN_ && std::abs(h) <= hShort_)
            {
                double a, b, c, d;
                shortPropagator(h, a, b, c, d);
                const double* n = &tab_[4*j];
                A = a*n[0] + b*n[2];
                B = a*n[1] + b*n[3];
                C = c*n[0] + d*n[2];
                D = c*n[1] + d*n[3];
                return;
            }
        }
        propagatorDirect(t, A, B, C, D);
    }

    //- The propagator over a short time h, |h| <= hShort_: the Taylor
    //  polynomials (Estrin's scheme), no exponential or trigonometric
    //  function
    inline void shortPropagator
    (
        double h, double& A, double& B, double& C, double& D
    ) const
    {
        const double h2 = h*h, h4 = h2*h2;
        auto poly7 = [&](const double* c)
        {
            return
                ((c[0] + c[1]*h) + h2*(c[2] + c[3]*h))
              + h4*((c[4] + c[5]*h) + h2*(c[6] + c[7]*h));
        };
        A = poly7(pA_);
        B = poly7(pB_);
        C = poly7(pC_);
        D = poly7(pD_);
    }

    //- The propagator at times near one evaluated before: propagator()
    //  at an anchor, and within hShort_ of it the anchor's composed with
    //  shortPropagator(). A root search's Newton steps, near the root
    //  after the first ones, then skip the nodes' lookup
    class Near
    {
        const NormalOscillator& o_;
        double tA_, A0_, B0_, C0_, D0_;

    public:

        explicit Near(const NormalOscillator& o)
        :
            o_(o), tA_(-1), A0_(1), B0_(0), C0_(0), D0_(1)
        {}

        void propagator(double t, double& A, double& B, double& C, double& D)
        {
            const double h = t - tA_;
            if (tA_ >= 0 && std::abs(h) <= o_.hShort_)
            {
                double a, b, c, d;
                o_.shortPropagator(h, a, b, c, d);
                A = a*A0_ + b*C0_;
                B = a*B0_ + b*D0_;
                C = c*A0_ + d*C0_;
                D = c*B0_ + d*D0_;
                return;
            }
            o_.propagator(t, A, B, C, D);
            tA_ = t;
            A0_ = A; B0_ = B; C0_ = C; D0_ = D;
        }
    };

    //- The half-step propagator (precomputed)
    void halfStep(double& A, double& B, double& C, double& D) const
    {
        A = H00_; B = H01_; C = H10_; D = H11_;
    }

    //- The overlap d and rate v at time t of the step on the contact's
    //  path r (ta <= t <= ta + tIn) under the other forces Fe, through
    //  a Near of this oscillator
    void stateAt
    (
        Near& near, const Result& r, double Fe, double t, double& d,
        double& v
    ) const
    {
        const double uInf = Fe*invK_;
        const double u0 = r.da - uInf;
        double A, B, C, D;
        near.propagator(t - r.ta, A, B, C, D);
        d = (A*u0 + B*r.va) + uInf;
        v = C*u0 + D*r.va;
    }

    //- The constants of the whole-step path of step() in a lane type
    template<class L>
    struct Whole
    {
        L M00, M01, M10, M11, invK, meff, dt;
        explicit Whole(const NormalOscillator& o)
        :
            M00(o.M00_), M01(o.M01_), M10(o.M10_), M11(o.M11_),
            invK(o.invK_), meff(o.meff_), dt(o.dt_)
        {}
    };

    //- A contact over the whole step from overlap d0, rate v0 and the
    //  other forces Fe: the overlap d1 and rate v1 at the end of the step
    //  (the one text of the one-pair and the two-pair paths)
    template<class L>
    static inline void propagate
    (
        const Whole<L>& k, const L d0, const L v0, const L Fe, L& d1, L& v1
    )
    {
        const L uInf = Fe*k.invK;
        const L u0 = d0 - uInf;
        d1 = k.M00*u0 + k.M01*v0 + uInf;
        v1 = k.M10*u0 + k.M11*v0;
    }

    //- The impulse J and position moment P of that step
    template<class L>
    static inline void impulse
    (
        const Whole<L>& k, const L d0, const L v0, const L Fe, const L d1,
        const L v1, L& J, L& P
    )
    {
        J = Fe*k.dt - k.meff*(v1 - v0);
        P = L(0.5)*Fe*k.dt*k.dt - k.meff*(d1 - d0 - k.dt*v0);
    }

    //- The overlap at the end of a free flight of a step from overlap d0,
    //  rate v0, under the other forces Fe alone
    template<class L>
    static inline L freeFlight(const Whole<L>& k, const L d0, const L v0, const L Fe)
    {
        const L a = Fe/k.meff;
        return d0 + v0*k.dt + L(0.5)*a*k.dt*k.dt;
    }

    //- The variant that releases at zero normal force
    bool clamp() const { return clamp_; }
};


inline NormalOscillator::Result
NormalOscillator::step(double d0, double v0, double Fe) const
{
    Result r;
    if (d0 > 0)
    {
        // Fast path: the contact lasts the whole step
        const Whole<double> k(*this);
        double d1, v1;
        propagate(k, d0, v0, Fe, d1, v1);

        if (releaseFunction(d1, v1) > 0)
        {
            impulse(k, d0, v0, Fe, d1, v1, r.J, r.P);
            r.active = true;
            r.tIn = dt_;
            r.ta = 0; r.da = d0; r.va = v0; r.d1 = d1; r.v1 = v1;
            return r;
        }
    }
    // Onset or release inside the step
    r.J = 0;
    r.P = 0;
    r.active = false;
    r.tIn = 0;
    r.ta = 0; r.da = d0; r.va = v0; r.d1 = d0; r.v1 = v0;

    double ta = 0;
    double da = d0, va = v0;
    if (d0 <= 0)
    {
        // Free flight: d(t) = d0 + v0 t + a t^2/2 with a = Fe/m*.
        // Smallest root in (0, dt] with the overlap increasing.
        const double a = Fe/meff_;
        const double d1 = freeFlight(Whole<double>(*this), d0, v0, Fe);
        if (d1 <= 0) return r;
        double t;
        if (std::abs(a)*dt_ < 1e-12*std::abs(v0) || a == 0)
        {
            t = -d0/v0;
        }
        else
        {
            // Numerically stable root of a/2 t^2 + v0 t + d0 = 0
            const double disc = std::sqrt(std::max(v0*v0 - 2*a*d0, 0.0));
            const double q = -0.5*(v0 + (v0 >= 0 ? disc : -disc));
            // (q = 0: d0 = v0 = 0, grains touching at rest: both roots 0)
            double t1 = q/(0.5*a), t2 = q != 0 ? d0/q : 0;
            if (t1 > t2) { const double s = t1; t1 = t2; t2 = s; }
            t = (t1 >= 0) ? t1 : t2;
        }
        if (!(t >= 0)) t = 0;
        if (t > dt_) t = dt_;
        ta = t;
        da = 0;
        va = v0 + a*t;
        // (va = 0 with a > 0: touching at rest and pressed together: the
        // contact starts now)
        if (va < 0 || (va == 0 && !(a > 0))) return r;
    }

    const double uInf = Fe*invK_;
    const double tLeft = dt_ - ta;
    double ub, vb;
    evolve(da - uInf, va, tLeft, ub, vb);
    double tb = dt_;
    double db = ub + uInf;

    if (releaseFunction(db, vb) > 0)
    {
        r.active = true;
    }
    else
    {
        const double tr = releaseTime(da, va, Fe, tLeft, db, vb, ub, vb);
        tb = ta + tr;
        db = ub + uInf;
    }

    // J = int f dt, f = Fe - m* d''
    // P = int (dt - t) f dt
    r.tIn = tb - ta;
    r.ta = ta; r.da = da; r.va = va; r.d1 = db; r.v1 = vb;
    r.J = Fe*(tb - ta) - meff_*(vb - va);
    const double sa = dt_ - ta, sb = dt_ - tb;
    r.P =
        0.5*Fe*(sa*sa - sb*sb)
      - meff_*(sb*vb - sa*va + db - da);
    return r;
}

} // End namespace dem
} // End namespace aeolian

#endif
