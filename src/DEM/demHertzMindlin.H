/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Class
    aeolian::dem::HertzMindlin

Description
    Hertz normal contact with Mindlin's no-slip tangential stiffness, in
    LIGGGHTS's 'hertz' conventions, stepped explicitly.

    With the effective modulus Y* (1/Y* = (1 - nu_a^2)/Y_a + (1 - nu_b^2)/Y_b),
    shear modulus G* (1/G* = 2(2 - nu_a)(1 + nu_a)/Y_a + 2(2 - nu_b)(1 +
    nu_b)/Y_b), radius R* = R_a R_b/(R_a + R_b) (R_a against a wall), mass
    m* and overlap delta:
        S_n = 2 Y* sqrt(R* delta),  S_t = 8 G* sqrt(R* delta)
        f_n = 4/3 Y* sqrt(R* delta) delta + gamma_n delta'
        gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*),
        k_t = S_t,  gamma_t = -2 sqrt(5/6) beta sqrt(S_t m*),
        beta = ln(e)/sqrt(ln(e)^2 + pi^2).
    The tangential spring, its Coulomb cap and its history are the
    engine's, with k_t and gamma_t of the step's overlap.

    The law has no closed-form solution over a step: the step is the
    drift-kick-drift leapfrog, the force evaluated at the overlap of the
    middle of the step, delta + delta' dt/2 (symplectic for the elastic
    part: an undamped collision keeps its energy to the step's order). Its
    result has the form of NormalOscillator's (impulse J and position
    moment P of the step), with the tangential coefficients of the step.

    With this damping the restitution of a head-on impact is e at every
    impact velocity (the converged equation gives e to 1e-6); the step
    reaches it to about 1/(steps per contact) (tests/contactModels).

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demHertzMindlin_H
#define aeolianDEM_demHertzMindlin_H

#include "demLanes.H"

#include <cmath>

namespace aeolian
{
namespace dem
{

class HertzMindlin
{
    // Coefficients: f_n = cn delta^3/2 + gn delta^1/4 delta',
    // k_t = ct delta^1/2, gamma_t = gt delta^1/4
    double cn_, gn_, ct_, gt_, meff_, dt_;
    bool clamp_;


public:

    //- Result of one step of one contact (as NormalOscillator::Result,
    //  with the tangential coefficients of the step)
    struct Result
    {
        double J;       // impulse of the normal force
        double P;       // int_0^dt (dt - t) f_n dt
        bool active;    // in contact at the end of the step
        double tIn;     // time in contact during the step
        double kt;      // tangential stiffness [N/m]
        double etat;    // tangential damping [N s/m]
    };

    HertzMindlin()
    :
        cn_(0), gn_(0), ct_(0), gt_(0), meff_(1), dt_(0), clamp_(false)
    {}

    //- From the effective moduli, radius and mass, the restitution
    //  coefficient e of LIGGGHTS's damping and the step
    HertzMindlin
    (
        double Yeff, double Geff, double Reff, double meff, double e,
        double dt, bool clamp
    )
    :
        meff_(meff), dt_(dt), clamp_(clamp)
    {
        const double pi = 3.14159265358979323846;
        const double le = std::log(e);
        const double beta = e < 1 ? le/std::sqrt(le*le + pi*pi) : 0;
        const double sR = std::sqrt(Reff);
        const double sqrtFiveSixths = std::sqrt(5.0/6.0);
        cn_ = 4.0/3.0*Yeff*sR;
        ct_ = 8*Geff*sR;
        gn_ = -2*sqrtFiveSixths*beta*std::sqrt(2*Yeff*sR*meff);
        gt_ = -2*sqrtFiveSixths*beta*std::sqrt(ct_*meff);
    }

