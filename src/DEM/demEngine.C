/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.
\*---------------------------------------------------------------------------*/

#include "demEngine.H"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <limits>

#if defined(__SSE2__) && !defined(AEOLIAN_DEM_NO_SSE2)
    // Two pairs at a time in the 2D pair loop (x86-64 always has SSE2;
    // -DAEOLIAN_DEM_NO_SSE2 keeps the plain loop)
    #include <emmintrin.h>
    #define AEOLIAN_DEM_SSE2
#endif

namespace aeolian
{
namespace dem
{

// * * * * * * * * * * * * * * * * Constructor  * * * * * * * * * * * * * * //

template<int D>
Engine<D>::Engine
(
    const Settings<D>& s,
    const Material& pair,
    const Material& wall
)
:
    set_(s),
    pairMat_(pair),
    wallMat_(wall)
{
    if (!(s.dt > 0))
    {
        throw std::invalid_argument("DEM time step must be positive");
    }
    if (!(s.skin > 0))
    {
        throw std::invalid_argument("neighbour-list skin must be positive");
    }
    for (int k = 0; k < D; ++k)
    {
        if (s.periodic[k] && !(s.hi[k] > s.lo[k]))
        {
            throw std::invalid_argument
            (
                "periodic direction with an empty box (hi <= lo)"
            );
        }
    }
}


// * * * * * * * * * * * * * * * * Set-up  * * * * * * * * * * * * * * * * //

template<int D>
int Engine<D>::addSpecies(double d, double rho)
{
    if (!(d > 0) || !(rho > 0))
    {
        throw std::invalid_argument
        (
            "particle diameter and density must be positive"
        );
    }
    species_.push_back(Species{d, rho});
    lawsValid_ = false;
    rMax_ = std::max(rMax_, 0.5*d);
    return int(species_.size()) - 1;
}


template<int D>
void Engine<D>::addWall(const Vec<D>& p, const Vec<D>& n, const std::string& nm)
{
    const double m = mag(n);
    if (!(m > 0)) throw std::invalid_argument("wall normal is zero");
    walls_.push_back(Wall<D>{p, (1.0/m)*n, nm});
    needBuild_ = true;
}


template<int D>
void Engine<D>::addReflector
(
    const Vec<D>& p, const Vec<D>& n, const std::string& nm
)
{
    const double m = mag(n);
    if (!(m > 0)) throw std::invalid_argument("reflector normal is zero");
    reflectors_.push_back(Reflector<D>{p, (1.0/m)*n, nm});
    reflectorsClear_ = false;
}


template<int D>
void Engine<D>::buildLaws()
{
    const int ns = int(species_.size());
    pairOsc_.assign(ns*ns, NormalOscillator());
    pairInvDsum_.assign(ns*ns, 0.0);
    wallOsc_.assign(ns, NormalOscillator());
    for (int i = 0; i < ns; ++i)
    {
        const double mi = species_[i].mass();
        for (int j = 0; j < ns; ++j)
        {
            const double mj = species_[j].mass();
            pairInvDsum_[i*ns + j] = 2.0/(species_[i].d + species_[j].d);
            pairOsc_[i*ns + j] = NormalOscillator
            (
                pairMat_.kn, pairMat_.etan, mi*mj/(mi + mj), set_.dt,
                pairMat_.clampNormal
            );
        }
        wallOsc_[i] = NormalOscillator
        (
            wallMat_.kn, wallMat_.etan, mi, set_.dt, wallMat_.clampNormal
        );
    }
    lawsValid_ = true;
}


template<int D>
void Engine<D>::checkTimeStep() const
{
    const double dt = set_.dt;
    const int ns = int(species_.size());
    const double pi = 3.14159265358979323846;

    // Check one contact type: normal resolution, tangential stability
    bool warnedPair = false, warnedWall = false;
    auto check = [&](const Material& m, double meff, double la2I,
        const char* what, bool& warned)
    {
        // Relaxation or contact time of the normal spring-dashpot: an
        // over-damped contact never releases; use its fastest time scale
        const double gam = 0.5*m.etan/meff;
        const double w0 = std::sqrt(m.kn/meff);
        double tc;
        if (w0 > gam) tc = pi/std::sqrt(w0*w0 - gam*gam);
        else tc = pi/(gam + std::sqrt(gam*gam - w0*w0));
        const double steps = tc/dt;

        // Tangential spring-dashpot with the rotational inertia:
        // 1/mt = 1/meff + sum l^2/I
        const double mt = 1.0/(1.0/meff + la2I);
        const double wt = std::sqrt(m.kt/mt);
        const double dampT = m.etat*dt/mt;

        std::ostringstream os;
        if (steps < set_.minStepsPerContact)
        {
            os  << "DEM time step " << dt << " s resolves a " << what
                << " contact (k = " << m.kn << " N/m, eta = " << m.etan
                << " N s/m, effective mass " << meff << " kg, "
                << (w0 > gam ? "contact duration " : "over-damped: fastest"
                    " relaxation time ")
                << tc << " s) in " << steps
                << " steps, fewer than minStepsPerContact = "
                << set_.minStepsPerContact << ". Reduce the DEM time step"
                << " to at most " << tc/set_.minStepsPerContact
                << " s (or raise the number of DEM sub-steps per gas step),"
                << " or lower the stiffness.";
            throw std::invalid_argument(os.str());
        }
        if (m.mu > 0 && (wt*dt > 1.2 || dampT > 1.5))
        {
            os  << "DEM time step " << dt << " s is too large for the "
                << what << " tangential spring-dashpot (kt = " << m.kt
                << " N/m, eta_t = " << m.etat << " N s/m, tangential mass "
                << mt << " kg: w_t dt = " << wt*dt << " (limit 1.2), "
                << "eta_t dt/m_t = " << dampT << " (limit 1.5)). Reduce the"
                << " DEM time step to at most "
                << std::min(1.2/wt, 1.5*mt/std::max(m.etat, 1e-300))
                << " s, or lower kt or eta_t.";
            throw std::invalid_argument(os.str());
        }

        // Within the one-contact limits a packing, where a grain's several
        // contacts are coupled through its spin, is stable only up to
        // about w_t dt 1.05 and eta_t dt/m_t 1.1 (with the spin's own
        // dashpots implicit; measured on a 600-grain bed, testDEM
        // tangentialDampingPacking); beyond, a bed never comes to rest (an
        // agitation bounded only by the Coulomb cap) and the run goes on:
        // a warning, once per contact type
        if (m.mu > 0 && guard_ && !warned && (wt*dt > 1.05 || dampT > 1.1))
        {
            warned = true;
            os  << "the " << what << " tangential spring-dashpot (kt = "
                << m.kt << " N/m, eta_t = " << m.etat << " N s/m, tangential"
                << " mass " << mt << " kg, the spins included) is stiff for"
                << " the DEM step " << dt << " s: w_t dt = " << wt*dt
                << ", eta_t dt/m_t = " << dampT << ". Stable for one contact"
                << " (the limits 1.2 and 1.5), but in a packing, where a"
                << " grain has several contacts, only up to about 1.05 and"
                << " 1.1: a bed then never comes to rest (an agitation"
                << " bounded by the Coulomb cap; contacts open and close"
                << " every few steps). For a bed at rest lower the DEM step"
                << " to " << std::min(1.05/wt, 1.1*mt/std::max(m.etat, 1e-300))
                << " s or less (more DEM sub-steps per gas step), or kt and"
                << " eta_t.";
            guard_->warning(os.str());
        }
    };

    for (int i = 0; i < ns; ++i)
    {
        const Species& si = species_[i];
        const double ri = 0.5*si.d;
        for (int j = i; j < ns; ++j)
        {
            const Species& sj = species_[j];
            const double rj = 0.5*sj.d;
            const double meff = si.mass()*sj.mass()/(si.mass() + sj.mass());
            check(pairMat_, meff, ri*ri/si.inertia() + rj*rj/sj.inertia(),
                "particle-particle", warnedPair);
        }
        if (!walls_.empty())
        {
            check
            (
                wallMat_, si.mass(), ri*ri/si.inertia(), "particle-wall",
                warnedWall
            );
        }
    }
}


// * * * * * * * * * * * * * * * * Particles  * * * * * * * * * * * * * * * //

template<int D>
int Engine<D>::add
(
    GlobalId id, int s, const Vec<D>& x, const Vec<D>& v, const Spin& w
)
{
    if (s < 0 || s >= int(species_.size()))
    {
        throw std::invalid_argument("unknown particle species");
    }
    dropGhosts();
    indicesStable_ = false;

    const int i = nLocal_++;
    gid_.push_back(id);
    spc_.push_back(s);
    x_.push_back(x);
    v_.push_back(v);
    w_.push_back(w);
    aPrev_.push_back(Vec<D>::zero());
    r_.push_back(0.5*species_[s].d);
    invM_.push_back(1.0/species_[s].mass());
    uf_.push_back(Vec<D>::zero());
    alpha_.push_back(1.0);
    dragBeta_.push_back(0.0);
    dragUr_.push_back(-1.0);
    dragSlope_.push_back(0.0);
    dragImpulse_.push_back(Vec<D>::zero());
    needBuild_ = true;
    return i;
}


template<int D>
int Engine<D>::addGhost
(
    GlobalId id, int s, const Vec<D>& x, const Vec<D>& v, const Spin& w,
    const Vec<D>& aPrev, double skin
)
{
    gid_.push_back(id);
    spc_.push_back(s);
    x_.push_back(x);
    v_.push_back(v);
    w_.push_back(w);
    aPrev_.push_back(aPrev);
    r_.push_back(0.5*species_[s].d);
    invM_.push_back(1.0/species_[s].mass());
    ghostSrc_.push_back(-1);
    ghostShift_.push_back(Vec<D>::zero());
    ghostSkin_.push_back(skin > 0 ? skin : set_.skin);
    return int(x_.size()) - 1;
}


template<int D>
void Engine<D>::collectHistoryByOwner()
{
    // Compressed rows: the live histories of the pairs and wall contacts
    // generated by each local particle, keyed by the partner's id
    hStart_.assign(nLocal_ + 1, 0);
    const auto live = [](double fn, const Tangent& dt)
    {
        return fn != 0 || Kinematics<D>::magT(dt) != 0;
    };
    for (std::size_t c = 0; c < pa_.size(); ++c)
    {
        if (live(pFn_[c], pDt_[c])) ++hStart_[pown_[c] + 1];
    }
    for (std::size_t c = 0; c < wp_.size(); ++c)
    {
        if (live(wFn_[c], wDt_[c])) ++hStart_[wp_[c] + 1];
    }
    for (int i = 0; i < nLocal_; ++i) hStart_[i + 1] += hStart_[i];
    const int n = hStart_[nLocal_];
    hGid_.resize(n); hDt_.resize(n); hFn_.resize(n);
    std::vector<int>& fill = scratch_.fill;
    fill.assign(hStart_.begin(), hStart_.end() - 1);
    for (std::size_t c = 0; c < pa_.size(); ++c)
    {
        if (!live(pFn_[c], pDt_[c])) continue;
        const int i = pown_[c];
        const int h = fill[i]++;
        hGid_[h] = gid_[pa_[c] == i ? pb_[c] : pa_[c]];
        hDt_[h] = pDt_[c];
        hFn_[h] = pFn_[c];
    }
    for (std::size_t c = 0; c < wp_.size(); ++c)
    {
        if (!live(wFn_[c], wDt_[c])) continue;
        const int h = fill[wp_[c]]++;
        hGid_[h] = -GlobalId(ww_[c]) - 1;
        hDt_[h] = wDt_[c];
        hFn_[h] = wFn_[c];
    }
    hValid_ = true;
    pa_.clear(); pb_.clear(); pown_.clear(); pDt_.clear(); pFn_.clear();
    wp_.clear(); ww_.clear(); wDt_.clear(); wFn_.clear();
}


template<int D>
void Engine<D>::collectHistory()
{
    // Store the live histories by key; they are looked up at the build
    for (std::size_t c = 0; c < pa_.size(); ++c)
    {
        if (pFn_[c] != 0 || Kinematics<D>::magT(pDt_[c]) != 0)
        {
            const GlobalId a = gid_[pa_[c]], b = gid_[pb_[c]];
            pending_[key(a, b)] = HistoryEntry<D>{a, b, pDt_[c], pFn_[c]};
        }
    }
    for (std::size_t c = 0; c < wp_.size(); ++c)
    {
        if (wFn_[c] != 0 || Kinematics<D>::magT(wDt_[c]) != 0)
        {
            const GlobalId a = gid_[wp_[c]], b = -GlobalId(ww_[c]) - 1;
            pending_[key(a, b)] = HistoryEntry<D>{a, b, wDt_[c], wFn_[c]};
        }
    }
    pa_.clear(); pb_.clear(); pown_.clear(); pDt_.clear(); pFn_.clear();
    wp_.clear(); ww_.clear(); wDt_.clear(); wFn_.clear();
}


template<int D>
void Engine<D>::dropGhosts()
{
    // The histories refer to ghost indices: store them by global id first
    collectHistory();
    x_.resize(nLocal_); v_.resize(nLocal_); w_.resize(nLocal_);
    aPrev_.resize(nLocal_); gid_.resize(nLocal_); spc_.resize(nLocal_);
    r_.resize(nLocal_); invM_.resize(nLocal_);
    ghostSrc_.clear(); ghostShift_.clear(); ghostSkin_.clear();
}


template<int D>
void Engine<D>::remove(int i)
{
    dropGhosts();
    indicesStable_ = false;
    const int last = nLocal_ - 1;
    if (i != last)
    {
        gid_[i] = gid_[last]; spc_[i] = spc_[last];
        x_[i] = x_[last]; v_[i] = v_[last]; w_[i] = w_[last];
        aPrev_[i] = aPrev_[last]; r_[i] = r_[last]; invM_[i] = invM_[last];
        uf_[i] = uf_[last]; alpha_[i] = alpha_[last];
        dragBeta_[i] = dragBeta_[last]; dragUr_[i] = dragUr_[last];
        dragSlope_[i] = dragSlope_[last];
        dragImpulse_[i] = dragImpulse_[last];
    }
    gid_.pop_back(); spc_.pop_back(); x_.pop_back(); v_.pop_back();
    w_.pop_back(); aPrev_.pop_back(); r_.pop_back(); invM_.pop_back();
    uf_.pop_back(); alpha_.pop_back(); dragImpulse_.pop_back();
    dragBeta_.pop_back(); dragUr_.pop_back(); dragSlope_.pop_back();
    --nLocal_;
    needBuild_ = true;
}


namespace
{
    //- a[k] = a_old[order[k]] for k < order.size()
    template<class T>
    void gather(std::vector<T>& a, const std::vector<int>& order)
    {
        std::vector<T> b(a.size());
        for (std::size_t k = 0; k < order.size(); ++k) b[k] = a[order[k]];
        a.swap(b);
    }
}


template<int D>
std::vector<int> Engine<D>::spatialOrder(double h) const
{
    if (!(h > 0))
    {
        throw std::invalid_argument("spatialOrder: column width must be > 0");
    }
    // Column keys relative to the lowest position (periodic positions are
    // wrapped only at builds: a grain just across the box keeps its column
    // beyond the last, which costs nothing here)
    Vec<D> lo;
    for (int k = 0; k < D; ++k) lo[k] = std::numeric_limits<double>::max();
    for (int i = 0; i < nLocal_; ++i)
    {
        for (int k = 0; k < D; ++k) lo[k] = std::min(lo[k], x_[i][k]);
    }
    struct Key { long col; double y; GlobalId id; int i; };
    std::vector<Key> keys(nLocal_);
    for (int i = 0; i < nLocal_; ++i)
    {
        long col = long(std::floor((x_[i][0] - lo[0])/h));
        if (D == 3)
        {
            const long cz = long(std::floor((x_[i][D - 1] - lo[D - 1])/h));
            col = (col << 24) + cz;
        }
        keys[i] = Key{col, x_[i][1], gid_[i], i};
    }
    std::sort
    (
        keys.begin(), keys.end(),
        [](const Key& a, const Key& b)
        {
            if (a.col != b.col) return a.col < b.col;
            if (a.y != b.y) return a.y < b.y;
            return a.id < b.id;
        }
    );
    std::vector<int> order(nLocal_);
    for (int k = 0; k < nLocal_; ++k) order[k] = keys[k].i;
    return order;
}


template<int D>
void Engine<D>::permute(const std::vector<int>& order)
{
    std::vector<char> seen(nLocal_, 0);
    bool valid = int(order.size()) == nLocal_;
    for (std::size_t k = 0; valid && k < order.size(); ++k)
    {
        const int i = order[k];
        valid = i >= 0 && i < nLocal_ && !seen[i];
        if (valid) seen[i] = 1;
    }
    if (!valid)
    {
        throw std::invalid_argument
        (
            "permute: the order is not a permutation of the local particles"
        );
    }
    // (the histories refer to indices: by global id from here to the build)
    dropGhosts();
    indicesStable_ = false;
    gather(gid_, order); gather(spc_, order);
    gather(x_, order); gather(v_, order); gather(w_, order);
    gather(aPrev_, order); gather(r_, order); gather(invM_, order);
    gather(uf_, order); gather(alpha_, order);
    gather(dragBeta_, order); gather(dragUr_, order);
    gather(dragSlope_, order); gather(dragImpulse_, order);
    needBuild_ = true;
}


template<int D>
void Engine<D>::clear()
{
    nLocal_ = 0;
    gid_.clear(); spc_.clear(); x_.clear(); v_.clear(); w_.clear();
    aPrev_.clear(); r_.clear(); invM_.clear(); ghostSrc_.clear();
    ghostShift_.clear(); ghostSkin_.clear();
    uf_.clear(); alpha_.clear(); dragImpulse_.clear();
    dragBeta_.clear(); dragUr_.clear(); dragSlope_.clear();
    pa_.clear(); pb_.clear(); pDt_.clear(); pFn_.clear();
    wp_.clear(); ww_.clear(); wDt_.clear(); wFn_.clear();
    pending_.clear();
    hValid_ = false;
    indicesStable_ = false;
    needBuild_ = true;
}


template<int D>
std::vector<HistoryEntry<D>> Engine<D>::exportHistory(int i) const
{
    std::vector<HistoryEntry<D>> out;
    const GlobalId id = gid_[i];
    for (std::size_t c = 0; c < pa_.size(); ++c)
    {
        const GlobalId a = gid_[pa_[c]], b = gid_[pb_[c]];
        if ((a == id || b == id)
         && (pFn_[c] != 0 || Kinematics<D>::magT(pDt_[c]) != 0))
        {
            out.push_back(HistoryEntry<D>{a, b, pDt_[c], pFn_[c]});
        }
    }
    for (std::size_t c = 0; c < wp_.size(); ++c)
    {
        if
        (
            gid_[wp_[c]] == id
         && (wFn_[c] != 0 || Kinematics<D>::magT(wDt_[c]) != 0)
        )
        {
            out.push_back
            (
                HistoryEntry<D>{id, -GlobalId(ww_[c]) - 1, wDt_[c], wFn_[c]}
            );
        }
    }
    for (const auto& kv : pending_)
    {
        if (kv.second.a == id || kv.second.b == id) out.push_back(kv.second);
    }
    return out;
}


template<int D>
std::vector<std::vector<HistoryEntry<D>>> Engine<D>::exportHistories() const
{
    // One pass over the lists: entry lists of every local particle, each
    // the same (and in the same order) as exportHistory(i)
    std::vector<std::vector<HistoryEntry<D>>> out(nLocal_);
    const auto owner = [&](int j)
    {
        return j < nLocal_ ? j : ghostSrc_[j - nLocal_];
    };
    for (std::size_t c = 0; c < pa_.size(); ++c)
    {
        if (pFn_[c] != 0 || Kinematics<D>::magT(pDt_[c]) != 0)
        {
            const HistoryEntry<D> h
                {gid_[pa_[c]], gid_[pb_[c]], pDt_[c], pFn_[c]};
            const int i = owner(pa_[c]), j = owner(pb_[c]);
            if (i >= 0) out[i].push_back(h);
            if (j >= 0 && j != i) out[j].push_back(h);
        }
    }
    for (std::size_t c = 0; c < wp_.size(); ++c)
    {
        if (wFn_[c] != 0 || Kinematics<D>::magT(wDt_[c]) != 0)
        {
            const int i = wp_[c];
            out[i].push_back
            (
                HistoryEntry<D>
                    {gid_[i], -GlobalId(ww_[c]) - 1, wDt_[c], wFn_[c]}
            );
        }
    }
    if (!pending_.empty())
    {
        std::unordered_map<GlobalId, int> local;
        for (int i = 0; i < nLocal_; ++i) local[gid_[i]] = i;
        for (const auto& kv : pending_)
        {
            const auto ia = local.find(kv.second.a);
            const auto ib = local.find(kv.second.b);
            const int i = ia == local.end() ? -1 : ia->second;
            const int j = ib == local.end() ? -1 : ib->second;
            if (i >= 0) out[i].push_back(kv.second);
            if (j >= 0 && j != i) out[j].push_back(kv.second);
        }
    }
    return out;
}


template<int D>
void Engine<D>::importHistory(const std::vector<HistoryEntry<D>>& h)
{
    if (h.empty()) return;
    for (const HistoryEntry<D>& e : h)
    {
        pending_[key(e.a, e.b)] = e;
    }
    needBuild_ = true;
}


template<int D>
void Engine<D>::resetDragImpulse()
{
    std::fill(dragImpulse_.begin(), dragImpulse_.end(), Vec<D>::zero());
}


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
    for (int k = 0; k < D; ++k)
    {
        if (!set_.periodic[k]) continue;
        const double L = set_.hi[k] - set_.lo[k];
        if (range > 0.5*L)
        {
            throw std::invalid_argument
            (
                "periodic length is shorter than twice the interaction range"
            );
        }
        // Images of locals and of the ghosts made so far (corners)
        const int n = int(x_.size());
        for (int i = 0; i < n; ++i)
        {
            const double xi = x_[i][k];
            double shift = 0;
            if (xi < set_.lo[k] + range) shift = L;
            else if (xi >= set_.hi[k] - range) shift = -L;
            else continue;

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
            r_.push_back(r_[i]);
            invM_.push_back(invM_[i]);
            ghostSrc_.push_back(src);
            ghostShift_.push_back(sh);
            ghostSkin_.push_back
            (
                i < nLocal_ ? skin0_[i] : ghostSkin_[i - nLocal_]
            );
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
        }
    }
    // Periodic images of remote ghosts: between builds the exchange
    // refreshes them itself (Engine::step)
}


namespace
{
    //- A bound of how far a pair can close within a step dt in free
    //  flight, from its relative velocity dv, relative acceleration da
    //  and the acceleration aFn of its own force of the last step (the
    //  approach dot(dv, n) dt + (dot(da, n) + aFn) dt^2/2 of the contact
    //  test, bounded for any normal n: L1 norms bound the Euclidean ones,
    //  no square roots). Grains of a bed move together: their relative
    //  motion is far smaller than the travel of each
    template<int D>
    inline double relativeTravel
    (
        const Vec<D>& dv, const Vec<D>& da, const double aFn, const double dt
    )
    {
        double vs = 0, as = 0;
        for (int k = 0; k < D; ++k)
        {
            vs += std::abs(dv[k]);
            as += std::abs(da[k]);
        }
        as += std::abs(aFn);
        return (vs + (0.5*dt)*as)*dt;
    }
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
            }
        }
    }

    // Skins of the locals: the base skin, or for a grain that would use it
    // up within skinSteps steps its travel over them, twice, up to
    // maxSkin x skin
    skin0_.assign(nLocal_, set_.skin);
    double sMax = set_.skin;
    if (set_.maxSkin > 1)
    {
        const double T = set_.skinSteps*set_.dt;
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
            const double travel = T*(mag(v_[i]) + 0.5*T*mag(aPrev_[i]));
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
        bs[s] = i < nLocal_ ? skin0_[i] : ghostSkin_[i - nLocal_];
        if (bs[s] > set_.skin) fastSorted.push_back(s);
    }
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
        if (gid_[i] < gid_[j]) { pa_.push_back(i); pb_.push_back(j); }
        else { pa_.push_back(j); pb_.push_back(i); }
        pown_.push_back(i);
    };
    // Within the pair cutoff (radii and half the two skins)
    auto within = [&](int sp, int sq)
    {
        const double rc = br[sp] + br[sq] + 0.5*(bs[sp] + bs[sq]);
        return magSqr(bx[sq] - bx[sp]) < rc*rc;
    };
    auto add = [&](int sp, int sq)
    {
        if (within(sp, sq)) addPair(sp, sq);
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

    // Fast grains: every candidate within the widest cutoff, over as many
    // bins as it spans (a pair of two fast grains from the first of them)
    if (!fastSorted.empty())
    {
        int m[D];
        for (int k = 0; k < D; ++k)
        {
            const double w = inv[k] > 0 ? 1/inv[k] : 1;
            m[k] = int(std::ceil((2*rMax_ + sMax)/w));
        }
        for (const int sp : fastSorted)
        {
            int c[D];
            {
                long bb = binOf[order[sp]];
                for (int k = 0; k < D; ++k) { c[k] = int(bb % nb[k]); bb /= nb[k]; }
            }
            int lo[D], hi[D], o[D];
            for (int k = 0; k < D; ++k)
            {
                lo[k] = std::max(0, c[k] - m[k]);
                hi[k] = std::min(nb[k] - 1, c[k] + m[k]);
                o[k] = lo[k];
            }
            while (true)
            {
                long bIdx = 0;
                for (int k = D - 1; k >= 0; --k) bIdx = bIdx*nb[k] + o[k];
                for (int sq = start[bIdx]; sq < start[bIdx + 1]; ++sq)
                {
                    if (sq == sp || (fast[sq] && sq < sp)) continue;
                    add(sp, sq);
                }
                int k = 0;
                while (k < D && ++o[k] > hi[k]) { o[k] = lo[k]; ++k; }
                if (k == D) break;
            }
        }
    }

    // Walls
    wp_.clear(); ww_.clear();
    for (int i = 0; i < nLocal_; ++i)
    {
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
    wDt_.assign(wp_.size(), Rot<D>::zero());
    wFn_.assign(wp_.size(), 0.0);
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
            }
        }
        for (std::size_t c = 0; c < wp_.size(); ++c)
        {
            auto it = pending_.find(key(gid_[wp_[c]], -GlobalId(ww_[c]) - 1));
            if (it != pending_.end())
            {
                wDt_[c] = it->second.deltaT;
                wFn_[c] = it->second.fnPrev;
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
    }

    x0_.assign(x_.begin(), x_.begin() + nLocal_);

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
}


