/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE).

Description
    Tests of the DEM engine against independent truths: closed-form
    solutions of the linear spring-dashpot, the SPEC's reference numbers,
    statics, conservation laws and symmetry. Prints PASS/FAIL lines.

\*---------------------------------------------------------------------------*/

#include "demEngine.H"
#include "demDiFelice.H"
#include "countedDiFelice.H"
#include "aeolianTest.H"

#include <cstdio>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>
#include <functional>
#include <random>
#include <stdexcept>

using namespace aeolian::dem;

typedef Vec<2> V2;
typedef Vec<3> V3;


static V2 v2(double x, double y) { V2 r; r[0] = x; r[1] = y; return r; }
static V3 v3(double x, double y, double z) { V3 r; r[0] = x; r[1] = y; r[2] = z; return r; }

// The paper's grain and contact law
static const double d0 = 0.33e-3, rho0 = 2650, k0 = 1500, eta0 = 0.002;
static const double PI = 3.14159265358979323846;
static const double m0 = rho0*PI*d0*d0*d0/6;

// Closed-form isolated linear spring-dashpot contact (paper's eq. 12):
// duration pi/wd and restitution exp(-gamma pi/wd)
static void analyticContact(double k, double eta, double meff, double& tc, double& e)
{
    const double g = eta/(2*meff), w0 = std::sqrt(k/meff);
    const double wd = std::sqrt(w0*w0 - g*g);
    tc = 3.14159265358979323846/wd;
    e = std::exp(-g*tc);
}

static Material law(double k = k0, double eta = eta0, double mu = 0.4)
{
    Material m; m.kn = k; m.kt = k; m.etan = eta; m.etat = eta; m.mu = mu;
    return m;
}

// A periodic box 0.02 m wide over a bottom wall at y = 0, and 600 grains
// in 12 rows of 50 (jittered lattice, rows 1.05 d apart) above it;
// 'agitated': random velocities (+-0.05 m/s) and spins (+-5 rad/s)
static void bed600(Engine<2>& e, bool agitated, bool fixedRow = false)
{
    const int sp = e.addSpecies(d0, rho0);
    e.addWall(v2(0, 0), v2(0, 1), "bottom");
    std::mt19937 rng(7u);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    // ('fixedRow': a row of 50 glued grains on the wall, the bed a
    // diameter higher)
    if (fixedRow)
    {
        const int sf = e.addSpecies(d0, rho0, true);
        for (int col = 0; col < 50; ++col)
        {
            e.add(601 + col, sf, v2((col + 0.5)*0.02/50, 0.5*d0), v2(0, 0), 0.0);
        }
    }
    const double y0 = fixedRow ? d0 : 0;
    for (int i = 0; i < 600; ++i)
    {
        const int col = i % 50, row = i/50;
        const V2 x = v2((col + 0.5 + u(rng))*0.02/50, y0 + (row + 0.6)*1.05*d0);
        if (agitated) e.add(i + 1, sp, x, v2(u(rng), u(rng)), 100*u(rng));
        else e.add(i + 1, sp, x, v2(0, 0), 0.0);
    }
}

static Settings<2> bedSettings()
{
    Settings<2> s; s.dt = 2e-6; s.skin = 0.3*d0; s.g = v2(0, -9.81);
    s.periodic[0] = true; s.lo = v2(0, -1); s.hi = v2(0.02, 1);
    return s;
}

// Head-on pair collision in 2D: returns restitution; tc from active steps
static double pairCollision
(
    double dt, double gap, double vApp, const Material& mat,
    double* tcOut = nullptr, double dA = d0, double dB = d0
)
{
    Settings<2> s; s.dt = dt; s.skin = 0.2e-3; s.minStepsPerContact = 1;
    Engine<2> e(s, mat, mat);
    int sa = e.addSpecies(dA, rho0);
    int sb = (dB == dA) ? sa : e.addSpecies(dB, rho0);
    const double ma = e.species()[sa].mass(), mb = e.species()[sb].mass();
    // centre-of-mass frame, relative approach speed vApp
    const double va = vApp*mb/(ma + mb), vb = -vApp*ma/(ma + mb);
    e.add(1, sa, v2(0, 0), v2(va, 0), 0);
    e.add(2, sb, v2(0.5*(dA + dB) + gap, 0), v2(vb, 0), 0);
    long active = 0;
    for (int n = 0; n < 100000; ++n)
    {
        e.step();
        if (e.stats().nContacts) ++active;
        const double sep = e.x(1)[0] - e.x(0)[0] - 0.5*(dA + dB);
        if (active && sep > 1e-6) break;
    }
    if (tcOut) *tcOut = active*dt;
    return (e.v(1)[0] - e.v(0)[0])/vApp;
}


// Exact contact duration from positions: time between the linear
// extrapolations of the free flights before and after the contact
static double pairContactTimeFromFlight(double dt, double gap, double vApp)
{
    Settings<2> s; s.dt = dt; s.skin = 0.2e-3; s.minStepsPerContact = 1;
    Engine<2> e(s, law(), law());
    int sp = e.addSpecies(d0, rho0);
    e.add(1, sp, v2(0, 0), v2(0.5*vApp, 0), 0);
    e.add(2, sp, v2(d0 + gap, 0), v2(-0.5*vApp, 0), 0);
    double t = 0;
    for (int n = 0; n < 100000; ++n)
    {
        e.step(); t += dt;
        const double sep = e.x(1)[0] - e.x(0)[0] - d0;
        if (e.stats().nContacts == 0 && sep > 0 && e.v(1)[0] > e.v(0)[0])
        {
            const double vRel = e.v(1)[0] - e.v(0)[0];
            // free flight after: sep = vRel (t - tRelease)
            const double tRelease = t - sep/vRel;
            const double tOnset = gap/vApp;
            return tRelease - tOnset;
        }
    }
    return -1;
}


// Particle falling on the wall (no gravity), normal approach speed vn
static double wallCollision(double dt, double gap, double vn, const Material& mat,
    double* tcOut = nullptr)
{
    Settings<2> s; s.dt = dt; s.skin = 0.2e-3; s.minStepsPerContact = 1;
    Engine<2> e(s, mat, mat);
    int sp = e.addSpecies(d0, rho0);
    e.addWall(v2(0, 0), v2(0, 1), "bottom");
    e.add(1, sp, v2(0, 0.5*d0 + gap), v2(0, -vn), 0);
    double t = 0, tRelease = -1;
    for (int n = 0; n < 100000; ++n)
    {
        e.step(); t += dt;
        const double h = e.x(0)[1] - 0.5*d0;
        if (e.stats().nContacts == 0 && h > 0 && e.v(0)[1] > 0)
        {
            tRelease = t - h/e.v(0)[1];
            break;
        }
    }
    if (tcOut) *tcOut = tRelease - gap/vn;
    return e.v(0)[1]/vn;
}


