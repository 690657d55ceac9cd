/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE).

Description
    Tests of the DEM engine in 3D (Engine<3>: spin and tangential history
    as vectors, walls of any orientation, periodicity in x and z) against
    independent truths: the closed forms of the linear spring-dashpot
    along any direction, gross sliding on a wall in any tangential
    direction, the 2D engine for a collision in a plane and the isotropy of
    space for that collision turned about two axes, a static column as an
    exact fixed point, the conservation of momentum and angular momentum of
    a free cluster, a pair across the periodic z boundary, a restart from
    exported histories, a packing that comes to rest at the paper's step,
    and the vector-lane pair path bitwise the one-pair path.

\*---------------------------------------------------------------------------*/

#include "demDiFelice.H"
#include "countedDiFelice.H"
#include "demEngine.H"
#include "aeolianTest.H"

#include <cstdio>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

using namespace aeolian::dem;

typedef Vec<2> V2;
typedef Vec<3> V3;

static V2 v2(double x, double y) { V2 r; r[0] = x; r[1] = y; return r; }
static V3 v3(double x, double y, double z)
{
    V3 r; r[0] = x; r[1] = y; r[2] = z; return r;
}
static V3 unit(const V3& a) { return (1.0/mag(a))*a; }
static V3 cross(const V3& a, const V3& b) { return Kinematics<3>::cross(a, b); }

static const double pi = 3.14159265358979323846;
static const double d0 = 0.33e-3, rho0 = 2650, k0 = 1500, eta0 = 0.002;
static const double m0 = rho0*pi*d0*d0*d0/6;
static const double I0 = 0.1*m0*d0*d0;

static Material law(double mu = 0.4, bool clamp = false)
{
    Material m; m.kn = k0; m.kt = k0; m.etan = eta0; m.etat = eta0; m.mu = mu;
    m.clampNormal = clamp;
    return m;
}

// Hertz-Mindlin with a sand-like reduced modulus, resolved at the paper's
// DEM step
static Material hertzLaw()
{
    Material m = law();
    m.law = ContactLaw::hertzMindlin;
    m.youngsModulus = 5e7;
    m.poissonsRatio = 0.3;
    m.restitution = 0.6;
    m.impactVelocity = 1;
    return m;
}

// A heap of 480 grains (8 x 6 columns of 10 rows, jittered, 1.1 d apart)
// over the floor of a box periodic in x and z, at the paper's DEM step;
// 'agitated': random velocities and spins
static Settings<3> heapSettings()
{
    Settings<3> s; s.dt = 2e-6; s.skin = 0.3*d0; s.g = v3(0, -9.81, 0);
    s.periodic[0] = true; s.periodic[2] = true;
    s.lo = v3(0, -1, 0); s.hi = v3(8*0.4e-3, 1, 6*0.4e-3);
    return s;
}

static void heap480
(
    Engine<3>& e, unsigned seed, bool agitated, bool fixedLayer = false
)
{
    const int sp = e.addSpecies(d0, rho0);
    e.addWall(V3::zero(), v3(0, 1, 0), "floor");
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    // ('fixedLayer': 8 x 6 glued grains on the floor, the heap a diameter
    // higher)
    if (fixedLayer)
    {
        const int sf = e.addSpecies(d0, rho0, true);
        for (int i = 0; i < 48; ++i)
        {
            e.add(481 + i, sf, v3((i % 8 + 0.5)*0.4e-3, 0.5*d0,
                (i/8 + 0.5)*0.4e-3), V3::zero(), V3::zero());
        }
    }
    const double y0 = fixedLayer ? d0 : 0;
    for (int i = 0; i < 480; ++i)
    {
        const int ix = i % 8, iz = (i/8) % 6, iy = i/48;
        if (agitated)
        {
            e.add(i + 1, sp, v3((ix + 0.5 + 0.05*u(rng))*0.4e-3,
                y0 + (iy + 0.7)*1.1*d0, (iz + 0.5 + 0.05*u(rng))*0.4e-3),
                0.05*v3(u(rng), u(rng), u(rng)), 100*v3(u(rng), u(rng), u(rng)));
        }
        else
        {
            e.add(i + 1, sp, v3((ix + 0.5 + 0.05*u(rng))*0.4e-3,
                y0 + (iy + 0.7)*1.1*d0, (iz + 0.5 + 0.05*u(rng))*0.4e-3),
                V3::zero(), V3::zero());
        }
    }
}

// Closed-form duration and restitution of the linear contact
static void analytic(double meff, double& tc, double& e)
{
    const double g = eta0/(2*meff), w0 = std::sqrt(k0/meff);
    tc = pi/std::sqrt(w0*w0 - g*g);
    e = std::exp(-g*tc);
}

// Rotation of a about the unit axis u by angle t (Rodrigues)
static V3 rotate(const V3& a, const V3& u, double t)
{
    return std::cos(t)*a + std::sin(t)*cross(u, a)
         + (1 - std::cos(t))*dot(u, a)*u;
}


