/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE).

Description
    Tests of the Hertz-Mindlin contact law through the engine against
    independent truths: LIGGGHTS's coefficient formulas written out, the
    closed forms of the undamped Hertz impact (largest overlap, duration),
    the converged solution of the damped equation (restitution, its
    independence of the impact speed), the static overlap on a wall of
    another material and on a glued grain, Mindlin's tangential stiffness through the frequency
    of a sticking grain's oscillation, and the time-step check.

\*---------------------------------------------------------------------------*/

#include "demEngine.H"
#include "aeolianTest.H"

#include <cstdio>
#include <cmath>
#include <string>
#include <stdexcept>

using namespace aeolian::dem;

typedef Vec<2> V2;

static V2 v2(double x, double y) { V2 r; r[0] = x; r[1] = y; return r; }

static const double pi = 3.14159265358979323846;

// The paper's grain; a sand-like reduced modulus
static const double d0 = 0.33e-3, rho0 = 2650;
static const double m0 = rho0*pi*d0*d0*d0/6;
static const double Y0 = 5e7, nu0 = 0.3;

static Material hertz(double e, double mu = 0.4, double Y = Y0, double nu = nu0)
{
    Material m;
    m.law = ContactLaw::hertzMindlin;
    m.youngsModulus = Y;
    m.poissonsRatio = nu;
    m.restitution = e;
    m.mu = mu;
    m.impactVelocity = 1;
    return m;
}

// The pair law of two paper grains, as the engine builds it
static HertzMindlin pairLaw(double e, double dt)
{
    const double Ys = HertzMindlin::effectiveYoung(Y0, nu0, Y0, nu0);
    const double Gs = HertzMindlin::effectiveShear(Y0, nu0, Y0, nu0);
    return HertzMindlin(Ys, Gs, 0.25*d0, 0.5*m0, e, dt, false);
}

// A head-on impact of the law's equation, m* d'' = -f_n(d, d'), from
// d = 0 at rate v, with RK4 at n steps per undamped contact time:
// restitution, duration and largest overlap (the release located by
// linear interpolation of the last step)
struct Impact { double e, tc, dmax; };

static Impact converged(const HertzMindlin& law, double v, int n)
{
    const double m = law.meff();
    const double h = law.contactTime(v)/n;
    auto acc = [&](double d, double dd)
    {
        if (d <= 0) return 0.0;
        return -(law.elasticForce(d) + law.normalDamping(d)*dd)/m;
    };
    double d = 0, dd = v, t = 0, dmax = 0;
    for (long k = 0; k < 100L*n; ++k)
    {
        const double k1d = dd, k1v = acc(d, dd);
        const double k2d = dd + 0.5*h*k1v, k2v = acc(d + 0.5*h*k1d, k2d);
        const double k3d = dd + 0.5*h*k2v, k3v = acc(d + 0.5*h*k2d, k3d);
        const double k4d = dd + h*k3v, k4v = acc(d + h*k3d, k4d);
        const double dn = d + h/6*(k1d + 2*k2d + 2*k3d + k4d);
        const double ddn = dd + h/6*(k1v + 2*k2v + 2*k3v + k4v);
        if (dn <= 0 && t > 0)
        {
            const double s = d/(d - dn);
            return Impact{-(dd + s*(ddn - dd))/v, t + s*h, dmax};
        }
        d = dn; dd = ddn; t += h;
        dmax = std::max(dmax, d);
    }
    return Impact{-1, -1, -1};
}

// A head-on collision of two paper grains through the engine at dt:
// restitution, time in contact (steps with a contact) and largest overlap
static Impact pairCollision(double e, double v, double dt, double phase)
{
    Settings<2> s; s.dt = dt; s.skin = 0.2e-3; s.minStepsPerContact = 1;
    Engine<2> eng(s, hertz(e), hertz(e));
    const int sp = eng.addSpecies(d0, rho0);
    const double gap = phase*v*dt;
    eng.add(1, sp, v2(0, 0), v2(0.5*v, 0), 0);
    eng.add(2, sp, v2(d0 + gap, 0), v2(-0.5*v, 0), 0);
    double dmax = 0;
    long active = 0;
    for (int n = 0; n < 1000000; ++n)
    {
        eng.step();
        if (eng.stats().nContacts) ++active;
        const double sep = eng.x(1)[0] - eng.x(0)[0] - d0;
        dmax = std::max(dmax, -sep);
        if (active && sep > 1e-7) break;
    }
    return Impact{(eng.v(1)[0] - eng.v(0)[0])/v, active*dt, dmax};
}


