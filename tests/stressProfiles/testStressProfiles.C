/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE).

Application
    testStressProfiles

Description
    Unit tests of aeolian::StressProfileBins (the math of the stressProfiles
    functionObject): synthetic particles and contacts with known values give
    the exact bin values; a static stack and a small periodic bed settled
    under gravity with the DEM engine give a collision stress sigma_yy equal
    to the weight above each plane per unit area (MercuryCG-style static
    balance); the bin edge cases (one geometric bin, many graded bins
    without a floating-point exception) and the refusal of bad bin values.
    Prints PASS/FAIL lines; exit code 1 on failure.

\*---------------------------------------------------------------------------*/

#include "stressProfileBins.H"
#include "demEngine.H"
#include "aeolianTest.H"

#include <cfenv>
#include <cstdio>
#include <cmath>
#include <stdexcept>
#include <functional>
#include <string>
#include <vector>
#include <algorithm>

using namespace aeolian;
using namespace aeolian::dem;
typedef StressProfileBins SPB;
typedef Vec<2> V2;


static bool near(double a, double b, double tol = 1e-12)
{
    return std::abs(a - b) <= tol*(1 + std::abs(b));
}

static V2 v2(double x, double y) { V2 r; r[0] = x; r[1] = y; return r; }

struct Res
{
    std::vector<SPB::Stat> b, e;
    int nb, ne;
    const SPB::Stat& bin(int r, int i) const { return b[std::size_t(r)*nb + i]; }
    const SPB::Stat& edge(int r, int k) const { return e[std::size_t(r)*ne + k]; }
};

static Res results(const SPB& s)
{
    Res r; r.nb = s.nBins(); r.ne = s.nEdges();
    s.results(r.b, r.e);
    return r;
}

// Forwards the engine's contacts to the bins
struct Forward : public ContactSampler<2>
{
    SPB* bins;
    virtual void contact(const ContactSample<2>& c)
    {
        const V2 F = c.fn + c.ft;
        if (c.b < 0) bins->wallContact(c.xa[1], c.xb[1], F[0], F[1]);
        else bins->pairContact(c.xa[1], c.xb[1], 0.5*(c.xa[1] + c.xb[1]), F[0], F[1]);
    }
};

static const double d0 = 0.33e-3, rho0 = 2650;

static Material law()
{
    Material m;
    m.kn = 1500; m.etan = 0.002; m.kt = 1500; m.etat = 0.002; m.mu = 0.4;
    return m;
}

// Settle an engine, then average nSample sampled steps into bins; returns
// the weight above each edge per area
static std::vector<double> settleAndSample
(
    Engine<2>& e, SPB& bins, int nSettle, int nSample
)
{
    for (int n = 0; n < nSettle; ++n) e.step();
    Forward fw; fw.bins = &bins;
    e.setSampler(&fw);
    for (int n = 0; n < nSample; ++n)
    {
        bins.countSample();
        for (int i = 0; i < e.nLocal(); ++i)
        {
            bins.particle(e.x(i)[1], e.mass(i), e.v(i)[0], e.v(i)[1]);
        }
        e.step(true);
    }
    e.setSampler(nullptr);
    std::vector<double> W(bins.nEdges(), 0.0);
    for (int k = 0; k < bins.nEdges(); ++k)
    {
        for (int i = 0; i < e.nLocal(); ++i)
        {
            if (e.x(i)[1] > bins.edges()[k]) W[k] += e.mass(i)*9.81;
        }
        W[k] /= bins.area();
    }
    return W;
}