    //- Effective moduli of two materials (Young's modulus, Poisson's ratio)
    static double effectiveYoung(double Ya, double na, double Yb, double nb)
    {
        return 1.0/((1 - na*na)/Ya + (1 - nb*nb)/Yb);
    }
    static double effectiveShear(double Ya, double na, double Yb, double nb)
    {
        return 1.0/(2*(2 - na)*(1 + na)/Ya + 2*(2 - nb)*(1 + nb)/Yb);
    }

    //- The constants of the step in a lane type
    template<class L>
    struct Whole
    {
        L cn, gn, ct, gt, dt, halfDt;
        explicit Whole(const HertzMindlin& h)
        :
            cn(h.cn_), gn(h.gn_), ct(h.ct_), gt(h.gt_), dt(h.dt_),
            halfDt(0.5*h.dt_)
        {}
    };

    //- A step from overlap d0 and rate v0 (the one text of the one-pair
    //  and the two-pair paths): whether the mid-step overlap is positive
    //  (force) and the end-of-step one (active); where force holds, the
    //  impulse J, the position moment P and the tangential coefficients
    //  (elsewhere zero)
    template<class L, class M>
    static inline void stepLanes
    (
        const Whole<L>& k, const L d0, const L v0, M& force, M& active,
        L& J, L& P, L& kt, L& etat
    )
    {
        const L dm = d0 + k.halfDt*v0;
        force = dm > L(0.0);
        active = d0 + k.dt*v0 > L(0.0);
        // (the overlap's positive part: a lane without force takes no
        // square root of a negative number)
        const L s = sqrtL(maxL(dm, L(0.0))), q = sqrtL(s);
        J = (k.cn*dm*s + k.gn*q*v0)*k.dt;
        P = k.halfDt*J;
        kt = k.ct*s;
        etat = k.gt*q;
    }

    //- Step a contact from overlap d0 (> 0 overlapping) and overlap rate
    //  v0 (the other forces Fe do not enter the explicit step)
    Result step(double d0, double v0, double) const
    {
        Result r;
        const Whole<double> k(*this);
        bool force, active;
        if (!(d0 + k.halfDt*v0 > 0))
        {
            r.J = 0; r.P = 0; r.active = false; r.tIn = 0;
            r.kt = 0; r.etat = 0;
            return r;
        }
        stepLanes(k, d0, v0, force, active, r.J, r.P, r.kt, r.etat);
        if (clamp_ && r.J < 0)
        {
            r.J = 0;
            r.P = 0;
        }
        r.active = active;
        r.tIn = dt_;
        return r;
    }

    //- The variant that releases at zero normal force
    bool clamp() const { return clamp_; }

    double meff() const { return meff_; }

    //- Elastic force, normal and tangential stiffness at overlap delta
    double elasticForce(double delta) const
    {
        return cn_*delta*std::sqrt(delta);
    }
    double normalStiffness(double delta) const
    {
        return 1.5*cn_*std::sqrt(delta);
    }
    double tangentialStiffness(double delta) const
    {
        return ct_*std::sqrt(delta);
    }
    double normalDamping(double delta) const
    {
        return gn_*std::sqrt(std::sqrt(delta));
    }
    double tangentialDamping(double delta) const
    {
        return gt_*std::sqrt(std::sqrt(delta));
    }

    //- The largest overlap and the duration of an undamped head-on impact
    //  at relative speed v (closed forms: delta_max = (15 m* v^2/(16 Y*
    //  sqrt(R*)))^2/5 = (5 m* v^2/(4 cn))^2/5; duration 2 delta_max/v
    //  int_0^1 dx/sqrt(1 - x^5/2) = 2.9432 delta_max/v)
    double maxOverlap(double v) const
    {
        return std::pow(1.25*meff_*v*v/cn_, 0.4);
    }
    double contactTime(double v) const
    {
        // int_0^1 (1 - x^5/2)^-1/2 dx = (2/5) B(2/5, 1/2)
        const double I =
            0.4*std::tgamma(0.4)*std::tgamma(0.5)/std::tgamma(0.9);
        return 2*maxOverlap(v)/v*I;
    }
};

} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