int main(int argc, char* argv[])
{
    aeolianTest::trapFloatingPointExceptions();
    run("hertzCoefficientsAreLIGGGHTSs", [&]()
    {
        // LIGGGHTS normal_model_hertz: Sn = 2 Y* sqrt(R* d), St = 8 G*
        // sqrt(R* d), kn = 4/3 Y* sqrt(R* d), gamma = -2 sqrt(5/6) beta
        // sqrt(S m*), beta = ln e/sqrt(ln^2 e + pi^2); the moduli mixed as
        // 1/Y* = sum (1 - nu^2)/Y, 1/G* = sum 2(2 - nu)(1 + nu)/Y
        const double Ya = 5e7, na = 0.3, Yb = 2e8, nb = 0.25;
        const double Ys = 1/((1 - na*na)/Ya + (1 - nb*nb)/Yb);
        const double Gs = 1/(2*(2 - na)*(1 + na)/Ya + 2*(2 - nb)*(1 + nb)/Yb);
        CHECK(std::abs(HertzMindlin::effectiveYoung(Ya, na, Yb, nb)/Ys - 1) < 1e-14, "Y*");
        CHECK(std::abs(HertzMindlin::effectiveShear(Ya, na, Yb, nb)/Gs - 1) < 1e-14, "G*");
        const double R = 1e-4, m = 3e-8, e = 0.5, d = 2e-6;
        const HertzMindlin law(Ys, Gs, R, m, e, 1e-7, false);
        const double beta = std::log(e)/std::sqrt(std::log(e)*std::log(e) + pi*pi);
        const double Sn = 2*Ys*std::sqrt(R*d), St = 8*Gs*std::sqrt(R*d);
        const double fn = 4.0/3.0*Ys*std::sqrt(R*d)*d;
        const double gn = -2*std::sqrt(5.0/6.0)*beta*std::sqrt(Sn*m);
        const double gt = -2*std::sqrt(5.0/6.0)*beta*std::sqrt(St*m);
        CHECK(std::abs(law.elasticForce(d)/fn - 1) < 1e-13, "f_n %g vs %g", law.elasticForce(d), fn);
        CHECK(std::abs(law.normalDamping(d)/gn - 1) < 1e-13, "gamma_n %g vs %g", law.normalDamping(d), gn);
        CHECK(std::abs(law.tangentialStiffness(d)/St - 1) < 1e-13, "k_t");
        CHECK(std::abs(law.tangentialDamping(d)/gt - 1) < 1e-13, "gamma_t");
        // the step's tangential coefficients are those of the mid-step overlap
        const HertzMindlin::Result r = law.step(d, 0, 0);
        CHECK(std::abs(r.kt/St - 1) < 1e-13 && std::abs(r.etat/gt - 1) < 1e-13, "step's k_t, eta_t");
        CHECK(std::abs(r.J/(1e-7*fn) - 1) < 1e-13, "static J %g", r.J);
    });

    run("hertzClosedFormsMatchTheEquation", [&]()
    {
        // delta_max = (15 m* v^2/(16 Y* sqrt(R*)))^2/5 and the duration
        // 2.9432 delta_max/v, against the undamped equation converged
        const HertzMindlin law = pairLaw(1, 1e-7);
        for (double v : {0.1, 1.0, 5.0})
        {
            const Impact c = converged(law, v, 20000);
            const double Ys = HertzMindlin::effectiveYoung(Y0, nu0, Y0, nu0);
            const double dmax = std::pow(15*0.5*m0*v*v/(16*Ys*std::sqrt(0.25*d0)), 0.4);
            CHECK(std::abs(law.maxOverlap(v)/dmax - 1) < 1e-12, "v %g: closed dmax %g vs %g", v, law.maxOverlap(v), dmax);
            CHECK(std::abs(c.dmax/dmax - 1) < 1e-6, "v %g: dmax %g vs %g", v, c.dmax, dmax);
            CHECK(std::abs(c.tc/law.contactTime(v) - 1) < 1e-4, "v %g: tc %g vs %g", v, c.tc, law.contactTime(v));
            CHECK(std::abs(law.contactTime(v)/(2.9432*dmax/v) - 1) < 1e-4, "v %g: 2.9432", v);
            CHECK(std::abs(c.e - 1) < 1e-6, "v %g: undamped e %g", v, c.e);
        }
    });

    run("hertzUndampedImpact", [&]()
    {
        // Through the engine: the elastic impact keeps its energy, reaches
        // the closed-form overlap and lasts the closed-form time, to the
        // step's order (over onset phases)
        const double v = 1;
        const HertzMindlin law = pairLaw(1, 1e-7);
        const double tc = law.contactTime(v), dmax = law.maxOverlap(v);
        for (double spc : {20.3, 50.7, 200.1})
        {
            double worstE = 0, worstD = 0, worstT = 0;
            for (double phase : {0.1, 0.37, 0.8})
            {
                const Impact r = pairCollision(1, v, tc/spc, phase);
                worstE = std::max(worstE, std::abs(r.e - 1));
                worstD = std::max(worstD, std::abs(r.dmax/dmax - 1));
                worstT = std::max(worstT, std::abs(r.tc/tc - 1));
            }
            const double tol = 2.0/spc;
            std::printf("    %g steps per contact: |e - 1| %.2e, overlap %.2e, duration %.2e\n", spc, worstE, worstD, worstT);
            CHECK(worstE < 0.5*tol, "spc %g: e off by %g", spc, worstE);
            CHECK(worstD < 0.5*tol, "spc %g: dmax off by %g", spc, worstD);
            CHECK(worstT < 1.5*tol, "spc %g: duration off by %g", spc, worstT);
        }
    });

    run("hertzDampedRestitution", [&]()
    {
        // The engine's restitution against the converged equation, at two
        // impact speeds (this damping makes it independent of the speed)
        for (double e : {0.3, 0.5, 0.8})
        {
            const HertzMindlin law = pairLaw(e, 1e-7);
            const Impact c1 = converged(law, 0.1, 20000);
            const Impact c2 = converged(law, 5.0, 20000);
            // (the damping is the one that gives the chosen e)
            CHECK(std::abs(c1.e - e) < 1e-5 && std::abs(c2.e - e) < 1e-5, "e %g: converged restitution %g at 0.1 m/s, %g at 5 m/s", e, c1.e, c2.e);
            for (double v : {0.1, 5.0})
            {
                const double tc = law.contactTime(v);
                for (double spc : {6.5, 10.0, 20.0, 50.0})
                {
                    double worst = 0;
                    for (double phase : {0.1, 0.37, 0.8})
                    {
                        const Impact r = pairCollision(e, v, tc/spc, phase);
                        worst = std::max(worst, std::abs(r.e - c1.e));
                    }
                    std::printf("    e %g, v %g m/s, %g steps per contact: restitution %.7f, off by %.2e\n", e, v, spc, c1.e, worst);
                    CHECK(worst < 1.0/spc, "e %g v %g spc %g: off by %g", e, v, spc, worst);
                }
            }
        }
    });

    run("hertzRestingOnAWallOfAnotherMaterial", [&]()
    {
        // A grain at the static Hertz overlap on a stiffer wall
        // (m g = 4/3 Y* sqrt(R) delta^3/2, Y* of both materials) stays there
        const double Yw = 2e8, nw = 0.25;
        const double Ys = 1/((1 - nu0*nu0)/Y0 + (1 - nw*nw)/Yw);
        const double g = 9.81;
        const double delta = std::pow(m0*g/(4.0/3.0*Ys*std::sqrt(0.5*d0)), 2.0/3.0);
        Settings<2> s; s.dt = 2e-7; s.skin = 0.2e-3; s.g = v2(0, -g);
        Material wall = hertz(0.5, 0.4, Yw, nw);
        Engine<2> eng(s, hertz(0.5), wall);
        const int sp = eng.addSpecies(d0, rho0);
        eng.addWall(v2(0, 0), v2(0, 1), "bottom");
        eng.add(1, sp, v2(0, 0.5*d0 - delta), v2(0, 0), 0);
        double vmax = 0;
        for (int n = 0; n < 5000; ++n)
        {
            eng.step();
            vmax = std::max(vmax, std::abs(eng.v(0)[1]));
        }
        const double y = eng.x(0)[1];
        CHECK(std::abs(y - (0.5*d0 - delta)) < 1e-9*delta, "moved by %g of the overlap %g", (y - (0.5*d0 - delta))/delta, delta);
        CHECK(vmax < 1e-12, "speed %g", vmax);
        // a wall of the grains' material would hold it deeper
        const double deltaSame = std::pow(m0*g/(4.0/3.0*(Y0/(2*(1 - nu0*nu0)))*std::sqrt(0.5*d0)), 2.0/3.0);
        CHECK(deltaSame > 1.3*delta, "the wall's modulus matters: %g vs %g", deltaSame, delta);
    });

    run("hertzRestingOnAGluedGrain", [&]()
    {
        // A grain on top of a glued grain of its own size (a fixed class:
        // a body of infinite mass) rests at the static Hertz overlap of
        // the pair, m g = 4/3 Y* sqrt(R/2) delta^3/2, and stays there
        const double g = 9.81;
        const double Ys = Y0/(2*(1 - nu0*nu0));
        const double delta = std::pow(m0*g/(4.0/3.0*Ys*std::sqrt(0.25*d0)), 2.0/3.0);
        Settings<2> s; s.dt = 2e-7; s.skin = 0.2e-3; s.g = v2(0, -g);
        Engine<2> eng(s, hertz(0.5), hertz(0.5));
        const int fixed = eng.addSpecies(d0, rho0, true);
        const int sp = eng.addSpecies(d0, rho0);
        eng.add(1, fixed, v2(0, 0), v2(0, 0), 0);
        eng.add(2, sp, v2(0, d0 - delta), v2(0, 0), 0);
        double vmax = 0;
        for (int n = 0; n < 5000; ++n)
        {
            eng.step();
            vmax = std::max(vmax, std::abs(eng.v(1)[1]));
        }
        CHECK(std::abs(eng.x(1)[1] - (d0 - delta)) < 1e-9*delta, "moved by %g of the overlap %g", (eng.x(1)[1] - (d0 - delta))/delta, delta);
        CHECK(vmax < 1e-12, "speed %g", vmax);
        CHECK(eng.x(0)[1] == 0 && eng.v(0)[1] == 0, "the glued grain moved");
    });

    run("mindlinStickingOscillation", [&]()
    {
        // A grain pressed on a wall by gravity, pushed sideways too gently
        // to slide: the contact point oscillates on the Mindlin spring
        // k_t = 8 G* sqrt(R delta) with the tangential mass of translation
        // and rotation, 1/m_t = 1/m + R^2/I = 3.5/m
        const double g = 9.81;
        const double Ys = Y0/(2*(1 - nu0*nu0));
        const double Gs = 1/(2*2*(2 - nu0)*(1 + nu0)/Y0);
        const double delta = std::pow(m0*g/(4.0/3.0*Ys*std::sqrt(0.5*d0)), 2.0/3.0);
        const double kt = 8*Gs*std::sqrt(0.5*d0*delta);
        const double wt = std::sqrt(3.5*kt/m0);
        const double period = 2*pi/wt;
        Settings<2> s; s.dt = period/400; s.skin = 0.2e-3; s.g = v2(0, -g);
        s.minStepsPerContact = 1;
        Engine<2> eng(s, hertz(1, 10), hertz(1, 10));
        const int sp = eng.addSpecies(d0, rho0);
        eng.addWall(v2(0, 0), v2(0, 1), "bottom");
        eng.add(1, sp, v2(0, 0.5*d0 - delta), v2(1e-6, 0), 0);
        // the contact point's slip velocity v_x + w R (2D: w about z)
        auto slip = [&]() { return eng.v(0)[0] + eng.w(0)*0.5*d0; };
        double prev = slip(), t = 0;
        std::vector<double> crossings;
        for (int n = 0; n < 4000 && crossings.size() < 7; ++n)
        {
            eng.step(); t += s.dt;
            const double cur = slip();
            if ((prev > 0) != (cur > 0))
            {
                crossings.push_back(t - s.dt*cur/(cur - prev));
            }
            prev = cur;
        }
        CHECK(crossings.size() >= 5, "%d crossings", int(crossings.size()));
        if (crossings.size() >= 5)
        {
            const double T = (crossings[4] - crossings[0])/2;
            CHECK(std::abs(T/period - 1) < 2e-3, "period %g vs Mindlin's %g", T, period);
        }
    });

    run("hertzTimeStepCheck", [&]()
    {
        // The contact at the impact velocity resolved in minStepsPerContact
        // steps, or refused with a message naming the law and the step
        const HertzMindlin law = pairLaw(0.5, 1e-7);
        const double tc = law.contactTime(1);
        for (double spc : {4.0, 6.0})
        {
            Settings<2> s; s.dt = tc/spc; s.skin = 0.2e-3; s.minStepsPerContact = 5;
            Engine<2> eng(s, hertz(0.5, 0), hertz(0.5, 0));
            eng.addSpecies(d0, rho0);
            std::string msg;
            try { eng.checkTimeStep(); }
            catch (const std::invalid_argument& ex) { msg = ex.what(); }
            if (spc < 5) CHECK(msg.find("Hertz contact") != std::string::npos && msg.find("Reduce the DEM time step") != std::string::npos, "spc %g: '%s'", spc, msg.c_str());
            else CHECK(msg.empty(), "spc %g refused: %s", spc, msg.c_str());
        }
        // out-of-range coefficients are refused by the engine
        std::string msg;
        try { Settings<2> s; Engine<2> eng(s, hertz(0.5, 0.4, Y0, 0.5), hertz(0.5)); }
        catch (const std::invalid_argument& ex) { msg = ex.what(); }
        CHECK(msg.find("Poisson") != std::string::npos, "nu 0.5: '%s'", msg.c_str());
    });

    return aeolianTest::summary();
}

// ************************************************************************* //
