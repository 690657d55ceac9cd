/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: DEM contact accuracy against cost (bench/accuracy)
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later

    demContact [nPhases]
    Head-on pair collision of two paper grains (d 0.33 mm, rho 2650,
    k 1500 N/m, eta 0.002 N s/m; analytic e 0.594, t_c 1.298e-5 s) at
    approach speed 1 m/s, swept over nPhases contact-start phases inside a
    step, at 6.5 ... 208 steps per contact, with
      ours : the project's DEM engine (libaeolianDEM, exact normal
             spring-dashpot over each step)
      vv   : REFERENCE EXPLICIT SCHEME written here: classical velocity
             Verlet (kick-drift-kick; the dashpot uses the half-step
             velocity), force evaluated at the step ends
    Restitution = relative velocity after / before; contact time = time
    between the free-flight extrapolations of the separation before and after
    (exact for free flight, so it measures the scheme, not the sampling).
    Prints one line per scheme and resolution: steps/contact, max and rms
    |e - e_exact|/e_exact, max |t_c - t_exact|/t_exact, ns per collision
    (wall time of one collision, median phase sweep), force evaluations.
\*---------------------------------------------------------------------------*/
#include "demEngine.H"
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace aeolian::dem;

static const double PI = 3.14159265358979323846;
static const double d0 = 0.33e-3, rho0 = 2650, k0 = 1500, eta0 = 0.002;
static const double m0 = rho0*PI*d0*d0*d0/6, meff = 0.5*m0, vApp = 1.0;

struct Result { double e, tc; long steps; };

// Gap at t = 0: the contact starts after gap/vApp
static Result ours(double dt, double gap)
{
    Settings<2> s; s.dt = dt; s.skin = 0.2e-3; s.minStepsPerContact = 1;
    Material mat; mat.kn = mat.kt = k0; mat.etan = mat.etat = eta0; mat.mu = 0.4;
    Engine<2> e(s, mat, mat);
    const int sp = e.addSpecies(d0, rho0);
    Vec<2> xa, xb, va, vb;
    xa[0] = 0; xa[1] = 0; xb[0] = d0 + gap; xb[1] = 0;
    va[0] = 0.5*vApp; va[1] = 0; vb[0] = -0.5*vApp; vb[1] = 0;
    e.add(1, sp, xa, va, 0);
    e.add(2, sp, xb, vb, 0);
    double t = 0; long n = 0; bool touched = false;
    for (; n < 1000000; ++n)
    {
        e.step(); t += dt;
        const double sep = e.x(1)[0] - e.x(0)[0] - d0;
        if (sep < 0) touched = true;
        const double vRel = e.v(1)[0] - e.v(0)[0];
        if (touched && e.stats().nContacts == 0 && sep > 0 && vRel > 0)
        {
            const double tRel = t - sep/vRel, tHit = gap/vApp;
            return {vRel/vApp, tRel - tHit, n + 1};
        }
    }
    return {NAN, NAN, n};
}

// REFERENCE EXPLICIT SCHEME: velocity Verlet on the separation s(t)
// (relative coordinate, effective mass), force -k delta - eta v_n when s < 0
static Result vv(double dt, double gap)
{
    double s = gap, v = -vApp, t = 0;
    auto acc = [](double s, double v)
    { return s < 0 ? (-k0*s - eta0*v)/meff : 0.0; };   // delta = -s
    double a = acc(s, v);
    bool touched = false;
    for (long n = 0; n < 10000000; ++n)
    {
        const double vh = v + 0.5*dt*a;
        s += dt*vh;
        a = acc(s, vh);
        v = vh + 0.5*dt*a;
        t += dt;
        if (s < 0) touched = true;
        if (touched && s > 0)
        {
            // the next force evaluation sees no contact: v is final
            const double tRel = t - s/v, tHit = gap/vApp;
            return {v/vApp, tRel - tHit, n + 1};
        }
    }
    return {NAN, NAN, 0};
}

int main(int argc, char* argv[])
{
    const int nPh = argc > 1 ? std::atoi(argv[1]) : 64;
    const double w0 = std::sqrt(k0/meff), g = eta0/(2*meff);
    const double tcEx = PI/std::sqrt(w0*w0 - g*g), eEx = std::exp(-g*tcEx);
    std::printf("# analytic pair: e %.6f  t_c %.6e s; approach %.1f m/s; %d phases\n",
        eEx, tcEx, vApp, nPh);
    std::printf("# scheme stepsPerContact dt_s maxRelErr_e rmsRelErr_e maxRelErr_tc"
                " ns_per_collision steps_per_collision\n");
    const double spcs[] = {6.49, 13, 26, 52, 104, 208};
    for (int sch = 0; sch < 2; ++sch)
    for (double spc : spcs)
    {
        const double dt = tcEx/spc;
        double eMax = 0, eSq = 0, tMax = 0; long steps = 0;
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < nPh; ++i)
        {
            // contact starts at phase (i + 0.5)/nPh inside a step, 2 steps in
            const double gap = (2 + (i + 0.5)/nPh)*dt*vApp;
            const Result r = sch == 0 ? ours(dt, gap) : vv(dt, gap);
            const double ee = std::abs(r.e - eEx)/eEx, et = std::abs(r.tc - tcEx)/tcEx;
            eMax = std::max(eMax, ee); eSq += ee*ee; tMax = std::max(tMax, et);
            steps += r.steps;
        }
        const double ns = std::chrono::duration<double, std::nano>
            (std::chrono::steady_clock::now() - t0).count()/nPh;
        std::printf("%s %.2f %.4e %.4e %.4e %.4e %.1f %.1f\n", sch == 0 ? "ours" : "vv",
            spc, dt, eMax, std::sqrt(eSq/nPh), tMax, ns, double(steps)/nPh);
    }
    return 0;
}
