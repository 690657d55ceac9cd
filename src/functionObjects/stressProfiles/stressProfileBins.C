/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.
\*---------------------------------------------------------------------------*/

#include "stressProfileBins.H"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace aeolian
{

StressProfileBins::StressProfileBins
(
    const std::vector<double>& edges, double area, int nBatches
)
:
    edges_(edges),
    area_(area),
    nBatches_(std::max(1, nBatches)),
    batch_(0),
    bin_(std::size_t(nBatches_)*nBinSums*std::max<int>(0, int(edges.size()) - 1), 0.0),
    edge_(std::size_t(nBatches_)*nEdgeSums*edges.size(), 0.0),
    nS_(nBatches_, 0.0),
    nG_(nBatches_, 0.0),
    wG_(nBatches_, 0.0),
    tFirst_(nBatches_, 0.0),
    tLast_(nBatches_, 0.0),
    tK_(nBatches_, 0.0),
    base_(nBatches_, 0.0)
{
    if (edges_.size() < 2)
    {
        throw std::invalid_argument("StressProfileBins: need >= 2 edges");
    }
    for (std::size_t i = 1; i < edges_.size(); ++i)
    {
        if (!(edges_[i] > edges_[i-1]))
        {
            throw std::invalid_argument
            (
                "StressProfileBins: edges must increase strictly"
            );
        }
    }
    if (!(area_ > 0))
    {
        throw std::invalid_argument("StressProfileBins: area must be > 0");
    }

    const double y0 = edges_.front(), L = edges_.back() - y0;
    double hMin = L;
    for (std::size_t i = 1; i < edges_.size(); ++i)
    {
        hMin = std::min(hMin, edges_[i] - edges_[i-1]);
    }
    const double m =
        std::min(std::max(std::ceil(L/hMin), 1.0), double(1 << 16));
    lookup_.resize(std::size_t(m));
    lookupInvH_ = m/L;
    int i = 0;
    for (std::size_t c = 0; c < lookup_.size(); ++c)
    {
        // (the bin of the cell's lower end, one lower for the rounding of
        // bin()'s cell index; bin() corrects it against the edges)
        const double y = y0 + double(c)/lookupInvH_;
        while (i + 2 < int(edges_.size()) && y >= edges_[i+1]) ++i;
        lookup_[c] = std::max(i - 1, 0);
    }
}


std::vector<double> StressProfileBins::uniformEdges
(
    double y0, double y1, int n
)
{
    if (n < 1 || !std::isfinite(y0) || !std::isfinite(y1) || !(y1 > y0))
    {
        throw std::invalid_argument
        (
            "StressProfileBins: uniform bins need n >= 1 and finite"
            " y0 < y1"
        );
    }
    std::vector<double> e(n + 1);
    for (int i = 0; i <= n; ++i) e[i] = y0 + (y1 - y0)*double(i)/n;
    e[n] = y1;
    return e;
}


std::vector<double> StressProfileBins::gradedEdges
(
    double y0, double y1, double h1, int n
)
{
    // Geometric growth r with h1 (r^n - 1)/(r - 1) = y1 - y0 (bisection)
    const double L = y1 - y0;
    if
    (
        !std::isfinite(y0) || !std::isfinite(y1) || !(L > 0)
     || !(h1 > 0) || n < 1 || h1*n > L
    )
    {
        throw std::invalid_argument
        (
            "StressProfileBins: graded bins need finite y0 < y1, n >= 1"
            " and 0 < firstHeight*n <= y1-y0"
        );
    }
    // One bin: the whole range (the series has the one term y1 - y0;
    // the growth ratio is arbitrary and the bisection below would not end)
    if (n == 1) return std::vector<double>{y0, y1};
    double lo = 1, hi = 2;
    auto len = [&](double r)
    {
        if (std::abs(r - 1) < 1e-12) return h1*n;
        // (r^n would overflow: longer than any range)
        if (n*std::log(r) > 700) return std::numeric_limits<double>::max();
        return h1*(std::pow(r, n) - 1)/(r - 1);
    };
    while (len(hi) < L) hi *= 2;
    for (int it = 0; it < 200; ++it)
    {
        const double mid = 0.5*(lo + hi);
        (len(mid) < L ? lo : hi) = mid;
    }
    const double r = 0.5*(lo + hi);
    std::vector<double> e(n + 1);
    e[0] = y0;
    double h = h1;
    for (int i = 1; i <= n; ++i) { e[i] = e[i-1] + h; h *= r; }
    e[n] = y1;
    return e;
}


void StressProfileBins::setBatch(int k)
{
    batch_ = std::min(std::max(k, 0), nBatches_ - 1);
}


void StressProfileBins::pairContact
(
    double ya, double yb, double yc, double Fx, double Fy, double w
)
{
    const int ic = bin(yc);
    if (ic >= 0) B(batch_, bPairs, ic) += w;

    if (ya == yb) return;
    // Force of the upper body on the lower one: F is on a
    const double lo = std::min(ya, yb), hi = std::max(ya, yb);
    const double s = (ya < yb) ? 1.0 : -1.0;
    const double fx = s*Fx, fy = s*Fy;

    // Edges strictly inside (lo, hi): from the first above lo
    const int b = bin(lo);
    const int e0 = b >= 0 ? b + 1 : (lo < edges_.front() ? 0 : nEdges());
    for (int e = e0; e < nEdges() && edges_[e] < hi; ++e)
    {
        E(batch_, eSx, e) += w*fx;
        E(batch_, eSy, e) -= w*fy;
        E(batch_, eNs, e) += w;
    }
}


void StressProfileBins::wallContact
(
    double ya, double yc, double Fx, double Fy, double w
)
{
    const int ic = bin(yc);
    if (ic >= 0) B(batch_, bWall, ic) += w;

    // The wall is the lower body: the particle (upper) gets F from it, so
    // the upper-on-lower force is -F, at every plane below the centre
    for (int e = 0; e < nEdges() && edges_[e] < ya; ++e)
    {
        E(batch_, eSx, e) -= w*Fx;
        E(batch_, eSy, e) += w*Fy;
        E(batch_, eNs, e) += w;
    }
}


void StressProfileBins::drag
(
    double y, double lo, double hi, double fx, double fy, double w
)
{
    // (the first edge above min(y, lo): the number of edges at or below
    // it, its side)
    const double a = std::min(y, lo);
    const int k0 = int
    (
        std::upper_bound(edges_.begin(), edges_.end(), a) - edges_.begin()
    );
    dragOnSides(k0, side(y), y, lo, hi, fx, fy, w);
}


void StressProfileBins::dragOnSides
(
    int k0, int sd, double y, double lo, double hi, double fx, double fy,
    double w
)
{
    // Plane h: the grain (above h when y >= h, as side() and the bins
    // count it) gets f from the gas of its cell, which gets -f spread by
    // volume, the fraction phi(h) of it above h; the region above h gains
    // f (H(y - h) - phi(h)) from the region below: zero for h at or below
    // both y and the cell's lower face, and for h above both y and the
    // cell's upper face
    const double b = std::max(y, hi);
    for (int k = k0; k < nEdges() && edges_[k] <= b; ++k)
    {
        const double h = edges_[k];
        const double phi =
            h <= lo ? 1 : (h >= hi ? 0 : (hi - h)/(hi - lo));
        const double H = y >= h ? 1 : 0;
        E(batch_, eDx, k) += w*fx*(H - phi);
    }
    // Vertical drag on the grains above h, for every edge at or below y:
    // kept at the highest of them (evaluate sums from the top down)
    if (sd > 0) E(batch_, eFyAbove, sd - 1) += w*fy;
}


void StressProfileBins::countGas(double t, double w)
{
    if (nG_[batch_] == 0 && !(base_[batch_] > 0)) tFirst_[batch_] = t;
    tLast_[batch_] = t;
    nG_[batch_] += 1;
    wG_[batch_] += w;
}


void StressProfileBins::momentumAbove
(
    const std::vector<double>& P, bool first
)
{
    const int ne = nEdges();
    for (int e = 0; e < ne; ++e)
    {
        if (first && !(base_[batch_] > 0))
        {
            E(batch_, ePfirst, e) = P[e];
            E(batch_, ePyFirst, e) = P[ne + e];
        }
        E(batch_, ePlast, e) = P[e];
        E(batch_, ePyLast, e) = P[ne + e];
    }
}


void StressProfileBins::gasBaseline
(
    double t0, const std::vector<double>& P0
)
{
    if (nG_[batch_] > 0 || base_[batch_] > 0) return;
    base_[batch_] = 1;
    tFirst_[batch_] = t0;
    const int ne = nEdges();
    for (int e = 0; e < ne; ++e)
    {
        E(batch_, ePfirst, e) = P0[e];
        E(batch_, ePyFirst, e) = P0[ne + e];
    }
}


void StressProfileBins::zeroSums()
{
    std::fill(bin_.begin(), bin_.end(), 0.0);
    std::fill(edge_.begin(), edge_.end(), 0.0);
}


void StressProfileBins::evaluate
(
    int k0, int k1, const std::vector<double>* Ug, const std::vector<double>* Vg,
    std::vector<double>& br, std::vector<double>& er,
    std::vector<char>& bok, std::vector<char>& eok
) const
{
    const int nb = nBins(), ne = nEdges();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    br.assign(std::size_t(nBinResults)*nb, nan);
    er.assign(std::size_t(nEdgeResults)*ne, nan);
    bok.assign(br.size(), 0);
    eok.assign(er.size(), 0);

    StressProfileBins& me = const_cast<StressProfileBins&>(*this);

    double S = 0, G = 0, dt = 0, T = 0;
    for (int k = k0; k <= k1; ++k)
    {
        S += nS_[k];
        G += wG_[k];
        T += tK_[k];
        if (hasStorage(k)) dt += tLast_[k] - tFirst_[k];
    }

    auto sumB = [&](int s, int i)
    {
        double x = 0;
        for (int k = k0; k <= k1; ++k) x += me.B(k, s, i);
        return x;
    };
    auto sumE = [&](int s, int i)
    {
        double x = 0;
        for (int k = k0; k <= k1; ++k) x += me.E(k, s, i);
        return x;
    };
    auto setB = [&](int r, int i, double v)
    {
        br[std::size_t(r)*nb + i] = v; bok[std::size_t(r)*nb + i] = 1;
    };
    auto setE = [&](int r, int e, double v)
    {
        er[std::size_t(r)*ne + e] = v; eok[std::size_t(r)*ne + e] = 1;
    };

    for (int i = 0; i < nb; ++i)
    {
        const double V = binVolume(i);
        if (S > 0)
        {
            const double N = sumB(bN, i);
            setB(rCount, i, N/S);
            setB(rRho, i, sumB(bM, i)/(S*V));
            setB(rFlux, i, sumB(bMU, i)/(S*V));
            setB(rPairs, i, sumB(bPairs, i)/S);
            setB(rWall, i, sumB(bWall, i)/S);
            if (N > 0)
            {
                const double u = sumB(bU, i)/N, v = sumB(bV, i)/N;
                const double U = Ug ? (*Ug)[i] : u;
                const double W = Vg ? (*Vg)[i] : v;
                const double uu = sumB(bUU, i)/N - 2*U*u + U*U;
                const double vv = sumB(bVV, i)/N - 2*W*v + W*W;
                const double uv = sumB(bUV, i)/N - U*v - W*u + U*W;
                setB(rU, i, u);
                setB(rV, i, v);
                setB(rUUp, i, uu);
                setB(rVVp, i, vv);
                setB(rUVp, i, uv);
                setB(rRxy, i, -(sumB(bM, i)/(S*V))*uv);
                // Mean-flow flux from these samples' own means
                setB(rRmean, i, -(sumB(bM, i)/(S*V))*u*v);
            }
            else
            {
                // No particle: no Reynolds stress, no flux
                setB(rRxy, i, 0.0);
                setB(rRmean, i, 0.0);
            }
        }
        if (G > 0)
        {
            setB(rDrag, i, sumB(bDrag, i)/(G*V));
            setB(rUgas, i, sumB(bUgas, i)/(G*V));
            setB(rAlpha, i, sumB(bAlpha, i)/(G*V));
        }
    }

    // R_xy and R_mean at the edges: linear between bin centres, the end
    // bins' values at the outer edges
    auto atEdge = [&](int r, int e)
    {
        auto Rbin = [&](int i) { return br[std::size_t(r)*nb + i]; };
        if (e == 0) return Rbin(0);
        if (e == nb) return Rbin(nb - 1);
        const double c0 = centre(e-1), c1 = centre(e);
        const double f = (edges_[e] - c0)/(c1 - c0);
        return (1 - f)*Rbin(e-1) + f*Rbin(e);
    };
    for (int e = 0; e < ne; ++e)
    {
        if (S > 0)
        {
            setE(rRxyEdge, e, atEdge(rRxy, e));
            setE(rRmeanEdge, e, atEdge(rRmean, e));
            setE(rSxy, e, sumE(eSx, e)/(S*area_));
            setE(rSyy, e, sumE(eSy, e)/(S*area_));
            setE(rNstraddle, e, sumE(eNs, e)/S);
        }
        if (G > 0)
        {
            setE(rTau, e, sumE(eTau, e)/(G*area_));
            setE(rAdv, e, sumE(eAdv, e)/(G*area_));
        }
        if (S > 0 && G > 0)
        {
            setE
            (
                rTotal, e,
                er[std::size_t(rTau)*ne + e] + er[std::size_t(rRxyEdge)*ne + e]
              + er[std::size_t(rSxy)*ne + e]
            );
        }
        if (dt > 0)
        {
            double dP = 0, dPy = 0;
            for (int k = k0; k <= k1; ++k)
            {
                if (hasStorage(k))
                {
                    dP += me.E(k, ePlast, e) - me.E(k, ePfirst, e);
                    dPy += me.E(k, ePyLast, e) - me.E(k, ePyFirst, e);
                }
            }
            setE(rStorage, e, dP/(dt*area_));
            setE(rStorageY, e, dPy/(dt*area_));
        }
        if (T > 0)
        {
            setE(rKxy, e, sumE(eKx, e)/(T*area_));
            setE(rKyy, e, sumE(eKy, e)/(T*area_));
            setE(rFyReflect, e, sumE(eRy, e)/(T*area_));
        }
        if (S > 0)
        {
            // grains above h: those of the bins from e up, and above the top
            double M = sumE(eMtop, ne - 1);
            for (int i = e; i < nb; ++i) M += sumB(bM, i);
            setE(rWabove, e, g_*M/(S*area_));
        }
        if (G > 0)
        {
            setE(rDx, e, sumE(eDx, e)/(G*area_));
            double Fy = 0;
            for (int k = e; k < ne; ++k) Fy += sumE(eFyAbove, k);
            setE(rFyAbove, e, Fy/(G*area_));
            setE
            (
                rGasPlane, e,
                er[std::size_t(rTau)*ne + e] - er[std::size_t(rDx)*ne + e]
            );
        }
        if (S > 0 && G > 0 && T > 0 && dt > 0)
        {
            auto at = [&](int r) { return er[std::size_t(r)*ne + e]; };
            setE
            (
                rPlane, e,
                at(rTau) - at(rDx) + at(rAdv) + at(rSxy) + at(rKxy)
              + at(rStorage)
            );
            setE
            (
                rPlaneY, e,
                at(rSyy) + at(rKyy) + at(rFyAbove) + at(rFyReflect)
              - at(rStorageY)
            );
        }
    }
}


void StressProfileBins::results
(
    std::vector<Stat>& binRes, std::vector<Stat>& edgeRes
) const
{
    std::vector<double> br, er;
    std::vector<char> bok, eok;
    evaluate(0, nBatches_ - 1, nullptr, nullptr, br, er, bok, eok);

    const int nb = nBins(), ne = nEdges();
    std::vector<double> U(nb), V(nb);
    for (int i = 0; i < nb; ++i)
    {
        U[i] = bok[std::size_t(rU)*nb + i] ? br[std::size_t(rU)*nb + i] : 0;
        V[i] = bok[std::size_t(rV)*nb + i] ? br[std::size_t(rV)*nb + i] : 0;
    }

    // Batch values
    std::vector<std::vector<double>> kb(nBatches_), ke(nBatches_);
    std::vector<std::vector<char>> kbok(nBatches_), keok(nBatches_);
    for (int k = 0; k < nBatches_; ++k)
    {
        evaluate(k, k, &U, &V, kb[k], ke[k], kbok[k], keok[k]);
    }

    auto stderrOf = [&](bool isBin, std::size_t j)
    {
        double s = 0, s2 = 0;
        int n = 0;
        for (int k = 0; k < nBatches_; ++k)
        {
            const bool ok = isBin ? kbok[k][j] : keok[k][j];
            if (!ok) continue;
            const double x = isBin ? kb[k][j] : ke[k][j];
            s += x; s2 += x*x; ++n;
        }
        if (n < 2) return std::numeric_limits<double>::quiet_NaN();
        const double m = s/n;
        const double var = std::max(0.0, (s2 - n*m*m)/(n - 1));
        return std::sqrt(var/n);
    };

    // Sample counts
    double S = 0, G = 0;
    for (int k = 0; k < nBatches_; ++k) { S += nS_[k]; G += nG_[k]; }

    binRes.resize(br.size());
    for (int r = 0; r < nBinResults; ++r)
    {
        for (int i = 0; i < nb; ++i)
        {
            const std::size_t j = std::size_t(r)*nb + i;
            double n;
            if (r == rDrag || r == rUgas || r == rAlpha) n = G;
            else if (r == rPairs || r == rWall || r == rCount || r == rRho
                  || r == rFlux) n = S;
            else
            {
                n = 0;
                for (int k = 0; k < nBatches_; ++k)
                {
                    n += const_cast<StressProfileBins&>(*this).B(k, bN, i);
                }
            }
            binRes[j] = Stat{br[j], stderrOf(true, j), n};
        }
    }

    edgeRes.resize(er.size());
    for (int r = 0; r < nEdgeResults; ++r)
    {
        for (int e = 0; e < ne; ++e)
        {
            const std::size_t j = std::size_t(r)*ne + e;
            double n;
            if
            (
                r == rTau || r == rAdv || r == rStorage || r == rDx
             || r == rStorageY
             || r == rFyAbove || r == rGasPlane
            ) n = G;
            else if (r == rSxy || r == rSyy || r == rNstraddle)
            {
                n = 0;
                for (int k = 0; k < nBatches_; ++k)
                {
                    n += const_cast<StressProfileBins&>(*this).E(k, eNs, e);
                }
            }
            else n = S;
            edgeRes[j] = Stat{er[j], stderrOf(false, j), n};
        }
    }
}


const char* StressProfileBins::binResultName(int r)
{
    static const char* n[] =
    {
        "count", "rho_m", "u", "v", "uu'", "vv'", "uv'", "R_xy", "q_x",
        "nPairs", "nWall", "f_drag_x", "U_gas", "alpha_f", "R_mean"
    };
    static_assert(sizeof(n)/sizeof(n[0]) == nBinResults, "bin names");
    return n[r];
}


const char* StressProfileBins::binResultUnit(int r)
{
    static const char* u[] =
    {
        "1", "kg/m3", "m/s", "m/s", "m2/s2", "m2/s2", "m2/s2", "Pa",
        "kg/m2/s", "1", "1", "N/m3", "m/s", "1", "Pa"
    };
    static_assert(sizeof(u)/sizeof(u[0]) == nBinResults, "bin units");
    return u[r];
}


const char* StressProfileBins::edgeResultName(int r)
{
    static const char* n[] =
    {
        "sigma_xy", "sigma_yy", "nStraddle", "tau_gas", "R_gas", "R_xy_h",
        "total", "dPdt", "R_mean_h", "K_xy", "K_yy", "W_above", "D_x",
        "Fy_above", "tau_gas_plane", "plane", "dPydt", "Fy_reflect",
        "planeY"
    };
    static_assert(sizeof(n)/sizeof(n[0]) == nEdgeResults, "edge names");
    return n[r];
}


const char* StressProfileBins::edgeResultUnit(int r)
{
    static const char* u[] =
    {
        "Pa", "Pa", "1", "Pa", "Pa", "Pa", "Pa", "Pa", "Pa", "Pa", "Pa",
        "Pa", "Pa", "Pa", "Pa", "Pa", "Pa", "Pa", "Pa"
    };
    static_assert(sizeof(u)/sizeof(u[0]) == nEdgeResults, "edge units");
    return u[r];
}

} // End namespace aeolian
