/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE).

Application
    aeolianDEMBench

Description
    The settling-bed benchmark with the project's DEM engine alone:
        aeolianDEMBench lattice.txt <steps> [final.txt] [skin/d] [law]
    2D (lattice '# id x y d rho'): x periodic over [0, 0.15) m; 3D (lattice
    '# id x y z d rho  (periods Lx Lz)'): x and z periodic; wall at y = 0,
    gravity, dt 2e-6 s; law 'hooke' (default): the paper's contact law
    (k 1500 N/m, eta 0.002 N s/m, mu 0.4); 'hertz': Hertz-Mindlin with
    Young's modulus 5e7 Pa, Poisson's ratio 0.3, restitution 0.6, mu 0.4
    (law.hertz.liggghts).
    Prints 'key value' lines; writes the final state in the lattice's
    columns with the velocities (vx vy, or vx vy vz).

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

namespace
{

struct P { long id; double x[3]; double d, rho; };

template<int D>
int bench
(
    const std::vector<P>& ps, const double L[3], const long steps,
    const double skinOverD, const Material& m, const char* finalPath,
    const bool exact
)
{
    const double d = ps[0].d;
    const int axes[2] = {0, 2};     // the periodic directions

    Settings<D> s;
    s.dt = 2e-6;
    s.exactTangential = exact;
    s.skin = skinOverD*d;
    s.g = Vec<D>::zero();
    s.g[1] = -9.81;
    s.lo = Vec<D>::zero();
    s.hi = Vec<D>::zero();
    s.hi[1] = 1;
    for (int a = 0; a < D - 1; ++a)
    {
        s.periodic[axes[a]] = true;
        s.hi[axes[a]] = L[axes[a]];
    }

    Engine<D> e(s, m, m);
    std::vector<int> spIds;
    std::vector<std::pair<double, double>> spKeys;
    Vec<D> n0 = Vec<D>::zero();
    n0[1] = 1;
    e.addWall(Vec<D>::zero(), n0, "bottom");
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
        Vec<D> x;
        for (int k = 0; k < D; ++k) x[k] = p.x[k];
        e.add(p.id, sp, x, Vec<D>::zero(), typename Engine<D>::Spin());
    }
    e.checkTimeStep();

    const auto t0 = std::chrono::steady_clock::now();
    for (long n = 0; n < steps; ++n) e.step();
    const auto t1 = std::chrono::steady_clock::now();
    const double wall = std::chrono::duration<double>(t1 - t0).count();

    // Physics summary (bench/settlingBed/analyse.py recomputes it from the
    // final file with the same code as for the peer)
    auto wrapped = [&](int i, int k)
    {
        double x = std::fmod(e.x(i)[k], L[k]);
        return x < 0 ? x + L[k] : x;
    };
    double vmax = 0;
    const int ncol = int(std::lround(L[0]/(2*d)));
    const int ncolz = D == 3 ? int(std::lround(L[2]/(2*d))) : 1;
    std::vector<double> top(ncol*ncolz, 0);
    for (int i = 0; i < e.nLocal(); ++i)
    {
        vmax = std::max(vmax, mag(e.v(i)));
        int c = std::min(ncol - 1, int(wrapped(i, 0)/L[0]*ncol));
        if (D == 3) c = c*ncolz + std::min(ncolz - 1, int(wrapped(i, 2)/L[2]*ncolz));
        top[c] = std::max(top[c], e.x(i)[1] + e.radius(i));
    }
    double surf = 0;
    for (double t : top) surf += t;
    surf /= top.size();

    const double N = e.nLocal();
    std::printf("engine aeolianDEM\n");
    std::printf("dimensions %d\n", D);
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

    if (finalPath)
    {
        std::ofstream os(finalPath);
        os.precision(12);
        os << (D == 2 ? "# id x y d rho vx vy\n" : "# id x y z d rho vx vy vz\n");
        for (int i = 0; i < e.nLocal(); ++i)
        {
            os << e.id(i) << ' ' << wrapped(i, 0) << ' ' << e.x(i)[1];
            if (D == 3) os << ' ' << wrapped(i, 2);
            os  << ' ' << 2*e.radius(i) << ' '
                << e.species()[e.speciesOf(i)].rho;
            for (int k = 0; k < D; ++k) os << ' ' << e.v(i)[k];
            os << '\n';
        }
    }
    return 0;
}

} // End anonymous namespace


int main(int argc, char* argv[])
{
    if (argc < 3)
    {
        std::fprintf(stderr,
            "usage: %s lattice.txt steps [final.txt] [skin/d] [hooke|hertz]"
            " [explicit|exact]\n",
            argv[0]);
        return 2;
    }
    const long steps = std::atol(argv[2]);
    const double skinOverD = argc > 4 ? std::atof(argv[4]) : 0.3;

    std::vector<P> ps;
    int dim = 2;
    double L[3] = {0.15, 1, 0};
    {
        std::ifstream is(argv[1]);
        if (!is) { std::fprintf(stderr, "cannot read %s\n", argv[1]); return 2; }
        std::string line;
        while (std::getline(is, line))
        {
            if (line.empty()) continue;
            if (line[0] == '#')
            {
                // '# id x y z d rho  (periods Lx Lz)': 3D
                const std::size_t k = line.find("(periods");
                if (line.find(" z ") != std::string::npos && k != std::string::npos)
                {
                    dim = 3;
                    std::istringstream ls(line.substr(k + 8));
                    ls >> L[0] >> L[2];
                }
                continue;
            }
            std::istringstream ls(line);
            P p;
            p.x[2] = 0;
            ls >> p.id >> p.x[0] >> p.x[1];
            if (dim == 3) ls >> p.x[2];
            if (ls >> p.d >> p.rho) ps.push_back(p);
        }
    }
    if (ps.empty()) { std::fprintf(stderr, "no particles\n"); return 2; }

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
    const char* finalPath = argc > 3 ? argv[3] : nullptr;
    const std::string ts = argc > 6 ? argv[6] : "explicit";
    if (ts != "explicit" && ts != "exact")
    {
        std::fprintf(stderr, "unknown tangential scheme '%s' (explicit or exact)\n",
            ts.c_str());
        return 2;
    }
    const bool exact = ts == "exact";
    return dim == 3
        ? bench<3>(ps, L, steps, skinOverD, m, finalPath, exact)
        : bench<2>(ps, L, steps, skinOverD, m, finalPath, exact);
}

// ************************************************************************* //