int main(int argc, char* argv[])
{
    aeolianTest::trapFloatingPointExceptions();
    double tcP, eP, tcW, eW;
    analytic(0.5*m0, tcP, eP);
    analytic(m0, tcW, eW);

    run("headOnAlongAnyDirection", [&]()
    {
        // A head-on pair along n and a grain hitting a tilted wall: the
        // restitution and, from the free flights before and after, the
        // duration of the closed forms, at any step and onset phase
        const V3 n = unit(v3(1, 2, 3));
        for (double spc : {6.5, 26.0})
        {
            for (double phase : {0.13, 0.71})
            {
                const double dt = tcP/spc, v = 0.5, gap = phase*v*dt;
                Settings<3> s; s.dt = dt; s.skin = 0.2e-3; s.minStepsPerContact = 1;
                Engine<3> e(s, law(0), law(0));
                const int sp = e.addSpecies(d0, rho0);
                e.add(1, sp, V3::zero(), 0.5*v*n, V3::zero());
                e.add(2, sp, (d0 + gap)*n, -0.5*v*n, V3::zero());
                double t = 0, tc = -1;
                for (int k = 0; k < 100000; ++k)
                {
                    e.step(); t += dt;
                    const double sep = dot(e.x(1) - e.x(0), n) - d0;
                    const double vRel = dot(e.v(1) - e.v(0), n);
                    if (e.stats().nContacts == 0 && sep > 0 && vRel > 0)
                    {
                        tc = t - sep/vRel - gap/v;
                        break;
                    }
                }
                const double er = dot(e.v(1) - e.v(0), n)/v;
                CHECK(std::abs(er - eP) < 1e-6*eP, "pair spc %g: e %.9f vs %.9f", spc, er, eP);
                CHECK(std::abs(tc - tcP) < 1e-6*tcP, "pair spc %g: tc %.9g vs %.9g", spc, tc, tcP);
                // off the line of centres nothing happens
                const V3 dv = e.v(1) - e.v(0);
                CHECK(mag(dv - dot(dv, n)*n) < 1e-12*v, "pair: sideways %g", mag(dv - dot(dv, n)*n));

                const V3 nw = unit(v3(0.3, 1, 0.2));
                Engine<3> w(s, law(0), law(0));
                const int sw = w.addSpecies(d0, rho0);
                w.addWall(V3::zero(), nw, "tilted");
                w.add(1, sw, (0.5*d0 + gap)*nw, -v*nw, V3::zero());
                for (int k = 0; k < 100000; ++k)
                {
                    w.step();
                    if (w.stats().nContacts == 0 && dot(w.v(0), nw) > 0) break;
                }
                const double ew = dot(w.v(0), nw)/v;
                CHECK(std::abs(ew - eW) < 1e-6*eW, "wall spc %g: e %.9f vs %.9f", spc, ew, eW);
            }
        }
    });

    run("grossSlidingOnWallAnyDirection", [&]()
    {
        // Gross sliding throughout on the floor (clamped normal force, so
        // int |f_n| = J_n = m vn (1 + e)): the tangential velocity drops by
        // mu J_n/m along the slip, the spin becomes (mu J_n r/I) n x t
        // (the exact tangential contact: to round-off at 6.5 steps per
        // contact)
        const double vn = 0.05, ut = 0.5, mu = 0.4;
        for (const bool exact : {false, true})
        for (double theta : {0.0, 0.5, 2.0})
        {
            const V3 t = v3(std::cos(theta), 0, std::sin(theta));
            const V3 n = v3(0, 1, 0);
            Settings<3> s; s.dt = exact ? tcW/6.5 : tcW/200; s.skin = 0.2e-3;
            s.minStepsPerContact = 1;
            s.exactTangential = exact;
            Engine<3> e(s, law(mu, true), law(mu, true));
            const int sp = e.addSpecies(d0, rho0);
            e.addWall(V3::zero(), n, "floor");
            e.add(1, sp, v3(0, 0.5*d0 + 1e-7, 0), ut*t - vn*n, V3::zero());
            bool touched = false;
            for (int k = 0; k < 100000; ++k)
            {
                e.step();
                if (e.stats().nContacts) touched = true;
                else if (touched) break;
            }
            const double vy = dot(e.v(0), n);
            const double Jn = m0*(vn + vy);
            const V3 vtA = (ut - mu*Jn/m0)*t;
            const V3 wA = (mu*Jn*0.5*d0/I0)*cross(n, t);
            const V3 vt = e.v(0) - vy*n;
            const double tv = exact ? 1e-10 : 2e-3, tw = exact ? 1e-10 : 5e-3;
            CHECK(mag(vt - vtA) < tv*mu*Jn/m0, "%s, theta %g: vt (%g %g %g) vs (%g %g %g)",
                exact ? "exact" : "explicit", theta, vt[0], vt[1], vt[2], vtA[0], vtA[1], vtA[2]);
            CHECK(mag(e.w(0) - wA) < tw*mag(wA), "%s, theta %g: w (%g %g %g) vs (%g %g %g)",
                exact ? "exact" : "explicit", theta, e.w(0)[0], e.w(0)[1], e.w(0)[2], wA[0], wA[1], wA[2]);
            if (exact && theta == 0.5)
            {
                std::printf("  exact, 6.5 steps per contact: |vt - vt_A| %.2g of %.2g m/s,"
                    " |w - w_A| %.2g of %.2g rad/s\n", mag(vt - vtA), mu*Jn/m0,
                    mag(e.w(0) - wA), mag(wA));
            }
        }
    });

    run("planeCollisionAs2DAndIsotropic", [&]()
    {
        // An oblique pair collision with spins and sticking friction in the
        // x-y plane gives the 2D engine's outcome; the same collision
        // turned about two axes gives the turned outcome
        const double dt = tcP/13;
        const V2 xb = v2(0.9*d0, 0.45*d0 + 1e-7), va = v2(0.3, 0.05), vb = v2(-0.2, 0.1);
        const double wa = 150, wb = -80;
        Settings<2> s2; s2.dt = dt; s2.skin = 0.2e-3; s2.minStepsPerContact = 1;
        Engine<2> e2(s2, law(), law());
        const int sp2 = e2.addSpecies(d0, rho0);
        e2.add(1, sp2, V2::zero(), va, wa);
        e2.add(2, sp2, xb, vb, wb);
        for (int k = 0; k < 200; ++k) e2.step();

        const V3 axis = unit(v3(1, -2, 0.5));
        for (double angle : {0.0, 0.9})
        {
            auto R = [&](const V3& a) { return rotate(a, axis, angle); };
            Settings<3> s; s.dt = dt; s.skin = 0.2e-3; s.minStepsPerContact = 1;
            Engine<3> e(s, law(), law());
            const int sp = e.addSpecies(d0, rho0);
            e.add(1, sp, V3::zero(), R(v3(va[0], va[1], 0)), R(v3(0, 0, wa)));
            e.add(2, sp, R(v3(xb[0], xb[1], 0)), R(v3(vb[0], vb[1], 0)), R(v3(0, 0, wb)));
            for (int k = 0; k < 200; ++k) e.step();
            double dv = 0, dw = 0, dx = 0;
            for (int i = 0; i < 2; ++i)
            {
                const V3 v2d = R(v3(e2.v(i)[0], e2.v(i)[1], 0));
                const V3 w2d = R(v3(0, 0, e2.w(i)));
                const V3 x2d = R(v3(e2.x(i)[0], e2.x(i)[1], 0));
                dv = std::max(dv, mag(e.v(i) - v2d));
                dw = std::max(dw, mag(e.w(i) - w2d));
                dx = std::max(dx, mag(e.x(i) - x2d));
            }
            CHECK(dv < 1e-10 && dw < 1e-7 && dx < 1e-15, "angle %g: |dv| %g, |dw| %g, |dx| %g", angle, dv, dw, dx);
            // the collision did happen and changed the spins
            CHECK(std::abs(e2.w(0) - wa) > 10, "2D spin unchanged: %g", e2.w(0));
        }
    });

    run("staticColumnExactFixedPoint3D", [&]()
    {
        // Three grains stacked on the floor under gravity, the z direction
        // periodic: the overlaps are n m g/k (n: the grains above each
        // contact) and the column stays at rest
        Settings<3> s; s.dt = 2e-6; s.skin = 0.1e-3; s.g = v3(0, -9.81, 0);
        s.periodic[2] = true; s.lo = v3(-1, -1, 0); s.hi = v3(1, 1, 10*d0);
        Engine<3> e(s, law(), law());
        const int sp = e.addSpecies(d0, rho0);
        e.addWall(V3::zero(), v3(0, 1, 0), "floor");
        for (int i = 0; i < 3; ++i)
        {
            e.add(i + 1, sp, v3(0, 0.5*d0 + i*1.01*d0 + 1e-6, d0), V3::zero(), V3::zero());
        }
        for (int k = 0; k < 200000; ++k) e.step();
        const double u = m0*9.81/k0;
        const double dw = 0.5*d0 - e.x(0)[1];
        const double d12 = d0 - (e.x(1)[1] - e.x(0)[1]);
        const double d23 = d0 - (e.x(2)[1] - e.x(1)[1]);
        CHECK(std::abs(dw/(3*u) - 1) < 1e-6, "wall %g vs %g", dw, 3*u);
        CHECK(std::abs(d12/(2*u) - 1) < 1e-6, "pair12 %g vs %g", d12, 2*u);
        CHECK(std::abs(d23/u - 1) < 1e-6, "pair23 %g vs %g", d23, u);
        std::vector<V3> x0;
        for (int i = 0; i < 3; ++i) x0.push_back(e.x(i));
        for (int k = 0; k < 1000; ++k) e.step();
        double vmax = 0, dxmax = 0;
        for (int i = 0; i < 3; ++i)
        {
            vmax = std::max(vmax, mag(e.v(i)));
            dxmax = std::max(dxmax, mag(e.x(i) - x0[i]));
        }
        CHECK(vmax < 1e-12 && dxmax < 1e-15, "moving: |v| %g, |dx| %g", vmax, dxmax);
    });

    run("freeClusterConservesMomenta3D", [&]()
    {
        // 300 grains with random velocities and spins colliding with
        // friction, no gravity, no walls, no periodicity: momentum to
        // round-off; angular momentum (orbital and spin) to the
        // integrator's small error per contact without the tangential
        // dashpot, and to the first-order error of the spin update's
        // implicit dashpot factor with it (docs/model.md: one scalar
        // factor scales all of a grain's spin components)
        // (without the dashpot at two steps: the error of a fixed time is
        // of first order in the step, its error per step of second order)
        double drift[2] = {0, 0};
        for (const int run : {0, 1, 2})
        {
            const double etat = run == 2 ? eta0 : 0.0;
            const double dt = run == 1 ? 1e-7 : 2e-7;
            Settings<3> s; s.dt = dt; s.skin = 0.05e-3; s.minStepsPerContact = 1;
            Material m = law();
            m.etat = etat;
            Engine<3> e(s, m, m);
            const int sp = e.addSpecies(d0, rho0);
            std::mt19937 rng(11u);
            std::uniform_real_distribution<double> u(-1, 1);
            int id = 1;
            for (int i = 0; i < 7 && id <= 300; ++i)
                for (int j = 0; j < 7 && id <= 300; ++j)
                    for (int k = 0; k < 7 && id <= 300; ++k, ++id)
                    {
                        const V3 x = 1.6*d0*v3(i + 0.05*u(rng), j + 0.05*u(rng), k + 0.05*u(rng));
                        e.add(id, sp, x, 0.5*v3(u(rng), u(rng), u(rng)), 300*v3(u(rng), u(rng), u(rng)));
                    }
            auto momenta = [&](V3& P, V3& L, double& pScale, double& lScale)
            {
                P = V3::zero(); L = V3::zero(); pScale = 0; lScale = 0;
                for (int i = 0; i < e.nLocal(); ++i)
                {
                    const V3 p = m0*e.v(i);
                    const V3 l = cross(e.x(i), p) + I0*e.w(i);
                    P += p; L += l; pScale += mag(p); lScale += mag(l);
                }
            };
            V3 P0, L0, P1, L1;
            double ps, ls, ps1, ls1;
            momenta(P0, L0, ps, ls);
            long contacts = 0;
            const int nSteps = int(std::lround(1e-3/dt));
            for (int k = 0; k < nSteps; ++k) { e.step(); contacts += e.stats().nContacts; }
            momenta(P1, L1, ps1, ls1);
            const double tol = etat > 0 ? 3e-5 : 2e-6;
            if (run < 2) drift[run] = mag(L1 - L0)/ls;
            CHECK(mag(P1 - P0) < 1e-13*ps, "etat %g: dP %g of %g", etat, mag(P1 - P0), ps);
            CHECK(mag(L1 - L0) < tol*ls, "etat %g: dL %g of %g", etat, mag(L1 - L0), ls);
            CHECK(contacts > 10000, "only %ld contact-steps", contacts);
            std::printf("  etat %g, dt %g s: momentum drift %.2g, angular momentum drift %.2g (relative), %ld contact-steps\n",
                etat, dt, mag(P1 - P0)/ps, mag(L1 - L0)/ls, contacts);
        }
        CHECK(drift[0] > 1.7*drift[1] && drift[0] < 2.3*drift[1],
            "not of first order: drift %g at 2e-7 s, %g at 1e-7 s", drift[0], drift[1]);
    });

    run("pairAcrossPeriodicZAndCorner", [&]()
    {
        // A sticking oblique pair across the periodic z boundary, and one
        // across the corner of the periodic x and z boundaries (a periodic
        // image in both directions), give the same grains as the pair
        // inside the box
        const double L = 10*d0;
        auto collide = [&](double x0, double z0, std::vector<V3>& out)
        {
            Settings<3> s; s.dt = tcP/13; s.skin = 0.2e-3; s.minStepsPerContact = 1;
            s.periodic[0] = true; s.periodic[2] = true;
            s.lo = v3(0, -1, 0); s.hi = v3(L, 1, L);
            Engine<3> e(s, law(), law());
            const int sp = e.addSpecies(d0, rho0);
            auto wrap = [&](double z) { return z >= L ? z - L : z; };
            e.add(1, sp, v3(wrap(x0), 0, wrap(z0)), v3(0.1, 0, 0.2), v3(50, 0, 0));
            e.add(2, sp, v3(wrap(x0 + 0.6*d0), 0.1*d0, wrap(z0 + 0.78*d0)),
                v3(-0.1, 0.05, -0.2), v3(0, 20, 0));
            for (int k = 0; k < 300; ++k) e.step();
            out.clear();
            for (int i = 0; i < 2; ++i) { out.push_back(e.v(i)); out.push_back(e.w(i)); }
        };
        std::vector<V3> inside, acrossZ, corner;
        collide(4*d0, 4*d0, inside);
        collide(4*d0, L - 0.3*d0, acrossZ);
        collide(L - 0.3*d0, L - 0.3*d0, corner);
        double dZ = 0, dC = 0;
        for (std::size_t k = 0; k < inside.size(); ++k)
        {
            dZ = std::max(dZ, mag(inside[k] - acrossZ[k]));
            dC = std::max(dC, mag(inside[k] - corner[k]));
        }
        const double change = mag(inside[0] - v3(0.1, 0, 0.2));
        CHECK(change > 1e-3, "no collision (change %g)", change);
        CHECK(dZ < 1e-9, "across z: differs by %g", dZ);
        CHECK(dC < 1e-9, "across the corner: differs by %g", dC);
    });

    run("restartFromExportedHistory3D", [&]()
    {
        // A settling heap with friction (x and z periodic); at a time its
        // state and contact histories go into a fresh engine: the
        // continuation equals the uninterrupted run to the round-off
        // growth of the sums (a fresh neighbour list sums the forces of a
        // grain in another order; the grains in another order too, at
        // which the round-off grows faster, the spins fastest)
        Settings<3> s; s.dt = 2e-6; s.skin = 0.05e-3; s.g = v3(0, -9.81, 0);
        s.periodic[0] = true; s.periodic[2] = true;
        s.lo = v3(0, 0, 0); s.hi = v3(5*0.34e-3, 1, 5*0.34e-3);
        auto setUp = [&](Engine<3>& e)
        {
            e.addSpecies(d0, rho0);
            e.addWall(V3::zero(), v3(0, 1, 0), "floor");
        };
        for (const bool exact : {false, true})
        for (const bool reversed : {false, true})
        {
            // (the exact contact: the same order only; with the grains
            // reversed the round-off of the force sums flips a stick-slide
            // or open-closed decision within a step or two)
            if (exact && reversed) continue;
            s.exactTangential = exact;
            Engine<3> a(s, law(), law());
            setUp(a);
            for (int i = 0; i < 75; ++i)
            {
                a.add(100 + i, 0, v3((i % 5)*0.34e-3 + 1e-5*(i % 3), 0.2e-3 + (i/25)*0.36e-3,
                    ((i/5) % 5)*0.34e-3 + 1e-5*(i % 2)), v3(0.01*(i % 4), 0, -0.01*(i % 3)), V3::zero());
            }
            for (int k = 0; k < 15000; ++k) a.step();
            // (a's next step builds its neighbour list afresh, as b's
            // does: in the same order the pairs then sum in the same
            // order, and the continuation is bitwise)
            a.invalidate();
            Engine<3> b(s, law(), law());
            setUp(b);
            std::vector<HistoryEntry<3>> hist;
            const int n = a.nLocal();
            for (int ii = 0; ii < n; ++ii)
            {
                const int i = reversed ? n - 1 - ii : ii;
                const int j = b.add(a.id(i), 0, a.x(i), a.v(i), a.w(i));
                b.setAPrev(j, a.aPrev(i));
                b.setWdotPrev(j, a.wdotPrev(i));
                const auto h = a.exportHistory(i);
                hist.insert(hist.end(), h.begin(), h.end());
            }
            b.importHistory(hist);
            // (the exact tangential contact over 2 steps: its decisions
            // -- stick or slide, a contact open or closed, which changes
            // the inertia its grains share among their contacts -- turn
            // the round-off into differences of 1e-7 m/s within a few
            // steps of this settling heap; without the spin rates the
            // first step is 2e-5 m/s and 0.3 rad/s off)
            const int nCont = exact ? 2 : 200;
            for (int k = 0; k < nCont; ++k) { a.step(); b.step(); }
            double dmax = 0, wmax = 0;
            for (int i = 0; i < n; ++i)
            {
                const int j = reversed ? n - 1 - i : i;
                // (the periodic image nearest: one engine may have wrapped
                // a grain that the other has not yet)
                V3 dx = a.x(i) - b.x(j);
                for (const int k : {0, 2})
                {
                    const double Lk = s.hi[k] - s.lo[k];
                    dx[k] -= Lk*std::round(dx[k]/Lk);
                }
                dmax = std::max(dmax, mag(dx));
                wmax = std::max(wmax, mag(a.w(i) - b.w(j)));
            }
            CHECK(hist.size() > 100, "few histories exported: %zu", hist.size());
            const double wTol = exact ? 1e-12 : 1e-6;
            CHECK(dmax < 1e-15 && wmax < wTol, "%s, %s: after %d steps |dx| %g, |dw| %g",
                exact ? "exact" : "explicit", reversed ? "reversed" : "same order", nCont,
                dmax, wmax);
            std::printf("  %s, %s, %d steps on: |dx| %.2g m, |dw| %.2g rad/s\n",
                exact ? "exact" : "explicit", reversed ? "grains reversed" : "same order",
                nCont, dmax, wmax);
        }
    });

    run("vectorisedPairsBitwiseScalar3D", [&]()
    {
        // A 3D heap falling onto the floor and settling (impacts, releases,
        // sliding and sticking, pairs across the periodic x and z
        // boundaries): the pair loop that takes several pairs at a time gives
        // bitwise the same grains and contact samples as the one that
        // takes them one by one, with either contact law
        struct Recorder : ContactSampler<3>
        {
            std::vector<double> v;
            void contact(const ContactSample<3>& s) override
            {
                v.push_back(double(s.a)); v.push_back(double(s.b));
                for (int k = 0; k < 3; ++k)
                {
                    v.push_back(s.xa[k]); v.push_back(s.xb[k]);
                    v.push_back(s.fn[k]); v.push_back(s.ft[k]);
                }
                v.push_back(s.fixedA || s.fixedB);
            }
        };
        Material mat = law();
        // (and on a layer of glued grains: their pairs one by one, the
        // others' several at a time)
        bool fixedLayer = false;
        // (and with the exact tangential contact: its pairs one by one
        // after the lanes' quick rejection)
        bool exact = false;
        // (and with a drag law: the grains' update with its exact drag
        // step, two grains at a time, against the plain loop)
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
        bool withDrag = false;
        long nRejected[2] = {0, 0};
        auto settle = [&](bool vec, std::vector<double>& state,
            std::vector<double>& samples, long& nVec)
        {
            Settings<3> s = heapSettings();
            s.vectorisePairs = vec;
            s.exactTangential = exact;
            Engine<3> e(s, mat, mat);
            heap480(e, 3u, true, fixedLayer);
            if (withDrag)
            {
                e.setDrag(dragLaw);
                for (int i = 0; i < e.nLocal(); ++i)
                {
                    e.setFluid(i, v3(2.0 + 1e-3*i, 0.1, -0.3 + 1e-3*i), 0.9);
                }
            }
            Recorder rec;
            e.setSampler(&rec);
            for (int n = 0; n < 8000; ++n) e.step(n % 10 == 0);
            e.setSampler(nullptr);
            samples.swap(rec.v);
            state.clear();
            for (int i = 0; i < e.nLocal(); ++i)
            {
                for (int k = 0; k < 3; ++k)
                {
                    state.push_back(e.x(i)[k]); state.push_back(e.v(i)[k]);
                    state.push_back(e.w(i)[k]); state.push_back(e.aPrev(i)[k]);
                    state.push_back(e.dragImpulse(i)[k]);
                }
            }
            nVec = e.stats().nPairsVectorised;
            nRejected[vec] = e.stats().nPairsRejectedVectorised;
        };
        auto differ = [](const std::vector<double>& a, const std::vector<double>& b)
        {
            long n = a.size() == b.size() ? 0 : -1;
            for (std::size_t i = 0; n >= 0 && i < a.size(); ++i)
            {
                if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0) ++n;
            }
            return n;
        };
        auto compare = [&](const char* name)
        {
            std::vector<double> s1, s2, q1, q2;
            long n1 = 0, n2 = 0;
            settle(true, s1, q1, n1);
            settle(false, s2, q2, n2);
            const long ds = differ(s1, s2), dq = differ(q1, q2);
            CHECK(ds == 0, "%s: %ld of %zu values differ", name, ds, s1.size());
            CHECK(dq == 0 && !q1.empty(), "%s: %ld of %zu sample values differ", name, dq, q1.size());
            CHECK(n2 == 0 && nRejected[0] == 0,
                "%s: %ld vectorised, %ld rejected in lanes, with vectorisePairs off",
                name, n2, nRejected[0]);
#if defined(__SSE2__) && !defined(AEOLIAN_DEM_NO_SSE2)
            if (exact)
            {
                CHECK(n1 == 0 && nRejected[1] > 100000,
                    "%s: %ld pair evaluations vectorised, %ld rejected in lanes",
                    name, n1, nRejected[1]);
                n1 = nRejected[1];
            }
            else
            {
                CHECK(n1 > 100000, "%s: only %ld pair evaluations vectorised", name, n1);
            }
#endif
            std::printf("  %s: %ld %s in vector lanes, all %zu values and %zu sample values equal\n",
                name, n1, exact ? "pair rejections" : "pair evaluations",
                s1.size(), q1.size());
        };
        compare("linear spring-dashpot");
        {
            withDrag = true;
            compare("linear spring-dashpot, with drag");
            std::vector<double> s1, q1;
            long n1 = 0;
            settle(true, s1, q1, n1);
            double dragSum = 0;
            for (std::size_t i = 4; i < s1.size(); i += 5) dragSum += std::abs(s1[i]);
            CHECK(dragSum > 0, "with drag: no drag impulse (%g)", dragSum);
            fixedLayer = true;
            compare("linear spring-dashpot, with drag, on a glued layer");
            fixedLayer = false;
            // (Di Felice: the vector path's stale grains four at a time,
            // the plain loop's one by one, many times over the run)
            dragLaw = &diFelice;
            diFelice.nOne = diFelice.nFour = 0;
            compare("linear spring-dashpot, with Di Felice's drag");
            CHECK
            (
                diFelice.nOne > 600
             && (!DiFeliceLaw::hasLanes() || diFelice.nFour > 150),
                "Di Felice: four-grain calls %ld, one-grain %ld",
                diFelice.nFour, diFelice.nOne
            );
            std::printf("  Di Felice drag: %ld four-grain and %ld one-grain"
                " calls of the law\n", diFelice.nFour, diFelice.nOne);
            dragLaw = &stokes;
            withDrag = false;
        }
        {
            // (the samples record 15 values each, the last whether a
            // partner is fixed: the glued layer's contacts are there)
            fixedLayer = true;
            std::vector<double> s1, q1;
            long n1 = 0;
            settle(false, s1, q1, n1);
            long nFixed = 0;
            for (std::size_t i = 14; i < q1.size(); i += 15) nFixed += q1[i] != 0;
            CHECK(q1.size() % 15 == 0 && nFixed > 1000,
                "glued layer: %ld samples of contacts with glued grains", nFixed);
            std::printf("  glued layer: %ld contact samples with a glued grain\n", nFixed);
            compare("linear spring-dashpot on a glued layer");
            // (and with rolling friction, on the floor and on the glued layer)
            mat.muR = 0.1;
            compare("linear spring-dashpot, rolling friction, on a glued layer");
            fixedLayer = false;
            compare("linear spring-dashpot, rolling friction");
            mat.muR = 0;
        }
        {
            exact = true;
            compare("exact tangential contact (pairs rejected in lanes)");
            fixedLayer = true;
            mat.muR = 0.1;
            compare("exact tangential contact, rolling friction, on a glued layer");
            fixedLayer = false;
            mat.muR = 0;
            exact = false;
        }
        mat = hertzLaw();
        compare("Hertz-Mindlin");
    });

    run("fastGrainsListEveryPairWithinCutoff3D", [&]()
    {
        // A lattice of grains in a box periodic in x and z, most of them
        // fast (each with a skin of its own, up to maxSkin x skin): the
        // neighbour list holds exactly the pairs that a search of all
        // pairs finds within the cutoff r_a + r_b + (s_a + s_b)/2 (the
        // nearest periodic image), each once
        Settings<3> s; s.dt = 2e-6; s.skin = 0.6*d0; s.maxSkin = 12;
        s.skinSteps = 30; s.g = V3::zero();
        s.periodic[0] = true; s.periodic[2] = true;
        const int nx = 15, ny = 6, nz = 12;
        const double a = 0.4e-3;
        s.lo = v3(0, -1, 0); s.hi = v3(nx*a, 1, nz*a);
        Engine<3> e(s, law(), law());
        const int sp = e.addSpecies(d0, rho0);
        std::mt19937 rng(7u);
        std::uniform_real_distribution<double> u(-1, 1), f(0, 1);
        std::vector<V3> xs, vs;
        for (int i = 0; i < nx*ny*nz; ++i)
        {
            const int ix = i % nx, iz = (i/nx) % nz, iy = i/(nx*nz);
            const V3 x = v3((ix + 0.5 + 0.05*u(rng))*a, (iy + 1)*a,
                (iz + 0.5 + 0.05*u(rng))*a);
            // (a third slow, the others up to 20 m/s)
            const double speed = f(rng) < 1.0/3 ? 0.05 : 20*f(rng);
            const V3 v = speed*unit(v3(u(rng), u(rng), u(rng)));
            e.add(i + 1, sp, x, v, V3::zero());
            xs.push_back(x); vs.push_back(v);
        }
        e.step();
        // the skins as the build sets them (no acceleration yet)
        const double T = s.skinSteps*s.dt, r0 = 0.5*d0;
        double cap = s.maxSkin*s.skin;
        for (const int k : {0, 2})
        {
            const double L = s.hi[k] - s.lo[k];
            cap = std::min(cap, std::max(s.skin, 0.5*L*(1 - 1e-9) - d0));
        }
        std::vector<double> sk(xs.size(), s.skin);
        int nFast = 0;
        for (std::size_t i = 0; i < xs.size(); ++i)
        {
            const double travel = T*mag(vs[i]);
            if (2*travel > s.skin) { sk[i] = std::min(cap, 2*travel); ++nFast; }
        }
        long nAll = 0;
        for (std::size_t i = 0; i < xs.size(); ++i)
        {
            for (std::size_t j = i + 1; j < xs.size(); ++j)
            {
                V3 dx = xs[j] - xs[i];
                for (const int k : {0, 2})
                {
                    const double L = s.hi[k] - s.lo[k];
                    dx[k] -= L*std::round(dx[k]/L);
                }
                const double rc = r0 + r0 + 0.5*(sk[i] + sk[j]);
                if (magSqr(dx) < rc*rc) ++nAll;
            }
        }
        std::printf("  %zu grains, %d fast: %ld pairs listed, %ld within the cutoff\n",
            xs.size(), nFast, e.nPairCandidates(), nAll);
        CHECK(nFast > int(xs.size())/2, "only %d fast grains", nFast);
        CHECK(e.nPairCandidates() == nAll, "%ld pairs listed, %ld within the cutoff",
            e.nPairCandidates(), nAll);
    });

    run("fastGrainWantsCornerImage3D", [&]()
    {
        // A fast grain near one corner of a box periodic in x and z and a
        // resting grain near the opposite corner, beyond the base range
        // (two radii and the base skin) of both faces but within the pair
        // cutoff of the fast one through the corner: the pair is listed.
        // The lower index is the fast grain's, so it is found only through
        // the resting grain's image across both boundaries, which its own
        // distances to the faces do not ask for
        Settings<3> s; s.dt = 2e-6; s.skin = 0.6*d0; s.maxSkin = 12;
        s.skinSteps = 30; s.g = V3::zero();
        s.periodic[0] = true; s.periodic[2] = true;
        s.lo = v3(0, -1, 0); s.hi = v3(6e-3, 1, 4.8e-3);
        Engine<3> e(s, law(), law());
        const int sp = e.addSpecies(d0, rho0);
        e.add(1, sp, v3(5.9e-3, 0, 4.7e-3), v3(-14, 0, -14), V3::zero());
        e.add(2, sp, v3(0.6e-3, 0, 0.6e-3), V3::zero(), V3::zero());
        e.step();
        // (the distance through the corner 0.99 mm; the cutoff d + (0.6 d
        // + the fast skin, capped at 2.07 mm)/2 = 1.46 mm)
        std::printf("  %ld pairs listed\n", e.nPairCandidates());
        CHECK(e.nPairCandidates() == 1, "%ld pairs listed, not 1",
            e.nPairCandidates());
    });

    run("packingComesToRest3D", [&]()
    {
        // A 3D bed of 480 grains (friction 0.4, x and z periodic) settling
        // onto the floor at the paper's DEM step 2e-6 s comes to rest within
        // 0.3 s (the spin implicit in its own dashpots, as in 2D), with
        // either contact law
        // (and the exact tangential contact with the linear law)
        for (const int variant : {0, 1, 2})
        {
            const bool hertz = variant == 1;
            const Material mat = hertz ? hertzLaw() : law();
            Settings<3> hs = heapSettings();
            hs.exactTangential = variant == 2;
            Engine<3> e(hs, mat, mat);
            heap480(e, 5u, false);
            for (long k = 0; k < 150000; ++k) e.step();
            double sum = 0, wsum = 0;
            int nMoving = 0;
            for (int i = 0; i < e.nLocal(); ++i)
            {
                const double sp2 = magSqr(e.v(i));
                sum += sp2;
                wsum += magSqr(e.w(i));
                if (sp2 > 1e-8) ++nMoving;
            }
            const double vrms = std::sqrt(sum/e.nLocal());
            const double wrms = std::sqrt(wsum/e.nLocal());
            const char* name = variant == 1 ? "Hertz-Mindlin"
              : (variant == 2 ? "linear spring-dashpot, exact tangential" : "linear spring-dashpot");
            CHECK(vrms < 3e-5 && nMoving < 5, "%s: rms speed %.3g m/s, %d grains above 1e-4 m/s after 0.3 s",
                name, vrms, nMoving);
            std::printf("  %s: after 0.3 s rms speed %.2g m/s, rms spin %.2g rad/s, %d grains above 1e-4 m/s\n",
                name, vrms, wrms, nMoving);
        }
    });

    run("movingFrameListsGalilean3D", [&]()
    {
        // The lists' skins in the grains' moving frame (skinFrame moving):
        // a cloud of colliding grains (no gravity, x and z periodic, random
        // velocities of 0.05 m/s and spins) carried at U = (3, 0, -2) m/s
        // is the cloud at rest seen from a moving frame (Galilean
        // invariance): its velocities less U are those of the cloud at
        // rest to round-off growth, its positions those shifted by U t.
        // In the box's frame every grain is fast (wide skins, a build every
        // few steps); in the moving one the lists are the resting cloud's.
        // With the floor and gravity (a heap sliding at U along the wall,
        // friction 0.4) the moving frame gives the box frame's run to
        // round-off growth: no contact is missed with the wall either
        const V3 U = v3(3, 0, -2);
        Settings<3> s = heapSettings();
        s.g = V3::zero();
        const double Lx = s.hi[0] - s.lo[0], Lz = s.hi[2] - s.lo[2];
        auto cloud = [&](Engine<3>& e, const V3& u0)
        {
            const int sp = e.addSpecies(d0, rho0);
            std::mt19937 rng(11u);
            std::uniform_real_distribution<double> u(-1, 1);
            for (int i = 0; i < 480; ++i)
            {
                const int ix = i % 8, iz = (i/8) % 6, iy = i/48;
                e.add(i + 1, sp, v3((ix + 0.5 + 0.05*u(rng))*0.4e-3,
                    (iy + 0.7)*1.1*d0, (iz + 0.5 + 0.05*u(rng))*0.4e-3),
                    u0 + 0.05*v3(u(rng), u(rng), u(rng)),
                    100*v3(u(rng), u(rng), u(rng)));
            }
        };
        const int nSteps = 3000;
        Settings<3> sm = s; sm.movingFrame = true;
        Engine<3> rest(s, law(), law()), box(s, law(), law()), moving(sm, law(), law());
        cloud(rest, V3::zero());
        cloud(box, U);
        cloud(moving, U);
        long contacts = 0;
        for (int k = 0; k < nSteps; ++k)
        {
            rest.step(); box.step(); moving.step();
            contacts += rest.stats().nContacts;
        }
        const double t = nSteps*s.dt;
        auto wrapped = [](double a, double L)
        {
            return a - L*std::floor(a/L + 0.5);
        };
        double dvBox = 0, dvMoving = 0, dxMoving = 0, dwMoving = 0;
        for (int i = 0; i < 480; ++i)
        {
            dvBox = std::max(dvBox, mag(box.v(i) - U - rest.v(i)));
            dvMoving = std::max(dvMoving, mag(moving.v(i) - U - rest.v(i)));
            dwMoving = std::max(dwMoving, mag(moving.w(i) - rest.w(i)));
            const V3 dx = moving.x(i) - t*U - rest.x(i);
            dxMoving = std::max
            (
                dxMoving,
                std::abs(wrapped(dx[0], Lx)) + std::abs(dx[1])
              + std::abs(wrapped(dx[2], Lz))
            );
        }
        std::printf("  %ld contact-steps; builds at rest %ld, box frame %ld, moving frame %ld; "
            "max |v - U - v_rest|: box %.2g, moving %.2g m/s; |x - Ut - x_rest| %.2g m; spin %.2g rad/s\n",
            contacts, rest.stats().nRebuilds, box.stats().nRebuilds,
            moving.stats().nRebuilds, dvBox, dvMoving, dxMoving, dwMoving);
        CHECK(contacts > 1000, "the cloud collides: %ld contact-steps", contacts);
        // (a missed contact would leave a grain off by its relative
        // velocity, 0.05 m/s; the runs part at round-off, and it grows)
        CHECK(dvMoving < 1e-6 && dvBox < 1e-6, "velocities less U against the cloud at rest: moving %g, box %g m/s",
            dvMoving, dvBox);
        CHECK(dxMoving < 1e-9 && dwMoving < 1e-2, "positions %g m, spins %g rad/s", dxMoving, dwMoving);
        CHECK(mag(moving.listFrameVelocity() - U) < 0.02,
            "frame velocity (%g %g %g)", moving.listFrameVelocity()[0],
            moving.listFrameVelocity()[1], moving.listFrameVelocity()[2]);
        CHECK(moving.stats().nRebuilds <= 2*rest.stats().nRebuilds + 2
           && box.stats().nRebuilds >= 5*moving.stats().nRebuilds,
            "builds: rest %ld, moving frame %ld, box frame %ld", rest.stats().nRebuilds,
            moving.stats().nRebuilds, box.stats().nRebuilds);

        // The heap sliding on the floor under gravity, and falling onto it
        // at 0.1 m/s (the bottom row lands within 0.9 ms), in the box's
        // frame (eb) and the moving one (em), compared at 2.5 ms, before
        // the round-off differences of the two lists' orders grow past
        // 1e-8 m/s: from 5e-14 at 0.5 ms they grow about tenfold each
        // 0.5 ms in this heap. Returns the grain-steps of moving grains
        // below yContact (on the floor or the layer) and the largest
        // velocity difference
        Settings<3> h = heapSettings();
        Settings<3> hm = h; hm.movingFrame = true;
        auto slide = [&](Engine<3>& eb, Engine<3>& em, double yContact, double& dv)
        {
            for (Engine<3>* e : {&eb, &em})
            {
                for (int i = 0; i < e->nLocal(); ++i)
                {
                    if (e->isFixed(i)) continue;
                    e->setState(i, e->x(i), e->v(i) + U + v3(0, -0.1, 0), e->w(i));
                }
            }
            long onIt = 0;
            for (int k = 0; k < 1250; ++k)
            {
                eb.step(); em.step();
                for (int i = 0; i < eb.nLocal(); ++i)
                {
                    onIt += !eb.isFixed(i) && eb.x(i)[1] < yContact;
                }
            }
            dv = 0;
            for (int i = 0; i < eb.nLocal(); ++i) dv = std::max(dv, mag(eb.v(i) - em.v(i)));
            return onIt;
        };
        Engine<3> hb(h, law(), law()), hmv(hm, law(), law());
        heap480(hb, 7u, true);
        heap480(hmv, 7u, true);
        double dv = 0;
        const long floorSteps = slide(hb, hmv, 0.5*d0, dv);
        std::printf("  heap sliding onto the floor, 2.5 ms: %ld grain-steps on the floor; builds box frame %ld,"
            " moving frame %ld; max |dv| %.2g m/s\n", floorSteps, hb.stats().nRebuilds,
            hmv.stats().nRebuilds, dv);
        CHECK(floorSteps > 1000, "the heap lands: %ld grain-steps on the floor", floorSteps);
        CHECK(dv < 1e-8, "moving frame against the box frame on the floor: %g m/s", dv);
        // (the floor does not move with the frame: none of its velocity
        // across it)
        CHECK(hmv.listFrameVelocity()[1] == 0 && mag(hmv.listFrameVelocity() - U) < 0.2,
            "frame velocity on the floor (%g %g %g)", hmv.listFrameVelocity()[0],
            hmv.listFrameVelocity()[1], hmv.listFrameVelocity()[2]);
        CHECK(hb.stats().nRebuilds >= 3*hmv.stats().nRebuilds, "builds: box %ld, moving %ld",
            hb.stats().nRebuilds, hmv.stats().nRebuilds);

        // The heap sliding over a glued layer: the glued grains stay in
        // the box's frame, moving against the frame at -U; their contacts
        // with the sliding ones are all found (the list rebuilt before
        // the frame's shift uses up half their skin)
        Engine<3> fb(h, law(), law()), fmv(hm, law(), law());
        heap480(fb, 7u, true, true);
        heap480(fmv, 7u, true, true);
        double dvl = 0;
        const long layerSteps = slide(fb, fmv, 1.5*d0, dvl);
        std::printf("  heap sliding onto a glued layer, 2.5 ms: %ld grain-steps on the layer; builds box frame %ld,"
            " moving frame %ld; max |dv| %.2g m/s\n", layerSteps, fb.stats().nRebuilds,
            fmv.stats().nRebuilds, dvl);
        CHECK(layerSteps > 1000, "the heap lands on the layer: %ld grain-steps", layerSteps);
        // (more contacts than on the floor: the round-off grows faster,
        // 1.2e-7 m/s at 2.5 ms; a contact with a glued grain missed leaves
        // the sliding grain off by up to 1.6 m/s)
        CHECK(dvl < 1e-5, "moving frame against the box frame on a glued layer: %g m/s", dvl);
    });

    return aeolianTest::summary();
}

// ************************************************************************* //