// * * * * * * * * * * * * * * * * Contacts  * * * * * * * * * * * * * * * * //

namespace
{
    //- Tangential spring-dashpot of a contact over its time in contact tIn
    //  this step: the spring takes the slip, the force is capped by
    //  Coulomb's mu |f_n| and, when sliding, the spring is scaled back to
    //  the cap (not reset). Returns the force on the first body.
    template<class Tangent, class K>
    inline Tangent tangentialForce
    (
        const Material& m, double invKt, Tangent& dT, const Tangent& vt,
        double tIn, double fnAbs, bool& slide
    )
    {
        dT += vt*tIn;
        Tangent ft = -m.kt*dT - m.etat*vt;
        const double cap = m.mu*fnAbs;
        slide = K::magT(ft) > cap;
        if (slide)
        {
            K::scaleTo(ft, cap);
            dT = (-invKt)*(ft + m.etat*vt);
        }
        return ft;
    }

    //- The same in 2D (a scalar tangent), without a branch: whether a
    //  contact slides is data-dependent and unpredictable
    template<>
    inline double tangentialForce<double, Kinematics<2>>
    (
        const Material& m, double invKt, double& dT, const double& vt,
        double tIn, double fnAbs, bool& slide
    )
    {
        dT += vt*tIn;
        const double ft = -m.kt*dT - m.etat*vt;
        const double cap = m.mu*fnAbs;
        slide = std::abs(ft) > cap;
        const double fc = slide ? std::copysign(cap, ft) : ft;
        const double dTs = (-invKt)*(fc + m.etat*vt);
        dT = slide ? dTs : dT;
        return fc;
    }
}

