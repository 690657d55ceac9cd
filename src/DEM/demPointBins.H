/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    Points binned on a uniform grid over their bounding box, for the few
    range queries of a neighbour-list build (the ghosts and images a fast
    grain wants): build once, then visit the points in the bins that a box
    overlaps.

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demPointBins_H
#define aeolianDEM_demPointBins_H

#include "demVector.H"
#include <algorithm>
#include <cmath>
#include <vector>

namespace aeolian
{
namespace dem
{

template<int D>
class PointBins
{
    Vec<D> lo_;
    int nb_[D];
    double inv_[D];
    std::vector<int> start_, order_;

public:

    //- Bin the points p(0) .. p(n-1) (p(i) a Vec<D>) on bins about
    //  'cell' wide (coarser where that would make more than 4 n + 1024)
    template<class Points>
    void build(int n, const Points& p, double cell)
    {
        Vec<D> hi;
        for (int k = 0; k < D; ++k)
        {
            lo_[k] = n ? p(0)[k] : 0;
            hi[k] = lo_[k];
        }
        for (int i = 1; i < n; ++i)
        {
            for (int k = 0; k < D; ++k)
            {
                lo_[k] = std::min(lo_[k], p(i)[k]);
                hi[k] = std::max(hi[k], p(i)[k]);
            }
        }
        long nBins = 1;
        for (int k = 0; k < D; ++k)
        {
            const double ext = hi[k] - lo_[k];
            nb_[k] = std::max(1, int(std::min(ext/cell, 1e6)));
            while (nBins*nb_[k] > 4L*n + 1024 && nb_[k] > 1) nb_[k] /= 2;
            nBins *= nb_[k];
            inv_[k] = ext > 0 ? nb_[k]/ext : 0;
        }
        std::vector<int> binOf(n);
        start_.assign(nBins + 1, 0);
        for (int i = 0; i < n; ++i)
        {
            long b = 0;
            for (int k = D - 1; k >= 0; --k) b = b*nb_[k] + cellOf(p(i)[k], k);
            binOf[i] = int(b);
            ++start_[b + 1];
        }
        for (long b = 0; b < nBins; ++b) start_[b + 1] += start_[b];
        std::vector<int> fill(start_.begin(), start_.end() - 1);
        order_.resize(n);
        for (int i = 0; i < n; ++i) order_[fill[binOf[i]]++] = i;
    }

    //- The bin index of coordinate x along k (clamped to the grid)
    int cellOf(double x, int k) const
    {
        const double c = std::floor((x - lo_[k])*inv_[k]);
        return int(std::min(std::max(c, 0.0), double(nb_[k] - 1)));
    }

    //- Call f(i) for every point in the bins that the box [a, b] overlaps
    //  (a superset of the points inside it)
    template<class F>
    void visit(const Vec<D>& a, const Vec<D>& b, const F& f) const
    {
        if (order_.empty()) return;
        int c0[D], c1[D], c[D];
        for (int k = 0; k < D; ++k)
        {
            // (a box wholly past an end of the grid holds none of them)
            if (b[k] < lo_[k]) return;
            if (inv_[k] > 0 && (a[k] - lo_[k])*inv_[k] >= nb_[k]) return;
            if (inv_[k] == 0 && a[k] > lo_[k]) return;
            c0[k] = cellOf(a[k], k);
            c1[k] = cellOf(b[k], k);
            c[k] = c0[k];
        }
        // (the bins of a row along the first direction are consecutive:
        // one run of points per row, in the order of the bins)
        while (true)
        {
            long row = 0;
            for (int k = D - 1; k >= 1; --k) row = row*nb_[k] + c[k];
            row *= nb_[0];
            const int q1 = start_[row + c1[0] + 1];
            for (int q = start_[row + c0[0]]; q < q1; ++q) f(order_[q]);
            int k = 1;
            while (k < D && ++c[k] > c1[k]) { c[k] = c0[k]; ++k; }
            if (k == D) break;
        }
    }
};

} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
