/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.
\*---------------------------------------------------------------------------*/

#include "demNormalOscillator.H"
#include <algorithm>
#include <math.h>

namespace aeolian
{
namespace dem
{

NormalOscillator::NormalOscillator
(
    double k, double eta, double meff, double dt, bool clamp
)
:
    k_(k), eta_(eta), meff_(meff), dt_(dt), invK_(1.0/k), clamp_(clamp),
    gamma_(0.5*eta/meff), w0sqr_(k/meff)
{
    const double disc = w0sqr_ - gamma_*gamma_;
    const double tol = 1e-12*w0sqr_;
    if (disc > tol)       { regime_ = 1;  wd_ = std::sqrt(disc); }
    else if (disc < -tol) { regime_ = -1; wd_ = std::sqrt(-disc); }
    else                  { regime_ = 0;  wd_ = 0; }

    // The propagator's Taylor coefficients: the n-th derivative of u is
    // a_n u0 + b_n v0, a_{n+2} = -2 gamma a_{n+1} - w0^2 a_n (and b)
    {
        double a[9] = {1, 0}, b[9] = {0, 1};
        for (int n = 0; n + 2 < 9; ++n)
        {
            a[n + 2] = -2*gamma_*a[n + 1] - w0sqr_*a[n];
            b[n + 2] = -2*gamma_*b[n + 1] - w0sqr_*b[n];
        }
        double f = 1;   // 1/n!
        for (int n = 0; n < 8; ++n)
        {
            pA_[n] = a[n]*f;
            pB_[n] = b[n]*f;
            pC_[n] = a[n + 1]*f;
            pD_[n] = b[n + 1]*f;
            f /= n + 1;
        }
        hShort_ = 1e-2/(std::sqrt(w0sqr_) + 2*std::abs(gamma_));
    }

    evolveDirect(1, 0, dt_, M00_, M10_);
    evolveDirect(0, 1, dt_, M01_, M11_);
    evolveDirect(1, 0, 0.5*dt_, H00_, H10_);
    evolveDirect(0, 1, 0.5*dt_, H01_, H11_);

    // The nodes: spaced 1.9 hShort_, so that every time of [0, dt] is
    // within 0.95 hShort_ of one
    tabStep_ = 1.9*hShort_;
    tabN_ = 0;
    if (dt_ > 0 && tabStep_ > 0 && dt_ < 4096*tabStep_)
    {
        invTabStep_ = 1/tabStep_;
        tabN_ = int(dt_*invTabStep_ + 0.5) + 1;
        tab_.resize(4*tabN_);
        for (int j = 0; j < tabN_; ++j)
        {
            double* n = &tab_[4*j];
            propagatorDirect(j*tabStep_, n[0], n[1], n[2], n[3]);
        }
    }
}


void NormalOscillator::modes
(
    double t, double& c, double& s, double& e
) const
{
    // c = cos(wd t), s = sin(wd t)/wd (under-damped), the hyperbolic
    // counterparts (over-damped) or c = 1, s = t (critical); e = e^{-g t}
    if (regime_ > 0)
    {
#ifdef __GLIBC__
        // (one call for both: glibc's sincos is its sin and cos, bitwise)
        double sn;
        ::sincos(wd_*t, &sn, &c);
        s = sn/wd_;
#else
        c = std::cos(wd_*t);  s = std::sin(wd_*t)/wd_;
#endif
    }
    else if (regime_ < 0) { c = std::cosh(wd_*t); s = std::sinh(wd_*t)/wd_; }
    else                  { c = 1; s = t; }
    e = std::exp(-gamma_*t);
}


void NormalOscillator::evolveDirect
(
    double u0, double v0, double t, double& u, double& v
) const
{
    // u = e^{-g t} [u0 c + (v0 + g u0) s]
    // v = e^{-g t} [v0 c - (w0^2 u0 + g v0) s]
    double c, s, e;
    modes(t, c, s, e);
    u = e*(u0*c + (v0 + gamma_*u0)*s);
    v = e*(v0*c - (w0sqr_*u0 + gamma_*v0)*s);
}


void NormalOscillator::propagatorDirect
(
    double t, double& A, double& B, double& C, double& D
) const
{
    // (evolve() of (1, 0) and (0, 1) with one set of exponential and
    // trigonometric functions)
    double c, s, e;
    modes(t, c, s, e);
    A = e*(c + gamma_*s);
    B = e*s;
    C = -e*w0sqr_*s;
    D = e*(c - gamma_*s);
}


double NormalOscillator::releaseTime
(
    double d0, double v0, double Fe, double tEnd, double d1, double v1,
    double& ur, double& vr
) const
{
    // Bracketed root of the release function: Halley steps safeguarded by
    // bisection; the bracket [lo, hi] has f(lo) > 0 >= f(hi).
    const double uInf = Fe/k_;
    double lo = 0, hi = tEnd;

    // Start: the root of the cubic Hermite interpolant of the release
    // function from its values and slopes at both ends (a few Newton steps
    // on the cubic, in s = t/tEnd), within ~1e-3 of the root, so that the
    // exact iteration below takes two steps
    // (the acceleration of u = d - uInf at (u, v), from the equation of
    // motion; accel(v, a) is the rate of the acceleration a: the jerk)
    auto accel = [&](double u, double v)
    {
        return -2*gamma_*v - w0sqr_*u;
    };
    // (the rate of the release function from u and v)
    auto slope = [&](double u, double v)
    {
        return clamp_ ? k_*v + eta_*accel(u, v) : v;
    };
    const double f0 = releaseFunction(d0, v0), f1 = releaseFunction(d1, v1);
    const double g0 = slope(d0 - uInf, v0)*tEnd;
    const double g1 = slope(d1 - uInf, v1)*tEnd;
    double s = (f0 > f1) ? f0/(f0 - f1) : 0.5;
    for (int k = 0; k < 4; ++k)
    {
        const double s2 = s*s, s3 = s2*s;
        const double p =
            f0*(2*s3 - 3*s2 + 1) + g0*(s3 - 2*s2 + s)
          + f1*(3*s2 - 2*s3) + g1*(s3 - s2);
        const double dp =
            (f0 - f1)*(6*s2 - 6*s) + g0*(3*s2 - 4*s + 1) + g1*(3*s2 - 2*s);
        const double sn = dp != 0 ? s - p/dp : s;
        if (!(sn > 0 && sn < 1)) break;
        s = sn;
    }
    double t = s*tEnd;

    // Halley's iteration (cubic convergence: the release function's
    // second derivative comes from the equation of motion). The last
    // state evaluated, at tu: the state at the root is its Taylor
    // expansion where the root is that near (below)
    const double u0 = d0 - uInf;
    const double omega = std::sqrt(w0sqr_) + 2*std::abs(gamma_);
    double tu = -1, u = 0, v = 0;
    for (int iter = 0; iter < 60; ++iter)
    {
        evolve(u0, v0, t, u, v);
        tu = t;
        const double d = u + uInf;
        const double f = releaseFunction(d, v);
        // (an exact root: the bracket update below would take it as the
        // upper end, reject the step onto it and bisect away)
        if (f == 0) break;
        const double df = slope(u, v);
        const double acc = accel(u, v);
        const double ddf = clamp_ ? k_*acc + eta_*accel(v, acc) : acc;

        if (f > 0) lo = t; else hi = t;
        if (hi - lo < 1e-15*tEnd) break;

        const double den = 2*df*df - f*ddf;
        const double step =
            (den != 0 && df != 0) ? 2*f*df/den : (df != 0 ? f/df : 0);
        // Converged: the error left after this step (about (omega
        // step)^3 of the state's time scale) below round-off, and the
        // Newton step as short (Halley's step is short near an extremum of
        // the release function too, far from a root: there Newton's is
        // long). (Taken without another evaluation; the step may round
        // onto t, which is now an end of the bracket: bisection would
        // leave the root and take some 50 halvings to come back)
        const double x = omega*std::abs(step);
        if
        (
            step != 0 && x*x*x < 1e-17
         && df != 0 && omega*std::abs(f/df) < 1e-5
        )
        {
            t = std::min(std::max(t - step, lo), hi);
            break;
        }
        double tn = (step != 0) ? t - step : 0.5*(lo + hi);
        if (!(tn > lo && tn < hi)) tn = 0.5*(lo + hi);
        t = tn;
    }
    t = std::min(std::max(t, 0.0), tEnd);

    // The state at the root
    const double h = t - tu;
    if (h == 0) {}
    else if (tu >= 0 && omega*std::abs(h) < 1e-5)
    {
        const double acc = accel(u, v);
        const double jerk = accel(v, acc);
        const double un = u + h*(v + 0.5*h*acc);
        v = v + h*(acc + 0.5*h*jerk);
        u = un;
    }
    else
    {
        evolve(u0, v0, t, u, v);
    }
    ur = u;
    vr = v;
    return t;
}


} // End namespace dem
} // End namespace aeolian
