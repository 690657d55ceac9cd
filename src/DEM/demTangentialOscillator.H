/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Class
    aeolian::dem::TangentialOscillator

Description
    Exact step of the linear tangential spring-dashpot with Coulomb's cap,
    over the normal contact's exact path (NormalOscillator).

    The tangential slip u of the contact point (a's relative to b's, its
    translation and the spins with the lever arms l = r) and the spring's
    stretch s (s' = u while sticking) carry the restoring force
        g = k_t s + eta_t u      (the force on a is -g),
    and u' = (Fe - g)/m_t, with the contact's effective tangential mass
        1/m_t = 1/m_a + 1/m_b + l_a^2/I_a + l_b^2/I_b
    and Fe = m_t a_o the part of the contact point's relative acceleration
    caused by every other force and torque on the two bodies, predicted
    from the previous step and held over the step (as the normal one).
    - Sticking, |g| <= mu |f_n(t)|: m_t s'' + eta_t s' + k_t s = Fe, a
      linear oscillator solved in closed form.
    - Sliding: g = mu |f_n(t)| e along the direction e that the force had
      when the sliding began (in 2D the sign), so u' = (Fe - g)/m_t with
      the integral of the exact f_n; the spring follows the cap,
      s = (g - eta_t u)/k_t. It sticks again when the sticking force
      would grow slower than the cap:
        e.(k_t u + eta_t (Fe - g)/m_t) < mu d|f_n|/dt.
    This is the continuous limit of the explicit scheme (the spring taking
    the slip, capped and scaled back to the cap), so both converge to the
    same collision. The transitions (stick to slide, slide to stick, f_n
    through zero, onset and release of the normal contact) are located
    inside the step by a bracketed root search (Newton steps on the root
    function's exact rate, safeguarded by bisection), to 1e-13 of the
    step (the sticking and sliding conditions checked at the middle and
    the end of a phase, the normal force's sign at its end). In
    3D the sliding direction is held over a sliding phase within a step
    (exact for a collision in a plane; otherwise turned once a step).

    The result is the impulse J = int g dt and the position moment
    P = int (dt - t) g dt of the step. A step that sticks or slides
    throughout (checked at its middle and end) costs two small propagators;
    only the steps with a transition evaluate exponentials.

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demTangentialOscillator_H
#define aeolianDEM_demTangentialOscillator_H

#include "demNormalOscillator.H"
#include "demVector.H"

#include <cmath>

namespace aeolian
{
namespace dem
{

//- The algebra of a tangent: a scalar along z x n (2D) or a vector in the
//  tangent plane (3D)
inline double tangentDot(double a, double b) { return a*b; }
inline double tangentDot(const Vec<3>& a, const Vec<3>& b) { return dot(a, b); }
template<class T> inline T tangentZero();
template<> inline double tangentZero<double>() { return 0; }
template<> inline Vec<3> tangentZero<Vec<3>>() { return Vec<3>::zero(); }


class TangentialOscillator
{
    NormalOscillator stick_;    // m_t s'' + eta_t s' + k_t s = Fe
    double kt_, etat_, mt_, invMt_, invKt_, dt_;
    double M00_, M01_, M10_, M11_;  // whole-step propagator of s - Fe/k_t
    double H00_, H01_, H10_, H11_;  // half-step one

    //- The normal force, its rate and the integrals of a normal path
    struct NormalView
    {
        const NormalOscillator& no;
        const NormalOscillator::Result& r;
        double Fe, kn, etan, invMeff;
        NormalOscillator::Near& near;

        double f(double d, double v) const { return kn*d + etan*v; }
        double df(double d, double v) const
        {
            const double fn = f(d, v);
            return kn*v + etan*(Fe - fn)*invMeff;
        }
        //- The second derivative of the normal force
        double ddf(double d, double v) const
        {
            return (kn*(Fe - f(d, v)) - etan*df(d, v))*invMeff;
        }
        void at(double t, double& d, double& v) const
        {
            // (the ends of the path are known)
            if (t == r.ta + r.tIn) { d = r.d1; v = r.v1; return; }
            if (t == r.ta) { d = r.da; v = r.va; return; }
            no.stateAt(near, r, Fe, t, d, v);
        }
        //- int f dt and int (dt - t) f dt over [t0, t1]
        void integrals
        (
            double dt, double t0, double d0, double v0, double t1,
            double d1, double v1, double& J, double& P
        ) const
        {
            const double m = no.meff();
            const double sa = dt - t0, sb = dt - t1;
            J = Fe*(t1 - t0) - m*(v1 - v0);
            P = 0.5*Fe*(sa*sa - sb*sb) - m*(sb*v1 - sa*v0 + d1 - d0);
        }
    };

    //- The sticking state (s, u) at time tau after (s0, u0)
    template<class T>
    void stickAt
    (
        NormalOscillator::Near& near, const T& s0, const T& u0, const T& Fe,
        double tau, T& s, T& u
    ) const
    {
        double A, B, C, D;
        // (the whole and the half step are precomputed)
        if (tau == dt_) { A = M00_; B = M01_; C = M10_; D = M11_; }
        else if (tau == 0.5*dt_) { A = H00_; B = H01_; C = H10_; D = H11_; }
        else near.propagator(tau, A, B, C, D);
        const T sInf = invKt_*Fe;
        const T w = s0 - sInf;
        s = A*w + B*u0 + sInf;
        u = C*w + D*u0;
    }

    //- The impulse and moment of a sticking phase [t0, t1]
    template<class T>
    void stickIntegrals
    (
        double t0, const T& s0, const T& u0, double t1, const T& s1,
        const T& u1, const T& Fe, T& J, T& P
    ) const
    {
        const double sa = dt_ - t0, sb = dt_ - t1;
        J = J + ((t1 - t0)*Fe - mt_*(u1 - u0));
        P = P + ((0.5*(sa*sa - sb*sb))*Fe - mt_*(sb*u1 - sa*u0 + s1 - s0));
    }

    //- The sliding test: the rate at which the sticking force along the
    //  sliding direction e would grow, less the rate of the cap mu |f_n|
    //  (sg the sign of f_n, dfn its rate), at slip u with the force at the
    //  cap; sliding goes on while it is not negative
    template<class T>
    double slideExcess
    (
        const T& e, const T& u, const T& Fe, const double cap,
        const double mu, const double sg, const double dfn
    ) const
    {
        return tangentDot(e, kt_*u + (etat_*invMt_)*(Fe - cap*e)) - mu*sg*dfn;
    }

    //- A root function's value and its rate
    struct RootValue
    {
        double f, df;
    };

    //- First time in (lo, hi] at which f turns positive, given f(lo) <= 0
    //  < f(hi) (f(lo) = 0: on the boundary, moving inwards), to 1e-13 of
    //  the step: Newton steps on the function's exact rate, from the
    //  secant's point, safeguarded by bisection (a step that leaves the
    //  bracket or does not halve the one before); the doubled step where
    //  Newton converges only linearly (a double root); a converged Newton
    //  step that ends below the root takes the first point past it
    template<class F>
    double firstRoot(const F& f, double lo, double flo, double hi, double fhi)
    const
    {
        const double tol = 1e-13*dt_;
        double t = (flo < 0) ? (lo*fhi - hi*flo)/(fhi - flo) : 0.5*(lo + hi);
        if (!(t > lo && t < hi)) t = 0.5*(lo + hi);
        double stepOld = hi - lo, stepLast = stepOld;
        double above = 0;
        for (int it = 0; it < 120 && hi - lo > tol; ++it)
        {
            const RootValue r = f(t);
            if (r.f > 0) hi = t; else lo = t;
            if (!(hi - lo > tol)) break;
            double step = (r.df != 0) ? r.f/r.df : 2*(hi - lo);
            if (std::abs(step) < 0.5*tol)
            {
                // (on the root: the end, or the first point past it)
                if (r.f > 0) return t;
                step = -tol;
            }
            // Newton converging only linearly from above, to a double
            // root (a tangency: most often the lower end itself, a contact
            // at the Coulomb limit that turns back at once): the doubled
            // step, to the root of the parabola
            const bool doubled =
                r.f > 0 && step > 0 && above > 0 && step > 0.3*above;
            if (doubled) step *= 2;
            above = (r.f > 0 && !doubled) ? step : 0;
            double tn = t - step;
            if (doubled && !(tn > lo))
            {
                // (the root at the lower end: the first point past it)
                tn = lo + tol;
            }
            else if
            (
                !(tn > lo && tn < hi)
             || (!doubled && 2*std::abs(step) > std::abs(stepOld))
            )
            {
                tn = 0.5*(lo + hi);
            }
            stepOld = stepLast;
            stepLast = tn - t;
            t = tn;
        }
        return hi;
    }

    //- The first of nk equal points of (t, tEnd] at which f > 0 (its
    //  bracket [lo, hi] and values), false if none
    template<class F>
    static bool firstViolation
    (
        const F& f, double t, double ft, double tEnd, double& lo,
        double& flo, double& hi, double& fhi, const int nk = 2
    )
    {
        double tPrev = t, fPrev = ft;
        for (int k = 1; k <= nk; ++k)
        {
            const double tk = (k == nk) ? tEnd : t + (tEnd - t)*k/nk;
            const double fk = f(tk).f;
            if (fk > 0)
            {
                lo = tPrev; flo = fPrev; hi = tk; fhi = fk;
                return true;
            }
            tPrev = tk; fPrev = fk;
        }
        return false;
    }


public:

    TangentialOscillator()
    :
        kt_(0), etat_(0), mt_(1), invMt_(1), invKt_(0), dt_(0),
        M00_(1), M01_(0), M10_(0), M11_(1), H00_(1), H01_(0), H10_(0),
        H11_(1)
    {}

    //- k_t, eta_t, the effective tangential mass m_t, the step
    TangentialOscillator(double kt, double etat, double mt, double dt)
    :
        stick_(kt, etat, mt, dt, false),
        kt_(kt), etat_(etat), mt_(mt), invMt_(1.0/mt), invKt_(1.0/kt),
        dt_(dt)
    {
        stick_.propagator(dt, M00_, M01_, M10_, M11_);
        stick_.halfStep(H00_, H01_, H10_, H11_);
    }

    double mt() const { return mt_; }
    double kt() const { return kt_; }
    double etat() const { return etat_; }

    //- One step of a contact whose normal path over the step is nr (law
    //  no, other normal forces Fen), friction mu, from the stretch s
    //  (updated) and the slip u0 at the start of the step, with the other
    //  tangential forces Fe: J = int g dt, P = int (dt - t) g dt
    template<class T>
    void step
    (
        const NormalOscillator& no, const NormalOscillator::Result& nr,
        double Fen, double mu, T& s, const T& u0, const T& Fe, T& J, T& P
    ) const;
};


template<class T>
inline void TangentialOscillator::step
(
    const NormalOscillator& no, const NormalOscillator::Result& nr,
    const double Fen, const double mu, T& s, const T& u0, const T& Fe,
    T& J, T& P
) const
{
    // (the root searches' states near their last exact ones: Near)
    NormalOscillator::Near nearN(no);
    const NormalView N{no, nr, Fen, no.k(), no.eta(), 1.0/no.meff(), nearN};
    const double dt = dt_;
    const double tol = 1 - 1e-12;
    J = tangentZero<T>();
    P = tangentZero<T>();
    if (!(nr.tIn > 0)) return;

    // Fast paths: a contact over the whole step that sticks, or slides,
    // throughout (at the start, the middle and the end)
    if (nr.ta == 0 && nr.tIn == dt)
    {
        const double fn0 = N.f(nr.da, nr.va), fn1 = N.f(nr.d1, nr.v1);
        double A, B, C, D;
        no.halfStep(A, B, C, D);
        const double uInfN = Fen/no.k();
        const double dm = A*(nr.da - uInfN) + B*nr.va + uInfN;
        const double vm = C*(nr.da - uInfN) + D*nr.va;
        const double fnm = N.f(dm, vm);
        const T g0 = kt_*s + etat_*u0;
        const double g0sq = tangentDot(g0, g0);
        const double cap0 = mu*std::abs(fn0);
        const bool oneSign =
            (fn0 > 0 && fnm > 0 && fn1 > 0) || (fn0 < 0 && fnm < 0 && fn1 < 0);
        if (oneSign && g0sq < tol*tol*cap0*cap0)
        {
            const T sInf = invKt_*Fe;
            const T w = s - sInf;
            const T s1 = M00_*w + M01_*u0 + sInf, u1 = M10_*w + M11_*u0;
            const T sm = H00_*w + H01_*u0 + sInf, um = H10_*w + H11_*u0;
            const T g1 = kt_*s1 + etat_*u1, gm = kt_*sm + etat_*um;
            if
            (
                tangentDot(g1, g1) <= mu*mu*fn1*fn1
             && tangentDot(gm, gm) <= mu*mu*fnm*fnm
            )
            {
                stickIntegrals(0.0, s, u0, dt, s1, u1, Fe, J, P);
                s = s1;
                return;
            }
        }
        else if (oneSign && g0sq > 0)
        {
            const double sg = fn0 > 0 ? 1 : -1;
            const T e = (1.0/std::sqrt(g0sq))*g0;
            const double dfn0 = N.df(nr.da, nr.va);
            const double h0 =
                slideExcess(e, u0, Fe, cap0, mu, sg, dfn0);
            if (h0 >= 0)
            {
                const double m = no.meff();
                // (the normal impulse over [0, dt/2] and [0, dt])
                const double Jm = Fen*0.5*dt - m*(vm - nr.va);
                const double J1 = nr.J;
                const T um = u0 + invMt_*(0.5*dt*Fe - (mu*sg*Jm)*e);
                const T u1 = u0 + invMt_*(dt*Fe - (mu*sg*J1)*e);
                const double capm = mu*sg*fnm, cap1 = mu*sg*fn1;
                const double hm =
                    slideExcess(e, um, Fe, capm, mu, sg, N.df(dm, vm));
                const double h1 =
                    slideExcess(e, u1, Fe, cap1, mu, sg, N.df(nr.d1, nr.v1));
                if (hm >= 0 && h1 >= 0)
                {
                    J = (mu*sg*nr.J)*e;
                    P = (mu*sg*nr.P)*e;
                    s = invKt_*(cap1*e - etat_*u1);
                    return;
                }
            }
        }
    }

    // The general path: phases from the onset (or the start) to the
    // release (or the end)
    double t = nr.ta;
    const double tb = nr.ta + nr.tIn;
    T u = u0 + (t*invMt_)*Fe;
    if (t > 0) s = tangentZero<T>();
    double dn = nr.da, vn = nr.va;
    int forced = 0;             // +1 slide, -1 stick: after a transition
    // On the Coulomb limit: a contact whose sticking phases after a
    // sliding one have slid again three times within the step (the
    // sticking force tangent to the cap, their rates equal there, which
    // the root searches would otherwise resolve as a string of ever
    // shorter phases) rides the cap: the force mu |f_n| along the cone,
    // what the sliding phase integrates, to the end of the step (or f_n's
    // change of sign)
    int nFlips = 0;             // sticking phases after a sliding one that slid
    const int maxPhases = 32;
    for (int phase = 0; phase < maxPhases && t < tb; ++phase)
    {
        // (the last phase allowed runs to the end without transitions: a
        // contact that flips between the two at the Coulomb limit)
        const bool last = phase == maxPhases - 1;
        const double fn = N.f(dn, vn), dfn = N.df(dn, vn);
        const double sg = fn > 0 ? 1 : (fn < 0 ? -1 : (dfn >= 0 ? 1 : -1));
        const double cap = mu*sg*fn;
        const T g = kt_*s + etat_*u;
        const double gm = std::sqrt(tangentDot(g, g));
        bool slide = false;
        T e = tangentZero<T>();
        if (gm > 0 && (gm >= tol*cap || forced == 1))
        {
            e = (1.0/gm)*g;
            const double h =
                slideExcess(e, u, Fe, cap, mu, sg, dfn);
            slide = forced == 1 || (forced == 0 && h >= 0);
            if (slide || gm > cap)
            {
                // (on the cone: the spring at the cap)
                s = invKt_*(cap*e - etat_*u);
            }
        }
        const bool afterSlide = forced == -1;
        forced = 0;

        // The phase ends at the first change of sign of f_n (the cap
        // through zero) at the latest
        double tPhase = tb;
        {
            auto fnSign = [&](double tau)
            {
                double d, v;
                N.at(tau, d, v);
                return RootValue{-sg*N.f(d, v), -sg*N.df(d, v)};
            };
            double lo, flo, hi, fhi;
            if
            (
                !last
             && firstViolation(fnSign, t, -std::abs(fn), tb, lo, flo, hi, fhi, 1)
            )
            {
                tPhase = firstRoot(fnSign, lo, flo, hi, fhi);
            }
        }

        if (!slide)
        {
            // Sticking until |g| reaches the cap
            const T s0 = s, uS = u;
            const double t0 = t;
            NormalOscillator::Near nearT(stick_);
            auto excess = [&](double tau)
            {
                T sx, ux;
                stickAt(nearT, s0, uS, Fe, tau - t0, sx, ux);
                double d, v;
                N.at(tau, d, v);
                const T gx = kt_*sx + etat_*ux;
                const double c = mu*N.f(d, v);
                // (u' = (Fe - g)/m_t while sticking)
                const T dgx = kt_*ux + (etat_*invMt_)*(Fe - gx);
                return RootValue
                {
                    tangentDot(gx, gx) - c*c,
                    2*(tangentDot(gx, dgx) - c*(mu*N.df(d, v)))
                };
            };
            const T gx0 = kt_*s0 + etat_*uS;
            const double f0 = std::min(tangentDot(gx0, gx0) - cap*cap, 0.0);
            double lo, flo, hi, fhi;
            double tEnd = tPhase;
            if (!last && firstViolation(excess, t0, f0, tPhase, lo, flo, hi, fhi))
            {
                tEnd = firstRoot(excess, lo, flo, hi, fhi);
                forced = 1;
                nFlips += afterSlide;
            }
            T s1, u1;
            stickAt(nearT, s0, uS, Fe, tEnd - t0, s1, u1);
            stickIntegrals(t0, s0, uS, tEnd, s1, u1, Fe, J, P);
            s = s1; u = u1; t = tEnd;
            N.at(t, dn, vn);
            continue;
        }

        // Sliding, the force mu |f_n| along e, until it sticks again or
        // f_n changes sign
        const double t0 = t, d0 = dn, v0 = vn;
        const T uS = u;
        auto slipAt = [&](double tau, double& d, double& v)
        {
            N.at(tau, d, v);
            double Jn, Pn;
            N.integrals(dt, t0, d0, v0, tau, d, v, Jn, Pn);
            return uS + invMt_*((tau - t0)*Fe - (mu*sg*Jn)*e);
        };
        double tEnd = tPhase;
        auto sticks = [&](double tau)
        {
            double d, v;
            const T ux = slipAt(tau, d, v);
            const double c = mu*sg*N.f(d, v);
            const double dfn = N.df(d, v);
            // (u' = (Fe - c e)/m_t while sliding, c' = mu sg f_n')
            const T dux = invMt_*(Fe - c*e);
            const double dc = mu*sg*dfn;
            return RootValue
            {
                -slideExcess(e, ux, Fe, c, mu, sg, dfn),
                -(
                    kt_*tangentDot(e, dux)
                  - (etat_*invMt_)*dc*tangentDot(e, e)
                  - mu*sg*N.ddf(d, v)
                 )
            };
        };
        {
            double lo, flo, hi, fhi;
            if
            (
                !last && nFlips < 3
             && firstViolation(sticks, t0, 0.0, tEnd, lo, flo, hi, fhi)
            )
            {
                tEnd = firstRoot(sticks, lo, flo, hi, fhi);
                forced = -1;
            }
        }
        double d1, v1;
        u = slipAt(tEnd, d1, v1);
        double Jn, Pn;
        N.integrals(dt, t0, d0, v0, tEnd, d1, v1, Jn, Pn);
        J = J + (mu*sg*Jn)*e;
        P = P + (mu*sg*Pn)*e;
        const double c1 = mu*sg*N.f(d1, v1);
        s = invKt_*(c1*e - etat_*u);
        t = tEnd; dn = d1; vn = v1;
    }
}

} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
