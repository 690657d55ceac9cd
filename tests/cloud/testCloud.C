/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Description
    Tests of the drag models through the DEM engine: terminal settling
    velocities against the closed-form balance m g = F_drag(v) of SPEC eqs
    6-9 (solved here independently by bisection) and the SPEC's 2.58 m/s;
    stability of the drag relaxation for grains whose relaxation time is
    far below the step; the closed-form drag slopes and the drag cache that
    follows them against Runge-Kutta; bad model names refused.

\*---------------------------------------------------------------------------*/

#include "aeolianDragModel.H"
#include "demEngine.H"
#include "demFastMath.H"
#include "demDiFelice.H"
#include "dictionary.H"
#include "IStringStream.H"
#include "error.H"

#include <cstdio>
#include <cmath>
#include <string>
#include <cstring>
#include <cstdint>
#include <algorithm>

using namespace Foam;
using namespace aeolian::dem;

static int nPass = 0, nFail = 0;

static void report(const char* name, bool ok, const std::string& msg)
{
    if (ok) { std::printf("PASS %s\n", name); ++nPass; }
    else { std::printf("FAIL %s: %s\n", name, msg.c_str()); ++nFail; }
    std::fflush(stdout);
}

static const double rhoF = 1.2, muF = 1.785e-5, g0 = 9.81;

// Uniform deviates in [lo, hi) (xorshift64): the same sequence everywhere
struct Uniform
{
    std::uint64_t st;
    explicit Uniform(std::uint64_t seed) : st(seed) {}
    double operator()(double lo, double hi)
    {
        st ^= st << 13; st ^= st >> 7; st ^= st << 17;
        return lo + (hi - lo)*double(st >> 11)/9007199254740992.0;
    }
};

// Di Felice drag force on a grain at slip speed u, fluid fraction a (SPEC)
static double diFeliceForce(double d, double a, double u)
{
    const double Re = a*rhoF*d*u/muF;
    const double Cd0 = Re < 1000 ? 24*(1 + 0.15*std::pow(Re, 0.687))/Re : 0.44;
    const double chi = 3.7 - 0.65*std::exp(-std::pow(1.5 - std::log10(Re), 2)/2);
    return Cd0/8*M_PI*d*d*rhoF*a*a*u*u*std::pow(a, -chi);
}

static double terminalAnalytic(double d, double rhoP, double a)
{
    const double mg = rhoP*M_PI*d*d*d/6*g0;
    double lo = 1e-9, hi = 100;
    for (int i = 0; i < 200; ++i)
    {
        const double mid = 0.5*(lo + hi);
        (diFeliceForce(d, a, mid) < mg ? lo : hi) = mid;
    }
    return 0.5*(lo + hi);
}

// Drop one grain in still air; return its speed after 'time'
static double drop(const DragLaw& drag, double d, double rhoP,
    double alpha, double dt, double time, double tol = 0.02)
{
    Settings<2> s; s.dt = dt; s.g[0] = 0; s.g[1] = -g0;
    s.dragTolerance = tol;
    Material m;
    Engine<2> e(s, m, m);
    e.setDrag(&drag);
    const int sp = e.addSpecies(d, rhoP);
    e.add(1, sp, Vec<2>::zero(), Vec<2>::zero(), 0.0);
    e.setFluid(0, Vec<2>::zero(), alpha);
    const long n = long(time/dt);
    for (long i = 0; i < n; ++i) e.step();
    return -e.v(0)[1];
}

// A law that hides its slope: the engine then holds beta frozen between
// evaluations (the scheme before the tangent was followed)
struct FrozenLaw : public DragLaw
{
    const DragLaw& law;
    explicit FrozenLaw(const DragLaw& l) : law(l) {}
    double beta(double d, double a, double u) const { return law.beta(d, a, u); }
    double betaAndSlope(double d, double a, double u, double& s) const
    {
        s = 0;
        return law.beta(d, a, u);
    }
};

// Speed after 'time' of a grain falling from rest, dv/dt = g - F(v)/m, by
// classical Runge-Kutta on the closed-form force (independent of the engine)
static double dropRK4(double d, double rhoP, double a, double time)
{
    const double m = rhoP*M_PI*d*d*d/6;
    auto f = [&](double v) { return g0 - (v > 0 ? diFeliceForce(d, a, v)/m : 0); };
    const double h = 1e-6;
    double v = 0;
    for (long i = 0, n = long(time/h + 0.5); i < n; ++i)
    {
        const double k1 = f(v), k2 = f(v + 0.5*h*k1), k3 = f(v + 0.5*h*k2),
            k4 = f(v + h*k3);
        v += h/6*(k1 + 2*k2 + 2*k3 + k4);
    }
    return v;
}

static autoPtr<aeolianDragModel> model(const char* type)
{
    dictionary dict(IStringStream(std::string("type ") + type + ";")());
    return aeolianDragModel::New(dict, rhoF, muF);
}

