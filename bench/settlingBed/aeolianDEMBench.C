/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE).

Application
    aeolianDEMBench

Description
    The settling-bed benchmark with the project's DEM engine alone:
        aeolianDEMBench lattice.txt <steps> [final.txt] [skin/d] [law]
    2D, x periodic over [0, 0.15) m, wall at y = 0, gravity, dt 2e-6 s;
    law 'hooke' (default): the paper's contact law (k 1500 N/m, eta 0.002
    N s/m, mu 0.4); 'hertz': Hertz-Mindlin with Young's modulus 5e7 Pa,
    Poisson's ratio 0.3, restitution 0.6, mu 0.4 (in.hertz.liggghts).
    Prints 'key value' lines; writes the final state as '# id x y d rho vx vy'.

\*---------------------------------------------------------------------------*/

#include "demEngine.H"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <algorithm>

using namespace aeolian::dem;

int main(int argc, char* argv[])
{
    if (argc < 3)
    {
        std::fprintf(stderr,
            "usage: %s lattice.txt steps [final.txt] [skin/d] [hooke|hertz]\n",
            argv[0]);
        return 2;
    }
    const long steps = std::atol(argv[2]);
    const double skinOverD = argc > 4 ? std::atof(argv[4]) : 0.3;

    struct P { long id; double x, y, d, rho; };
    std::vector<P> ps;
    {
        std::ifstream is(argv[1]);
        if (!is) { std::fprintf(stderr, "cannot read %s\n", argv[1]); return 2; }
        std::string line;
        while (std::getline(is, line))
        {
            if (line.empty() || line[0] == '#') continue;
            std::istringstream ls(line);
            P p;
            if (ls >> p.id >> p.x >> p.y >> p.d >> p.rho) ps.push_back(p);
        }
    }
    if (ps.empty()) { std::fprintf(stderr, "no particles\n"); return 2; }

    const double L = 0.15;
    const double d = ps[0].d;

    Settings<2> s;
    s.dt = 2e-6;
    s.skin = skinOverD*d;
    s.g[0] = 0; s.g[1] = -9.81;
    s.periodic[0] = true;
    s.lo[0] = 0; s.hi[0] = L;
    s.lo[1] = 0; s.hi[1] = 1;

    Material m;   // the paper's law (defaults)
    const std::string law = argc > 5 ? argv[5] : "hooke";
    if (law == "hertz")
    {
        m.law = ContactLaw::hertzMindlin;
        m.youngsModulus = 5e7;
        m.poissonsRatio = 0.3;
        m.restitution = 0.6;
        m.mu = 0.4;
        m.impactVelocity = 1;
    }
    else if (law != "hooke")
    {
        std::fprintf(stderr, "unknown law '%s' (hooke or hertz)\n", law.c_str());
        return 2;
    }
    Engine<2> e(s, m, m);
    std::vector<int> spIds;
    std::vector<std::pair<double, double>> spKeys;
    Vec<2> p0 = Vec<2>::zero(), n0 = Vec<2>::zero();
    n0[1] = 1;
    e.addWall(p0, n0, "bottom");
    for (const P& p : ps)
    {
        int sp = -1;
        for (std::size_t k = 0; k < spKeys.size(); ++k)
        {
            if (spKeys[k].first == p.d && spKeys[k].second == p.rho) sp = spIds[k];
        }
        if (sp < 0)
        {
            sp = e.addSpecies(p.d, p.rho);
            spIds.push_back(sp);
            spKeys.push_back(std::make_pair(p.d, p.rho));
        }
        Vec<2> x; x[0] = p.x; x[1] = p.y;
        e.add(p.id, sp, x, Vec<2>::zero(), 0.0);
    }
    e.checkTimeStep();

    const auto t0 = std::chrono::steady_clock::now();
    for (long n = 0; n < steps; ++n) e.step();
    const auto t1 = std::chrono::steady_clock::now();
    const double wall = std::chrono::duration<double>(t1 - t0).count();

    // Physics summary (bench/settlingBed/analyse.py recomputes it from the
    // final file with the same code as for the peer)
    double vmax = 0;
    const int ncol = int(std::lround(L/(2*d)));
    std::vector<double> top(ncol, 0);
    for (int i = 0; i < e.nLocal(); ++i)
    {
        vmax = std::max(vmax, mag(e.v(i)));
        double x = std::fmod(e.x(i)[0], L);
        if (x < 0) x += L;
        const int c = std::min(ncol - 1, int(x/L*ncol));
        top[c] = std::max(top[c], e.x(i)[1] + e.radius(i));
    }
    double surf = 0;
    for (double t : top) surf += t;
    surf /= ncol;

    const double N = e.nLocal();
    std::printf("engine aeolianDEM\n");
    std::printf("n %d\n", e.nLocal());
    std::printf("steps %ld\n", steps);
    std::printf("wall_s %.4f\n", wall);
    std::printf("ns_per_particle_step %.2f\n", 1e9*wall/(N*steps));
    std::printf("max_speed %.4g\n", vmax);
    std::printf("bed_surface_mm %.4f\n", 1e3*surf);
    std::printf("contacts_per_particle %.4f\n", double(e.stats().nContacts)/N);
    std::printf("coordination %.4f\n", 2.0*double(e.stats().nContacts)/N);
    std::printf("max_overlap_over_d %.4g\n", e.stats().maxOverlapRatio);
    std::printf("neighbour_builds %ld\n", e.stats().nRebuilds);
    std::printf("pair_candidates %ld\n", e.nPairCandidates());

    if (argc > 3)
    {
        std::ofstream os(argv[3]);
        os.precision(12);
        os << "# id x y d rho vx vy\n";
        for (int i = 0; i < e.nLocal(); ++i)
        {
            double x = std::fmod(e.x(i)[0], L);
            if (x < 0) x += L;
            os << e.id(i) << ' ' << x << ' ' << e.x(i)[1] << ' '
               << 2*e.radius(i) << ' ' << e.species()[e.speciesOf(i)].rho
               << ' ' << e.v(i)[0] << ' ' << e.v(i)[1] << '\n';
        }
    }
    return 0;
}
