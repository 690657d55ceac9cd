/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    Engine<D>: periodic images and the binned neighbour list with
    skins (fast grains' own skins, pair tiers, wall candidates, the
    histories carried over to the new list, the reflectors' clearance).

\*---------------------------------------------------------------------------*/

#include "demEngineImpl.H"
#include "demPointBins.H"

namespace aeolian
{
namespace dem
{
// * * * * * * * * * * * * * * * Neighbour list * * * * * * * * * * * * * * //

namespace
{
    //- v in the given order, through w (swapped: each keeps a buffer)
    template<class T>
    void permuteList
    (
        std::vector<T>& v,
        const std::vector<std::size_t>& order,
        std::vector<T>& w
    )
    {
        w.resize(v.size());
        for (std::size_t k = 0; k < order.size(); ++k) w[k] = v[order[k]];
        v.swap(w);
    }
}

template<int D>
void Engine<D>::makePeriodicGhosts(double range)
{
    // In 3D the images are chosen as the processors' ghosts are: a pair is
    // listed within r_a + r_b + (s_a + s_b)/2, and only the fast grains
    // have wide skins, so a grain is imaged across a face when it lies
    // within the base range (two of the largest radii and the base skin)
    // of it, when it is fast and within its own widest cutoff of it (its
    // radius and half its skin, the largest radius and half the widest
    // skin), or when its image would lie within the pair cutoff of a fast
    // grain (taken through the periodic directions still to come, for the
    // corners). In a 3D box a few grains across, the widest range would
    // image most of the grains at every step. In 2D every grain within the
    // widest range is imaged (the periodic length is long there, and the
    // images few).
    const bool select = D == 3;
    const double base = baseRange();
    const double sMax = std::max(range - 2*rMax_, set_.skin);
    std::vector<char> want;
    std::vector<int> cand;
    PointBins<D> bins;
    for (int k = 0; k < D; ++k)
    {
        if (!set_.periodic[k]) continue;
        const double lo = set_.lo[k], hi = set_.hi[k], L = hi - lo;
        if (range > 0.5*L)
        {
            throw std::invalid_argument
            (
                "periodic length is shorter than twice the interaction range"
            );
        }
        // Images of locals and of the ghosts made so far (corners)
        const int n = int(x_.size());

        if (select)
        {
            // The grains a fast grain wants imaged next to it
            want.assign(n, 0);
            cand.clear();
            for (int i = 0; i < n; ++i)
            {
                const double xi = x_[i][k];
                if (xi < lo + range || xi >= hi - range) cand.push_back(i);
            }
            bool binned = false;
            for (const int j : cand)
            {
                const double sj = skinAt(j);
                if (!(sj > set_.skin)) continue;
                const double xj = x_[j][k];
                const double reach = fastReach(r_[j], sj, sMax);
                // (its partners' images come from the other face)
                double sh;
                if (xj >= hi - reach) sh = -L;
                else if (xj < lo + reach) sh = L;
                else continue;
                if (!binned)
                {
                    bins.build
                    (
                        int(cand.size()),
                        [&](int c) -> const Vec<D>& { return x_[cand[c]]; },
                        base
                    );
                    binned = true;
                }
                // The point in the partners' frame, and its copies through
                // the periodic directions after k
                int nq = 1;
                Vec<D> q[9];
                q[0] = x_[j];
                q[0][k] += sh;
                for (int m = k + 1; m < D; ++m)
                {
                    if (!set_.periodic[m]) continue;
                    const double Lm = set_.hi[m] - set_.lo[m];
                    const int n0 = nq;
                    for (int c = 0; c < n0; ++c)
                    {
                        q[nq] = q[c]; q[nq++][m] += Lm;
                        q[nq] = q[c]; q[nq++][m] -= Lm;
                    }
                }
                for (int c = 0; c < nq; ++c)
                {
                    Vec<D> a = q[c], b = q[c];
                    for (int m = 0; m < D; ++m) { a[m] -= reach; b[m] += reach; }
                    bins.visit(a, b, [&](int ci)
                    {
                        const int i = cand[ci];
                        if (want[i] || i == j) return;
                        const double rc =
                            pairCutoff(r_[i], r_[j], skinAt(i), sj);
                        if (magSqr(x_[i] - q[c]) < rc*rc) want[i] = 1;
                    });
                }
            }
        }

        for (int i = 0; i < n; ++i)
        {
            const double xi = x_[i][k];
            double shift = 0;
            if (xi < lo + range) shift = L;
            else if (xi >= hi - range) shift = -L;
            else continue;
            if (select)
            {
                const double dist = shift > 0 ? xi - lo : hi - xi;
                const double si = skinAt(i);
                const bool keep = dist < base || want[i]
                    || (si > set_.skin && dist < fastReach(r_[i], si, sMax));
                if (!keep) continue;
            }

            const int src = i < nLocal_ ? i : ghostSrc_[i - nLocal_];
            Vec<D> sh = i < nLocal_ ? Vec<D>::zero() : ghostShift_[i - nLocal_];
            sh[k] += shift;
            Vec<D> xg = x_[i];
            xg[k] += shift;
            gid_.push_back(gid_[i]);
            spc_.push_back(spc_[i]);
            x_.push_back(xg);
            v_.push_back(v_[i]);
            w_.push_back(w_[i]);
            aPrev_.push_back(aPrev_[i]);
            wdotPrev_.push_back(wdotPrev_[i]);
            coord_.push_back(coord_[i]);
            r_.push_back(r_[i]);
            invM_.push_back(invM_[i]);
            ghostSrc_.push_back(src);
            ghostShift_.push_back(sh);
            ghostSkin_.push_back(skinAt(i));
        }
    }
}


template<int D>
void Engine<D>::countContacts()
{
    int* __restrict c = coord_.data();
    for (int i = 0; i < nLocal_; ++i) c[i] = 0;
    // (a ghost's contacts count for its source; another processor's
    // ghost's for no local)
    const auto local = [&](int j)
    {
        return j < nLocal_ ? j : ghostSrc_[j - nLocal_];
    };
    for (std::size_t k = 0; k < pa_.size(); ++k)
    {
        if (pFn_[k] == 0) continue;
        const int i = local(pa_[k]), j = local(pb_[k]);
        if (i >= 0) ++c[i];
        if (j >= 0) ++c[j];
    }
    for (std::size_t k = 0; k < wp_.size(); ++k)
    {
        if (wFn_[k] != 0) ++c[wp_[k]];
    }
    if (!pending_.empty())
    {
        std::unordered_map<GlobalId, int> index;
        for (int i = 0; i < nLocal_; ++i) index[gid_[i]] = i;
        for (const auto& kv : pending_)
        {
            const HistoryEntry<D>& h = kv.second;
            if (h.fnPrev == 0) continue;
            auto ia = index.find(h.a);
            if (ia != index.end()) ++c[ia->second];
            if (h.b >= 0)
            {
                auto ib = index.find(h.b);
                if (ib != index.end()) ++c[ib->second];
            }
        }
    }
}


template<int D>
void Engine<D>::refreshPeriodicGhosts()
{
    const int n = int(x_.size());
    for (int g = nLocal_; g < n; ++g)
    {
        const int s = ghostSrc_[g - nLocal_];
        if (s >= 0)
        {
            x_[g] = x_[s] + ghostShift_[g - nLocal_];
            v_[g] = v_[s];
            w_[g] = w_[s];
            aPrev_[g] = aPrev_[s];
            wdotPrev_[g] = wdotPrev_[s];
            coord_[g] = coord_[s];
        }
    }
    // Periodic images of remote ghosts: between builds the exchange
    // refreshes them itself (Engine::step)
}


template<int D>
bool Engine<D>::wrapLocals()
{
    bool moved = false;
    for (int i = 0; i < nLocal_; ++i)
    {
        for (int k = 0; k < D; ++k)
        {
            if (!set_.periodic[k]) continue;
            const double L = set_.hi[k] - set_.lo[k];
            double& xk = x_[i][k];
            if (xk < set_.lo[k] || xk >= set_.hi[k])
            {
                xk -= L*std::floor((xk - set_.lo[k])/L);
                if (xk >= set_.hi[k]) xk -= L;
                moved = true;
            }
        }
    }
    if (moved) needBuild_ = true;
    return moved;
}


template<int D>
Vec<D> Engine<D>::frameVelocity() const
{
    Vec<D> V = Vec<D>::zero();
    if (!set_.movingFrame) return V;
    std::vector<double> c(nLocal_);
    // (every direction: on a processor the directions decomposed are not
    // the engine's periodic ones, though the domain's)
    for (int k = 0; k < D; ++k)
    {
        // (a processor without grains takes no part in the midpoint)
        double med = -std::numeric_limits<double>::infinity();
        double negMed = med;
        if (nLocal_ > 0)
        {
            for (int i = 0; i < nLocal_; ++i) c[i] = v_[i][k];
            const int h = nLocal_/2;
            std::nth_element(c.begin(), c.begin() + h, c.end());
            med = c[h];
            negMed = -med;
        }
        if (exchange_)
        {
            med = exchange_->reduceMax(med);
            negMed = exchange_->reduceMax(negMed);
        }
        if (std::isfinite(med) && std::isfinite(negMed))
        {
            V[k] = 0.5*(med - negMed);
        }
    }
    // (a wall or a reflecting plane does not move with the frame: none of
    // its velocity across one; the walls' lists keep their skin. Planes
    // that are not at right angles leave some: then no frame)
    std::vector<Vec<D>> normals;
    for (const auto& w : walls_) normals.push_back(w.n);
    for (const Reflector<D>& rf : reflectors_) normals.push_back(rf.n);
    for (const Vec<D>& n : normals) V -= dot(V, n)*n;
    double worst = 0;
    for (const Vec<D>& n : normals) worst = std::max(worst, std::abs(dot(V, n)));
    if (!(worst <= 1e-12*mag(V)) || !std::isfinite(mag(V)))
    {
        return Vec<D>::zero();
    }
    return V;
}


template<int D>
void Engine<D>::build()
{
    // The live histories, by owner (cheap) while the local indices have
    // not changed since the last build, else by key (dropGhosts)
    if (indicesStable_) collectHistoryByOwner();

    // Ghosts are rebuilt from scratch
    dropGhosts();

    // Wrap locals into the periodic box
    wrapLocals();

    // The frame the skins are measured in (the box's, or moving with the
    // grains: Settings::movingFrame)
    frameV_ = frameVelocity();

    // Skins of the locals: the base skin, or for a grain that would use it
    // up within skinSteps steps (or the list's horizon, if shorter) its
    // travel over them, twice, up to maxSkin x skin
    skin0_.assign(nLocal_, set_.skin);
    double sMax = set_.skin;
    if (set_.maxSkin > 1)
    {
        const int steps =
            horizon_ > 0 ? std::min(set_.skinSteps, horizon_) : set_.skinSteps;
        const double T = steps*set_.dt;
        // (and no wider than a periodic box allows: a grain must not reach
        // its own image)
        double cap = set_.maxSkin*set_.skin;
        for (int k = 0; k < D; ++k)
        {
            if (!set_.periodic[k]) continue;
            const double L = set_.hi[k] - set_.lo[k];
            cap = std::min
            (
                cap, std::max(set_.skin, 0.5*L*(1 - 1e-9) - 2*rMax_)
            );
        }
        for (int i = 0; i < nLocal_; ++i)
        {
            const double travel =
                T*(mag(v_[i] - frameV_) + 0.5*T*mag(aPrev_[i]));
            if (2*travel > set_.skin)
            {
                skin0_[i] = std::min(cap, 2*travel);
                sMax = std::max(sMax, skin0_[i]);
            }
        }
    }

    // Ghosts and images reach the widest pair cutoff (of all processors);
    // bins stay at the base range (the fast grains search a wider stencil)
    if (exchange_) sMax = exchange_->reduceMax(sMax);
    const double range = 2*rMax_ + sMax;
    const double binRange = 2*rMax_ + set_.skin;
    if (exchange_) exchange_->build(*this, range);
    makePeriodicGhosts(range);

    const int n = int(x_.size());

    // Bins over the bounding box of all particles
    Vec<D> bmin, bmax;
    for (int k = 0; k < D; ++k)
    {
        bmin[k] = std::numeric_limits<double>::max();
        bmax[k] = -bmin[k];
    }
    for (int i = 0; i < n; ++i)
    {
        for (int k = 0; k < D; ++k)
        {
            if (!std::isfinite(x_[i][k]))
            {
                std::ostringstream os;
                os  << "particle " << gid_[i] << " has a non-finite position"
                    << " at DEM step " << stats_.nSteps;
                throw std::runtime_error(os.str());
            }
            bmin[k] = std::min(bmin[k], x_[i][k]);
            bmax[k] = std::max(bmax[k], x_[i][k]);
        }
    }

    int nb[D];
    long nBins = 1;
    for (int k = 0; k < D; ++k)
    {
        const double ext = n ? bmax[k] - bmin[k] : 0;
        nb[k] = std::max(1, int(ext/binRange));
        // Bound the number of bins by the number of particles (loosely:
        // a few grains flying high above a bed make a tall, mostly empty
        // box, and coarser bins there would multiply the candidates of
        // every bed grain; empty bins cost one skip each)
        while (nBins*nb[k] > 32L*n + 65536 && nb[k] > 1) nb[k] /= 2;
        nBins *= nb[k];
    }
    double inv[D];
    for (int k = 0; k < D; ++k)
    {
        const double ext = n ? bmax[k] - bmin[k] : 0;
        inv[k] = ext > 0 ? nb[k]/ext : 0;
    }

    // (scratch arrays kept between builds: allocating and freeing them at
    // every build made the kernel map and clear fresh pages each time)
    BuildScratch& S = scratch_;
    std::vector<int>& binOf = S.binOf;
    std::vector<int>& start = S.start;
    std::vector<int>& order = S.order;
    binOf.resize(n);
    order.resize(n);
    start.assign(nBins + 1, 0);
    for (int i = 0; i < n; ++i)
    {
        long b = 0;
        for (int k = D - 1; k >= 0; --k)
        {
            int c = int((x_[i][k] - bmin[k])*inv[k]);
            c = std::min(std::max(c, 0), nb[k] - 1);
            b = b*nb[k] + c;
        }
        binOf[i] = int(b);
        ++start[b + 1];
    }
    for (long b = 0; b < nBins; ++b) start[b + 1] += start[b];
    {
        std::vector<int>& fill = S.fill;
        fill.assign(start.begin(), start.end() - 1);
        for (int i = 0; i < n; ++i) order[fill[binOf[i]]++] = i;
    }

    // Pairs, each unordered pair of particles visited once: the particles
    // after it in its own bin and all those of the forward half of the
    // neighbouring bins. Kept: local-local; local-image of local k once
    // (when the local index is below k); local-remote always (each
    // processor keeps its own side). Owner: the lower local index.
    pa_.clear(); pb_.clear(); pown_.clear();

    // Positions, radii and skins in bin order, for a sequential scan (a
    // ghost or image has the skin of its source)
    std::vector<Vec<D>>& bx = S.bx;
    std::vector<double>& br = S.br;
    std::vector<double>& bs = S.bs;
    std::vector<int>& fastSorted = S.fastSorted;
    bx.resize(n); br.resize(n); bs.resize(n);
    fastSorted.clear();
    for (int s = 0; s < n; ++s)
    {
        const int i = order[s];
        bx[s] = x_[i];
        br[s] = r_[i];
        bs[s] = skinAt(i);
        if (bs[s] > set_.skin) fastSorted.push_back(s);
    }
    nFast_ = int(fastSorted.size());
#ifdef AEOLIAN_DEM_AVX512
    // (the positions by component, for the fast grains' scans in lanes)
    if (!fastSorted.empty())
    {
        for (int k = 0; k < D; ++k)
        {
            std::vector<double>& xc = S.bxc[k];
            xc.resize(n);
            for (int s = 0; s < n; ++s) xc[s] = bx[s][k];
        }
    }
#endif
    std::vector<char>& fast = S.fast;
    fast.assign(n, 0);
    for (const int s : fastSorted) fast[s] = 1;

    // Forward half of the stencil: offsets whose most significant nonzero
    // component is positive
    std::vector<std::array<int, D>> fwd;
    {
        int o[D];
        for (int k = 0; k < D; ++k) o[k] = -1;
        while (true)
        {
            int k = D - 1;
            while (k >= 0 && o[k] == 0) --k;
            if (k >= 0 && o[k] > 0)
            {
                std::array<int, D> a;
                for (int q = 0; q < D; ++q) a[q] = o[q];
                fwd.push_back(a);
            }
            int q = 0;
            while (q < D && ++o[q] > 1) { o[q] = -1; ++q; }
            if (q == D) break;
        }
    }

    // A pair within the cutoff (in bin order) to the list, by the rules
    // above
    auto addPair = [&](int sp, int sq)
    {
        int i = order[sp], j = order[sq];
        const bool li = i < nLocal_, lj = j < nLocal_;
        if (!li && !lj) return;
        if (!li) std::swap(i, j);           // i local
        if (j < nLocal_)
        {
            if (j < i) std::swap(i, j);     // owner: the lower local index
        }
        else
        {
            const int src = ghostSrc_[j - nLocal_];
            if (src >= 0 && src <= i) return;
        }
        // (two fixed grains never meet)
        if (hasFixed_ && invM_[i] == 0 && invM_[j] == 0) return;
        if (gid_[i] < gid_[j]) { pa_.push_back(i); pb_.push_back(j); }
        else { pa_.push_back(j); pb_.push_back(i); }
        pown_.push_back(i);
    };
    // Within the pair cutoff (radii and half the two skins)
    auto within = [&](int sp, int sq)
    {
        const double rc = pairCutoff(br[sp], br[sq], bs[sp], bs[sq]);
        return magSqr(bx[sq] - bx[sp]) < rc*rc;
    };

    // The occupied bins, in order (from the sorted particles: a tall box
    // of a few flying grains over a bed is mostly empty bins)
    std::vector<int>& occupied = S.occupied;
    occupied.clear();
    for (int s = 0; s < n; ++s)
    {
        const int b = binOf[order[s]];
        if (occupied.empty() || occupied.back() != b) occupied.push_back(b);
    }

    // The candidates within the cutoff are first listed without a branch
    // (whether a candidate is within it is unpredictable), then added in
    // the order they were found
    std::vector<std::array<int, 2>>& cand = S.candidates;
    std::size_t nc = 0;
    auto probe = [&](int sp, int sq)
    {
        cand[nc] = {{sp, sq}};
        nc += within(sp, sq) & !fast[sq];
    };
    long nbr[27];                       // (the forward half: 4 in 2D, 13 in 3D)
    for (const int b : occupied)
    {
        const int s0 = start[b], s1 = start[b + 1];
        int c[D];
        {
            long bb = b;
            for (int k = 0; k < D; ++k) { c[k] = int(bb % nb[k]); bb /= nb[k]; }
        }
        // (the forward neighbours inside the box, and room for every
        // candidate of this bin)
        int nn = 0;
        std::size_t room = std::size_t(s1 - s0)*(s1 - s0);
        for (const std::array<int, D>& o : fwd)
        {
            long nbIdx = 0;
            bool inside = true;
            for (int k = D - 1; k >= 0; --k)
            {
                const int ck = c[k] + o[k];
                if (ck < 0 || ck >= nb[k]) { inside = false; break; }
                nbIdx = nbIdx*nb[k] + ck;
            }
            if (!inside) continue;
            nbr[nn++] = nbIdx;
            room += std::size_t(s1 - s0)*(start[nbIdx + 1] - start[nbIdx]);
        }
        if (cand.size() < nc + room) cand.resize(2*(nc + room));

        // Same bin
        for (int sp = s0; sp < s1; ++sp)
        {
            if (fast[sp]) continue;
            for (int sq = sp + 1; sq < s1; ++sq) probe(sp, sq);
        }
        // Forward neighbours
        for (int q = 0; q < nn; ++q)
        {
            const int t0 = start[nbr[q]], t1 = start[nbr[q] + 1];
            for (int sp = s0; sp < s1; ++sp)
            {
                if (fast[sp]) continue;
                for (int sq = t0; sq < t1; ++sq) probe(sp, sq);
            }
        }
    }
    for (std::size_t k = 0; k < nc; ++k) addPair(cand[k][0], cand[k][1]);

    // Fast grains: every candidate within the grain's cutoff with a
    // partner whose skin is no wider (its radius and skin, and the largest
    // radius), over as many bins as that spans; a pair of two fast grains
    // is found from the one with the wider skin (equal skins: the first of
    // them), so that a grain searches by its own skin, not the widest one
    // of all. The bins of a row along x are
    // consecutive in the sorted order: one run of candidates per row, first
    // listed without a branch, then added in the order they were found
    if (!fastSorted.empty())
    {
        double w[D];
        for (int k = 0; k < D; ++k) w[k] = inv[k] > 0 ? 1/inv[k] : 1;
        nc = 0;
        for (const int sp : fastSorted)
        {
            const double reach = br[sp] + rMax_ + bs[sp];
            int c[D];
            {
                long bb = binOf[order[sp]];
                for (int k = 0; k < D; ++k) { c[k] = int(bb % nb[k]); bb /= nb[k]; }
            }
            int lo[D], hi[D], o[D];
            for (int k = 0; k < D; ++k)
            {
                const int m = int(std::ceil(reach/w[k]));
                lo[k] = std::max(0, c[k] - m);
                hi[k] = std::min(nb[k] - 1, c[k] + m);
                o[k] = lo[k];
            }
            while (true)
            {
                long row = 0;
                for (int k = D - 1; k >= 1; --k) row = row*nb[k] + o[k];
                row *= nb[0];
                const int q0 = start[row + lo[0]];
                const int q1 = start[row + hi[0] + 1];
                if (cand.size() < nc + (q1 - q0)) cand.resize(2*(nc + q1 - q0));
                int sq = q0;
#ifdef AEOLIAN_DEM_AVX512
                // (eight candidates at a time, the last fewer under a mask:
                // within() on the lanes, its operations in its order, and
                // the same exclusions)
                {
                    const __m512d half = _mm512_set1_pd(0.5);
                    const __m512d rp = _mm512_set1_pd(br[sp]);
                    const __m512d sp2 = _mm512_set1_pd(bs[sp]);
                    __m512d xp[D];
                    for (int k = 0; k < D; ++k) xp[k] = _mm512_set1_pd(bx[sp][k]);
                    for (; sq < q1; sq += 8)
                    {
                        const __mmask8 in = q1 - sq >= 8
                            ? __mmask8(0xff) : __mmask8((1u << (q1 - sq)) - 1);
                        __m512d d2 = _mm512_setzero_pd();
                        for (int k = 0; k < D; ++k)
                        {
                            const __m512d e = _mm512_sub_pd
                            (
                                _mm512_maskz_loadu_pd(in, S.bxc[k].data() + sq),
                                xp[k]
                            );
                            d2 = _mm512_add_pd(d2, _mm512_mul_pd(e, e));
                        }
                        const __m512d rc = _mm512_add_pd
                        (
                            _mm512_add_pd
                            (
                                rp, _mm512_maskz_loadu_pd(in, br.data() + sq)
                            ),
                            _mm512_mul_pd
                            (
                                half,
                                _mm512_add_pd
                                (
                                    sp2, _mm512_maskz_loadu_pd(in, bs.data() + sq)
                                )
                            )
                        );
                        unsigned m = _mm512_mask_cmp_pd_mask
                        (
                            in, d2, _mm512_mul_pd(rc, rc), _CMP_LT_OQ
                        );
                        while (m)
                        {
                            // (not itself, nor a fast grain with a wider
                            // skin, or as wide and before it)
                            const int q = sq + __builtin_ctz(m);
                            m &= m - 1;
                            if
                            (
                                q == sp
                             || (
                                    fast[q]
                                 && (bs[q] > bs[sp] || (bs[q] == bs[sp] && q < sp))
                                )
                            )
                            {
                                continue;
                            }
                            cand[nc++] = {{sp, q}};
                        }
                    }
                }
#endif
                for (; sq < q1; ++sq)
                {
                    cand[nc] = {{sp, sq}};
                    const bool later =
                        (bs[sq] > bs[sp]) | ((bs[sq] == bs[sp]) & (sq < sp));
                    nc += (sq != sp) & !(fast[sq] & later) & within(sp, sq);
                }
                int k = 1;
                while (k < D && ++o[k] > hi[k]) { o[k] = lo[k]; ++k; }
                if (k == D) break;
            }
        }
        for (std::size_t k = 0; k < nc; ++k) addPair(cand[k][0], cand[k][1]);
    }

    // Walls
    wp_.clear(); ww_.clear();
    for (int i = 0; i < nLocal_; ++i)
    {
        // (a fixed grain has no wall contacts)
        if (hasFixed_ && invM_[i] == 0) continue;
        for (int w = 0; w < int(walls_.size()); ++w)
        {
            const double h = dot(x_[i] - walls_[w].p, walls_[w].n);
            if (h < r_[i] + skin0_[i])
            {
                wp_.push_back(i);
                ww_.push_back(w);
            }
        }
    }

    // Accumulation targets: the local particle, the source of a periodic
    // image, or the sink slot nLocal for another processor's ghost
    pta_.resize(pa_.size());
    ptb_.resize(pb_.size());
    for (std::size_t c = 0; c < pa_.size(); ++c)
    {
        const int ta = target(pa_[c]), tb = target(pb_[c]);
        pta_[c] = ta >= 0 ? ta : nLocal_;
        ptb_[c] = tb >= 0 ? tb : nLocal_;
    }

    // Carry the histories over
    pDt_.assign(pa_.size(), Rot<D>::zero());
    pFn_.assign(pa_.size(), 0.0);
    pGt_.assign(pa_.size(), Rot<D>::zero());
    pNp_.assign(pa_.size(), Vec<D>::zero());
    wDt_.assign(wp_.size(), Rot<D>::zero());
    wFn_.assign(wp_.size(), 0.0);
    wGt_.assign(wp_.size(), Rot<D>::zero());
    if (hValid_)
    {
        // Each pair is generated by the same local particle at every build:
        // its previous histories are a short list to scan
        for (std::size_t c = 0; c < pa_.size(); ++c)
        {
            const int i = pown_[c];
            const GlobalId partner = gid_[pa_[c] == i ? pb_[c] : pa_[c]];
            for (int h = hStart_[i]; h < hStart_[i + 1]; ++h)
            {
                if (hGid_[h] == partner)
                {
                    pDt_[c] = hDt_[h];
                    pFn_[c] = hFn_[h];
                    pGt_[c] = hGt_[h];
                    pNp_[c] = hNp_[h];
                    break;
                }
            }
        }
        for (std::size_t c = 0; c < wp_.size(); ++c)
        {
            const int i = wp_[c];
            const GlobalId partner = -GlobalId(ww_[c]) - 1;
            for (int h = hStart_[i]; h < hStart_[i + 1]; ++h)
            {
                if (hGid_[h] == partner)
                {
                    wDt_[c] = hDt_[h];
                    wFn_[c] = hFn_[h];
                    wGt_[c] = hGt_[h];
                    break;
                }
            }
        }
        hValid_ = false;
    }
    if (!pending_.empty())
    {
        for (std::size_t c = 0; c < pa_.size(); ++c)
        {
            auto it = pending_.find(key(gid_[pa_[c]], gid_[pb_[c]]));
            if (it != pending_.end())
            {
                pDt_[c] = it->second.deltaT;
                pFn_[c] = it->second.fnPrev;
                pGt_[c] = it->second.gPrev;
                pNp_[c] = it->second.nPrev;
            }
        }
        for (std::size_t c = 0; c < wp_.size(); ++c)
        {
            auto it = pending_.find(key(gid_[wp_[c]], -GlobalId(ww_[c]) - 1));
            if (it != pending_.end())
            {
                wDt_[c] = it->second.deltaT;
                wFn_[c] = it->second.fnPrev;
                wGt_[c] = it->second.gPrev;
            }
        }
        pending_.clear();
    }

    // Pairs in contact at the last step first, then those the contact
    // test's quick rejection would not reject now (a gap within what the
    // pair can close in one step), then the rest: until the next build
    // the test then takes the same branch for long runs of pairs, and the
    // two-at-a-time path seldom pairs a rejected lane with a computed one
    {
        std::vector<std::size_t>& order = S.permutation;
        std::vector<char>& near = S.near;
        order.clear();
        order.reserve(pa_.size());
        near.assign(pa_.size(), 0);
        const double dt = set_.dt;
        for (std::size_t c = 0; c < pa_.size(); ++c)
        {
            if (pFn_[c] != 0) { order.push_back(c); continue; }
            const int a = pa_[c], b = pb_[c];
            const double rr = r_[a] + r_[b]
              + relativeTravel(v_[a] - v_[b], aPrev_[a] - aPrev_[b], 0, dt);
            near[c] = magSqr(x_[b] - x_[a]) <= rr*rr;
        }
        for (std::size_t c = 0; c < pa_.size(); ++c)
        {
            if (near[c]) order.push_back(c);
        }
        for (std::size_t c = 0; c < pa_.size(); ++c)
        {
            if (pFn_[c] == 0 && !near[c]) order.push_back(c);
        }
        permuteList(pa_, order, S.ints); permuteList(pb_, order, S.ints);
        permuteList(pown_, order, S.ints);
        permuteList(pta_, order, S.ints); permuteList(ptb_, order, S.ints);
        permuteList(pDt_, order, S.tangents);
        permuteList(pFn_, order, S.doubles);
        permuteList(pGt_, order, S.tangents);
        permuteList(pNp_, order, S.vecs);
    }

    x0_.assign(x_.begin(), x_.begin() + nLocal_);
    frameSteps_ = 0;
    if (magSqr(frameV_) > 0) x0Build_ = x0_;
    else x0Build_.clear();
    fixedSkinMin_ = std::numeric_limits<double>::infinity();
    if (hasFixed_ && !x0Build_.empty())
    {
        for (int i = 0; i < nLocal_; ++i)
        {
            if (invM_[i] == 0) fixedSkinMin_ = std::min(fixedSkinMin_, skin0_[i]);
        }
    }

    // Whether every local is more than its skin from every reflecting
    // plane: then, until a grain has moved by half its skin (moved_, which
    // forces the next build), none can have reached one
    reflectorsClear_ = true;
    for (const Reflector<D>& rf : reflectors_)
    {
        for (int i = 0; i < nLocal_ && reflectorsClear_; ++i)
        {
            reflectorsClear_ = dot(x_[i] - rf.p, rf.n) > skin0_[i];
        }
    }
    needBuild_ = false;
    moved_ = false;
    indicesStable_ = true;
    ++stats_.nRebuilds;
    pairOtherValid_ = false;
}

// * * * * * * * * * * * * * * Instantiations  * * * * * * * * * * * * * * * //

// (each file instantiates the members it defines)
template class Engine<2>;
template class Engine<3>;

} // End namespace dem
} // End namespace aeolian

// ************************************************************************* //
