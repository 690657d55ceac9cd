/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.
\*---------------------------------------------------------------------------*/

#include "demNormalOscillator.H"
#include <algorithm>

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

    evolve(1, 0, dt_, M00_, M10_);
    evolve(0, 1, dt_, M01_, M11_);
}


void NormalOscillator::evolve
(
    double u0, double v0, double t, double& u, double& v
) const
{
    // u = e^{-g t} [u0 c + (v0 + g u0) s]
    // v = e^{-g t} [v0 c - (w0^2 u0 + g v0) s]
    // with c = cos(wd t), s = sin(wd t)/wd (under-damped), the hyperbolic
    // counterparts (over-damped) or c = 1, s = t (critical).
    double c, s;
    if (regime_ > 0)      { c = std::cos(wd_*t);  s = std::sin(wd_*t)/wd_; }
    else if (regime_ < 0) { c = std::cosh(wd_*t); s = std::sinh(wd_*t)/wd_; }
    else                  { c = 1; s = t; }
    const double e = std::exp(-gamma_*t);
    u = e*(u0*c + (v0 + gamma_*u0)*s);
    v = e*(v0*c - (w0sqr_*u0 + gamma_*v0)*s);
}


double NormalOscillator::releaseTime
(
    double d0, double v0, double Fe, double tEnd
) const
{
    // Bracketed root of the release function: Newton steps safeguarded by
    // bisection; the bracket [lo, hi] has f(lo) > 0 >= f(hi).
    const double uInf = Fe/k_;
    double lo = 0, hi = tEnd;
    double t = 0.5*tEnd;
    for (int iter = 0; iter < 60; ++iter)
    {
        double u, v;
        evolve(d0 - uInf, v0, t, u, v);
        const double d = u + uInf;
        const double f = releaseFunction(d, v);
        // derivative of the release function
        const double acc = -2*gamma_*v - w0sqr_*u;
        const double df = clamp_ ? k_*v + eta_*acc : v;

        if (f > 0) lo = t; else hi = t;
        if (hi - lo < 1e-15*tEnd) break;

        double tn = (df != 0) ? t - f/df : 0.5*(lo + hi);
        if (!(tn > lo && tn < hi)) tn = 0.5*(lo + hi);
        if (std::abs(tn - t) < 1e-14*tEnd) { t = tn; break; }
        t = tn;
    }
    return std::min(std::max(t, 0.0), tEnd);
}


} // End namespace dem
} // End namespace aeolian
