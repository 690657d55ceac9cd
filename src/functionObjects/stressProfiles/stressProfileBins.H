/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Class
    aeolian::StressProfileBins

Description
    Mesh-free accumulators of horizontally averaged profiles in height bins
    (the statistics of section 3 of the paper), with batch means.

    Geometry: bin edges h_0 < h_1 < ... < h_n, horizontal area A = Lx * slab
    thickness; bin volume V_i = A (h_{i+1} - h_i).

    Per bin (particle centre in the bin), number-weighted as eqs 19-20:
      count     = N/S                      (S: DEM samples, N: particles)
      rho_m     = sum m / (S V)            (apparent density, eq 21)
      u, v      = sum u / N, sum v / N     (eq 19)
      u'v'      = sum (u - U)(v - V) / N   with U, V the time means of the
                  bin over the whole window (eq 20), computed as
                  sum uv/N - U sum v/N - V sum u/N + U V
      R_xy      = -rho_m u'v'              (eq 21)
      R_mean    = -rho_m u v               the grains' mean-flow momentum
                  flux (u, v the bin means): with R_xy the whole particle
                  x-momentum flux through a plane, -sum m u v/(S V) for
                  grains of equal mass. It vanishes in a steady state
                  (v = 0) and is left out of the paper's budget; the
                  any-state budget needs it (an eroding bed has v > 0)
      q         = sum m u / (S V)          (horizontal mass flux density)
      nPairs    = pairs whose contact point lies in the bin, per sample
    Per edge h (plane), from the contacts whose two bodies straddle h
    (y_lower < h < y_upper; a wall is the lower body and reaches -inf):
      sigma_xy  = sum F_x(upper on lower) / (S A)   tension-positive, the
                  convention of the gas shear stress: a wind-sheared bed
                  carries the wind stress down as sigma_xy > 0
      sigma_yy  = -sum F_y(upper on lower) / (S A)  compression-positive:
                  a static bed gives the weight above h per unit area
      R_xy_h, R_mean_h: R_xy, R_mean interpolated linearly between bin
                  centres (the end bins' values at the outer edges)
      K_xy      = sum over crossings of the plane by grain centres of
                  m u (downward) - m u (upward), per A and time: the
                  x-momentum the grains carry down through the plane (the
                  method of planes; the caller reports every crossing,
                  checking every DEM step, and the time it watched)
      K_yy      = the same for m v, upward minus downward (the grains'
                  y-momentum flux up through the plane, compression-
                  positive as sigma_yy)
      W_above   = g (mass of the grains above h) / A (DEM samples; g from
                  setGravity)
      D_x, Fy_above (gas steps, from the caller): the drag between the
                  gas below h and the grains above it, and the vertical
                  drag on the grains above h, per A
    The plane budget of the x-momentum above h, exact in any state:
      plane = (tau_gas - D_x) + R_gas + sigma_xy + K_xy + dPdt = top stress
    (tau_gas - D_x is what the gas carries across the plane, D_x the part
    of the cell's drag between the plane and the cell's faces); of the
    y-momentum of the grains above h, in any state:
      planeY = sigma_yy + K_yy + Fy_above + Fy_reflect - dPydt = W_above
    (dPydt: the rate of change of the grains' y-momentum above h;
    Fy_reflect: the push of reflecting planes, such as a specular top, on
    the grains above h, per A and time, from the caller)
    Gas quantities are added by the caller once per gas step (G steps).

    Standard errors: the window is cut into nBatches batches (by time, the
    caller chooses the batch of each sample); each quantity is evaluated per
    batch (u'v' about the window means) and SE = sd(batch values)/sqrt(B),
    B = number of batches with data for that quantity (nan if B < 2).

    All sums are additive: the parallel caller sums the flat arrays over
    processors (the sample counters are not summed: they are the same on
    every processor).

SourceFiles
    stressProfileBins.C

\*---------------------------------------------------------------------------*/

#ifndef aeolian_stressProfileBins_H
#define aeolian_stressProfileBins_H

#include <vector>
#include <string>

namespace aeolian
{

class StressProfileBins
{
public:

    //- Sums per bin
    enum BinSum
    {
        bN, bM, bU, bV, bUU, bVV, bUV, bMU, bPairs, bWall,
        bDrag,      // gas steps: sum over cells of w f_x V_cell [N]
        bUgas,      // gas steps: sum over cells of w U_x V_cell [m^4/s]
        bAlpha,     // gas steps: sum over cells of w alpha_f V_cell [m^3]
        nBinSums
    };

    //- Sums per edge
    enum EdgeSum
    {
        eSx, eSy, eNs,
        eTau,       // gas steps: sum of the gas shear force on the plane [N]
        eAdv,       // gas steps: -rho alpha U_x U_y on the plane [N]
        ePfirst,    // x-momentum above h at the first gas sample [kg m/s]
        ePlast,     // x-momentum above h at the last gas sample
        eKx,        // crossings: m u down - m u up [kg m/s]
        eKy,        // crossings: m v up - m v down [kg m/s]
        eDx,        // gas steps: drag of the gas below h on the grains
                    // above it, minus that of the gas above on those below
        eFyAbove,   // gas steps: vertical drag on the grains whose
                    // highest edge at or below them is this one [N]
                    // (Fy_above: the sum from this edge up)
        eMtop,      // (last edge only) mass of the grains above the top
        eRy,        // reflecting planes: y-momentum given to the grains
                    // above h (horizontal planes above h) [N s]
        ePyFirst,   // y-momentum of the grains above h, first gas sample
        ePyLast,    // ... and last
        nEdgeSums
    };

    //- Results per bin
    enum BinResult
    {
        rCount, rRho, rU, rV, rUUp, rVVp, rUVp, rRxy, rFlux, rPairs, rWall,
        rDrag, rUgas, rAlpha,
        rRmean,     // -rho_m u v (last: the older columns keep their numbers)
        nBinResults
    };

    //- Results per edge
    enum EdgeResult
    {
        rSxy, rSyy, rNstraddle, rTau, rAdv, rRxyEdge, rTotal, rStorage,
        rRmeanEdge, // R_mean at the plane (last, as rRmean)
        rKxy, rKyy, rWabove, rDx, rFyAbove,
        rGasPlane,  // tau_gas - D_x: the gas's part of the plane budget
        rPlane,     // the plane budget's sum (see above)
        rStorageY,  // rate of the grains' y-momentum above h per area
        rFyReflect, // force of the reflecting planes on the grains above h
        rPlaneY,    // sigma_yy + K_yy + Fy_above + Fy_reflect - dPydt
        nEdgeResults
    };

    //- A mean, its standard error (batch means) and its sample count
    struct Stat
    {
        double value, stdErr, n;
    };

private:

    std::vector<double> edges_;

    // Lookup of bin(): the bin near each of m equal cells of [h_0, h_n)
    // (cells no larger than the smallest bin; bin() then checks one or
    // two edges instead of a binary search over all)
    std::vector<int> lookup_;
    double lookupInvH_ = 0;

    double area_;
    int nBatches_;
    int batch_;

    // [batch][sum][bin or edge]
    std::vector<double> bin_, edge_;
    // per batch: DEM samples, gas samples, their weights (the gas sums
    // are weighted sums: a sample's weight is its gas step over the
    // reference step, 1 for a fixed step), time of first/last gas sample
    std::vector<double> nS_, nG_, wG_, tFirst_, tLast_;
    // per batch: DEM time over which crossings were counted
    std::vector<double> tK_;
    // per batch: 1 if its storage starts at a baseline (gasBaseline), the
    // state before its first gas sample's step
    std::vector<double> base_;

    //- Whether batch k has a storage term (its momentum above at two
    //  times that bracket its gas samples' steps)
    bool hasStorage(int k) const
    {
        return base_[k] > 0 ? nG_[k] > 0 : nG_[k] > 1;
    }

    // |g| for W_above
    double g_ = 0;

    double& B(int k, int s, int i)
    {
        return bin_[(std::size_t(k)*nBinSums + s)*nBins() + i];
    }
    double& E(int k, int s, int i)
    {
        return edge_[(std::size_t(k)*nEdgeSums + s)*nEdges() + i];
    }

    //- Results of the sums of a set of batches (kFirst..kLast inclusive);
    //  with U, V given the fluctuations are about them
    void evaluate
    (
        int k0, int k1, const std::vector<double>* U,
        const std::vector<double>* V,
        std::vector<double>& binRes, std::vector<double>& edgeRes,
        std::vector<char>& binOk, std::vector<char>& edgeOk
    ) const;

public:

    StressProfileBins
    (
        const std::vector<double>& edges, double area, int nBatches
    );

    // Geometry

        int nBins() const { return int(edges_.size()) - 1; }
        int nEdges() const { return int(edges_.size()); }
        int nBatches() const { return nBatches_; }
        const std::vector<double>& edges() const { return edges_; }
        double area() const { return area_; }
        double binVolume(int i) const
        {
            return area_*(edges_[i+1] - edges_[i]);
        }
        double centre(int i) const { return 0.5*(edges_[i] + edges_[i+1]); }

        //- Bin of height y, -1 outside [h_0, h_n)
        int bin(double y) const
        {
            if (!(y >= edges_.front()) || !(y < edges_.back())) return -1;
            std::size_t c = std::size_t((y - edges_.front())*lookupInvH_);
            if (c >= lookup_.size()) c = lookup_.size() - 1;
            int i = lookup_[c];
            while (y < edges_[i]) --i;
            while (y >= edges_[i+1]) ++i;
            return i;
        }

        //- Equal bins, or geometric bins from a first height (ratio > 1)
        static std::vector<double> uniformEdges(double y0, double y1, int n);
        static std::vector<double> gradedEdges
        (
            double y0, double y1, double firstHeight, int n
        );

    // Accumulation

        //- Batch of the following samples (out-of-range is clamped)
        void setBatch(int k);
        int batch() const { return batch_; }

        //- One DEM sample begins
        void countSample() { nS_[batch_] += 1; }

        //- A particle of the sample
        void particle(double y, double m, double u, double v)
        {
            particleOnSide(side(y), m, u, v);
        }

        //- A particle of the sample on side s (side(y) of its height)
        void particleOnSide(int s, double m, double u, double v)
        {
            if (s == 0) return;
            if (s == nEdges())
            {
                E(batch_, eMtop, nEdges() - 1) += m;
                return;
            }
            double* b = &B(batch_, 0, s - 1);
            const std::size_t n = nBins();
            b[bN*n] += 1;
            b[bM*n] += m;
            b[bU*n] += u;
            b[bV*n] += v;
            b[bUU*n] += u*u;
            b[bVV*n] += v*v;
            b[bUV*n] += u*v;
            b[bMU*n] += m*u;
        }

        //- A particle-particle contact: centres' heights ya, yb, force on a
        //  (Fx, Fy); weight 1 (0.5 for a pair seen by two processors)
        void pairContact
        (
            double ya, double yb, double ycontact, double Fx, double Fy,
            double w = 1
        );

        //- A wall contact: particle centre ya, contact height yc, force on
        //  the particle (by the wall: the lower body); weight w as for a
        //  pair (a glued grain of the bottom is a wall too)
        void wallContact
        (
            double ya, double yc, double Fx, double Fy, double w = 1
        );

        //- Side of height y: the number of edges at or below y (a grain
        //  crosses edge k when its side changes across k + 1)
        int side(double y) const
        {
            if (!(y >= edges_.front())) return 0;
            if (!(y < edges_.back())) return nEdges();
            return bin(y) + 1;
        }

        //- A grain's centre moved from side s0 to side s1 (velocity u, v
        //  after the move): its momentum crosses the edges between
        void crossing(int s0, int s1, double m, double u, double v)
        {
            if (s1 > s0)
            {
                for (int k = s0; k < s1; ++k)
                {
                    E(batch_, eKx, k) -= m*u;
                    E(batch_, eKy, k) += m*v;
                }
            }
            else
            {
                for (int k = s1; k < s0; ++k)
                {
                    E(batch_, eKx, k) += m*u;
                    E(batch_, eKy, k) -= m*v;
                }
            }
        }

        //- A horizontal reflecting plane at height y gave the grains the
        //  y-momentum Jy: the grains above every edge at or below y
        void reflection(double y, double Jy)
        {
            for (int k = 0; k < nEdges() && edges_[k] <= y; ++k)
            {
                E(batch_, eRy, k) += Jy;
            }
        }

        //- DEM time over which every crossing was reported
        void countCrossingTime(double dt) { tK_[batch_] += dt; }

        //- Drag of a gas step (weight w): fx, fy on a grain at height y,
        //  its gas reaction spread over its cell [cellLo, cellHi]
        void drag
        (
            double y, double cellLo, double cellHi, double fx, double fy,
            double w = 1
        );

        //- drag() with the sides known: k0 of min(y, cellLo), sd of y
        void dragOnSides
        (
            int k0, int sd, double y, double cellLo, double cellHi,
            double fx, double fy, double w = 1
        );

        //- |g| for W_above
        void setGravity(double g) { g_ = g; }

        //- One gas sample at time t begins, of weight w: the gas sums of
        //  this sample are added times w, and the gas results are the
        //  weighted means (w = the sample's gas step / a reference step:
        //  time means with an adjustable step)
        void countGas(double t, double w = 1);

        //- Gas sums of the current batch
        double& binSum(BinSum s, int i) { return B(batch_, s, i); }
        double& edgeSum(EdgeSum s, int i) { return E(batch_, s, i); }

        //- Set the momentum-above profile at a gas sample (first of the
        //  batch or the latest; a batch with a baseline keeps it as its
        //  first): P[0, nEdges) the x-momentum (gas and grains) above
        //  each edge, P[nEdges, 2 nEdges) the grains' y-momentum
        void momentumAbove(const std::vector<double>& P, bool first);

        //- Before the first gas sample of the current batch: the
        //  momentum above at the start of that sample's step (time t0),
        //  so that the storage spans exactly the steps whose fluxes the
        //  batch averages (without it, it spans the steps after the
        //  first sample)
        void gasBaseline(double t0, const std::vector<double>& P0);
        bool batchHasGas() const { return nG_[batch_] > 0; }

    // Results

        void results
        (
            std::vector<Stat>& binRes,      // [result*nBins + i]
            std::vector<Stat>& edgeRes      // [result*nEdges + i]
        ) const;

        static const char* binResultName(int r);
        static const char* binResultUnit(int r);
        static const char* edgeResultName(int r);
        static const char* edgeResultUnit(int r);

    // State (restart, parallel)

        //- Additive sums (summed over processors)
        std::vector<double>& binSums() { return bin_; }
        std::vector<double>& edgeSums() { return edge_; }
        //- Counters (not summed over processors)
        std::vector<double>& sampleCounts() { return nS_; }
        std::vector<double>& gasCounts() { return nG_; }
        std::vector<double>& gasWeights() { return wG_; }
        std::vector<double>& firstTimes() { return tFirst_; }
        std::vector<double>& lastTimes() { return tLast_; }
        std::vector<double>& crossingTimes() { return tK_; }
        std::vector<double>& baselines() { return base_; }

        //- Zero the additive sums (keeps the counters)
        void zeroSums();
};

} // End namespace aeolian

#endif