#ifdef AEOLIAN_DEM_SSE2
namespace
{
    //- p[i0] - p[j0] and p[i1] - p[j1] (two pairs), as the x and y
    //  components of both pairs
    inline void differenceXY
    (
        const Vec<2>* __restrict p, int i0, int j0, int i1, int j1,
        __m128d& X, __m128d& Y
    )
    {
        const __m128d e0 =
            _mm_sub_pd(_mm_loadu_pd(p[i0].c), _mm_loadu_pd(p[j0].c));
        const __m128d e1 =
            _mm_sub_pd(_mm_loadu_pd(p[i1].c), _mm_loadu_pd(p[j1].c));
        X = _mm_unpacklo_pd(e0, e1);
        Y = _mm_unpackhi_pd(e0, e1);
    }

    inline double lane0(__m128d a) { return _mm_cvtsd_f64(a); }
    inline double lane1(__m128d a)
    {
        return _mm_cvtsd_f64(_mm_unpackhi_pd(a, a));
    }

    //- The update of the locals in 2D (integrateLocals' second pass) with
    //  the x and y components of each vector in one SSE2 register: the
    //  operations of the plain loop in its order, so bitwise the same
    //  results. notFinite and moved as there (the finiteness sums in
    //  another order: only their being zero counts)
    template<bool Drag>
    inline void updateSSE2
    (
        const int n, const double dt, const double invDt, const double gx,
        const double gy, const double* __restrict invM,
        const int* __restrict spc,
        Vec<2>* __restrict x, Vec<2>* __restrict v, double* __restrict w,
        Vec<2>* __restrict aPrev, Vec<2>* __restrict imp,
        Vec<2>* __restrict mom, double* __restrict timp,
        double* __restrict tdamp, const Vec<2>* __restrict x0,
        const double* __restrict skin0, const Vec<2>* __restrict uf,
        const double* __restrict coef, Vec<2>* __restrict dragImpulse,
        const double* sm, const double* si, double& notFinite,
        double& moved
    )
    {
        const __m128d zero = _mm_setzero_pd();
        const __m128d dtv = _mm_set1_pd(dt);
        const __m128d invDtv = _mm_set1_pd(invDt);
        const __m128d gv = _mm_set_pd(gy, gx);
        const __m128d dtg = _mm_mul_pd(gv, dtv);
        const __m128d hg = _mm_mul_pd(gv, _mm_set1_pd(0.5*dt*dt));
        __m128d nf = zero;
        double nfw = 0, mv = moved;
        for (int i = 0; i < n; ++i)
        {
            const int sp = spc[i];
            const __m128d im = _mm_set1_pd(invM[i]);
            const __m128d v0 = _mm_loadu_pd(v[i].c);
            // v1 = v0 + dt g + im imp, x1 = x + dt v0 + dt^2/2 g + im mom
            __m128d v1 = _mm_add_pd
            (
                _mm_add_pd(v0, dtg), _mm_mul_pd(_mm_loadu_pd(imp[i].c), im)
            );
            __m128d x1 = _mm_add_pd
            (
                _mm_add_pd
                (
                    _mm_add_pd(_mm_loadu_pd(x[i].c), _mm_mul_pd(v0, dtv)),
                    hg
                ),
                _mm_mul_pd(_mm_loadu_pd(mom[i].c), im)
            );
            _mm_storeu_pd(imp[i].c, zero);
            _mm_storeu_pd(mom[i].c, zero);
            if (Drag)
            {
                const __m128d ur = _mm_sub_pd(_mm_loadu_pd(uf[i].c), v0);
                const __m128d A = _mm_mul_pd(_mm_sub_pd(v1, v0), invDtv);
                const __m128d f = _mm_set1_pd(coef[3*i]);
                const __m128d g1 = _mm_set1_pd(coef[3*i + 1]);
                const __m128d g2 = _mm_set1_pd(coef[3*i + 2]);
                const __m128d dvd =
                    _mm_sub_pd(_mm_mul_pd(ur, f), _mm_mul_pd(A, g1));
                v1 = _mm_add_pd(v1, dvd);
                x1 = _mm_add_pd
                (
                    x1, _mm_add_pd(_mm_mul_pd(ur, g1), _mm_mul_pd(A, g2))
                );
                _mm_storeu_pd
                (
                    dragImpulse[i].c,
                    _mm_add_pd
                    (
                        _mm_loadu_pd(dragImpulse[i].c),
                        _mm_mul_pd(dvd, _mm_set1_pd(sm[sp]))
                    )
                );
            }
            w[i] += (si[sp]/(1 + si[sp]*tdamp[i]))*timp[i];
            timp[i] = 0;
            tdamp[i] = 0;
            _mm_storeu_pd(aPrev[i].c, _mm_mul_pd(_mm_sub_pd(v1, v0), invDtv));
            _mm_storeu_pd(v[i].c, v1);
            _mm_storeu_pd(x[i].c, x1);

            nf = _mm_add_pd
            (
                nf, _mm_add_pd(_mm_sub_pd(x1, x1), _mm_sub_pd(v1, v1))
            );
            nfw += std::abs(w[i] - w[i]);
            const __m128d d = _mm_sub_pd(x1, _mm_loadu_pd(x0[i].c));
            const __m128d d2 = _mm_mul_pd(d, d);
            const double s0 = skin0[i];
            mv = std::max(mv, ((0 + lane0(d2)) + lane1(d2)) - 0.25*s0*s0);
        }
        notFinite += nfw + lane0(nf) + lane1(nf);
        moved = mv;
    }