int main(int argc, char* argv[])
{
    aeolianTest::trapFloatingPointExceptions();
    const double pi = 3.14159265358979323846;
    double tcP, eP, tcW, eW;
    analyticContact(k0, eta0, 0.5*m0, tcP, eP);
    analyticContact(k0, eta0, m0, tcW, eW);

    run("analyticReferenceMatchesSpec", [&]()
    {
        // SPEC: 1.298e-5 s, 0.594 (pair); 1.824e-5 s, 0.694 (wall)
        CHECK(std::abs(tcP - 1.298e-5) < 0.0005e-5, "tc pair %g", tcP);
        CHECK(std::abs(eP - 0.594) < 0.0005, "e pair %g", eP);
        CHECK(std::abs(tcW - 1.824e-5) < 0.0005e-5, "tc wall %g", tcW);
        CHECK(std::abs(eW - 0.694) < 0.0005, "e wall %g", eW);
    });

    run("pairRestitutionAndContactTime", [&]()
    {
        for (double spc : {6.5, 13.0, 26.0, 52.0})
        {
            const double dt = tcP/spc;
            const double e = pairCollision(dt, 0.37*0.5*dt, 0.5, law());
            const double tc = pairContactTimeFromFlight(dt, 0.37*0.5*dt, 0.5);
            CHECK(std::abs(e - eP) < 1e-6*eP, "spc %g: e %.9f vs %.9f", spc, e, eP);
            CHECK(std::abs(tc - tcP) < 1e-6*tcP, "spc %g: tc %.9g vs %.9g", spc, tc, tcP);
        }
    });

    run("wallRestitutionAndContactTime", [&]()
    {
        for (double spc : {6.5, 13.0, 26.0, 52.0})
        {
            const double dt = tcW/spc;
            double tc;
            const double e = wallCollision(dt, 0.61*dt*0.3, 0.3, law(), &tc);
            CHECK(std::abs(e - eW) < 1e-6*eW, "spc %g: e %.9f vs %.9f", spc, e, eW);
            CHECK(std::abs(tc - tcW) < 1e-6*tcW, "spc %g: tc %.9g vs %.9g", spc, tc, tcW);
        }
    });

    run("restitutionOrderAgainstStepsPerContact", [&]()
    {
        // The normal law is integrated exactly over each step: the error
        // does not fall with an algebraic order, it is at round-off for
        // every step size. Assert that (an explicit second-order scheme
        // would show errors of 1e-2 at 6.5 steps and ratio 4 per halving).
        double worst = 0;
        for (double spc : {6.5, 13.0, 26.0, 52.0})
        {
            const double dt = tcP/spc;
            const double err = std::abs(pairCollision(dt, 0.2*dt*0.5, 0.5, law()) - eP);
            worst = std::max(worst, err);
        }
        CHECK(worst < 1e-9, "max restitution error %g", worst);
    });

    run("onsetPhaseSweepAtPaperStep", [&]()
    {
        // dt = 2e-6 s = 6.5 steps per pair contact; the contact onset
        // swept over 40 phases inside a step: restitution within 3 %
        // (LAMMPS/LIGGGHTS: 0.513, -14 %)
        const double dt = 2e-6, vApp = 0.5;
        double emin = 1, emax = 0;
        for (int p = 0; p < 40; ++p)
        {
            const double gap = vApp*dt*(p + 0.5)/40.0 + 3*vApp*dt;
            const double e = pairCollision(dt, gap, vApp, law());
            emin = std::min(emin, e); emax = std::max(emax, e);
        }
        CHECK(emin > 0.97*0.594 && emax < 1.03*0.594,
            "restitution range %.4f-%.4f", emin, emax);
        CHECK(emax - emin < 1e-6, "phase dependence %.3g", emax - emin);
    });

    run("propagatorAgainstClosedForm", [&]()
    {
        // NormalOscillator::propagator at any time of the step (the
        // nearest node's composed with the short Taylor propagator)
        // against the closed form in long double: under-damped (the
        // paper's pair and wall), near-critical and over-damped, over
        // 2001 times of [0, dt] and the step's end. Each element to 1e-14
        // of its scale (A, D: 1; B: dt; C: w0^2 dt)
        struct Case { double k, eta, meff, dt; };
        const double mc = 0.5*m0;
        const double etaCrit = 2*std::sqrt(k0*mc);
        const Case cases[] =
        {
            {k0, eta0, 0.5*m0, 2e-6}, {k0, eta0, m0, 2e-6},
            {k0, 0.999*etaCrit, mc, 2e-6}, {k0, 3*etaCrit, mc, 5e-6},
            {k0, eta0, 0.5*m0, 1e-7}
        };
        double worst = 0;
        for (const Case& c : cases)
        {
            const NormalOscillator o(c.k, c.eta, c.meff, c.dt, false);
            const long double g = 0.5L*c.eta/c.meff, w02 = static_cast<long double>(c.k)/c.meff;
            const long double disc = w02 - g*g;
            for (int j = 0; j <= 2001; ++j)
            {
                const double t = j == 2001 ? c.dt : c.dt*j/2000.0*0.9999;
                long double cs, sn;
                if (disc > 0)
                {
                    const long double wd = std::sqrt(disc);
                    cs = std::cos(wd*t); sn = std::sin(wd*t)/wd;
                }
                else
                {
                    const long double wd = std::sqrt(-disc);
                    cs = std::cosh(wd*t); sn = std::sinh(wd*t)/wd;
                }
                const long double e = std::exp(-g*t);
                const long double A = e*(cs + g*sn), B = e*sn;
                const long double C = -e*w02*sn, D = e*(cs - g*sn);
                double a, b, cc, d;
                o.propagator(t, a, b, cc, d);
                const double errs[4] =
                {
                    double(std::abs(a - A)), double(std::abs(b - B)/c.dt),
                    double(std::abs(cc - C)/(w02*c.dt)), double(std::abs(d - D))
                };
                for (double er : errs) worst = std::max(worst, er);
            }
        }
        CHECK(worst < 1e-14, "largest error %.3g of the scale", worst);
    });

    run("releaseTimeAgainstClosedForm", [&]()
    {
        // NormalOscillator::step with a release inside the step, over
        // random states (overlap, its rate, the other forces) and grazing
        // ones (the overlap's minimum near zero): the overlap at the
        // release it returns, evaluated by the closed form in long double,
        // is zero to 1e-12 of the state's scale, and the closed form on a
        // grid of 4000 times has no root before it
        const double dt = 2e-6, meff = 0.5*m0;
        const NormalOscillator o(k0, eta0, meff, dt, false);
        const long double g = 0.5L*eta0/meff, w02 = static_cast<long double>(k0)/meff;
        const long double wd = std::sqrt(w02 - g*g);
        auto overlap = [&](double da, double va, double Fe, long double t)
        {
            const long double uInf = static_cast<long double>(Fe)/k0, u0 = da - uInf;
            const long double cs = std::cos(wd*t), sn = std::sin(wd*t)/wd;
            return uInf + std::exp(-g*t)*(u0*(cs + g*sn) + va*sn);
        };
        std::mt19937_64 rng(20261225);
        std::uniform_real_distribution<double> U(-1, 1);
        const double dScale = 4e-6, vScale = 1.0, fScale = k0*dScale;
        int nReleases = 0, nGrazing = 0;
        double worstResidual = 0, worstEarly = 0;
        for (int c = 0; c < 40000; ++c)
        {
            double d0, v0, Fe;
            if (c % 2 == 0)
            {
                d0 = dScale*(0.5*(U(rng) + 1));
                v0 = vScale*U(rng);
                Fe = fScale*U(rng);
            }
            else
            {
                // grazing: pressed (Fe > 0), the state a time delta in
                // the step before a turning point of the overlap at
                // dMin (v = 0), dMin within 1e-4 of the equilibrium's
                // overlap of zero: a release near a double root, or none
                Fe = fScale*0.5*(U(rng) + 1.01);
                const long double uInf = static_cast<long double>(Fe)/k0;
                const long double u1 = 1e-4L*U(rng)*uInf - uInf;
                const long double t = -dt*0.5L*(U(rng) + 1);
                const long double cs = std::cos(wd*t), sn = std::sin(wd*t)/wd;
                const long double e = std::exp(-g*t);
                d0 = double(uInf + e*(u1*(cs + g*sn)));
                v0 = double(e*(-w02*u1*sn));
            }
            const NormalOscillator::Result r = o.step(d0, v0, Fe);
            if (r.active || r.tIn <= 0) continue;
            ++nReleases;
            if (c % 2) ++nGrazing;
            const double scale = std::abs(r.da) + std::abs(r.va)*dt + std::abs(Fe)/k0;
            const double res = double(std::abs(overlap(r.da, r.va, Fe, r.tIn)));
            worstResidual = std::max(worstResidual, res/scale);
            // no root before the release (a grid of 4000 times)
            for (int j = 1; j < 4000; ++j)
            {
                const long double t = static_cast<long double>(r.tIn)*j/4000;
                const double dj = double(overlap(r.da, r.va, Fe, t));
                if (dj < 0) worstEarly = std::max(worstEarly, -dj/scale);
            }
        }
        CHECK(nReleases > 1000 && nGrazing > 100,
            "releases %d (grazing %d)", nReleases, nGrazing);
        CHECK(worstResidual < 1e-12, "overlap at the release %.3g of the scale", worstResidual);
        CHECK(worstEarly < 1e-12, "overlap before the release %.3g of the scale", worstEarly);
    });

    run("clampedNormalVariant", [&]()
    {
        // SPEC: the variant without attraction gives 0.628 (pair), 0.713 (wall)
        Material m = law(); m.clampNormal = true;
        const double ep = pairCollision(2e-6, 0.3e-6, 0.5, m);
        const double ew = wallCollision(2e-6, 0.1e-6, 0.3, m);
        CHECK(std::abs(ep - 0.628) < 0.0015, "pair %g", ep);
        CHECK(std::abs(ew - 0.713) < 0.0015, "wall %g", ew);
    });

    run("polydispersePair", [&]()
    {
        const double dB = 0.5e-3;
        const double mB = rho0*pi*dB*dB*dB/6;
        double tc, e;
        analyticContact(k0, eta0, m0*mB/(m0 + mB), tc, e);
        const double eNum = pairCollision(tc/7, 1e-7, 0.4, law(), nullptr, d0, dB);
        CHECK(std::abs(eNum - e) < 1e-6, "e %.8f vs %.8f", eNum, e);
    });

    run("elasticEnergyConserved", [&]()
    {
        // zero damping: kinetic energy after == before
        for (int p = 0; p < 10; ++p)
        {
            const double e = pairCollision(2e-6, 1e-6*(p + 0.5)/10 + 1e-7, 0.7, law(k0, 0, 0));
            CHECK(std::abs(e*e - 1) < 1e-9, "energy ratio %.12f", e*e);
        }
    });

    // Oblique impact on the wall: normal speed vn, tangential ut
    auto oblique = [&](double dt, double vn, double ut, double mu, bool clamp,
        double& vxOut, double& wOut, double& vyOut)
    {
        Settings<2> s; s.dt = dt; s.skin = 0.2e-3; s.minStepsPerContact = 1;
        Material m = law(k0, eta0, mu); m.clampNormal = clamp;
        Engine<2> e(s, m, m);
        int sp = e.addSpecies(d0, rho0);
        e.addWall(v2(0, 0), v2(0, 1), "bottom");
        e.add(1, sp, v2(0, 0.5*d0 + 0.31*vn*dt), v2(ut, -vn), 0);
        for (int n = 0; n < 100000; ++n)
        {
            e.step();
            if (e.stats().nContacts == 0 && e.v(0)[1] > 0) break;
        }
        vxOut = e.v(0)[0]; wOut = e.w(0); vyOut = e.v(0)[1];
    };

    run("obliqueImpactSliding", [&]()
    {
        // Gross sliding throughout (ut > 7/2 mu (1+e) vn): the tangential
        // impulse is mu times the normal impulse m vn (1+e). With the
        // clamped normal force f_n >= 0, so int |f_n| = int f_n.
        const double vn = 0.05, ut = 0.5, mu = 0.4;
        double vx, w, vy;
        oblique(tcW/200, vn, ut, mu, true, vx, w, vy);
        const double e = vy/vn;
        const double Jn = m0*vn*(1 + e);
        const double vxA = ut - mu*Jn/m0;
        const double I = 0.1*m0*d0*d0;
        const double wA = -mu*Jn*0.5*d0/I;   // spin so that the bottom moves backwards
        CHECK(std::abs(e - 0.713) < 0.0015, "e %g", e);
        CHECK(std::abs(vx - vxA) < 2e-3*std::abs(ut - vxA), "vx %.6g vs %.6g", vx, vxA);
        CHECK(std::abs(w - wA) < 5e-3*std::abs(wA), "w %.6g vs %.6g", w, wA);
    });

    run("obliqueImpactStickingAndOrder", [&]()
    {
        // No sliding (mu huge): the slip velocity of the contact point
        // follows a damped oscillator of mass mt = 2m/7 over the contact
        // duration tcW; final slip compared with the closed form, and its
        // error must fall at first order or better with the step.
        const double vn = 0.002, ut = 0.001, mu = 1e6;
        const double mt = 2*m0/7;
        const double g = eta0/(2*mt), w0 = std::sqrt(k0/mt);
        const double wd = std::sqrt(w0*w0 - g*g);
        // slip from (0, ut): v(t) = ut e^{-gt}(cos wd t - g/wd sin wd t)
        const double vtA = ut*std::exp(-g*tcW)*(std::cos(wd*tcW) - g/wd*std::sin(wd*tcW));
        double errs[3];
        const double spcs[3] = {100, 200, 400};
        for (int q = 0; q < 3; ++q)
        {
            double vx, w, vy;
            oblique(tcW/spcs[q], vn, ut, mu, false, vx, w, vy);
            const double vt = vx + w*0.5*d0;
            errs[q] = std::abs(vt - vtA);
        }
        CHECK(errs[2] < 0.002*ut, "final slip error %g of %g (analytic %g)", errs[2], ut, vtA);
        const double order = std::log(errs[0]/errs[2])/std::log(4.0);
        CHECK(order > 0.85, "observed order %.2f (errors %g %g %g)", order, errs[0], errs[1], errs[2]);
        std::printf("  tangential sticking: errors %.3g %.3g %.3g, observed order %.2f\n",
            errs[0], errs[1], errs[2], order);
    });

    run("staticOverlapOnWallAndStack", [&]()
    {
        // Three grains stacked on the wall under gravity: the overlaps
        // are n m g/k with n the number of grains above each contact
        Settings<2> s; s.dt = 2e-6; s.skin = 0.1e-3; s.g = v2(0, -9.81);
        Engine<2> e(s, law(), law());
        int sp = e.addSpecies(d0, rho0);
        e.addWall(v2(0, 0), v2(0, 1), "bottom");
        for (int i = 0; i < 3; ++i) e.add(i + 1, sp, v2(0, 0.5*d0 + i*1.01*d0 + 1e-6), v2(0, 0), 0);
        for (int n = 0; n < 200000; ++n) e.step();
        const double dw = 0.5*d0 - e.x(0)[1];
        const double d12 = d0 - (e.x(1)[1] - e.x(0)[1]);
        const double d23 = d0 - (e.x(2)[1] - e.x(1)[1]);
        const double u = m0*9.81/k0;
        CHECK(std::abs(dw/(3*u) - 1) < 1e-6, "wall %g vs %g", dw, 3*u);
        CHECK(std::abs(d12/(2*u) - 1) < 1e-6, "pair12 %g vs %g", d12, 2*u);
        CHECK(std::abs(d23/u - 1) < 1e-6, "pair23 %g vs %g", d23, u);
        double vmax = 0;
        for (int i = 0; i < 3; ++i) vmax = std::max(vmax, mag(e.v(i)));
        CHECK(vmax < 1e-9, "still moving %g", vmax);
    });

    run("fixedGrainsActAsInfiniteMass", [&]()
    {
        // 1. A grain thrown head-on at a fixed grain (no gravity): the
        //    fixed grain never moves; the other rebounds with the
        //    restitution of the closed form for m* = m (a body of infinite
        //    mass), as exactly as the normal oscillator is, at 6.5 and 30
        //    steps per contact
        double tc, eA;
        analyticContact(k0, eta0, m0, tc, eA);
        for (double steps : {6.5, 30.0})
        {
            Settings<2> s; s.dt = tc/steps; s.skin = 0.2e-3; s.minStepsPerContact = 1;
            Engine<2> e(s, law(), law());
            const int sp = e.addSpecies(d0, rho0);
            const int sf = e.addSpecies(d0, rho0, true);
            e.add(1, sp, v2(0, 0), v2(0.5, 0), 0);
            e.add(2, sf, v2(d0 + 1e-5, 0), v2(0, 0), 0);
            const V2 xf = e.x(1);
            bool touched = false;
            for (int n = 0; n < 100000; ++n)
            {
                e.step();
                touched = touched || e.stats().nContacts > 0;
                if (touched && e.stats().nContacts == 0) break;
            }
            const double eNum = -e.v(0)[0]/0.5;
            CHECK(touched && std::abs(eNum/eA - 1) < 1e-9,
                "%g steps per contact: restitution %.12g vs %.12g", steps, eNum, eA);
            CHECK(e.x(1)[0] == xf[0] && e.x(1)[1] == xf[1] && mag(e.v(1)) == 0
               && e.isFixed(1) && !e.isFixed(0), "the fixed grain moved");
        }

        // 2. A column of two grains on a fixed grain under gravity: the
        //    overlaps come to n m g/k (n grains above), the fixed grain
        //    does not sink; two fixed grains that overlap exert nothing
        Settings<2> s; s.dt = 2e-6; s.skin = 0.1e-3; s.g = v2(0, -9.81);
        Engine<2> e(s, law(), law());
        const int sp = e.addSpecies(d0, rho0);
        const int sf = e.addSpecies(d0, rho0, true);
        e.addWall(v2(0, 0), v2(0, 1), "bottom");
        e.add(1, sf, v2(0, 0.5*d0), v2(0, 0), 0);
        e.add(2, sf, v2(0.9*d0, 0.5*d0), v2(0, 0), 0);     // overlaps the first
        e.add(3, sp, v2(0, 1.5*d0 + 1e-6), v2(0, 0), 0);
        e.add(4, sp, v2(0, 2.5*d0 + 3e-6), v2(0, 0), 0);
        for (int n = 0; n < 200000; ++n) e.step();
        const double u = m0*9.81/k0;
        const double d1 = d0 - (e.x(2)[1] - e.x(0)[1]);
        const double d2 = d0 - (e.x(3)[1] - e.x(2)[1]);
        CHECK(std::abs(d1/(2*u) - 1) < 1e-6 && std::abs(d2/u - 1) < 1e-6,
            "overlaps %g, %g vs %g, %g", d1, d2, 2*u, u);
        CHECK(e.x(0)[1] == 0.5*d0 && e.x(1)[1] == 0.5*d0 && e.x(1)[0] == 0.9*d0,
            "fixed grains moved: %.17g %.17g", e.x(0)[1], e.x(1)[1]);
        CHECK(mag(e.v(2)) < 1e-9 && mag(e.v(3)) < 1e-9, "still moving");
    });

    run("rollingFrictionOnPlane", [&]()
    {
        // A grain rolling without slip on the wall under gravity: with a
        // rolling torque M = muR r m g against the spin, (m + I/r^2) a =
        // -M/r, so a = -muR g/(1 + 2/5) = -(5/7) muR g; it stops and stays
        // at rest (the torque never reverses the spin). Without rolling
        // friction it keeps its speed
        double dtRoll = 2e-6;
        auto roll = [&](double muR, double T, double& v, double& w,
                        double& vMid, double tMid)
        {
            Settings<2> s; s.dt = dtRoll; s.skin = 0.1e-3; s.g = v2(0, -9.81);
            Material m = law(); m.muR = muR;
            Engine<2> e(s, m, m);
            const int sp = e.addSpecies(d0, rho0);
            e.addWall(v2(0, 0), v2(0, 1), "bottom");
            const double r = 0.5*d0, v0 = 0.1;
            e.add(1, sp, v2(0, r - m0*9.81/k0), v2(v0, 0), -v0/r);
            const long n = long(T/s.dt + 0.5), nMid = long(tMid/s.dt + 0.5);
            vMid = v0;
            for (long k = 0; k < n; ++k)
            {
                e.step();
                if (k + 1 == nMid) vMid = e.v(0)[0];
            }
            v = e.v(0)[0]; w = e.w(0);
        };
        const double muR = 0.1, a = 5.0/7.0*muR*9.81;
        double v1, w1, vA, vB, dummy;
        roll(muR, 0.02, vA, dummy, dummy, 0.02);
        roll(muR, 0.08, vB, dummy, dummy, 0.08);
        const double aNum = (vA - vB)/0.06;
        dtRoll = 2e-7;
        double vA2, vB2;
        roll(muR, 0.02, vA2, dummy, dummy, 0.02);
        roll(muR, 0.08, vB2, dummy, dummy, 0.08);
        const double aNum2 = (vA2 - vB2)/0.06;
        dtRoll = 2e-6;
        std::printf("  rolling deceleration %.6g (dt 2e-6 s), %.6g (2e-7 s) vs (5/7) muR g = %.6g m/s2\n", aNum, aNum2, a);
        // (the spin update implicit in the sticking contact's own dashpot
        // scales the grain's torques by 1/(1 + dt etat l^2/I): a first-order
        // error, 5 % at the paper's step)
        const double e1 = std::abs(aNum/a - 1), e2 = std::abs(aNum2/a - 1);
        CHECK(e2 < 0.01, "deceleration at dt 2e-7 s %.6g vs (5/7) muR g %.6g", aNum2, a);
        CHECK(e2 < 0.15*e1 && e1 < 0.1, "not first order: errors %.3g, %.3g", e1, e2);
        roll(muR, 0.3, v1, w1, dummy, 0.3);
        CHECK(std::abs(v1) < 1e-4 && std::abs(w1) < 1e-4/(0.5*d0), "at rest after stopping: v %g, w %g", v1, w1);
        double v0v, w0v;
        roll(0, 0.08, v0v, w0v, dummy, 0.08);
        CHECK(std::abs(v0v/0.1 - 1) < 1e-3, "without rolling friction: v %g after 0.08 s", v0v);
    });

    run("periodicContactSameAsInside", [&]()
    {
        // The same oblique frictional collision inside the box and across
        // the periodic boundary x = 0 / L
        auto collide = [&](double x0, V2& va, V2& vb, double& wa)
        {
            Settings<2> s; s.dt = 2e-6; s.skin = 0.1e-3;
            s.periodic[0] = true; s.lo = v2(0, -1); s.hi = v2(0.01, 1);
            Engine<2> e(s, law(), law());
            int sp = e.addSpecies(d0, rho0);
            e.add(1, sp, v2(x0, 0), v2(0.3, 0.1), 0);
            e.add(2, sp, v2(x0 + d0 + 2e-6, 0.3*d0), v2(-0.3, 0), 50);
            for (int n = 0; n < 60; ++n) e.step();
            va = e.v(0); vb = e.v(1); wa = e.w(0);
        };
        V2 a1, b1, a2, b2; double w1, w2;
        collide(0.005, a1, b1, w1);
        collide(0.01 - 0.5*d0 - 1e-6, a2, b2, w2);
        CHECK(mag(a1 - a2) < 1e-12 && mag(b1 - b2) < 1e-12 && std::abs(w1 - w2) < 1e-6,
            "inside (%g %g) periodic (%g %g)", a1[0], a1[1], a2[0], a2[1]);
        CHECK(std::abs(a1[0] - 0.3) > 1e-3, "no collision happened");
    });

    run("specularReflectionExact", [&]()
    {
        // Grains fly up without gravity into the reflecting plane y = 0.01 m:
        // each step the height must be the mirror image of free flight,
        // p - |p - (y0 + v t)|, and the vertical velocity must come back
        // reversed exactly (round-off of the 20000 position updates aside:
        // 1e-10 m; a reflection a step late or early is off by v dt = 1e-6
        // to 2e-4 m). The grains start far from the plane: the engine skips
        // its scan until one has used half its skin, so the second run
        // (one skin for all, maxSkin 1) has a grain of 100 m/s that moves
        // two skins a step and is 1.5 skins below the plane one step before
        // it crosses
        auto fly = [&](double maxSkin, std::vector<double> vy)
        {
            Settings<2> s; s.dt = 2e-6; s.skin = 0.3*d0; s.maxSkin = maxSkin;
            s.lo = v2(0, -1); s.hi = v2(1, 1);
            Engine<2> e(s, law(), law());
            int sp = e.addSpecies(d0, rho0);
            const double top = 0.01, y0 = top - 20*d0 - 1.5e-4;
            e.addReflector(v2(0, top), v2(0, -1), "top");
            const int n = int(vy.size());
            for (int k = 0; k < n; ++k)
            {
                e.add(k + 1, sp, v2(0.01*(k + 1), y0), v2(0, vy[k]), 0);
            }
            double worst = 0, above = 0;
            for (int step = 1; step <= 20000; ++step)
            {
                e.step();
                for (int k = 0; k < n; ++k)
                {
                    const double free = y0 + vy[k]*step*s.dt;
                    const double y = top - std::abs(top - free);
                    worst = std::max(worst, std::abs(e.x(k)[1] - y));
                    above = std::max(above, e.x(k)[1] - top);
                }
            }
            bool reversed = true;
            for (int k = 0; k < n; ++k) reversed = reversed && e.v(k)[1] == -vy[k];
            CHECK(worst < 1e-10 && above <= 0 && reversed,
                "maxSkin %g: largest height error %g m, largest height above "
                "the plane %g m, velocities reversed: %d", maxSkin, worst,
                above, int(reversed));
            CHECK(e.stats().nReflections == n, "maxSkin %g: %ld reflections "
                "(%d expected)", maxSkin, e.stats().nReflections, n);
        };
        fly(8, {0.5, 3, 12, 25});
        fly(1, {0.5, 3, 25, 100});
    });

    run("fastGrainsOwnSkinSameCollisions", [&]()
    {
        // Grains at 20-25 m/s hit a resting row on the wall, some across
        // the periodic boundary: with their own wider skins (maxSkin 4) the
        // outcome equals the one with a single skin (maxSkin 1) to
        // round-off, with fewer neighbour-list builds
        auto shoot = [&](double maxSkin, std::vector<V2>& xs, std::vector<V2>& vs,
                         long& builds)
        {
            Settings<2> s; s.dt = 2e-6; s.skin = 0.2*d0; s.g = v2(0, -9.81);
            s.maxSkin = maxSkin;
            s.periodic[0] = true; s.lo = v2(0, -1); s.hi = v2(0.01, 1);
            Engine<2> e(s, law(), law());
            const int sp = e.addSpecies(d0, rho0);
            e.addWall(v2(0, 0), v2(0, 1), "bottom");
            for (int i = 0; i < 28; ++i)
            {
                e.add(i + 1, sp, v2((i + 0.5)*0.01/28, 0.5*d0), V2::zero(), 0);
            }
            // impacts near x = 0.0002, 0.0098 (across the boundary), 0.005
            const double T = 2.4e-3/20;
            e.add(101, sp, v2(0.0002 + 15*T, 2.4e-3 + 0.5*d0), v2(-15, -20), 0);
            e.add(102, sp, v2(0.0098 - 12*T, 2.4e-3 + 0.5*d0), v2(12, -20), 300);
            e.add(103, sp, v2(0.005, 2.4e-3 + 0.5*d0), v2(0, -25), 0);
            e.add(104, sp, v2(0.0099, 3.0e-3), v2(20, -20), 0);
            for (int n = 0; n < 250; ++n) e.step();
            xs.clear(); vs.clear();
            for (int i = 0; i < e.nLocal(); ++i) { xs.push_back(e.x(i)); vs.push_back(e.v(i)); }
            builds = e.stats().nRebuilds;
        };
        std::vector<V2> x1, v1, x4, v4;
        long b1, b4;
        shoot(1, x1, v1, b1);
        shoot(4, x4, v4, b4);
        double dx = 0, dv = 0;
        for (std::size_t i = 0; i < x1.size(); ++i)
        {
            dx = std::max(dx, mag(x1[i] - x4[i]));
            dv = std::max(dv, mag(v1[i] - v4[i]));
        }
        CHECK(x1.size() == x4.size() && dx < 1e-12 && dv < 1e-9,
            "max |dx| %g m, |dv| %g m/s", dx, dv);
        // the fast grains did collide (rebounded upwards or deflected)
        int hit = 0;
        for (std::size_t i = 28; i < v1.size(); ++i) if (v1[i][1] > -15) ++hit;
        CHECK(hit == 4, "only %d of 4 fast grains collided", hit);
        CHECK(b4 < b1/2, "list builds %ld (own skins) vs %ld (one skin)", b4, b1);
        std::printf("  builds %ld vs %ld, max |dx| %.2g m, |dv| %.2g m/s\n", b4, b1, dx, dv);
    });

    run("vectorisedPairsBitwiseScalar", [&]()
    {
        // A bed of 600 grains falling onto the wall and settling (impacts,
        // releases, sliding and sticking, contacts across the periodic
        // boundary): the pair loop that takes several pairs at a time (the
        // vector lanes of the build: AVX2 or SSE2) gives
        // bitwise the same grains as the one that takes them one by one
        // (every 10th step sampled: the samples of the contacts, in the
        // order the sampler sees them, are compared too)
        struct Recorder : ContactSampler<2>
        {
            std::vector<double> v;
            void contact(const ContactSample<2>& s) override
            {
                v.push_back(double(s.a)); v.push_back(double(s.b));
                for (int k = 0; k < 2; ++k)
                {
                    v.push_back(s.xa[k]); v.push_back(s.xb[k]);
                    v.push_back(s.fn[k]); v.push_back(s.ft[k]);
                }
                v.push_back(s.shared);
                v.push_back(s.fixedA || s.fixedB);
            }
        };
        // (and with a drag law: the grains' update with its exact drag
        // step, two components at a time, against the plain loop)
        struct Stokes : DragLaw
        {
            double beta(double d, double, double) const override
            {
                return 3*3.14159265358979323846*1.8e-5*d;
            }
        } stokes;
        // (and Di Felice's law, whose stale grains the drag pass evaluates
        // four at a time: each lane bitwise the one-grain law)
        aeolianTest::CountedDiFelice diFelice;
        const DragLaw* dragLaw = &stokes;
        std::vector<double> samples[2];
        bool withDrag = false;
        // (and on a row of glued grains: their pairs one by one, the
        // others' several at a time)
        bool fixedRow = false;
        // (and with the Hertz-Mindlin law: its step is one text for both)
        Material mat = law();
        // (and with the exact tangential contact: its pairs one by one
        // after the lanes' quick rejection)
        bool exact = false;
        long nRejected[2] = {0, 0};
        auto settle = [&](bool vec, std::vector<double>& state, long& nVec)
        {
            Settings<2> s = bedSettings();
            s.vectorisePairs = vec;
            s.exactTangential = exact;
            Engine<2> e(s, mat, mat);
            bed600(e, true, fixedRow);
            if (withDrag)
            {
                e.setDrag(dragLaw);
                for (int i = 0; i < e.nLocal(); ++i)
                {
                    e.setFluid(i, v2(2.0 + 1e-3*i, 0.1), 0.9);
                }
            }
            Recorder rec;
            e.setSampler(&rec);
            for (int n = 0; n < 15000; ++n) e.step(n % 10 == 0);
            e.setSampler(nullptr);
            samples[vec].swap(rec.v);
            state.clear();
            for (int i = 0; i < e.nLocal(); ++i)
            {
                state.push_back(e.x(i)[0]); state.push_back(e.x(i)[1]);
                state.push_back(e.v(i)[0]); state.push_back(e.v(i)[1]);
                state.push_back(e.w(i));
                state.push_back(e.aPrev(i)[0]); state.push_back(e.aPrev(i)[1]);
                state.push_back(e.dragImpulse(i)[0]);
                state.push_back(e.dragImpulse(i)[1]);
            }
            nVec = e.stats().nPairsVectorised;
            nRejected[vec] = e.stats().nPairsRejectedVectorised;
        };
        // values that differ bitwise (of the common length)
        auto bitwiseDiffer = [](const std::vector<double>& a, const std::vector<double>& b)
        {
            long n = 0;
            for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
            {
                if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0) ++n;
            }
            return n;
        };
        // both loops: their states, vectorised counts, bitwise differences
        auto bothLoops = [&]
        (
            std::vector<double>& a, std::vector<double>& b, long& na, long& nb
        )
        {
            settle(true, a, na);
            settle(false, b, nb);
            return bitwiseDiffer(a, b);
        };
        // (with drag: the same checks of the states)
        {
            withDrag = true;
            std::vector<double> d1, d2;
            long m1 = 0, m2 = 0;
            const long differ = bothLoops(d1, d2, m1, m2);
            double dragSum = 0;
            for (std::size_t i = 7; i < d1.size(); i += 9) dragSum += std::abs(d1[i]);
            CHECK(d1.size() == d2.size() && differ == 0 && dragSum > 0,
                "with drag: %ld of %zu values differ (drag impulse %g)",
                differ, d1.size(), dragSum);
            // (Di Felice: the vector path's stale grains four at a time,
            // the plain loop's one by one, many times over the run)
            dragLaw = &diFelice;
            std::vector<double> f1, f2;
            settle(true, f1, m1);
            const long four = diFelice.nFour;
            settle(false, f2, m2);
            const long one = diFelice.nOne;
            const long differF = bitwiseDiffer(f1, f2);
            CHECK
            (
                f1.size() == f2.size() && differF == 0 && one > 600
             && (!DiFeliceLaw::hasLanes() || four > 150),
                "Di Felice: %ld of %zu values differ (four-grain calls %ld,"
                " one-grain %ld)", differF, f1.size(), four, one
            );
            std::printf("  Di Felice drag: the lanes' four-grain calls %ld,"
                " the plain loop's one-grain calls %ld, bitwise the same\n",
                four, one);
            dragLaw = &stokes;
            withDrag = false;
        }
        // both loops with the law mat: states and samples bitwise equal
        auto compare = [&](const char* name)
        {
            std::vector<double> s1, s2;
            long n1 = 0, n2 = 0;
            const long differ = bothLoops(s1, s2, n1, n2);
            CHECK(s1.size() == s2.size() && differ == 0,
                "%s: %ld of %zu values differ", name, differ, s1.size());
            const long sDiffer = bitwiseDiffer(samples[0], samples[1]);
            CHECK(samples[0].size() == samples[1].size() && sDiffer == 0
               && !samples[0].empty(),
                "%s samples: %zu vs %zu values, %ld differ", name,
                samples[1].size(), samples[0].size(), sDiffer);
            CHECK(n2 == 0 && nRejected[0] == 0,
                "%s: %ld pairs vectorised, %ld rejected in lanes, with"
                " vectorisePairs off", name, n2, nRejected[0]);
#if defined(__SSE2__) && !defined(AEOLIAN_DEM_NO_SSE2)
            if (exact)
            {
                CHECK(n1 == 0 && nRejected[1] > 1000000,
                    "%s: %ld pair evaluations vectorised, %ld rejected in"
                    " lanes", name, n1, nRejected[1]);
                n1 = nRejected[1];
            }
            else
            {
                CHECK(n1 > 1000000, "%s: only %ld pair evaluations vectorised",
                    name, n1);
            }
#endif
            std::printf("  %s: %ld %s in vector lanes, all %zu"
                " values and %zu sample values equal\n", name, n1,
                exact ? "pair rejections" : "pair evaluations",
                s1.size(), samples[1].size());
        };
        compare("linear spring-dashpot");
        {
            // (the samples record 12 values each, the last whether a
            // partner is fixed: the glued row's contacts are there)
            fixedRow = true;
            compare("linear spring-dashpot on a glued row");
            long nFixed = 0;
            for (std::size_t i = 11; i < samples[1].size(); i += 12)
            {
                nFixed += samples[1][i] != 0;
            }
            CHECK(samples[1].size() % 12 == 0 && nFixed > 10000,
                "glued row: %ld samples of contacts with glued grains", nFixed);
            std::printf("  glued row: %ld contact samples with a glued grain\n", nFixed);
            // (and with rolling friction, on the wall and on the glued row)
            mat.muR = 0.1;
            compare("linear spring-dashpot, rolling friction, on a glued row");
            fixedRow = false;
            compare("linear spring-dashpot, rolling friction");
            mat.muR = 0;
        }
        {
            exact = true;
            compare("exact tangential contact (pairs rejected in lanes)");
            fixedRow = true;
            mat.muR = 0.1;
            compare("exact tangential contact, rolling friction, on a glued row");
            fixedRow = false;
            mat.muR = 0;
            exact = false;
        }

        // Hertz-Mindlin (a sand-like modulus resolved at the bed's step)
        mat.law = ContactLaw::hertzMindlin;
        mat.youngsModulus = 5e7;
        mat.poissonsRatio = 0.3;
        mat.restitution = 0.6;
        mat.impactVelocity = 1;
        compare("Hertz-Mindlin");
    });

    run("tangentialHistorySurvivesRebuild", [&]()
    {
        // A grain dragged along the wall by a slow push sticks: the
        // trajectory with a rebuild at every step equals the one without
        auto drag = [&](bool rebuild, double& x, double& dtMag)
        {
            Settings<2> s; s.dt = 2e-6; s.skin = 0.1e-3; s.g = v2(0, -9.81);
            Engine<2> e(s, law(), law());
            int sp = e.addSpecies(d0, rho0);
            e.addWall(v2(0, 0), v2(0, 1), "bottom");
            e.add(7, sp, v2(0, 0.5*d0 - m0*9.81/k0), v2(0.002, 0), 0);
            for (int n = 0; n < 300; ++n)
            {
                if (rebuild) e.invalidate();
                e.step();
            }
            x = e.x(0)[0];
            auto h = e.exportHistory(0);
            dtMag = h.empty() ? 0 : std::abs(h[0].deltaT);
        };
        double x1, x2, t1, t2;
        drag(false, x1, t1);
        drag(true, x2, t2);
        CHECK(t1 > 0, "no tangential displacement stored");
        CHECK(x1 == x2 && t1 == t2, "x %.17g vs %.17g, dt %g vs %g", x1, x2, t1, t2);
    });

    // A dense random 2D gas
    auto gas = [&](Engine<2>& e, int n, unsigned seed, double L)
    {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> u(-1, 1);
        int sp = e.addSpecies(d0, rho0);
        int sq = e.addSpecies(0.8*d0, rho0);
        const int side = int(std::ceil(std::sqrt(double(n))));
        const double a = L/side;
        for (int i = 0; i < n; ++i)
        {
            V2 x = v2((i % side + 0.5)*a + 0.05*a*u(rng), (i/side + 0.5)*a + 0.05*a*u(rng));
            e.add(i + 1, i % 3 ? sp : sq, x, v2(0.5*u(rng), 0.5*u(rng)), 100*u(rng));
        }
    };

    run("momentumConservedManyParticles", [&]()
    {
        Settings<2> s; s.dt = 1e-6; s.skin = 0.05e-3;
        s.periodic[0] = s.periodic[1] = true;
        const double L = 40*0.4e-3;
        s.lo = v2(0, 0); s.hi = v2(L, L);
        Engine<2> e(s, law(), law());
        gas(e, 1600, 3u, L);
        auto P = [&]()
        {
            V2 p = V2::zero(); double scale = 0;
            for (int i = 0; i < e.nLocal(); ++i) { p += e.mass(i)*e.v(i); scale += e.mass(i)*mag(e.v(i)); }
            return std::make_pair(p, scale);
        };
        auto p0 = P();
        long contacts = 0;
        for (int n = 0; n < 2000; ++n) { e.step(); contacts += e.stats().nContacts; }
        auto p1 = P();
        CHECK(contacts > 1000, "too few contacts %ld", contacts);
        CHECK(mag(p1.first - p0.first) < 1e-13*p0.second, "momentum change %g of %g",
            mag(p1.first - p0.first), p0.second);
    });

    run("angularMomentumFreeCluster", [&]()
    {
        // Non-periodic colliding cluster with friction: the torques use
        // lever arms that meet at the mid-overlap, so angular momentum is
        // conserved up to the integrator's O(dt^2) error per contact
        Settings<2> s; s.dt = 2e-7; s.skin = 0.05e-3;
        Engine<2> e(s, law(), law());
        gas(e, 400, 5u, 20*0.4e-3);
        auto L = [&]()
        {
            double l = 0, scale = 0;
            for (int i = 0; i < e.nLocal(); ++i)
            {
                const double m = e.mass(i);
                const double I = 0.1*m*4*e.radius(i)*e.radius(i);
                const double li = m*(e.x(i)[0]*e.v(i)[1] - e.x(i)[1]*e.v(i)[0]) + I*e.w(i);
                l += li; scale += std::abs(li);
            }
            return std::make_pair(l, scale);
        };
        auto l0 = L();
        for (int n = 0; n < 5000; ++n) e.step();
        auto l1 = L();
        CHECK(std::abs(l1.first - l0.first) < 1e-6*l0.second, "dL %g of %g",
            std::abs(l1.first - l0.first), l0.second);
        std::printf("  angular momentum drift %.3g (relative to sum |L_i|)\n",
            std::abs(l1.first - l0.first)/l0.second);
    });

    run("stabilityGuardStiffContact", [&]()
    {
        Settings<2> s; s.dt = 2e-6;
        Engine<2> e(s, law(1e6), law(1e6));
        e.addSpecies(d0, rho0);
        e.addWall(v2(0, 0), v2(0, 1), "bottom");
        bool thrown = false; std::string msg;
        try { e.checkTimeStep(); }
        catch (const std::invalid_argument& ex) { thrown = true; msg = ex.what(); }
        CHECK(thrown, "k = 1e6 N/m at dt = 2e-6 s was accepted");
        CHECK(msg.find("steps") != std::string::npos
           && msg.find("Reduce the DEM time step") != std::string::npos
           && msg.find("1e+06") != std::string::npos,
            "message does not say why: %s", msg.c_str());
        // the paper's set-up passes
        Engine<2> ok(s, law(), law());
        ok.addSpecies(d0, rho0);
        ok.addWall(v2(0, 0), v2(0, 1), "bottom");
        ok.checkTimeStep();
    });

    run("restartFromExportedHistory", [&]()
    {
      // (both tangential schemes: the exact one's state includes the
      // previous spin rates and the last tangential forces)
      for (const bool exact : {false, true})
      {
        // A settling column with friction; at half time its state, the
        // previous-step accelerations and the contact histories are copied
        // into a fresh engine: the continuation equals the uninterrupted run
        Settings<2> s; s.dt = 2e-6; s.skin = 0.05e-3; s.g = v2(0, -9.81);
        s.exactTangential = exact;
        s.periodic[0] = true; s.lo = v2(0, 0); s.hi = v2(6*0.34e-3, 1);
        Engine<2> a(s, law(), law());
        int sp = a.addSpecies(d0, rho0);
        a.addWall(v2(0, 0), v2(0, 1), "bottom");
        for (int i = 0; i < 30; ++i)
        {
            a.add(100 + i, sp, v2((i % 6)*0.34e-3 + 1e-5*(i % 3), 0.2e-3 + (i/6)*0.36e-3),
                v2(0.01*(i % 4), 0), 0);
        }
        for (int n = 0; n < 20000; ++n) a.step();
        Engine<2> b(s, law(), law());
        b.addSpecies(d0, rho0);
        b.addWall(v2(0, 0), v2(0, 1), "bottom");
        std::vector<HistoryEntry<2>> hist;
        for (int i = a.nLocal() - 1; i >= 0; --i)   // another order on purpose
        {
            const int j = b.add(a.id(i), 0, a.x(i), a.v(i), a.w(i));
            b.setAPrev(j, a.aPrev(i));
            b.setWdotPrev(j, a.wdotPrev(i));
            auto h = a.exportHistory(i);
            hist.insert(hist.end(), h.begin(), h.end());
        }
        b.importHistory(hist);
        // The one-pass export of all particles gives each particle's list
        // exactly (live pairs, across the periodic boundary, wall, and the
        // imported entries still pending in b)
        auto sameExport = [](const Engine<2>& e)
        {
            const auto all = e.exportHistories();
            long n = 0;
            for (int i = 0; i < e.nLocal(); ++i)
            {
                const auto one = e.exportHistory(i);
                if (one.size() != all[i].size()) return -1L;
                for (std::size_t k = 0; k < one.size(); ++k)
                {
                    if (one[k].a != all[i][k].a || one[k].b != all[i][k].b
                     || one[k].deltaT != all[i][k].deltaT
                     || one[k].fnPrev != all[i][k].fnPrev) return -1L;
                }
                n += long(one.size());
            }
            return n;
        };
        const long nA = sameExport(a), nB = sameExport(b);
        CHECK(nA > 80 && nB == nA, "exportHistories: %ld (live), %ld (pending) entries",
            nA, nB);
        for (int n = 0; n < 3000; ++n) { a.step(); b.step(); }
        double dmax = 0;
        for (int i = 0; i < a.nLocal(); ++i)
        {
            const int j = a.nLocal() - 1 - i;
            dmax = std::max(dmax, mag(a.x(i) - b.x(j)));
        }
        CHECK(hist.size() > 40, "%s: few histories exported: %zu",
            exact ? "exact" : "explicit", hist.size());
        CHECK(dmax < 1e-9*d0, "%s: restart deviates by %g m",
            exact ? "exact" : "explicit", dmax);
      }
    });

    run("spatialPermutationKeepsState", [&]()
    {
        // A frictional bed falls and settles, with contacts and tangential
        // springs; one copy is put in spatial order half way (indices permuted, the
        // histories carried by id): it follows the unpermuted run to
        // round-off (the force sums run in another order). The same
        // permutation with the histories lost departs by far more
        auto settle = [&](Engine<2>& e)
        {
            bed600(e, true);
            for (int n = 0; n < 4000; ++n) e.step();
        };
        const Settings<2> s = bedSettings();
        Engine<2> a(s, law(), law()), b(s, law(), law()), c(s, law(), law());
        settle(a); settle(b); settle(c);
        CHECK(a.stats().nContacts > 40, "few contacts: %ld", a.stats().nContacts);

        const std::vector<int> order = b.spatialOrder(4*d0);
        int nMoved = 0;
        for (int k = 0; k < int(order.size()); ++k) nMoved += order[k] != k;
        CHECK(nMoved > 300, "the lattice order is nearly spatial: %d moved", nMoved);
        b.permute(order);
        // Columns of 4 d0, upwards within a column, and a fixed point
        long col0 = -1; double y0 = -1;
        double xlo = 1e9;
        for (int i = 0; i < b.nLocal(); ++i) xlo = std::min(xlo, b.x(i)[0]);
        bool ordered = true;
        for (int i = 0; i < b.nLocal(); ++i)
        {
            const long col = long(std::floor((b.x(i)[0] - xlo)/(4*d0)));
            ordered = ordered && (col > col0 || (col == col0 && b.x(i)[1] >= y0));
            col0 = col; y0 = b.x(i)[1];
        }
        CHECK(ordered, "not in columns, upwards");
        const std::vector<int> again = b.spatialOrder(4*d0);
        bool fixed = true;
        for (int k = 0; k < int(again.size()); ++k) fixed = fixed && again[k] == k;
        CHECK(fixed, "sorting a sorted engine moves grains");

        // c: the same permutation, its histories lost (a fresh engine
        // holding c's state in b's order)
        Engine<2> d(s, law(), law());
        d.addSpecies(d0, rho0);
        d.addWall(v2(0, 0), v2(0, 1), "bottom");
        for (int k = 0; k < c.nLocal(); ++k)
        {
            const int i = order[k];
            const int j = d.add(c.id(i), 0, c.x(i), c.v(i), c.w(i));
            d.setAPrev(j, c.aPrev(i));
        }

        // (a chaotic gas of grains: round-off doubles every ~10 steps,
        // measured 2e-15 d after 100 steps, 1e-5 d after 1000; without the
        // histories 4e-6 d after one step, 2e-4 d after 100)
        for (int n = 0; n < 100; ++n) { a.step(); b.step(); d.step(); }
        std::vector<int> ofId(a.nLocal() + 1);
        for (int i = 0; i < a.nLocal(); ++i) ofId[a.id(i)] = i;
        for (int i = 0; i < a.nLocal(); ++i) ofId[a.id(i)] = i;
        double dB = 0, dD = 0;
        for (int i = 0; i < b.nLocal(); ++i)
        {
            dB = std::max(dB, mag(b.x(i) - a.x(ofId[b.id(i)])));
            dD = std::max(dD, mag(d.x(i) - a.x(ofId[d.id(i)])));
        }
        CHECK(dB < 1e-12*d0, "permuted run deviates by %g d", dB/d0);
        CHECK(dD > 1e-5*d0,
            "histories lost: %g d (permuted with histories: %g d)", dD/d0, dB/d0);

        bool refused = false;
        try { std::vector<int> bad(order); bad[1] = bad[0]; b.permute(bad); }
        catch (const std::invalid_argument&) { refused = true; }
        CHECK(refused, "a non-permutation was accepted");
    });

    run("threeDimensionalCollision", [&]()
    {
        // 3D oblique pair collision: restitution along the line of centres
        Settings<3> s; s.dt = 2e-6; s.skin = 0.1e-3; s.minStepsPerContact = 1;
        Engine<3> e(s, law(k0, eta0, 0), law(k0, eta0, 0));
        int sp = e.addSpecies(d0, rho0);
        V3 n = v3(1, 1, 1); n *= 1/mag(n);
        e.add(1, sp, V3::zero(), 0.25*n, V3::zero());
        e.add(2, sp, (d0 + 0.7e-6)*n, -0.25*n, V3::zero());
        for (int k = 0; k < 100; ++k) e.step();
        const double e3 = dot(e.v(1) - e.v(0), n)/0.5;
        CHECK(std::abs(e3 - eP) < 1e-6, "e %g", e3);
    });

    run("nonFiniteStateGuard", [&]()
    {
        // (non-finite states on purpose: no trap)
        aeolianTest::trapFloatingPointExceptions(false);
        // A NaN gas velocity handed to a grain: the step that makes its
        // state non-finite is stopped with the particle id, position and
        // step in the message (guard tripped through a handler too)
        struct ConstDrag : public DragLaw
        {
            double beta(double, double, double) const { return 1e-6; }
        } drag;
        struct Handler : public GuardHandler
        {
            std::string last;
            void error(const std::string& m) { last = m; }
        } handler;
        Settings<2> s; s.dt = 2e-6;
        Engine<2> e(s, law(), law());
        e.setDrag(&drag);
        e.setGuard(&handler);
        const int sp = e.addSpecies(d0, rho0);
        e.add(42, sp, v2(0.01, 0.02), v2(0, 0), 0);
        e.add(43, sp, v2(0.02, 0.02), v2(0, 0), 0);
        e.step();   // finite: passes
        e.setFluid(1, v2(std::nan(""), 0), 1.0);
        bool thrown = false; std::string msg;
        try { e.step(); }
        catch (const std::runtime_error& ex) { thrown = true; msg = ex.what(); }
        CHECK(thrown, "a NaN state was not stopped");
        CHECK(msg.find("particle 43") != std::string::npos
           && msg.find("step") != std::string::npos
           && msg.find("position") != std::string::npos,
            "message: %s", msg.c_str());
        CHECK(handler.last == msg, "handler not called: '%s'", handler.last.c_str());
        aeolianTest::trapFloatingPointExceptions();
    });

    run("tangentialDampingPacking", [&]()
    {
        // A bed of 600 grains (12 rows, friction 0.4) settling onto the
        // wall for 0.3 s. A damped packing comes to rest: at the paper's
        // DEM step 2e-6 s (w_t dt 0.92, etat dt/m_t 0.56, stable for one
        // contact; the spin's own dashpot implicit, without which this bed
        // kept 3.6e-4 m/s rms) and with half the tangential damping. At
        // 2.5e-6 s (w_t dt 1.15, inside the guard's one-contact limit 1.2)
        // it does not: the packing limit of about 1.05 that checkTimeStep's
        // warning states (a more stable tangential scheme would make this
        // last check fail: then update the warning)
        auto settle = [&](double dt, double etat, double& vrms, int& nMoving)
        {
            Material m = law();
            m.etat = etat;
            Settings<2> s = bedSettings();
            s.dt = dt;
            Engine<2> e(s, m, m);
            bed600(e, false);
            const long n = std::lround(0.3/dt);
            for (long k = 0; k < n; ++k) e.step();
            double sum = 0; nMoving = 0;
            for (int i = 0; i < e.nLocal(); ++i)
            {
                const double sp2 = magSqr(e.v(i));
                sum += sp2;
                if (sp2 > 1e-8) ++nMoving;
            }
            vrms = std::sqrt(sum/e.nLocal());
        };
        const double mt = 1/(2/m0 + 2*0.25*d0*d0/(0.1*m0*d0*d0));
        const double wt = std::sqrt(k0/mt);
        struct Case { double dt, etat; bool rest; };
        for (const Case& c : {Case{2e-6, eta0, true}, Case{2e-6, 0.5*eta0, true},
                              Case{2.5e-6, eta0, false}})
        {
            double vrms = 0;
            int nMoving = 0;
            settle(c.dt, c.etat, vrms, nMoving);
            if (c.rest)
            {
                CHECK(vrms < 3e-5 && nMoving < 5, "dt %g etat dt/m_t %.2f:"
                    " rms speed %.3g m/s, %d grains above 1e-4 m/s after"
                    " 0.3 s (a damped packing comes to rest)", c.dt,
                    c.etat*c.dt/mt, vrms, nMoving);
            }
            else
            {
                CHECK(nMoving > 100, "dt %g (w_t dt %.2f): only %d of 600"
                    " grains above 1e-4 m/s (the packing limit checkTimeStep's"
                    " warning states has moved: update it)", c.dt,
                    wt*c.dt, nMoving);
            }
            std::printf("  dt %g: w_t dt %.2f, etat dt/m_t %.2f: rms speed"
                " %.2e m/s, %d of 600 grains above 1e-4 m/s after 0.3 s\n",
                c.dt, wt*c.dt, c.etat*c.dt/mt, vrms, nMoving);
        }
    });

    // The exact tangential contact (Settings::exactTangential)

    // An oblique collision of the paper's grains at 1 m/s, against the
    // same collision at 400 steps per contact (the converged outcome):
    // the spin after, the contact point's tangential velocity after
    // (slip) and the normal restitution, at the line of centres of the
    // separation
    struct Oblique { double w, slip, en; bool ok; };
    auto obliqueX = [&](bool pairCase, bool exact, double dt, double ph, double th)
    {
        Settings<2> s; s.dt = dt; s.skin = 0.2e-3; s.minStepsPerContact = 1;
        s.exactTangential = exact;
        Engine<2> e(s, law(), law());
        const int sp = e.addSpecies(d0, rho0);
        const double c = std::cos(th), sn = std::sin(th), r = 0.5*d0;
        const double gap = (2 + ph)*dt*c;
        if (pairCase)
        {
            e.add(1, sp, v2(0, 0), v2(0.5*c, 0.5*sn), 0);
            e.add(2, sp, v2(d0 + gap, gap*sn/c), v2(-0.5*c, -0.5*sn), 0);
        }
        else
        {
            e.addWall(v2(0, 0), v2(0, 1), "bottom");
            e.add(1, sp, v2(0, r + gap), v2(sn, -c), 0);
        }
        bool touched = false;
        for (long n = 0; n < 100000; ++n)
        {
            e.step();
            touched = touched || e.stats().nContacts > 0;
            if (!touched || e.stats().nContacts > 0) continue;
            if (!pairCase)
            {
                return Oblique{e.w(0), e.v(0)[0] + e.w(0)*r, e.v(0)[1]/c, true};
            }
            const V2 dx = e.x(1) - e.x(0), dv = e.v(0) - e.v(1);
            const double A = dot(dv, dv), B = dot(dx, dv);
            const double C = dot(dx, dx) - d0*d0;
            const double tau = (-B - std::sqrt(std::max(B*B - A*C, 0.0)))/A;
            const V2 xs = dx + tau*dv;
            const V2 nh = (1/std::sqrt(dot(xs, xs)))*xs, t = v2(-nh[1], nh[0]);
            return Oblique
            {
                0.5*(e.w(0) + e.w(1)), dot(dv, t) + (e.w(0) + e.w(1))*r,
                -dot(dv, nh)/c, true
            };
        }
        return Oblique{0, 0, 0, false};
    };
    auto contactTime = [&](double meff)
    {
        const double w0 = std::sqrt(k0/meff), g = eta0/(2*meff);
        return PI/std::sqrt(w0*w0 - g*g);
    };

    run("exactTangentialObliqueCollisions", [&]()
    {
        // At 6.5 steps per contact over 8 onset phases, 10-75 degrees from
        // the normal: on the wall the outcome is that of 400 steps per
        // contact to round-off; a pair's line of centres turns within a
        // step (second order): spin and slip within 0.2 %; the explicit
        // scheme is 2-27 % off (bench/accuracy)
        for (const bool pairCase : {false, true})
        {
            const double tc = contactTime(pairCase ? 0.5*m0 : m0);
            double eW = 0, eS = 0, eE = 0, eWx = 0;
            for (const double deg : {10.0, 30.0, 45.0, 60.0, 75.0})
            {
                const double th = deg*PI/180;
                const Oblique ref = obliqueX(pairCase, true, tc/400, 0.5, th);
                const Oblique refX = obliqueX(pairCase, false, tc/400, 0.5, th);
                for (int i = 0; i < 8; ++i)
                {
                    const Oblique o =
                        obliqueX(pairCase, true, tc/6.5, (i + 0.5)/8, th);
                    const Oblique x =
                        obliqueX(pairCase, false, tc/6.5, (i + 0.5)/8, th);
                    CHECK(o.ok && ref.ok && x.ok && refX.ok, "no collision");
                    eW = std::max(eW, std::abs(o.w/ref.w - 1));
                    eS = std::max(eS, std::abs(o.slip - ref.slip));
                    eE = std::max(eE, std::abs(o.en/ref.en - 1));
                    eWx = std::max(eWx, std::abs(x.w/refX.w - 1));
                }
            }
            const double tol = pairCase ? 2e-3 : 1e-11;
            CHECK(eW < tol && eS < tol && eE < tol, "%s: spin %.2e, slip %.2e"
                " (of the impact speed), restitution %.2e off the converged"
                " outcome (allowed %g)", pairCase ? "pair" : "wall", eW, eS,
                eE, tol);
            CHECK(eWx > 0.05, "%s: the explicit scheme's spin is only %.2e"
                " off (the test no longer tells the schemes apart)",
                pairCase ? "pair" : "wall", eWx);
            std::printf("  %s at 6.5 steps per contact: spin %.2e, slip %.2e,"
                " e_n %.2e (explicit: spin %.2e)\n", pairCase ? "pair" : "wall",
                eW, eS, eE, eWx);
        }
    });

    run("exactTangentialStaticAndPacking", [&]()
    {
        // 1. The stack of staticOverlapOnWallAndStack with the exact
        //    scheme: the overlaps n m g/k, at rest, and then a fixed point
        //    (one more step moves nothing by more than round-off)
        {
            Settings<2> s; s.dt = 2e-6; s.skin = 0.1e-3; s.g = v2(0, -9.81);
            s.exactTangential = true;
            Engine<2> e(s, law(), law());
            int sp = e.addSpecies(d0, rho0);
            e.addWall(v2(0, 0), v2(0, 1), "bottom");
            for (int i = 0; i < 3; ++i)
            {
                e.add(i + 1, sp, v2(0, 0.5*d0 + i*1.01*d0 + 1e-6), v2(0, 0), 0);
            }
            for (int n = 0; n < 200000; ++n) e.step();
            const double u = m0*9.81/k0;
            const double dw = 0.5*d0 - e.x(0)[1];
            double vmax = 0;
            for (int i = 0; i < 3; ++i) vmax = std::max(vmax, mag(e.v(i)));
            CHECK(std::abs(dw/(3*u) - 1) < 1e-6 && vmax < 1e-9,
                "stack: wall overlap %g vs %g, speed %g", dw, 3*u, vmax);
            const V2 x0 = e.x(2);
            e.step();
            CHECK(mag(e.x(2) - x0) < 1e-15, "stack: moved %g m in a step",
                mag(e.x(2) - x0));
        }
        // 2. The 600-grain packing of tangentialDampingPacking comes to
        //    rest at the paper's step and at 2.5e-6 s (w_t dt 1.15, where
        //    the explicit scheme keeps it moving)
        for (const double dt : {2e-6, 2.5e-6})
        {
            Settings<2> s = bedSettings();
            s.dt = dt;
            s.exactTangential = true;
            Engine<2> e(s, law(), law());
            bed600(e, false);
            const long n = std::lround(0.3/dt);
            for (long k = 0; k < n; ++k) e.step();
            double sum = 0;
            int nMoving = 0;
            for (int i = 0; i < e.nLocal(); ++i)
            {
                const double sp2 = magSqr(e.v(i));
                sum += sp2;
                if (sp2 > 1e-8) ++nMoving;
            }
            const double vrms = std::sqrt(sum/e.nLocal());
            CHECK(vrms < 3e-5 && nMoving < 5, "dt %g: rms speed %.3g m/s, %d"
                " grains above 1e-4 m/s after 0.3 s", dt, vrms, nMoving);
            std::printf("  exact, dt %g: rms speed %.2e m/s, %d of 600 above"
                " 1e-4 m/s after 0.3 s\n", dt, vrms, nMoving);
        }
    });

    return aeolianTest::summary();
}