int main()
{
    run("binsUniformGradedAndLookup", [&]()
    {
        const std::vector<double> u = SPB::uniformEdges(0, 1, 4);
        CHECK(u.size() == 5 && near(u[1], 0.25) && u[4] == 1, "uniform");
        const std::vector<double> g = SPB::gradedEdges(0, 0.35, 1e-4, 30);
        CHECK(g.size() == 31 && near(g[1], 1e-4) && g[30] == 0.35, "graded ends");
        bool grows = true;
        for (int i = 2; i < 31; ++i) grows = grows && (g[i] - g[i-1] > g[i-1] - g[i-2]);
        CHECK(grows, "graded bins do not grow");
        SPB s(u, 1.0, 1);
        CHECK(s.bin(-0.1) == -1 && s.bin(0) == 0 && s.bin(0.25) == 1
           && s.bin(0.99) == 3 && s.bin(1) == -1, "bin lookup");

        // The table lookup of bin() against a binary search of the edges:
        // at every edge, one ulp either side of it and at 1e5 random
        // heights, for equal, graded (the tutorial's 60 from 0.1 mm) and
        // irregular bins
        std::vector<double> irregular{-0.01, 0, 1e-7, 0.003, 0.0031, 0.2, 0.35};
        for (const auto& e :
            {u, g, SPB::gradedEdges(0, 0.35, 1e-4, 60), irregular})
        {
            SPB b(e, 1.0, 1);
            auto search = [&e](double y)
            {
                if (!(y >= e.front()) || !(y < e.back())) return -1;
                return int(std::upper_bound(e.begin(), e.end(), y) - e.begin()) - 1;
            };
            std::vector<double> ys;
            for (double y : e)
            {
                ys.push_back(y);
                ys.push_back(std::nextafter(y, -1e9));
                ys.push_back(std::nextafter(y, 1e9));
            }
            unsigned long z = 12345;
            for (int k = 0; k < 100000; ++k)
            {
                z = z*6364136223846793005UL + 1442695040888963407UL;
                const double r = double(z >> 11)/9007199254740992.0;
                ys.push_back(e.front() + (e.back() - e.front())*(1.2*r - 0.1));
            }
            int bad = 0;
            for (double y : ys) bad += b.bin(y) != search(y);
            CHECK(bad == 0, "%d of %zu heights in another bin than the search",
                bad, ys.size());
        }
    });

    run("binsEdgeCasesAndBadValues", [&]()
    {
        // (OpenFOAM traps these: a raised flag is a SIGFPE in a run)
        const int trapped = FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW;
        auto invalid = [](const std::function<void()>& f)
        {
            try { f(); }
            catch (const std::invalid_argument&) { return true; }
            catch (...) {}
            return false;
        };

        // One geometric bin: [y0, y1] (any firstHeight in (0, y1 - y0]),
        // without a floating-point exception
        for (double h1 : {0.35, 1e-4})
        {
            std::feclearexcept(FE_ALL_EXCEPT);
            const std::vector<double> g1 = SPB::gradedEdges(0, 0.35, h1, 1);
            const int fe = std::fetestexcept(trapped);
            CHECK(g1.size() == 2 && g1[0] == 0 && g1[1] == 0.35,
                "nBins 1 geometric (firstHeight %g): %zu edges, not [0, 0.35]",
                h1, g1.size());
            CHECK(fe == 0, "nBins 1 geometric (firstHeight %g): floating-point"
                " exception %d", h1, fe);
            CHECK(!invalid([&]() { SPB b(g1, 1.0, 2); }), "one bin refused");
        }

        // Many graded bins: r^n must not overflow
        std::feclearexcept(FE_ALL_EXCEPT);
        const std::vector<double> gm = SPB::gradedEdges(0, 0.35, 1e-7, 3000);
        const int fe = std::fetestexcept(trapped);
        CHECK(fe == 0, "3000 graded bins: floating-point exception %d", fe);
        CHECK(gm.size() == 3001 && near(gm[1], 1e-7) && gm[3000] == 0.35,
            "3000 graded bins: ends");

        // Bad values are refused (std::invalid_argument)
        CHECK(invalid([]() { SPB::uniformEdges(0, 1, 0); }), "uniform n 0");
        CHECK(invalid([]() { SPB::uniformEdges(0, 1, -3); }), "uniform n -3");
        CHECK(invalid([]() { SPB::uniformEdges(1, 0, 4); }), "uniform y1 < y0");
        CHECK(invalid([]() { SPB::uniformEdges(0, 0, 4); }), "uniform y1 = y0");
        CHECK
        (
            invalid([]() { SPB::uniformEdges(0, INFINITY, 4); }),
            "uniform y1 inf"
        );
        CHECK(invalid([]() { SPB::gradedEdges(0, 1, 0.1, 0); }), "graded n 0");
        CHECK(invalid([]() { SPB::gradedEdges(0, 1, 0.1, -3); }), "graded n -3");
        CHECK(invalid([]() { SPB::gradedEdges(0, 1, 0, 4); }), "graded h1 0");
        CHECK(invalid([]() { SPB::gradedEdges(0, 1, -0.1, 4); }), "graded h1 < 0");
        CHECK(invalid([]() { SPB::gradedEdges(0, 1, 0.3, 4); }), "graded h1 n > L");
        CHECK(invalid([]() { SPB::gradedEdges(0, 1, NAN, 4); }), "graded h1 nan");
        CHECK(invalid([]() { SPB::gradedEdges(1, 0, 0.1, 4); }), "graded y1 < y0");
        CHECK
        (
            invalid([]() { SPB b(std::vector<double>{0, 0.2, 0.2, 1}, 1.0, 2); }),
            "edges not strictly increasing"
        );
        CHECK
        (
            invalid([]() { SPB b(std::vector<double>{0}, 1.0, 2); }),
            "a single edge"
        );
    });

    run("particleMomentsExact", [&]()
    {
        // Two bins [0,1), [1,2), area 0.5; two samples
        SPB s(SPB::uniformEdges(0, 2, 2), 0.5, 1);
        struct P { double y, m, u, v; };
        const std::vector<std::vector<P>> samples =
        {
            {{0.5, 2, 1, 0}, {0.2, 1, 3, 2}, {1.5, 1, 7, -1}},
            {{0.7, 2, -1, 4}, {1.9, 3, 5, 1}}
        };
        for (const auto& sm : samples)
        {
            s.countSample();
            for (const P& p : sm) s.particle(p.y, p.m, p.u, p.v);
        }
        const Res r = results(s);
        // Direct two-pass evaluation of eqs 19-21 for each bin
        for (int i = 0; i < 2; ++i)
        {
            std::vector<P> in;
            for (const auto& sm : samples) for (const P& p : sm)
                if (int(p.y) == i) in.push_back(p);
            double U = 0, V = 0, M = 0, MU = 0;
            for (const P& p : in) { U += p.u; V += p.v; M += p.m; MU += p.m*p.u; }
            U /= in.size(); V /= in.size();
            double uv = 0;
            for (const P& p : in) uv += (p.u - U)*(p.v - V);
            uv /= in.size();
            const double rho = M/(2*0.5*1.0);   // 2 samples, bin volume 0.5
            CHECK(near(r.bin(SPB::rCount, i).value, in.size()/2.0), "count %d", i);
            CHECK(near(r.bin(SPB::rRho, i).value, rho), "rho %d", i);
            CHECK(near(r.bin(SPB::rU, i).value, U), "u %d", i);
            CHECK(near(r.bin(SPB::rV, i).value, V), "v %d", i);
            CHECK(near(r.bin(SPB::rUVp, i).value, uv), "u'v' %d: %g vs %g",
                i, r.bin(SPB::rUVp, i).value, uv);
            CHECK(near(r.bin(SPB::rRxy, i).value, -rho*uv), "R_xy %d", i);
            CHECK(near(r.bin(SPB::rRmean, i).value, -rho*U*V), "R_mean %d", i);
            CHECK(near(r.bin(SPB::rFlux, i).value, MU/(2*0.5)), "q %d", i);
            CHECK(r.bin(SPB::rU, i).n == in.size(), "n %d", i);
        }
    });

    run("meanFlowFluxUniformMotion", [&]()
    {
        // Grains all moving with the same (u, v) != 0 (a uniform eroding or
        // settling sheet): no fluctuation, so R_xy = 0, and the whole
        // momentum flux is the mean-flow part R_mean = -rho_m u v, at the
        // bins and, interpolated, at the planes. Without R_mean the
        // any-state budget misses -rho_m u v at every plane.
        const double u = 2.5, v = 0.3, m = 1.5e-7, A = 2e-4;
        SPB s(SPB::uniformEdges(0, 3e-3, 3), A, 3);
        // 3 particles in bin 0, 3 in bin 1, none in bin 2; 6 samples in 3
        // batches, the same in each: batch values equal, SE 0
        for (int k = 0; k < 3; ++k)
        {
            s.setBatch(k);
            for (int n = 0; n < 2; ++n)
            {
                s.countSample();
                for (int j = 0; j < 3; ++j)
                {
                    s.particle(0.2e-3 + 0.3e-3*j, m, u, v);
                    s.particle(1.1e-3 + 0.4e-3*j, m, u, v);
                }
            }
        }
        const Res r = results(s);
        const double V = A*1e-3, rho = 3*m/V;   // per sample, per bin volume
        for (int i = 0; i < 2; ++i)
        {
            CHECK(near(r.bin(SPB::rRho, i).value, rho), "rho %d", i);
            CHECK(std::abs(r.bin(SPB::rRxy, i).value) <= 1e-12*rho*u*v,
                "R_xy %d = %g, expected 0", i, r.bin(SPB::rRxy, i).value);
            CHECK(near(r.bin(SPB::rRmean, i).value, -rho*u*v),
                "R_mean %d = %g, expected %g", i, r.bin(SPB::rRmean, i).value,
                -rho*u*v);
            CHECK(std::abs(r.bin(SPB::rRmean, i).stdErr) <= 1e-12*rho*u*v,
                "R_mean se %d = %g", i, r.bin(SPB::rRmean, i).stdErr);
            CHECK(r.bin(SPB::rRmean, i).n == 18, "R_mean n %d", i);
        }
        CHECK(r.bin(SPB::rRmean, 2).value == 0, "R_mean empty bin");
        // Planes: 0 (bin 0's value), 1 (between two full bins), 2 (halfway
        // between the centres 1.5 mm, full, and 2.5 mm, empty), 3 (bin 2's)
        const double Rm = -rho*u*v;
        const double expect[4] = {Rm, Rm, 0.5*Rm, 0};
        for (int k = 0; k < 4; ++k)
        {
            CHECK(near(r.edge(SPB::rRmeanEdge, k).value, expect[k]),
                "R_mean_h %d = %g, expected %g", k,
                r.edge(SPB::rRmeanEdge, k).value, expect[k]);
            CHECK(std::abs(r.edge(SPB::rRxyEdge, k).value) <= 1e-12*rho*u*v,
                "R_xy_h %d = %g", k, r.edge(SPB::rRxyEdge, k).value);
        }
        // The particle x-momentum flux -sum m u v/(S V) equals R_xy + R_mean
        const double direct = -(3*2*3*m*u*v)/(6*V);
        CHECK(near(r.bin(SPB::rRxy, 0).value + r.bin(SPB::rRmean, 0).value,
            direct), "R_xy + R_mean != -sum m u v/(S V)");
        CHECK(std::string(SPB::binResultName(SPB::rRmean)) == "R_mean"
           && std::string(SPB::edgeResultName(SPB::rRmeanEdge)) == "R_mean_h",
            "column names");
    });

    run("straddlingContactsExactAndSigns", [&]()
    {
        // Edges 0, 1, 2, 3; area 2; one sample
        SPB s(SPB::uniformEdges(0, 3, 3), 2.0, 1);
        s.countSample();
        // a below b, straddling h = 1 and h = 2; force on a (lower) by b
        s.pairContact(0.5, 2.5, 1.5, 2.0, -3.0);
        // same pair seen with a above: force on a is minus the above
        s.pairContact(2.5, 0.5, 1.5, -2.0, 3.0);
        // pair inside bin 0: straddles nothing
        s.pairContact(0.2, 0.8, 0.5, 5.0, 5.0);
        // wall contact: particle at 1.2, contact at 0, force on it (1, 4)
        s.wallContact(1.2, 0.0, 1.0, 4.0);
        const Res r = results(s);
        // h = 1, 2: two copies of upper-on-lower (2, -3) -> sigma_xy 4/2,
        // sigma_yy = +6/2; the wall adds -1 and +4 at h = 0 and h = 1
        CHECK(near(r.edge(SPB::rSxy, 0).value, -1.0/2), "sxy0 %g", r.edge(SPB::rSxy, 0).value);
        CHECK(near(r.edge(SPB::rSyy, 0).value, 4.0/2), "syy0 %g", r.edge(SPB::rSyy, 0).value);
        CHECK(near(r.edge(SPB::rSxy, 1).value, (4.0 - 1)/2), "sxy1 %g", r.edge(SPB::rSxy, 1).value);
        CHECK(near(r.edge(SPB::rSyy, 1).value, (6.0 + 4)/2), "syy1 %g", r.edge(SPB::rSyy, 1).value);
        CHECK(near(r.edge(SPB::rSxy, 2).value, 4.0/2), "sxy2");
        CHECK(near(r.edge(SPB::rSyy, 2).value, 6.0/2), "syy2");
        CHECK(near(r.edge(SPB::rSxy, 3).value, 0), "sxy3");
        CHECK(near(r.edge(SPB::rNstraddle, 0).value, 1)
           && near(r.edge(SPB::rNstraddle, 1).value, 3)
           && near(r.edge(SPB::rNstraddle, 2).value, 2), "nStraddle");
        CHECK(near(r.bin(SPB::rPairs, 0).value, 1) && near(r.bin(SPB::rPairs, 1).value, 2)
           && near(r.bin(SPB::rWall, 0).value, 1), "pairs per bin");
    });

    run("batchMeansStandardError", [&]()
    {
        // Batch values 1 and 3 of a per-sample quantity: SE = |3-1|/2
        SPB s(SPB::uniformEdges(0, 1, 1), 1.0, 2);
        s.setBatch(0); s.countSample(); s.pairContact(0.2, 0.8, 0.5, 0, 0);
        s.setBatch(1); s.countSample();
        s.pairContact(0.2, 0.8, 0.5, 0, 0); s.pairContact(0.2, 0.8, 0.5, 0, 0);
        s.pairContact(0.2, 0.8, 0.5, 0, 0);
        const Res r = results(s);
        CHECK(near(r.bin(SPB::rPairs, 0).value, 2), "mean %g", r.bin(SPB::rPairs, 0).value);
        CHECK(near(r.bin(SPB::rPairs, 0).stdErr, 1), "se %g", r.bin(SPB::rPairs, 0).stdErr);
        // Gas: tau sums per batch 2 and 4 (one gas step each), area 1
        s.setBatch(0); s.countGas(0.0); s.edgeSum(SPB::eTau, 0) += 2;
        s.momentumAbove(std::vector<double>(2, 0.0), true);
        s.countGas(1.0); s.momentumAbove(std::vector<double>(2, 1.0), false);
        const Res r2 = results(s);
        // batch 0 has two gas steps: tau mean over 2 steps -> 1
        CHECK(near(r2.edge(SPB::rTau, 0).value, 1), "tau %g", r2.edge(SPB::rTau, 0).value);
        CHECK(near(r2.edge(SPB::rStorage, 0).value, 1), "dPdt %g", r2.edge(SPB::rStorage, 0).value);
    });

    run("gasMeansWeightedByStep", [&]()
    {
        // Two gas samples of tau 2 Pa (step 1) and 6 Pa (a step three
        // times as long, weight 3), area 1: the time mean is
        // (2*1 + 6*3)/4 = 5 Pa (the plain mean of the samples would be 4);
        // the fluid fraction 1 in both stays 1; the sample count stays 2
        SPB s(SPB::uniformEdges(0, 1, 1), 1.0, 1);
        s.setBatch(0);
        s.countGas(0.0, 1); s.edgeSum(SPB::eTau, 0) += 1*2.0;
        s.binSum(SPB::bAlpha, 0) += 1*1.0*s.binVolume(0);
        s.countGas(1.0, 3); s.edgeSum(SPB::eTau, 0) += 3*6.0;
        s.binSum(SPB::bAlpha, 0) += 3*1.0*s.binVolume(0);
        const Res r = results(s);
        CHECK(near(r.edge(SPB::rTau, 0).value, 5), "tau %g", r.edge(SPB::rTau, 0).value);
        CHECK(near(r.bin(SPB::rAlpha, 0).value, 1), "alpha %g", r.bin(SPB::rAlpha, 0).value);
        CHECK(near(r.edge(SPB::rTau, 0).n, 2), "n %g", r.edge(SPB::rTau, 0).n);
    });

    run("staticColumnCollisionStressEqualsWeight", [&]()
    {
        // Three grains on the wall (MercuryCG's self-test): sigma_yy at
        // each plane = weight above it / area, sigma_xy = 0
        Settings<2> st; st.dt = 2e-6; st.skin = 0.1e-3; st.g = v2(0, -9.81);
        Engine<2> e(st, law(), law());
        const int sp = e.addSpecies(d0, rho0);
        e.addWall(v2(0, 0), v2(0, 1), "bottom");
        for (int i = 0; i < 3; ++i)
            e.add(i + 1, sp, v2(0, 0.5*d0 + i*1.01*d0 + 1e-6), v2(0, 0), 0);
        // planes: below the first centre, between centres, above the top
        const std::vector<double> edges = {0, 0.1e-3, 0.4e-3, 0.7e-3, 1.0e-3, 1.2e-3};
        SPB s(edges, d0*d0, 1);
        const std::vector<double> W = settleAndSample(e, s, 200000, 10);
        const Res r = results(s);
        for (int k = 0; k < s.nEdges(); ++k)
        {
            CHECK(std::abs(r.edge(SPB::rSyy, k).value - W[k]) <= 1e-6*W[0],
                "h %g: sigma_yy %.9g vs weight %.9g", edges[k],
                r.edge(SPB::rSyy, k).value, W[k]);
            CHECK(std::abs(r.edge(SPB::rSxy, k).value) <= 1e-9*W[0], "sxy %g",
                r.edge(SPB::rSxy, k).value);
        }
        std::printf("  column: sigma_yy(0) = %.6g Pa, weight/area = %.6g Pa\n",
            r.edge(SPB::rSyy, 0).value, W[0]);
    });

    run("staticPeriodicBedCollisionStressEqualsWeight", [&]()
    {
        // 48 grains dropped from a jittered lattice into a periodic box
        // (12 d wide) on a wall, settled: sigma_yy at every plane equals
        // the weight above it per area (Lx * d)
        const double Lx = 12*d0;
        Settings<2> st; st.dt = 2e-6; st.skin = 0.1e-3; st.g = v2(0, -9.81);
        st.periodic[0] = true; st.lo = v2(0, 0); st.hi = v2(Lx, 0);
        Engine<2> e(st, law(), law());
        const int sp = e.addSpecies(d0, rho0);
        e.addWall(v2(0, 0), v2(0, 1), "bottom");
        int id = 1;
        for (int row = 0; row < 4; ++row)
            for (int c = 0; c < 12; ++c)
            {
                const double x = (c + 0.5 + 0.25*(row % 2) + 0.03*((c*7 + row*3) % 5 - 2))*d0;
                e.add(id++, sp, v2(x, (0.6 + 1.15*row)*d0), v2(0, 0), 0);
            }
        SPB s(SPB::uniformEdges(0, 6*d0, 24), Lx*d0, 1);
        const std::vector<double> W = settleAndSample(e, s, 150000, 50);
        const Res r = results(s);
        double vmax = 0;
        for (int i = 0; i < e.nLocal(); ++i) vmax = std::max(vmax, mag(e.v(i)));
        double worst = 0;
        for (int k = 0; k < s.nEdges(); ++k)
        {
            worst = std::max(worst, std::abs(r.edge(SPB::rSyy, k).value - W[k]));
        }
        CHECK(worst <= 1e-4*W[0], "max |sigma_yy - weight| %g Pa of %g Pa (vmax %g)",
            worst, W[0], vmax);
        // the bins' own weight above (from the sampled masses) is the same
        s.setGravity(9.81);
        const Res rw = results(s);
        double worstW = 0;
        for (int k = 0; k < s.nEdges(); ++k)
        {
            worstW = std::max(worstW, std::abs(rw.edge(SPB::rWabove, k).value - W[k]));
        }
        CHECK(worstW <= 1e-3*W[0], "W_above off the weight above by %g Pa", worstW);
        std::printf("  periodic bed: weight/area at h=0 %.6g Pa, max deviation %.3g Pa, "
            "vmax %.3g m/s\n", W[0], worst, vmax);
    });

    run("crossingsCarryTheirMomentum", [&]()
    {
        // Edges 0, 1, 2, 3 (area 2); one grain (m 3) watched for 4 s: up
        // from y 0.5 to 2.5 with (u, v) = (5, 2) (crosses edges 1 and 2),
        // down to 1.5 with (7, -1) (crosses 2), to -0.5 with (4, -3)
        // (crosses 1 and 0)
        SPB s(SPB::uniformEdges(0, 3, 3), 2.0, 1);
        CHECK(s.side(-1) == 0 && s.side(0) == 1 && s.side(0.5) == 1
           && s.side(2.99) == 3 && s.side(3) == 4 && s.side(7) == 4,
            "side()");
        const double m = 3;
        int k = s.side(0.5);
        auto moveTo = [&](double y, double u, double v)
        {
            const int k1 = s.side(y);
            s.crossing(k, k1, m, u, v);
            k = k1;
        };
        moveTo(2.5, 5, 2);
        moveTo(1.5, 7, -1);
        moveTo(-0.5, 4, -3);
        s.countCrossingTime(4);
        const Res r = results(s);
        // K_xy: m u down minus m u up; K_yy: m v up minus m v down; / (A T)
        const double Kx[4] = {m*4, m*4 - m*5, m*7 - m*5, 0};
        const double Ky[4] = {m*3, m*2 + m*3, m*2 + m*1, 0};
        for (int e = 0; e < 4; ++e)
        {
            CHECK(near(r.edge(SPB::rKxy, e).value, Kx[e]/8),
                "K_xy(%d) = %g, expected %g", e, r.edge(SPB::rKxy, e).value,
                Kx[e]/8);
            CHECK(near(r.edge(SPB::rKyy, e).value, Ky[e]/8),
                "K_yy(%d) = %g, expected %g", e, r.edge(SPB::rKyy, e).value,
                Ky[e]/8);
        }
        // Nothing watched: no flux (not zero)
        SPB none(SPB::uniformEdges(0, 3, 3), 2.0, 1);
        const Res r0 = results(none);
        CHECK(!std::isfinite(r0.edge(SPB::rKxy, 1).value)
           && !std::isfinite(r0.edge(SPB::rPlane, 1).value),
            "no crossing time: K_xy %g, plane %g", r0.edge(SPB::rKxy, 1).value,
            r0.edge(SPB::rPlane, 1).value);
    });

    run("dragAcrossPlanesInsideCells", [&]()
    {
        // Edges 0 .. 4 (area 1); a cell [0.5, 2.5] with two grains, at
        // 0.75 (f = (4, 1)) and 2.25 (f = (2, 3)); the cell's gas gets
        // -(6, 4) spread over it by volume
        SPB s(SPB::uniformEdges(0, 4, 4), 1.0, 1);
        s.setGravity(9.81);
        s.countGas(0);
        s.drag(0.75, 0.5, 2.5, 4, 1);
        s.drag(2.25, 0.5, 2.5, 2, 3);
        const Res r = results(s);
        // plane h: region above gains sum f [y >= h] - phi(h) sum f,
        // phi(1) = 0.75, phi(2) = 0.25; planes 0, 3, 4 outside the cell
        const double D[5] = {0, 2 - 0.75*6, 2 - 0.25*6, 0, 0};
        const double Fy[5] = {4, 3, 3, 0, 0};
        for (int e = 0; e < 5; ++e)
        {
            CHECK(near(r.edge(SPB::rDx, e).value, D[e]), "D_x(%d) = %g,"
                " expected %g", e, r.edge(SPB::rDx, e).value, D[e]);
            CHECK(near(r.edge(SPB::rFyAbove, e).value, Fy[e]),
                "Fy_above(%d) = %g, expected %g", e,
                r.edge(SPB::rFyAbove, e).value, Fy[e]);
        }
        // A grain outside its cell (moved during the gas step): the whole
        // force crosses the planes between
        SPB o(SPB::uniformEdges(0, 4, 4), 1.0, 1);
        o.countGas(0);
        o.drag(3.5, 0.5, 1.5, 1, 0);
        const Res ro = results(o);
        const double Do[5] = {0, 1 - 0.5, 1, 1, 0};
        for (int e = 0; e < 5; ++e)
        {
            CHECK(near(ro.edge(SPB::rDx, e).value, Do[e]), "outside: D_x(%d)"
                " = %g, expected %g", e, ro.edge(SPB::rDx, e).value, Do[e]);
        }
    });

    run("planeBudgetExactInAnAgitatedBed", [&]()
    {
        // 48 grains thrown about in a periodic box on a wall (no gas): at
        // every plane, through the rows too, the particle momentum above h
        // changes by the collision stress, the grains' crossings and the
        // weight alone; checked at 97 planes (0.0625 d apart), every step
        // sampled:  sigma_xy + K_xy + dPx/dt = 0,
        //           sigma_yy + K_yy - W_above = dPy/dt
        const double Lx = 12*d0, g = 9.81;
        Settings<2> st; st.dt = 2e-6; st.skin = 0.1e-3; st.g = v2(0, -g);
        st.periodic[0] = true; st.lo = v2(0, 0); st.hi = v2(Lx, 0);
        Engine<2> e(st, law(), law());
        const int sp = e.addSpecies(d0, rho0);
        e.addWall(v2(0, 0), v2(0, 1), "bottom");
        int id = 1;
        unsigned long z = 99;
        auto rnd = [&z]()
        {
            z = z*6364136223846793005UL + 1442695040888963407UL;
            return double(z >> 11)/9007199254740992.0 - 0.5;
        };
        for (int row = 0; row < 4; ++row)
            for (int c = 0; c < 12; ++c)
            {
                const double x = (c + 0.5 + 0.25*(row % 2) + 0.06*rnd())*d0;
                e.add(id++, sp, v2(x, (0.6 + 1.15*row)*d0),
                    v2(0.3*rnd(), 0.3*rnd()), 0);
            }
        for (int n = 0; n < 2000; ++n) e.step();

        const std::vector<double> edges = SPB::uniformEdges(0, 6*d0, 96);
        SPB s(edges, Lx*d0, 1);
        s.setGravity(g);
        auto above = [&](std::vector<double>& Px, std::vector<double>& Py)
        {
            Px.assign(edges.size(), 0); Py.assign(edges.size(), 0);
            for (int i = 0; i < e.nLocal(); ++i)
                for (std::size_t k = 0; k < edges.size(); ++k)
                    if (e.x(i)[1] >= edges[k])
                    {
                        Px[k] += e.mass(i)*e.v(i)[0];
                        Py[k] += e.mass(i)*e.v(i)[1];
                    }
        };
        std::vector<double> Px0, Py0, Px1, Py1;
        above(Px0, Py0);
        Forward fw; fw.bins = &s;
        std::vector<int> side(e.nLocal());
        for (int i = 0; i < e.nLocal(); ++i) side[i] = s.side(e.x(i)[1]);
        const int nSteps = 20000;
        long nCross = 0;
        double vmax = 0;
        for (int n = 0; n < nSteps; ++n)
        {
            s.countSample();
            for (int i = 0; i < e.nLocal(); ++i)
                s.particle(e.x(i)[1], e.mass(i), e.v(i)[0], e.v(i)[1]);
            e.setSampler(&fw);
            e.step(true);
            e.setSampler(nullptr);
            for (int i = 0; i < e.nLocal(); ++i)
            {
                const int k1 = s.side(e.x(i)[1]);
                if (k1 != side[i])
                {
                    nCross += std::abs(k1 - side[i]);
                    s.crossing(side[i], k1, e.mass(i), e.v(i)[0], e.v(i)[1]);
                    side[i] = k1;
                }
                vmax = std::max(vmax, mag(e.v(i)));
            }
            s.countCrossingTime(st.dt);
        }
        above(Px1, Py1);
        const Res r = results(s);
        const double T = nSteps*st.dt, A = Lx*d0;
        const double W0 = r.edge(SPB::rWabove, 0).value;
        double worstX = 0, worstY = 0, worstSyy = 0, Kyy = 0;
        for (std::size_t k = 0; k < edges.size(); ++k)
        {
            const double dPx = (Px1[k] - Px0[k])/(T*A);
            const double dPy = (Py1[k] - Py0[k])/(T*A);
            const double x = r.edge(SPB::rSxy, k).value
              + r.edge(SPB::rKxy, k).value + dPx;
            const double y = r.edge(SPB::rSyy, k).value
              + r.edge(SPB::rKyy, k).value - r.edge(SPB::rWabove, k).value
              - dPy;
            worstX = std::max(worstX, std::abs(x));
            worstY = std::max(worstY, std::abs(y));
            worstSyy = std::max(worstSyy, std::abs(r.edge(SPB::rSyy, k).value
              - r.edge(SPB::rWabove, k).value));
            Kyy = std::max(Kyy, r.edge(SPB::rKyy, k).value);
        }
        CHECK(nCross > 1000, "only %ld crossings: the bed is not agitated", nCross);
        CHECK(worstX <= 1e-9*W0, "x budget off by %g Pa (weight %g Pa)", worstX, W0);
        CHECK(worstY <= 1e-9*W0, "y budget off by %g Pa (weight %g Pa)", worstY, W0);
        // ... and without the crossings it is not: sigma_yy alone misses
        CHECK(worstSyy > 1e-3*W0, "sigma_yy = W_above without K_yy (%g Pa):"
            " the test has no power", worstSyy);
        std::printf("  agitated bed: %ld crossings, vmax %.3g m/s, weight/area"
            " %.5g Pa; budget off by %.2g (x), %.2g (y) Pa; sigma_yy alone off"
            " by up to %.3g Pa, K_yy up to %.3g Pa\n", nCross, vmax, W0, worstX,
            worstY, worstSyy, Kyy);
    });

    return aeolianTest::summary();
}