    //- The quick rejection of pair() on two lanes, in the order of
    //  relativeTravel(): all bits set in a lane apart by more than it can
    //  close within the step (DX, DY: x_b - x_a; DV, DA: v_a - v_b and
    //  ap_a - ap_b; pf: the pairs' forces of the last step)
    inline __m128d quickRejection
    (
        const __m128d DX, const __m128d DY, const __m128d DVX,
        const __m128d DVY, const __m128d DAX, const __m128d DAY,
        const __m128d pf, const __m128d invMsum, const __m128d rs,
        const __m128d dt, const __m128d halfDt
    )
    {
        const __m128d zero = _mm_setzero_pd();
        const __m128d sign = _mm_set1_pd(-0.0);
        const __m128d dist2 = _mm_add_pd
        (
            _mm_add_pd(zero, _mm_mul_pd(DX, DX)), _mm_mul_pd(DY, DY)
        );
        const __m128d vs = _mm_add_pd
        (
            _mm_add_pd(zero, _mm_andnot_pd(sign, DVX)),
            _mm_andnot_pd(sign, DVY)
        );
        const __m128d as = _mm_add_pd
        (
            _mm_add_pd
            (
                _mm_add_pd(zero, _mm_andnot_pd(sign, DAX)),
                _mm_andnot_pd(sign, DAY)
            ),
            _mm_andnot_pd(sign, _mm_mul_pd(pf, invMsum))
        );
        const __m128d rr = _mm_add_pd
        (
            rs, _mm_mul_pd(_mm_add_pd(vs, _mm_mul_pd(halfDt, as)), dt)
        );
        return _mm_cmpgt_pd(dist2, _mm_mul_pd(rr, rr));
    }