int main()
{
    {
        // SPEC: 0.33 mm grain, 2650 kg/m3, still air: 2.58 m/s (Re ~ 57)
        auto df = model("DiFelice");
        const double vA = terminalAnalytic(0.33e-3, 2650, 1);
        const double v = drop(df(), 0.33e-3, 2650, 1, 2e-6, 3.0);
        const double Re = rhoF*0.33e-3*v/muF;
        char buf[256];
        std::snprintf(buf, sizeof buf, "v %.5f analytic %.5f Re %.1f", v, vA, Re);
        report("settlingVelocityDiFelice", std::abs(v - vA) < 1e-3*vA
            && std::abs(v - 2.58) < 0.01 && std::abs(Re - 57) < 1.5, buf);
        std::printf("  %s\n", buf);
    }
    {
        // At alpha = 1 Schiller-Naumann and Di Felice coincide
        auto sn = model("SchillerNaumann");
        const double v = drop(sn(), 0.33e-3, 2650, 1, 2e-6, 3.0);
        const double vA = terminalAnalytic(0.33e-3, 2650, 1);
        char buf[128];
        std::snprintf(buf, sizeof buf, "v %.5f vs %.5f", v, vA);
        report("settlingVelocitySchillerNaumann", std::abs(v - vA) < 1e-3*vA, buf);
    }
    {
        // Hindered settling in a dense suspension (alpha 0.6): Di Felice's
        // alpha^(2-chi) factor, against the independent balance
        auto df = model("DiFelice");
        const double vA = terminalAnalytic(0.33e-3, 2650, 0.6);
        const double v = drop(df(), 0.33e-3, 2650, 0.6, 2e-6, 1.0);
        char buf[128];
        std::snprintf(buf, sizeof buf, "v %.5f vs %.5f", v, vA);
        report("hinderedSettlingDiFelice", std::abs(v - vA) < 1e-3*vA, buf);
    }
    {
        // Grains of 50, 10 and 5 um (relaxation times 2e-2, 8e-4 and
        // 2e-4 s) at a coarse 2e-3 s step: the exact relaxation step stays
        // stable and reaches the terminal velocity
        auto df = model("DiFelice");
        bool ok = true;
        std::string msg;
        for (double d : {50e-6, 10e-6, 5e-6})
        {
            const double vA = terminalAnalytic(d, 2650, 1);
            const double v = drop(df(), d, 2650, 1, 2e-3, 1.0);
            char buf[128];
            std::snprintf(buf, sizeof buf, "d %g: v %.6g vs %.6g; ", d, v, vA);
            msg += buf;
            ok = ok && std::isfinite(v) && std::abs(v - vA) < 2e-3*vA;
        }
        report("smallGrainDragStable", ok, msg);
    }
    {
        // The closed-form slopes dbeta/d|ur| the engine follows between two
        // evaluations, against central differences of the test's own
        // Di Felice force (beta = F/|ur|) and of Schiller-Naumann (Di Felice
        // at alpha 1), over Re 1e-4..3e3 and alpha 0.3..1
        auto df = model("DiFelice");
        auto sn = model("SchillerNaumann");
        const double d = 0.33e-3;
        double worst = 0;
        for (double a : {0.3, 0.45, 0.7, 0.9, 1.0})
        {
            for (int k = -50; k <= 15; ++k)
            {
                const double u = std::pow(10.0, k/10.0);
                const double Re = a*rhoF*d*u/muF;
                if (std::abs(Re/1000 - 1) < 0.02) continue;   // Cd kink
                const double h = 1e-5*u;
                const double fd =
                    (diFeliceForce(d, a, u + h)/(u + h)
                   - diFeliceForce(d, a, u - h)/(u - h))/(2*h);
                double sl = 0;
                df->betaAndSlope(d, a, u, sl);
                worst = std::max(worst, std::abs(sl - fd)/std::abs(fd));
                if (a == 1.0)
                {
                    sn->betaAndSlope(d, a, u, sl);
                    worst = std::max(worst, std::abs(sl - fd)/std::abs(fd));
                }
            }
        }
        char buf[128];
        std::snprintf(buf, sizeof buf, "max relative slope error %.2e", worst);
        report("dragSlopeClosedForm", worst < 1e-6, buf);
    }
    {
        // A grain accelerating from rest for 0.15 s (slip 0 -> 1.6 m/s,
        // Re 0 -> 35): the engine with the default dragTolerance (0.02,
        // beta following the law's tangent, beta error <= 1e-5) against
        // re-evaluating at every step, and both against RK4 on the
        // closed-form force: the speed error stays below 1e-5. The frozen
        // beta at the same tolerance is shown to fail the bound, so the
        // test can tell the two schemes apart.
        auto df = model("DiFelice");
        const double d = 0.33e-3, T = 0.15;
        const double vRef = dropRK4(d, 2650, 1, T);
        const double vEvery = drop(df(), d, 2650, 1, 2e-6, T, 0);
        const double vTan = drop(df(), d, 2650, 1, 2e-6, T, 0.02);
        FrozenLaw frozen(df());
        const double vFrozen = drop(frozen, d, 2650, 1, 2e-6, T, 0.02);
        const double eTan = std::abs(vTan - vEvery)/vEvery;
        const double eFrozen = std::abs(vFrozen - vEvery)/vEvery;
        const double eRef = std::abs(vEvery - vRef)/vRef;
        char buf[256];
        std::snprintf(buf, sizeof buf, "v %.7f (every step %.7f, RK4 %.7f):"
            " tangent %.2e, frozen %.2e, every-step vs RK4 %.2e",
            vTan, vEvery, vRef, eTan, eFrozen, eRef);
        report("dragCacheFollowsTangent",
            eTan < 1e-5 && eFrozen > 1e-4 && eRef < 1e-5, buf);
        std::printf("  %s\n", buf);
    }
    {
        // The drag law's exp and log (demFastMath.H) against libm's, on
        // the law's arguments' ranges and far beyond: within a few units
        // in the last place (libm's are within one)
        Uniform uniform(88172645463325252ull);
        double eExp = 0, eLog = 0;
        for (int k = 0; k < 200000; ++k)
        {
            const double x = k % 2 ? uniform(-700, 700) : uniform(-30, 30);
            const double ref = std::exp(x);
            eExp = std::max(eExp, std::abs(fastMath::exp(x) - ref)/ref);
            const double y = k % 2
                ? std::exp(uniform(-700, 700)) : uniform(1e-3, 10);
            const double lref = std::log(y);
            if (lref != 0)
            {
                eLog = std::max
                (
                    eLog, std::abs(fastMath::log(y) - lref)/std::abs(lref)
                );
            }
        }
        const bool special =
            fastMath::exp(0) == 1 && fastMath::log(1) == 0
         && std::isinf(fastMath::exp(800)) && fastMath::exp(-800) == 0
         && std::isnan(fastMath::log(-1)) && std::isinf(fastMath::log(0));
        char buf[160];
        std::snprintf(buf, sizeof buf, "max relative error: exp %.2e, log %.2e"
            " (2^-52 = 2.22e-16)", eExp, eLog);
        report("fastMathAgainstLibm",
            eExp < 6e-16 && eLog < 6e-16 && special, buf);
        std::printf("  %s\n", buf);
    }
    {
        // Di Felice four grains at a time (the drag pass's lanes) bitwise
        // one at a time, and both against the test's own closed form
        // (std::pow) over Re 1e-6..1e4 (both sides of the kink at 1000),
        // alpha 0.2..1 and a slip at rest
        const aeolian::dem::DiFeliceLaw law(rhoF, muF);
        Uniform uniform(2463534242ull);
        bool same = true;
        double worst = 0;
        for (int k = 0; k < 20000; ++k)
        {
            double d[4], a[4], u[4], b4[4], s4[4];
            for (int l = 0; l < 4; ++l)
            {
                d[l] = uniform(0.1e-3, 0.6e-3);
                a[l] = (k + l) % 7 == 0 ? 1.0 : uniform(0.2, 1.0);
                const double Re = std::pow(10.0, uniform(-6, 4));
                u[l] = (k + l) % 101 == 0 ? 0.0 : Re*muF/(a[l]*rhoF*d[l]);
            }
            law.beta4(d, a, u, b4, s4);
            for (int l = 0; l < 4; ++l)
            {
                double s1;
                const double b1 = law.beta(d[l], a[l], u[l], &s1);
                same = same
                 && std::memcmp(&b1, &b4[l], sizeof b1) == 0
                 && std::memcmp(&s1, &s4[l], sizeof s1) == 0;
                if (u[l] > 0)
                {
                    const double ref = diFeliceForce(d[l], a[l], u[l])/u[l];
                    worst = std::max(worst, std::abs(b1 - ref)/ref);
                }
            }
        }
        char buf[160];
        std::snprintf(buf, sizeof buf, "lanes bitwise one by one: %s;"
            " max relative error against std::pow's %.2e",
            same ? "yes" : "NO", worst);
        report("diFeliceLanesBitwise", same && worst < 1e-13, buf);
        std::printf("  %s\n", buf);
    }
    {
        // An unknown model name is refused with the list of valid ones
        FatalIOError.throwExceptions();
        bool thrown = false;
        std::string msg;
        try { model("DiFeliceX"); }
        catch (const Foam::IOerror& err)
        {
            thrown = true;
            msg = err.message();
        }
        report("unknownDragModelRefused", thrown
            && msg.find("DiFeliceX") != std::string::npos
            && msg.find("SchillerNaumann") != std::string::npos, msg);
    }

    std::printf("%d passed, %d failed\n", nPass, nFail);
    return nFail ? 1 : 0;
}
