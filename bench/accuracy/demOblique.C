/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: DEM oblique-collision accuracy (bench/accuracy)
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later

    demOblique [nPhases] [exact|explicit]
    Oblique collisions of paper grains (d 0.33 mm, rho 2650, k_n = k_t =
    1500 N/m, eta_n = eta_t = 0.002 N s/m, mu 0.4) through the project's DEM
    engine: a pair (relative velocity 1 m/s) and a grain on the wall (1 m/s),
    both without spin before, at 10, 30, 45, 60 and 75 degrees from the
    normal, swept over nPhases contact-start phases inside a step, at 6.5,
    13, 26 and 52 steps per contact. Each outcome is compared with the
    engine's own converged outcome at 400 steps per contact (the same law:
    this measures the time integration, not the law):
      spin     : max over the phases of |w - w_ref|/|w_ref| (the pair: the
                 spin of either grain, equal and of the same sign)
      slip     : max |u - u_ref|/V, u the tangential velocity of the contact
                 point after the collision, V the impact speed
      e_n      : max |e_n - e_ref|/e_ref, the normal restitution
    The tangential scheme (default exact): the engine's exact tangential
    contact, or the explicit spring with the spin implicit in its own
    dashpots (Settings::exactTangential false).
    Prints one line per case, angle and resolution.
\*---------------------------------------------------------------------------*/
#include "demEngine.H"
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace aeolian::dem;

static const double PI = 3.14159265358979323846;
static bool exactT = true;
static const double d0 = 0.33e-3, rho0 = 2650, k0 = 1500, eta0 = 0.002, V0 = 1.0;

struct Out { double w, slip, en; bool ok; };

static Vec<2> v2(double x, double y) { Vec<2> v; v[0] = x; v[1] = y; return v; }

static Material law()
{
    Material m; m.kn = m.kt = k0; m.etan = m.etat = eta0; m.mu = 0.4;
    return m;
}

// pair: b at +x approaches a; relative velocity V0 (cos th, sin th)
static Out pair(double dt, double gapSteps, double th)
{
    Settings<2> s; s.dt = dt; s.skin = 0.2e-3; s.minStepsPerContact = 1;
    s.exactTangential = exactT;
    Engine<2> e(s, law(), law());
    const int sp = e.addSpecies(d0, rho0);
    const double c = std::cos(th), sn = std::sin(th);
    const double gap = gapSteps*dt*V0*c;
    // (b placed so that the pair touches with its line of centres along
    // x: the impact angle th whatever the step and phase)
    e.add(1, sp, v2(0, 0), v2(0.5*V0*c, 0.5*V0*sn), 0);
    e.add(2, sp, v2(d0 + gap, gap*sn/c), v2(-0.5*V0*c, -0.5*V0*sn), 0);
    bool touched = false;
    for (long n = 0; n < 2000000; ++n)
    {
        e.step();
        const Vec<2> dx = e.x(1) - e.x(0);
        const double dist = std::sqrt(dot(dx, dx));
        if (dist < d0) touched = true;
        if (touched && e.stats().nContacts == 0 && dist > d0)
        {
            // The outcome at the separation: the line of centres when the
            // grains were last touching (free flight back from now: the
            // line keeps turning after the contact, and the step leaves
            // it some time after the separation)
            const Vec<2> dv = e.v(0) - e.v(1);
            const double A = dot(dv, dv), B = dot(dx, dv), C = dist*dist - d0*d0;
            const double tau = (-B - std::sqrt(std::max(B*B - A*C, 0.0)))/A;
            const Vec<2> xs = dx + tau*dv;
            const Vec<2> nh = (1.0/std::sqrt(dot(xs, xs)))*xs, t = v2(-nh[1], nh[0]);
            const double r = 0.5*d0;
            // the contact points' tangential relative velocity
            const double u = dot(dv, t) + (e.w(0) + e.w(1))*r;
            const double en = -dot(dv, nh)/(V0*c);
            return {0.5*(e.w(0) + e.w(1)), u, en, true};
        }
    }
    return {NAN, NAN, NAN, false};
}

// wall at y = 0; the grain comes in at V0 (sin th, -cos th)
static Out wall(double dt, double gapSteps, double th)
{
    Settings<2> s; s.dt = dt; s.skin = 0.2e-3; s.minStepsPerContact = 1;
    s.exactTangential = exactT;
    Engine<2> e(s, law(), law());
    const int sp = e.addSpecies(d0, rho0);
    e.addWall(v2(0, 0), v2(0, 1), "bottom");
    const double c = std::cos(th), sn = std::sin(th), r = 0.5*d0;
    e.add(1, sp, v2(0, r + gapSteps*dt*V0*c), v2(V0*sn, -V0*c), 0);
    bool touched = false;
    for (long n = 0; n < 2000000; ++n)
    {
        e.step();
        const double h = e.x(0)[1] - r;
        if (h < 0) touched = true;
        if (touched && e.stats().nContacts == 0 && h > 0)
        {
            // the contact point's velocity along the wall: v_x + w r
            return {e.w(0), e.v(0)[0] + e.w(0)*r, e.v(0)[1]/(V0*c), true};
        }
    }
    return {NAN, NAN, NAN, false};
}

int main(int argc, char* argv[])
{
    const int nPh = argc > 1 ? std::atoi(argv[1]) : 32;
    if (argc > 2) exactT = std::string(argv[2]) != "explicit";
    // contact time of the pair (m* = m/2) and of the wall (m* = m)
    const double m0 = rho0*PI*d0*d0*d0/6;
    auto tc = [](double meff)
    {
        const double w0 = std::sqrt(k0/meff), g = eta0/(2*meff);
        return PI/std::sqrt(w0*w0 - g*g);
    };
    std::printf("# oblique collisions, engine against its converged outcome (400 steps"
                " per contact); %d onset phases; scheme %s\n", nPh,
                exactT ? "exact" : "explicit");
    std::printf("# case angle_deg stepsPerContact spin_ref_rad/s maxRelErr_spin"
                " slip_ref/V maxErr_slip/V maxRelErr_en\n");
    const double angles[] = {10, 30, 45, 60, 75};
    const double spcs[] = {6.49, 13, 26, 52};
    for (int cs = 0; cs < 2; ++cs)
    {
        const double tcc = tc(cs == 0 ? 0.5*m0 : m0);
        auto run = [&](double dt, double ph, double th)
        { return cs == 0 ? pair(dt, 2 + ph, th) : wall(dt, 2 + ph, th); };
        for (double a : angles)
        {
            const double th = a*PI/180;
            const Out ref = run(tcc/400, 0.5, th);
            for (double spc : spcs)
            {
                const double dt = tcc/spc;
                double eW = 0, eS = 0, eE = 0;
                for (int i = 0; i < nPh; ++i)
                {
                    const Out o = run(dt, (i + 0.5)/nPh, th);
                    if (!o.ok) { eW = eS = eE = NAN; break; }
                    eW = std::max(eW, std::abs(o.w - ref.w)/std::abs(ref.w));
                    eS = std::max(eS, std::abs(o.slip - ref.slip)/V0);
                    eE = std::max(eE, std::abs(o.en - ref.en)/ref.en);
                }
                std::printf("%s %.0f %.2f %.4g %.3e %.4g %.3e %.3e\n",
                    cs == 0 ? "pair" : "wall", a, spc, ref.w, eW, ref.slip/V0, eS, eE);
            }
        }
    }
    return 0;
}