    //- Two pairs at a time, 2D, one species: the operations of pair() in
    //  the same order on both lanes (bitwise the same results). Returns
    //  the number of pairs done (even). A lane may be apart, in contact
    //  over the whole step, or in a free flight that does not reach
    //  contact within the step; a couple with a lane in any other case
    //  (onset or release within the step) goes through pair().
    template<bool Friction, bool Sample, class F, class G>
    inline std::size_t pairsSSE2
    (
        const std::size_t np, F& pair, G& sample,
        const int* __restrict pa, const int* __restrict pb,
        const int* __restrict pta, const int* __restrict ptb,
        const Vec<2>* __restrict x, const Vec<2>* __restrict v,
        const Vec<2>* __restrict ap, const double* __restrict w,
        double* __restrict pFn,
        double* __restrict pDt, Vec<2>* __restrict imp,
        Vec<2>* __restrict mom, double* __restrict timp,
        double* __restrict tdamp,
        const NormalOscillator::FastPath& k, const double r0,
        const double invMsum0, const double invDsum0, const Material& pm,
        const double invKt, double& maxRatio, long& nContacts,
        long& nVectorised, unsigned* __restrict work,
        unsigned char* __restrict workApart
    )
    {
        const __m128d zero = _mm_setzero_pd();
        const __m128d sign = _mm_set1_pd(-0.0);
        const __m128d half = _mm_set1_pd(0.5);
        const __m128d one = _mm_set1_pd(1.0);
        const __m128d rs = _mm_set1_pd(2*r0);
        const __m128d r0v = _mm_set1_pd(r0);
        const __m128d dt = _mm_set1_pd(k.dt);
        const __m128d invDt = _mm_set1_pd(1.0/k.dt);
        const __m128d halfDt = _mm_set1_pd(0.5*k.dt);
        const __m128d meff = _mm_set1_pd(k.meff);
        const __m128d invK = _mm_set1_pd(k.invK);
        const __m128d M00 = _mm_set1_pd(k.M00), M01 = _mm_set1_pd(k.M01);
        const __m128d M10 = _mm_set1_pd(k.M10), M11 = _mm_set1_pd(k.M11);
        const __m128d invMsum = _mm_set1_pd(invMsum0);
        const __m128d negKt = _mm_set1_pd(-pm.kt);
        const __m128d etat = _mm_set1_pd(pm.etat);
        const __m128d mu = _mm_set1_pd(pm.mu);
        const __m128d negInvKt = _mm_set1_pd(-invKt);

        // Pass 1, without branches: the quick rejection of every couple.
        // A rejected lane's force and spring are zeroed here; the couples
        // with a lane not rejected are listed for pass 2 (in order: the
        // accumulations below keep the order of pair())
        std::size_t c = 0;
        std::size_t nw = 0;
        for (; c + 1 < np; c += 2)
        {
            const int a0 = pa[c], b0 = pb[c], a1 = pa[c + 1], b1 = pb[c + 1];
            __m128d DX, DY, DVX, DVY, DAX, DAY;
            differenceXY(x, b0, a0, b1, a1, DX, DY);
            differenceXY(v, a0, b0, a1, b1, DVX, DVY);
            differenceXY(ap, a0, b0, a1, b1, DAX, DAY);
            const __m128d pf = _mm_loadu_pd(pFn + c);
            const __m128d am =
                quickRejection
                (
                    DX, DY, DVX, DVY, DAX, DAY, pf, invMsum, rs, dt, halfDt
                );
            _mm_storeu_pd(pFn + c, _mm_andnot_pd(am, pf));
            if (Friction)
            {
                _mm_storeu_pd(pDt + c, _mm_andnot_pd(am, _mm_loadu_pd(pDt + c)));
            }
            const int apart = _mm_movemask_pd(am);
            work[nw] = unsigned(c);
            workApart[nw] = static_cast<unsigned char>(apart);
            nw += (apart != 3);
        }
        const std::size_t cEnd = c;

        // Pass 2: the couples with a lane not rejected
        for (std::size_t q = 0; q < nw; ++q)
        {
            c = work[q];
            const int apart = workApart[q];
            const int a0 = pa[c], b0 = pb[c], a1 = pa[c + 1], b1 = pb[c + 1];

            __m128d DX, DY, DVX, DVY, DAX, DAY;
            differenceXY(x, b0, a0, b1, a1, DX, DY);
            differenceXY(v, a0, b0, a1, b1, DVX, DVY);
            differenceXY(ap, a0, b0, a1, b1, DAX, DAY);
            const __m128d dist2 = _mm_add_pd
            (
                _mm_add_pd(zero, _mm_mul_pd(DX, DX)), _mm_mul_pd(DY, DY)
            );
            const __m128d aFn = _mm_mul_pd(_mm_loadu_pd(pFn + c), invMsum);
            const __m128d dist = _mm_sqrt_pd(dist2);
            const __m128d inv = _mm_div_pd(one, dist);
            const __m128d NX = _mm_mul_pd(inv, DX);
            const __m128d NY = _mm_mul_pd(inv, DY);
            const __m128d delta = _mm_sub_pd(rs, dist);
            const __m128d ddelta = _mm_add_pd
            (
                _mm_add_pd(zero, _mm_mul_pd(DVX, NX)), _mm_mul_pd(DVY, NY)
            );
            const __m128d ao = _mm_add_pd
            (
                _mm_add_pd
                (
                    _mm_add_pd(zero, _mm_mul_pd(DAX, NX)), _mm_mul_pd(DAY, NY)
                ),
                aFn
            );
            const __m128d Fe = _mm_mul_pd(meff, ao);

            // NormalOscillator::step, contact over the whole step
            const __m128d uInf = _mm_mul_pd(Fe, invK);
            const __m128d u0 = _mm_sub_pd(delta, uInf);
            const __m128d d1 = _mm_add_pd
            (
                _mm_add_pd(_mm_mul_pd(M00, u0), _mm_mul_pd(M01, ddelta)),
                uInf
            );
            const __m128d v1 =
                _mm_add_pd(_mm_mul_pd(M10, u0), _mm_mul_pd(M11, ddelta));
            // Each lane is apart (quick rejection), in contact over the
            // whole step, in free flight that does not reach contact
            // within the step (step() returns no impulse), or something
            // else (onset or release within the step: pair())
            const int whole = _mm_movemask_pd
            (
                _mm_and_pd(_mm_cmpgt_pd(delta, zero), _mm_cmpgt_pd(d1, zero))
            ) & ~apart;
            int none = apart;
            if ((whole | apart) != 3)
            {
                // (only when a lane is neither: the free flight's division)
                const __m128d aFree = _mm_div_pd(Fe, meff);
                const __m128d d1Free = _mm_add_pd
                (
                    _mm_add_pd(delta, _mm_mul_pd(ddelta, dt)),
                    _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(half, aFree), dt), dt)
                );
                none |= _mm_movemask_pd
                (
                    _mm_and_pd
                    (
                        _mm_cmple_pd(delta, zero), _mm_cmple_pd(d1Free, zero)
                    )
                );
            }
            if (none == 3)
            {
                pFn[c] = 0; pFn[c + 1] = 0;
                if (Friction) { pDt[c] = 0; pDt[c + 1] = 0; }
                continue;
            }
            if ((whole | none) != 3)
            {
                // a lane with an onset or a release: this couple one by one
                pair(c); pair(c + 1);
                continue;
            }
            const __m128d J = _mm_sub_pd
            (
                _mm_mul_pd(Fe, dt), _mm_mul_pd(meff, _mm_sub_pd(v1, ddelta))
            );
            const __m128d P = _mm_sub_pd
            (
                _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(half, Fe), dt), dt),
                _mm_mul_pd
                (
                    meff,
                    _mm_sub_pd(_mm_sub_pd(d1, delta), _mm_mul_pd(dt, ddelta))
                )
            );

            const __m128d fn = _mm_mul_pd(J, invDt);
            const __m128d ratio = _mm_mul_pd(delta, _mm_set1_pd(invDsum0));

            const __m128d negJ = _mm_xor_pd(J, sign);
            const __m128d negP = _mm_xor_pd(P, sign);
            __m128d IX = _mm_mul_pd(negJ, NX), IY = _mm_mul_pd(negJ, NY);
            __m128d MX = _mm_mul_pd(negP, NX), MY = _mm_mul_pd(negP, NY);
            __m128d T = zero, dT = zero, TD = zero, FtX = zero, FtY = zero;
            if (Friction)
            {
                // lever arms (delta > 0 here); t = z x n = (-ny, nx)
                const __m128d l = _mm_sub_pd(r0v, _mm_mul_pd(half, delta));
                const __m128d TX = _mm_xor_pd(NY, sign);
                const __m128d vt = _mm_add_pd
                (
                    _mm_add_pd
                    (
                        _mm_add_pd
                        (
                            _mm_add_pd(zero, _mm_mul_pd(DVX, TX)),
                            _mm_mul_pd(DVY, NX)
                        ),
                        _mm_mul_pd(_mm_set_pd(w[a1], w[a0]), l)
                    ),
                    _mm_mul_pd(_mm_set_pd(w[b1], w[b0]), l)
                );
                const __m128d fnAbs = _mm_andnot_pd(sign, fn);
                dT = _mm_loadu_pd(pDt + c);
                dT = _mm_add_pd(dT, _mm_mul_pd(vt, dt));
                const __m128d ft = _mm_sub_pd
                (
                    _mm_mul_pd(negKt, dT), _mm_mul_pd(etat, vt)
                );
                const __m128d cap = _mm_mul_pd(mu, fnAbs);
                const __m128d slide =
                    _mm_cmpgt_pd(_mm_andnot_pd(sign, ft), cap);
                const __m128d capSigned =
                    _mm_or_pd(_mm_andnot_pd(sign, cap), _mm_and_pd(sign, ft));
                const __m128d fc = _mm_or_pd
                (
                    _mm_and_pd(slide, capSigned), _mm_andnot_pd(slide, ft)
                );
                const __m128d dTs = _mm_mul_pd
                (
                    negInvKt, _mm_add_pd(fc, _mm_mul_pd(etat, vt))
                );
                dT = _mm_or_pd
                (
                    _mm_and_pd(slide, dTs), _mm_andnot_pd(slide, dT)
                );

                FtX = _mm_mul_pd(dt, _mm_mul_pd(fc, TX));
                FtY = _mm_mul_pd(dt, _mm_mul_pd(fc, NX));
                IX = _mm_add_pd(IX, FtX); IY = _mm_add_pd(IY, FtY);
                MX = _mm_add_pd(MX, _mm_mul_pd(halfDt, FtX));
                MY = _mm_add_pd(MY, _mm_mul_pd(halfDt, FtY));
                T = _mm_mul_pd(dt, _mm_mul_pd(l, fc));
                // the spin's own damping of the sticking lanes (see pair())
                TD = _mm_andnot_pd
                (
                    slide, _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(dt, etat), l), l)
                );
            }

            // Pair c, then pair c + 1 (the order of pair())
            double fnL[2], dTL[2], rL[2], tL[2], ixL[2], iyL[2], mxL[2], myL[2];
            double tdL[2];
            _mm_storeu_pd(tdL, TD);
            _mm_storeu_pd(fnL, fn); _mm_storeu_pd(dTL, dT);
            _mm_storeu_pd(rL, ratio); _mm_storeu_pd(tL, T);
            _mm_storeu_pd(ixL, IX); _mm_storeu_pd(iyL, IY);
            _mm_storeu_pd(mxL, MX); _mm_storeu_pd(myL, MY);
            double nxL[2], nyL[2], fxL[2], fyL[2];
            if (Sample)
            {
                _mm_storeu_pd(nxL, NX); _mm_storeu_pd(nyL, NY);
                _mm_storeu_pd(fxL, FtX); _mm_storeu_pd(fyL, FtY);
            }
            for (int k = 0; k < 2; ++k)
            {
                const std::size_t ck = c + k;
                if (none & (1 << k))
                {
                    pFn[ck] = 0;
                    if (Friction) pDt[ck] = 0;
                    continue;
                }
                pFn[ck] = fnL[k];
                if (Friction) pDt[ck] = dTL[k];
                maxRatio = std::max(maxRatio, rL[k]);
                ++nContacts;
                ++nVectorised;
                const int ta = pta[ck], tb = ptb[ck];
                if (Friction)
                {
                    timp[ta] += tL[k]; timp[tb] += tL[k];
                    tdamp[ta] += tdL[k]; tdamp[tb] += tdL[k];
                }
                imp[ta].c[0] += ixL[k]; imp[ta].c[1] += iyL[k];
                mom[ta].c[0] += mxL[k]; mom[ta].c[1] += myL[k];
                imp[tb].c[0] -= ixL[k]; imp[tb].c[1] -= iyL[k];
                mom[tb].c[0] -= mxL[k]; mom[tb].c[1] -= myL[k];
                if (Sample)
                {
                    sample(ck, fnL[k], nxL[k], nyL[k], fxL[k], fyL[k]);
                }
            }
        }
        return cEnd;
    }
}
#endif


template<int D>
template<bool Friction, bool Sample, bool Mono>
void Engine<D>::computeContacts()
{
    typedef Kinematics<D> K;
    const double dt = set_.dt;
    const double invDt = 1.0/dt;
    const int ns = int(species_.size());
    const Material& pm = pairMat_;
    const Material& wm = wallMat_;
    const double invKtPair = 1.0/pm.kt, invKtWall = 1.0/wm.kt;

    double maxRatio = 0;
    long nContacts = 0;

    // One species (the paper's case): the law's constants stay in
    // registers instead of being looked up per pair
    const NormalOscillator osc0 = pairOsc_[0];
    const double r0 = ns ? 0.5*species_[0].d : 0;
    const double invMsum0 = ns ? 2.0/species_[0].mass() : 0;
    const double invDsum0 = pairInvDsum_.empty() ? 0 : pairInvDsum_[0];

    // Pairs (local pointers: the accumulations do not force reloads)
    const int* __restrict pa = pa_.data();
    const int* __restrict pb = pb_.data();
    const int* __restrict pta = pta_.data();
    const int* __restrict ptb = ptb_.data();
    const int* __restrict spc = spc_.data();
    const Vec<D>* __restrict x = x_.data();
    const Vec<D>* __restrict v = v_.data();
    const Vec<D>* __restrict ap = aPrev_.data();
    const Spin* __restrict w = w_.data();
    const double* __restrict r = r_.data();
    const double* __restrict invM = invM_.data();
    double* __restrict pFn = pFn_.data();
    Tangent* __restrict pDt = pDt_.data();
    Vec<D>* __restrict imp = imp_.data();
    Vec<D>* __restrict mom = mom_.data();
    Spin* __restrict timp = timp_.data();
    double* __restrict tdamp = tdamp_.data();
    const std::size_t np = pa_.size();

    // One pair, any case (the reference path)
    auto pair = [&](const std::size_t c) __attribute__((always_inline))
    {
        const int a = pa[c], b = pb[c];
        const Vec<D> dx = x[b] - x[a];
        const double dist2 = magSqr(dx);
        const double rs = Mono ? 2*r0 : r[a] + r[b];
        const Vec<D> dv = v[a] - v[b];
        const Vec<D> da = ap[a] - ap[b];
        const double invMab = Mono ? invMsum0 : invM[a] + invM[b];

        // Quick rejection without a square root: apart by more than the
        // pair can close within the step (a bound of the free flight's
        // approach below)
        const double rr = rs + relativeTravel(dv, da, pFn[c]*invMab, dt);
        if (dist2 > rr*rr)
        {
            pFn[c] = 0;
            if (Friction) pDt[c] = Rot<D>::zero();
            return;
        }

        const double dist = std::sqrt(dist2);
        const Vec<D> n = (1.0/dist)*dx;
        const double delta = rs - dist;
        const double ddelta = dot(dv, n);
        const NormalOscillator& osc =
            Mono ? osc0 : pairOsc_[spc[a]*ns + spc[b]];
        const double meff = osc.meff();

        // Other forces on the pair, predicted from the previous step
        const double ao = dot(da, n) + pFn[c]*invMab;

        const NormalOscillator::Result res =
            osc.step(delta, ddelta, meff*ao);

        if (res.J == 0 && !res.active)
        {
            pFn[c] = 0;
            if (Friction) pDt[c] = Rot<D>::zero();
            return;
        }

        const double fn = res.J*invDt;
        // Accumulation targets (a sink slot for other processors' ghosts)
        const int ta = pta[c], tb = ptb[c];
        maxRatio = std::max
        (
            maxRatio,
            delta*(Mono ? invDsum0 : pairInvDsum_[spc[a]*ns + spc[b]])
        );
        ++nContacts;

        // Impulse and position moment on a (b gets the opposite)
        Vec<D> I = (-res.J)*n, M = (-res.P)*n;
        Vec<D> ftVec = Vec<D>::zero();
        if (Friction)
        {
            const double la = (Mono ? r0 : r[a]) - 0.5*std::max(delta, 0.0);
            const double lb = (Mono ? r0 : r[b]) - 0.5*std::max(delta, 0.0);
            Tangent& dT = pDt[c];
            K::rotateHistory(dT, n);
            const Tangent vt = K::slip(dv, n, w[a], la, w[b], lb);
            const double tIn = res.tIn;
            bool slide;
            const Tangent ft = tangentialForce<Tangent, K>
            (
                pm, invKtPair, dT, vt, tIn, std::abs(tIn == dt ? fn : res.J/tIn),
                slide
            );
            const Vec<D> Ft = tIn*K::vector(ft, n);
            I += Ft;
            M += (0.5*dt)*Ft;
            timp[ta] += tIn*K::torque(la, n, ft);
            timp[tb] += tIn*K::torque(lb, n, ft);
            // The spin's own damping: a sticking contact's dashpot acts on
            // the spin with the coefficient etat l^2; summed over a
            // grain's contacts it makes the spin update implicit in the
            // grain's own spin (integrateLocals), which the explicit
            // update is not stable without in a packing
            if (!slide)
            {
                tdamp[ta] += tIn*pm.etat*la*la;
                tdamp[tb] += tIn*pm.etat*lb*lb;
            }
            ftVec = invDt*Ft;
            if (!res.active) dT = Rot<D>::zero();
        }
        imp[ta] += I; mom[ta] += M;
        imp[tb] -= I; mom[tb] -= M;
        pFn[c] = res.active ? fn : 0;

        if (Sample)
        {
            ContactSample<D> s;
            s.a = gid_[a]; s.b = gid_[b];
            s.xa = x[a]; s.xb = x[b];
            s.fn = -fn*n; s.ft = ftVec;
            // (a partner is another processor's ghost: no local target)
            s.shared = target(a) < 0 || target(b) < 0;
            sampler_->contact(s);
        }
    };

    std::size_t c0 = 0;
#ifdef AEOLIAN_DEM_SSE2
    // Two pairs at a time (2D, one species, the paper's unclamped law): the
    // same operations in the same order as pair(), on both lanes of SSE2
    // registers, so the results (and the samples) are bitwise those of
    // pair(); a couple of pairs that is not in the common case (both in
    // contact over the whole step, or both apart) goes through pair().
    if
    (
        D == 2 && Mono && set_.vectorisePairs && !osc0.fastPath().clamp
    )
    {
        // A contact over the whole step, for the sampler: pair c, its
        // normal force fn (along -n on a), normal n and tangential impulse
        // Ft over the step (as pair() makes them)
        auto sampleLane = [&]
        (
            const std::size_t c, const double fn, const double nx,
            const double ny, const double fx, const double fy
        ) __attribute__((always_inline))
        {
            const int a = pa[c], b = pb[c];
            ContactSample<D> s;
            s.a = gid_[a]; s.b = gid_[b];
            s.xa = x[a]; s.xb = x[b];
            s.fn[0] = -fn*nx; s.fn[1] = -fn*ny;
            s.ft[0] = invDt*fx; s.ft[1] = invDt*fy;
            // (a partner is another processor's ghost: no local target)
            s.shared = target(a) < 0 || target(b) < 0;
            sampler_->contact(s);
        };
        pairWork_.resize(np/2 + 1);
        pairWorkApart_.resize(np/2 + 1);
        // (the casts are the identity in 2D, the only case that gets here)
        c0 = pairsSSE2<Friction, Sample>
        (
            np, pair, sampleLane, pa, pb, pta, ptb,
            reinterpret_cast<const Vec<2>*>(x),
            reinterpret_cast<const Vec<2>*>(v),
            reinterpret_cast<const Vec<2>*>(ap),
            reinterpret_cast<const double*>(w), pFn,
            reinterpret_cast<double*>(pDt),
            reinterpret_cast<Vec<2>*>(imp), reinterpret_cast<Vec<2>*>(mom),
            reinterpret_cast<double*>(timp), tdamp,
            osc0.fastPath(), r0, invMsum0, invDsum0, pm, invKtPair,
            maxRatio, nContacts, stats_.nPairsVectorised,
            pairWork_.data(), pairWorkApart_.data()
        );
    }
#endif
    for (std::size_t c = c0; c < np; ++c) pair(c);

    // Walls
    const std::size_t nw = wp_.size();
    for (std::size_t c = 0; c < nw; ++c)
    {
        const int i = wp_[c];
        const Wall<D>& wl = walls_[ww_[c]];
        const double h = dot(x_[i] - wl.p, wl.n);
        const double delta = r_[i] - h;
        const double ddelta = -dot(v_[i], wl.n);
        if (delta < -stepTravel(i, dt))
        {
            wFn_[c] = 0;
            if (Friction) wDt_[c] = Rot<D>::zero();
            continue;
        }
        const Vec<D> n = -wl.n;
        const NormalOscillator& osc = wallOsc_[spc_[i]];
        const double ao = dot(aPrev_[i], n) + wFn_[c]*invM_[i];
        const NormalOscillator::Result res =
            osc.step(delta, ddelta, osc.meff()*ao);
        if (res.J == 0 && !res.active)
        {
            wFn_[c] = 0;
            if (Friction) wDt_[c] = Rot<D>::zero();
            continue;
        }
        const double fn = res.J*invDt;
        maxRatio = std::max(maxRatio, 0.5*delta/r_[i]);
        ++nContacts;

        Vec<D> I = (-res.J)*n, M = (-res.P)*n;
        Vec<D> ftVec = Vec<D>::zero();
        if (Friction)
        {
            const double l = r_[i] - std::max(delta, 0.0);
            Tangent& dT = wDt_[c];
            K::rotateHistory(dT, n);
            const Tangent vt = K::slip(v_[i], n, w_[i], l, Rot<D>::zero(), 0);
            const double tIn = res.tIn;
            bool slide;
            const Tangent ft = tangentialForce<Tangent, K>
            (
                wm, invKtWall, dT, vt, tIn, std::abs(tIn == dt ? fn : res.J/tIn),
                slide
            );
            const Vec<D> Ft = tIn*K::vector(ft, n);
            I += Ft;
            M += (0.5*dt)*Ft;
            timp_[i] += tIn*K::torque(l, n, ft);
            if (!slide) tdamp_[i] += tIn*wm.etat*l*l;
            ftVec = invDt*Ft;
            if (!res.active) dT = Rot<D>::zero();
        }
        imp_[i] += I;
        mom_[i] += M;
        wFn_[c] = res.active ? fn : 0;

        if (Sample)
        {
            ContactSample<D> s;
            s.a = gid_[i]; s.b = -GlobalId(ww_[c]) - 1;
            s.xa = x_[i]; s.xb = x_[i] + h*n;
            s.fn = -fn*n; s.ft = ftVec;
            sampler_->contact(s);
        }
    }

    stats_.maxOverlapRatio = maxRatio;
    stats_.nContacts = nContacts;
}


// * * * * * * * * * * * * * * * * Evolution * * * * * * * * * * * * * * * * //

namespace
{
    //- Whether the drag cache of a grain, last evaluated at slip speed u0
    //  (< 0: not since the last gas state), holds at squared slip ur2:
    //  within the relative band tol around u0, or with both below the slip
    //  floor (squared: the test need not wait for a square root)
    inline bool dragCacheHolds
    (
        const double u0, const double ur2, const double tol,
        const double floor
    )
    {
        const double lo = std::max(u0*(1 - tol), 0.0);
        const double hi = u0*(1 + tol);
        return u0 >= 0
            && (
                   (ur2 >= lo*lo && ur2 <= hi*hi)
                || (ur2 <= floor*floor && u0 <= floor)
               );
    }
}


template<int D>
template<bool Drag>
bool Engine<D>::integrateLocals(const double* sm, const double* si)
{
    const double dt = set_.dt;
    const Vec<D> g = set_.g;
    const double invDt = 1.0/dt;
    const int n = nLocal_;

    // (local pointers: stores through one array do not force reloads of
    // the others)
    const double* __restrict invM = invM_.data();
    const int* __restrict spc = spc_.data();
    Vec<D>* __restrict x = x_.data();
    Vec<D>* __restrict v = v_.data();
    Spin* __restrict w = w_.data();
    Vec<D>* __restrict aPrev = aPrev_.data();
    Vec<D>* __restrict imp = imp_.data();
    Vec<D>* __restrict mom = mom_.data();
    Spin* __restrict timp = timp_.data();
    double* __restrict tdamp = tdamp_.data();
    const Vec<D>* __restrict x0 = x0_.data();
    const double* __restrict skin0 = skin0_.data();
    const double* __restrict r = r_.data();
    const Vec<D>* __restrict uf = uf_.data();
    const double* __restrict alpha = alpha_.data();
    double* __restrict dragUr = dragUr_.data();
    double* __restrict dragBeta = dragBeta_.data();
    double* __restrict dragSlope = dragSlope_.data();
    Vec<D>* __restrict dragImpulse = dragImpulse_.data();
    const double dragTol = set_.dragTolerance;
    const double slipFloor = set_.dragSlipFloor;

    // Drag, first pass: the coefficients of each grain's exact drag step
    // (a short loop of independent iterations; the update below is long,
    // and a grain's drag chain through the square root would otherwise
    // wait within it)
    if (Drag)
    {
        dragCoef_.resize(n);
        DragCoef* __restrict coef = dragCoef_.data();
        for (int i = 0; i < n; ++i)
        {
            // Exact step of dv/dt = A + lambda (uf - v), with A the mean
            // acceleration of all other forces over the step and lambda =
            // beta/m from the slip at the start of the step: stable and
            // exact in the limit of grains relaxing far faster than dt
            const Vec<D> ur = uf[i] - v[i];
            // The drag law is re-evaluated only when the slip speed has
            // moved by more than dragTolerance (relative) from its last
            // evaluation; in between beta follows the law's tangent there,
            // an error of second order in the slip change (max 1e-5
            // relative at 0.02 over Re 1e-4..1e4 and alpha 0.3..1, against
            // 2e-2 for a frozen beta). Below dragSlipFloor (Stokes regime,
            // set by the coupling) beta is constant.
            // (the test on the squared slip: the branch does not wait for
            // the square root)
            const double ur2 = magSqr(ur);
            const double mur = std::sqrt(ur2);
            if (!dragCacheHolds(dragUr[i], ur2, dragTol, slipFloor))
            {
                dragBeta[i] =
                    drag_->betaAndSlope(2*r[i], alpha[i], mur, dragSlope[i]);
                dragUr[i] = mur;
            }
            const double beta =
                dragBeta[i] + dragSlope[i]*(mur - dragUr[i]);
            const double lx = beta*invM[i]*dt;
            double f, g1, g2;
            if (lx < 1e-3)
            {
                // (series; multiplications, no division in the chain)
                const double third = 1.0/3.0, sixth = 1.0/6.0;
                g1 = 0.5*lx*(1 - lx*third);
                f = lx*(1 - g1);
                g2 = -sixth*lx*(1 - 0.25*lx);
            }
            else
            {
                f = 1 - std::exp(-lx);
                g1 = 1 - f/lx;
                g2 = g1/lx - 0.5;
            }
            coef[i] = DragCoef{f, dt*g1, dt*dt*g2};
        }
    }
    const DragCoef* __restrict coef = dragCoef_.data();

    // One pass over the locals: the update, the accumulators zeroed for
    // the next step, the finiteness check and the skin test of the next
    // step's neighbour list (no separate sweeps)
    double notFinite = 0;
    double moved = -1;
#ifdef AEOLIAN_DEM_SSE2
    if (D == 2 && set_.vectorisePairs)
    {
        // (the casts are the identity in 2D, the only case that gets here)
        updateSSE2<Drag>
        (
            n, dt, invDt, g[0], g[1], invM, spc,
            reinterpret_cast<Vec<2>*>(x), reinterpret_cast<Vec<2>*>(v),
            reinterpret_cast<double*>(w), reinterpret_cast<Vec<2>*>(aPrev),
            reinterpret_cast<Vec<2>*>(imp), reinterpret_cast<Vec<2>*>(mom),
            reinterpret_cast<double*>(timp), tdamp,
            reinterpret_cast<const Vec<2>*>(x0), skin0,
            reinterpret_cast<const Vec<2>*>(uf),
            reinterpret_cast<const double*>(coef),
            reinterpret_cast<Vec<2>*>(dragImpulse), sm, si, notFinite, moved
        );
        moved_ = moved > 0;
        accumulatorsZero_ = true;
        return notFinite == 0;
    }
#endif
    for (int i = 0; i < n; ++i)
    {
        const double im = invM[i];
        const int sp = spc[i];
        const Vec<D> v0 = v[i];
        Vec<D> v1 = v0 + dt*g + im*imp[i];
        Vec<D> x1 = x[i] + dt*v0 + (0.5*dt*dt)*g + im*mom[i];
        imp[i] = Vec<D>::zero();
        mom[i] = Vec<D>::zero();

        if (Drag)
        {
            // (the drag step with the coefficients of the first pass)
            const Vec<D> ur = uf[i] - v0;
            const Vec<D> A = invDt*(v1 - v0);
            const DragCoef& k = coef[i];
            const Vec<D> dvd = k.f*ur - k.dtg1*A;
            v1 += dvd;
            x1 += k.dtg1*ur + k.dt2g2*A;
            dragImpulse[i] += sm[sp]*dvd;
        }

        // (implicit in the grain's own spin for its sticking dashpots)
        w[i] += (si[sp]/(1 + si[sp]*tdamp[i]))*timp[i];
        timp[i] = Rot<D>::zero();
        tdamp[i] = 0;
        aPrev[i] = invDt*(v1 - v0);
        v[i] = v1;
        x[i] = x1;

        // (u - u is 0 for a finite u and NaN for an infinite or NaN one:
        // a sum without compares, branches or overflow)
        Vec<D> xv = x1 - x1;
        xv += v1 - v1;
        notFinite += Kinematics<D>::magT(w[i] - w[i]);
        for (int k = 0; k < D; ++k) notFinite += xv[k];
        const double s0 = skin0[i];
        moved = std::max(moved, magSqr(x1 - x0[i]) - 0.25*s0*s0);
    }
    moved_ = moved > 0;
    accumulatorsZero_ = true;
    return notFinite == 0;
}


template<int D>
double Engine<D>::dragBeta(int i, double magUr) const
{
    if (!drag_) return 0;
    // (the test of the steps, on the squared slip as they make it)
    const double u0 = dragUr_[i];
    if
    (
        dragCacheHolds
        (
            u0, magUr*magUr, set_.dragTolerance, set_.dragSlipFloor
        )
    )
    {
        return dragBeta_[i] + dragSlope_[i]*(magUr - u0);
    }
    return drag_->beta(2*r_[i], alpha_[i], magUr);
}


template<int D>
bool Engine<D>::integrate()
{
    // Mass and inverse moment of inertia (I = m d^2/10) per species: no
    // division per particle
    const int ns = int(species_.size());
    double spMass[8], spInvI[8];
    std::vector<double> spMassV, spInvIV;
    double* sm = spMass;
    double* si = spInvI;
    if (ns > 8)
    {
        spMassV.resize(ns); spInvIV.resize(ns);
        sm = spMassV.data(); si = spInvIV.data();
    }
    for (int s = 0; s < ns; ++s)
    {
        const double m = species_[s].mass(), d = species_[s].d;
        sm[s] = m;
        si[s] = 1.0/(0.1*m*d*d);
    }

    const bool finite =
        drag_ ? integrateLocals<true>(sm, si) : integrateLocals<false>(sm, si);

    // Specular reflection at the reflecting planes (no grain within reach
    // of one: no scan)
    if (reflectorsClear_ && !moved_) return finite;
    for (const Reflector<D>& rf : reflectors_)
    {
        for (int i = 0; i < nLocal_; ++i)
        {
            const double h = dot(x_[i] - rf.p, rf.n);
            if (h < 0)
            {
                x_[i] -= (2*h)*rf.n;
                const double vn = dot(v_[i], rf.n);
                if (vn < 0) v_[i] -= (2*vn)*rf.n;
                const double an = dot(aPrev_[i], rf.n);
                aPrev_[i] -= (2*an)*rf.n;
                ++stats_.nReflections;
                moved_ = moved_
                 || magSqr(x_[i] - x0_[i]) > 0.25*skin0_[i]*skin0_[i];
            }
        }
    }

    return finite;
}


template<int D>
void Engine<D>::step(bool sample)
{
    if (!lawsValid_) buildLaws();

    // One exchange with the neighbours: the rebuild decision and, without
    // a build, the remote ghosts' refresh
    bool rebuild = needBuild_ || moved_;
    if (exchange_) rebuild = exchange_->forwardOr(*this, rebuild);
    if (rebuild) build();
    else refreshPeriodicGhosts();

    // One extra slot: the sink of forces on other processors' ghosts
    // (integrate() leaves the locals' slots zero)
    if (!accumulatorsZero_ || int(imp_.size()) != nLocal_ + 1)
    {
        imp_.assign(nLocal_ + 1, Vec<D>::zero());
        mom_.assign(nLocal_ + 1, Vec<D>::zero());
        timp_.assign(nLocal_ + 1, Rot<D>::zero());
        tdamp_.assign(nLocal_ + 1, 0.0);
    }
    else
    {
        imp_[nLocal_] = Vec<D>::zero();
        mom_[nLocal_] = Vec<D>::zero();
        timp_[nLocal_] = Rot<D>::zero();
        tdamp_[nLocal_] = 0;
    }
    accumulatorsZero_ = false;

    const bool friction = pairMat_.mu > 0 || wallMat_.mu > 0;
    const bool s = sample && sampler_;
    const bool mono = species_.size() == 1;
    if (friction)
    {
        if (s) mono ? computeContacts<true, true, true>()
                    : computeContacts<true, true, false>();
        else mono ? computeContacts<true, false, true>()
                  : computeContacts<true, false, false>();
    }
    else
    {
        if (s) mono ? computeContacts<false, true, true>()
                    : computeContacts<false, true, false>();
        else mono ? computeContacts<false, false, true>()
                  : computeContacts<false, false, false>();
    }

    checkOverlap();

    if (!integrate()) checkFinite();
    ++stats_.nSteps;

    if (guard_) guard_->afterStep();
}


// * * * * * * * * * * * * * * * Run-time guards * * * * * * * * * * * * * * //

template<int D>
void Engine<D>::guardError(const std::string& msg) const
{
    if (guard_) guard_->error(msg);
    throw std::runtime_error(msg);
}


template<int D>
std::string Engine<D>::describeMaxOverlap() const
{
    auto put = [](std::ostringstream& os, const Vec<D>& x)
    {
        os << '(';
        for (int k = 0; k < D; ++k) os << (k ? " " : "") << x[k];
        os << ')';
    };
    double best = -1;
    std::ostringstream os;
    for (std::size_t c = 0; c < pa_.size(); ++c)
    {
        const int a = pa_[c], b = pb_[c];
        const double rs = r_[a] + r_[b];
        const double ratio = (rs - mag(x_[b] - x_[a]))/rs;
        if (ratio > best)
        {
            best = ratio;
            os.str("");
            os  << "particles " << gid_[a] << " at ";
            put(os, x_[a]);
            os  << " and " << gid_[b] << " at ";
            put(os, x_[b]);
            os  << " overlap by " << ratio << " of their mean diameter";
        }
    }
    for (std::size_t c = 0; c < wp_.size(); ++c)
    {
        const int i = wp_[c];
        const Wall<D>& wl = walls_[ww_[c]];
        const double ratio = 0.5*(r_[i] - dot(x_[i] - wl.p, wl.n))/r_[i];
        if (ratio > best)
        {
            best = ratio;
            os.str("");
            os  << "particle " << gid_[i] << " at ";
            put(os, x_[i]);
            os  << " overlaps wall '" << wl.name << "' by " << ratio
                << " of its diameter";
        }
    }
    return best < 0 ? std::string("no contact found") : os.str();
}


template<int D>
void Engine<D>::checkOverlap()
{
    const double r = stats_.maxOverlapRatio;
    if (!(r > set_.overlapWarn)) return;
    ++stats_.nOverlapWarnings;
    std::ostringstream os;
    if (r > set_.overlapAbort)
    {
        os  << "maximum overlap/d " << r << " exceeds overlapAbort = "
            << set_.overlapAbort << " at DEM step " << stats_.nSteps << ": "
            << describeMaxOverlap() << ". Likely causes: contacts too soft"
            << " for the impact speeds (raise the stiffness and lower the"
            << " DEM time step), grains overlapping in the initial state, or"
            << " a run that has become unstable.";
        guardError(os.str());
    }
    if (guard_ && r > std::max(set_.overlapWarn, 1.2*overlapReported_))
    {
        overlapReported_ = r;
        os  << "maximum overlap/d " << r << " exceeds overlapWarn = "
            << set_.overlapWarn << " at DEM step " << stats_.nSteps << ": "
            << describeMaxOverlap() << " (reported again only if it grows"
            << " by 20 %; the run stops above overlapAbort = "
            << set_.overlapAbort << ").";
        guard_->warning(os.str());
    }
}


template<int D>
void Engine<D>::checkFinite() const
{
    // (called when the update's sum of u - u was not zero: some position,
    // velocity or spin is infinite or NaN)
    for (int i = 0; i < nLocal_; ++i)
    {
        bool ok = std::isfinite(Kinematics<D>::magT(w_[i]));
        for (int k = 0; k < D; ++k)
        {
            ok = ok && std::isfinite(x_[i][k]) && std::isfinite(v_[i][k]);
        }
        if (!ok)
        {
            std::ostringstream os;
            os  << "particle " << gid_[i] << " has a non-finite state at DEM"
                << " step " << stats_.nSteps << ": position (";
            for (int k = 0; k < D; ++k) os << (k ? " " : "") << x_[i][k];
            os  << "), velocity (";
            for (int k = 0; k < D; ++k) os << (k ? " " : "") << v_[i][k];
            os  << "). Likely causes: a non-finite gas velocity or fluid"
                << " fraction handed to the particle, or an unstable"
                << " contact (check the stiffness and the DEM time step).";
            guardError(os.str());
        }
    }
}


// * * * * * * * * * * * * * * Instantiations  * * * * * * * * * * * * * * * //

template class Engine<2>;
template class Engine<3>;

} // End namespace dem
} // End namespace aeolian
