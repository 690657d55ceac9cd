/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Class
    aeolian::dem::Engine<D>

Description
    Soft-sphere DEM engine that knows particles, contacts, walls,
    periodicity and ghosts, but no mesh.

    - Flat arrays; local particles first, then ghosts (periodic images and,
      through a GhostExchange, copies of other processors' particles).
    - Binned neighbour list with a skin, rebuilt only when some particle has
      moved more than half its skin; bins are independent of any CFD mesh.
      A grain fast enough to exhaust the skin within skinSteps steps gets a
      wider skin of its own (up to maxSkin x skin; a pair is listed within
      r_a + r_b + (s_a + s_b)/2), so that a few grains flying over a bed do
      not force a rebuild of everything every few steps (ghosts carry the
      skin of their source; the widest skin sets the ghost range).
    - Contact history (tangential spring, previous normal force) lives
      beside the pair list and is carried across rebuilds by global id
      pairs; it can be exported and imported per particle.
    - Every pair is evaluated in a canonical orientation (lower global id
      first), so a pair seen by two processors gives bit-identical results
      on both, and a periodic pair gives the same force as the same pair
      inside the domain.

    Integrator (documented choice):
    - Normal spring-dashpot: exact over the step (NormalOscillator), with
      onset and release located inside the step. This removes the
      time-discretisation error of the restitution that explicit schemes
      have at the paper's 6.5 steps per contact.
    - Gravity and the tangential spring-dashpot: explicit, constant over the
      step (x += v dt + a dt^2/2, v += a dt). The tangential spring is
      updated with the step's slip before its force is evaluated, which
      makes the explicit update stable up to w_t dt < 4/3.
    - Drag: exponential relaxation towards the gas velocity with the
      coefficient of the start of the step, unconditionally stable for
      grains whose relaxation time is far below the step.
    - Spin: Euler with the torque of the step, implicit in the grain's own
      spin for the tangential dashpots of its sticking contacts:
        w += dt T/(I + dt sum_c etat l_c^2)
      (T the step's torque from the spins at its start). Fully explicit,
      the dashpots of a grain's several contacts, coupled through its light
      spin, are not stable in a packing at the paper's step (etat dt/m_t =
      0.56: a bed never came to rest, 3e-4 m/s rms, bounded only by the
      Coulomb cap); with the grain's own part implicit it settles (5e-6
      m/s). Linear momentum is untouched; the factor tends to 1 with dt.
      (In 3D the one scalar sum scales all spin components, also the twist
      about a contact normal that its dashpot does not damp: a first-order
      approximation there.)
    With these weights a static packing is an exact fixed point.

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demEngine_H
#define aeolianDEM_demEngine_H

#include "demVector.H"
#include "demAccumulators.H"
#include "demNormalOscillator.H"
#include "demTangentialOscillator.H"
#include "demHertzMindlin.H"
#include "demMaterial.H"
#include "demSettings.H"
#include "demWalls.H"
#include "demHistoryEntry.H"
#include "demContactSampler.H"
#include "demDragLaw.H"
#include "demGuardHandler.H"
#include "demGhostExchange.H"

#include <array>
#include <vector>
#include <string>
#include <cstdint>
#include <unordered_map>
#include <stdexcept>

namespace aeolian
{
namespace dem
{

template<int D> class Engine;


template<int D>
class Engine
{
public:

    typedef typename Kinematics<D>::Spin Spin;
    typedef typename Kinematics<D>::Tangent Tangent;

    //- Step statistics
    struct Stats
    {
        double maxOverlapRatio = 0;     // max overlap/d of the last step
        long nContacts = 0;             // active contacts (pairs + walls)
        long nRebuilds = 0;             // neighbour-list builds so far
        long nReflections = 0;          // specular reflections so far
        long nSteps = 0;
        long nOverlapWarnings = 0;      // steps with overlap/d > overlapWarn
        long nPairsVectorised = 0;      // pair evaluations in vector lanes
        long nPairsRejectedVectorised = 0;  // listed pairs rejected in
                                        // vector lanes before pair() (the
                                        // exact tangential contact)
    };

private:

    Settings<D> set_;
    Material pairMat_, wallMat_;
    std::vector<Species> species_;
    //- Their masses (Species::mass(), once)
    std::vector<double> speciesMass_;
    bool hasFixed_ = false;

    //- Inverse mass of a class (0: fixed)
    double invMassOf(int s) const
    {
        return species_[s].fixed ? 0 : 1.0/species_[s].mass();
    }
    std::vector<Wall<D>> walls_;
    std::vector<Reflector<D>> reflectors_;
    std::vector<Vec<D>> reflectorImpulse_;  // momentum given to the grains

    // Contact laws per species pair / species-wall
    std::vector<NormalOscillator> pairOsc_, wallOsc_;
    std::vector<HertzMindlin> pairHertz_, wallHertz_;
    // The exact tangential contact (the linear law with exactTangential),
    // the grains' inertia shared among their contacts of the last step:
    // per species pair (species-wall) and contacts (1..nShare) of each
    // grain (1: a contact of its own)
    bool exactTangential_ = false;
    static const int nShare = 8, nShare2 = 64;
    static int shareIndex(const int n)
    {
        return (n < 1 ? 1 : (n > nShare ? nShare : n)) - 1;
    }
    std::vector<TangentialOscillator> pairTanShared_, wallTanShared_;
    std::vector<double> pairMtOwn_;     // per species pair: m_t of a
                                        // contact of its own
    std::vector<double> pairInvDsum_;   // 1/(r_a + r_b) per species pair
    bool lawsValid_ = false;

    // Particle arrays: [0, nLocal) local, [nLocal, size) ghosts
    int nLocal_ = 0;
    std::vector<GlobalId> gid_;
    std::vector<int> spc_;
    std::vector<Vec<D>> x_, v_, aPrev_;
    std::vector<Spin> w_;
    std::vector<Spin> wdotPrev_;        // mean spin rate of the last step
    std::vector<int> coord_;            // contacts at the end of the last
                                        // step (the exact tangential
                                        // contact shares the inertia)
    std::vector<double> r_, invM_;

    // Ghost bookkeeping: root local index of a periodic image (-1: remote)
    std::vector<int> ghostSrc_;
    std::vector<Vec<D>> ghostShift_;
    std::vector<double> ghostSkin_;     // skin of each ghost's source

    // Fluid seen by each local particle (set by the coupling)
    const DragLaw* drag_ = nullptr;
    std::vector<Vec<D>> uf_;
    std::vector<double> alpha_;
    std::vector<Vec<D>> dragImpulse_;
    std::vector<double> dragBeta_, dragUr_, dragSlope_;     // drag law cache
    //- The drag pass's scratch: the groups of four whose law is evaluated
    //  at the end of the pass, those grains and their slips
    struct DragScratch
    {
        std::vector<int> groups, grains;
        std::vector<double> slips;
    };
    DragScratch dragScratch_;

    // Coefficients of this step's exact drag step: f, dt g1, dt^2 g2
    struct DragCoef { double f, dtg1, dt2g2; };
    std::vector<DragCoef> dragCoef_;

    // Scratch of the vector-lane contact pass: the pairs not rejected at
    // once, in order
    std::vector<int> pairWork_;
    // Each grain's bound of its travel within the step (the lanes' quick
    // rejection in 3D)
    std::vector<double> pairTravel_;
    int nFast_ = 0;             // grains and ghosts with a skin of their own
    // Each pair's flag of a grain of another species than pairOtherSpecies_
    // (the lanes' one, among fixed ones), valid until the next build
    std::vector<unsigned char> pairOther_;
    bool pairOtherValid_ = false;
    int pairOtherSpecies_ = -1;

    // Step accumulators (locals and a sink): the impulse and position
    // moment, the angular impulse and the spin's own damping
    AlignedVector<Accum<D>> acc_;
    AlignedVector<SpinAccum<Spin>> sacc_;

    // Pair list with history; accumulation targets of each pair; the
    // local particle whose search generated it
    std::vector<int> pa_, pb_, pta_, ptb_, pown_;

    // Histories of the last build by generating particle (compressed rows)
    std::vector<int> hStart_;
    std::vector<GlobalId> hGid_;
    std::vector<Tangent> hDt_;
    std::vector<double> hFn_;
    std::vector<Tangent> hGt_;
    std::vector<Vec<D>> hNp_;
    bool hValid_ = false;

    // Local indices unchanged since the last build (no add/remove)
    bool indicesStable_ = false;
    std::vector<Tangent> pDt_;
    std::vector<double> pFn_;
    std::vector<Tangent> pGt_;      // mean tangential force of the last step
    std::vector<Vec<D>> pNp_;       // and the line of centres it acted along

    // Wall candidate list with history
    std::vector<int> wp_, ww_;
    std::vector<Tangent> wDt_;
    std::vector<double> wFn_;
    std::vector<Tangent> wGt_;

    // Histories waiting for the next build (imports, removed entries)
    std::unordered_map<std::uint64_t, HistoryEntry<D>> pending_;

    // Displacement tracking: positions and skins of the locals at the
    // last build
    std::vector<Vec<D>> x0_;
    std::vector<double> skin0_;
    // The lists' frame (Settings::movingFrame): its velocity, the locals'
    // positions at the build, and the steps since (x0_ then moves with it)
    Vec<D> frameV_ = Vec<D>::zero();
    std::vector<Vec<D>> x0Build_;
    long frameSteps_ = 0;
    // (a fixed grain stays in the box's frame: it moves against the
    // frame by its shift, and the list lasts while that is within half the
    // narrowest skin of the fixed locals; infinite without fixed locals or
    // a moving frame)
    double fixedSkinMin_ = 0;
    bool needBuild_ = true;
    // Steps within which the list will be rebuilt anyway (0: none known)
    int horizon_ = 0;
    bool reflectorsClear_ = false;      // no local within reach of a reflector
    bool moved_ = false;                // a local used up half its skin
    bool accumulatorsZero_ = false;     // acc_, sacc_ zero (locals)
    double rMax_ = 0;

    // Scratch arrays of build(), kept between builds
    struct BuildScratch
    {
        std::vector<int> binOf, start, fill, order, fastSorted, occupied;
        std::vector<int> ints;
        std::vector<double> doubles;
        std::vector<Tangent> tangents;
        std::vector<Vec<D>> bx, vecs;
        std::vector<double> br, bs;
        std::array<std::vector<double>, D> bxc;     // bx by component
        std::vector<char> fast;
        std::vector<std::size_t> permutation;
        std::vector<std::array<int, 2>> candidates;
        std::vector<char> near;
    };
    BuildScratch scratch_;

    GhostExchange<D>* exchange_ = nullptr;
    ContactSampler<D>* sampler_ = nullptr;
    GuardHandler* guard_ = nullptr;
    double overlapReported_ = 0;        // largest overlap/d warned about

    Stats stats_;


    // Private member functions

        static std::uint64_t key(GlobalId a, GlobalId b)
        {
            return (std::uint64_t(std::uint32_t(a)) << 32)
                 | std::uint64_t(std::uint32_t(b));
        }

        //- A bound of the distance particle i can travel within a step dt
        //  (from its velocity and last acceleration; L1 norms bound the
        //  Euclidean ones: no square roots)
        double stepTravel(int i, double dt) const
        {
            double vs = 0, as = 0;
            for (int k = 0; k < D; ++k)
            {
                vs += std::abs(v_[i][k]);
                as += std::abs(aPrev_[i][k]);
            }
            return (vs + as*dt)*dt;
        }

        void buildLaws();

        //- The grains' own travel bounds of a step dt (pairTravel_) for
        //  the 3D lanes' first rejection test, or nullptr where it does
        //  not pay
        const double* travelBounds(double dt);

        //- The Hertz-Mindlin law of a pair of classes and of a class
        //  against the walls
        HertzMindlin pairHertz(const Species& a, const Species& b) const;
        HertzMindlin wallHertz(const Species& a) const;

        //- checkTimeStep() of the Hertz-Mindlin law
        void checkTimeStepHertz() const;
        void collectHistory();
        void collectHistoryByOwner();
        void dropGhosts();
        void build();
        //- The lists' frame velocity at a build (Settings::movingFrame):
        //  the locals' median velocity in each direction (the midpoint of
        //  the processors' medians), less its part along the normal of any
        //  wall or reflecting plane; zero without the setting
        Vec<D> frameVelocity() const;
        void makePeriodicGhosts(double range);
        void refreshPeriodicGhosts();

        //- The locals' contacts at the end of the last step (coord_), from
        //  the contact lists or the histories waiting for the next build
        void countContacts();

        template<class Law, bool Friction, bool Sample, bool Mono>
        void computeContacts();

        //- The pair and wall laws of a law type, by species (pairs: a*ns + b)
        const std::vector<NormalOscillator>&
        pairLaws(const NormalOscillator*) const { return pairOsc_; }
        const std::vector<HertzMindlin>&
        pairLaws(const HertzMindlin*) const { return pairHertz_; }
        const std::vector<NormalOscillator>&
        wallLaws(const NormalOscillator*) const { return wallOsc_; }
        const std::vector<HertzMindlin>&
        wallLaws(const HertzMindlin*) const { return wallHertz_; }

        //- The contact pass of a law with the step's options
        template<class Law>
        void computeContactsOf(bool friction, bool sample, bool mono);

        //- One step of the locals and the reflections; false if some
        //  state became non-finite
        bool integrate();

        //- The update of the locals (integrate()); sm, si: mass and
        //  inverse moment of inertia per species; false if some state
        //  became non-finite
        template<bool Drag>
        bool integrateLocals(const double* sm, const double* si);

        // Run-time guards (step())

            //- Report to the guard handler, then throw
            void guardError(const std::string& msg) const;

            //- The contact of the largest overlap/d (this step's positions):
            //  its description (ids, positions, overlap/d)
            std::string describeMaxOverlap() const;

            //- Warn above overlapWarn, stop above overlapAbort
            void checkOverlap();

            //- Stop at a non-finite position, velocity or spin
            void checkFinite() const;

        int target(int j) const
        {
            return j < nLocal_ ? j : ghostSrc_[j - nLocal_];
        }


public:

    Engine(const Settings<D>& s, const Material& pair, const Material& wall);

    // Set-up

        int addSpecies(double d, double rho, bool fixed = false);
        void addWall(const Vec<D>& p, const Vec<D>& n, const std::string&);
        void addReflector(const Vec<D>& p, const Vec<D>& n, const std::string&);
        void setExchange(GhostExchange<D>* e) { exchange_ = e; needBuild_ = true; }
        void setSampler(ContactSampler<D>* s) { sampler_ = s; }

        //- The list will be rebuilt within this many steps anyway (a
        //  parallel cloud migrates grains, and so rebuilds, at every gas
        //  step): the fast grains' skins need last no longer than this
        //  (0: skinSteps alone)
        void setListHorizon(int steps) { horizon_ = steps; }
        void setDrag(const DragLaw* d) { drag_ = d; resetDragCache(); }
        void setGuard(GuardHandler* h) { guard_ = h; }

        //- Refuse a time step that resolves a contact too coarsely;
        //  throws std::invalid_argument with the numbers and the fix.
        //  Warns (through the guard handler) where a packing would not be
        //  stable with it (the tangential spring-dashpot)
        void checkTimeStep() const;


    // Particles

        //- Add a local particle; returns its index
        int add
        (
            GlobalId id, int species, const Vec<D>& x, const Vec<D>& v,
            const Spin& w
        );

        //- Remove local particle i (the last local takes its index); its
        //  histories are kept for the partners until the next build
        void remove(int i);

        //- Remove all particles and histories
        void clear();

        //- Add a ghost (for a GhostExchange): a copy of another processor's
        //  particle; returns its index
        int addGhost
        (
            GlobalId id, int species, const Vec<D>& x, const Vec<D>& v,
            const Spin& w, const Vec<D>& aPrev, const Spin& wdotPrev,
            int coordination, double skin = -1
        );

        //- Skin of local particle i since the last build (send it with
        //  the ghost: the pair cutoff is r_a + r_b + (s_a + s_b)/2)
        double skinOf(int i) const { return skin0_[i]; }
        //- The velocity of the frame the skins are measured in since the
        //  last build (zero: the box's)
        const Vec<D>& listFrameVelocity() const { return frameV_; }

        //- Update ghost g's motion alone (index >= nLocal): its last spin
        //  rate and contacts are read by the exact tangential contact
        //  only (exactTangential)
        void setGhostMotion(int g, const Vec<D>& x, const Vec<D>& v,
            const Spin& w, const Vec<D>& aPrev)
        {
            x_[g] = x; v_[g] = v; w_[g] = w; aPrev_[g] = aPrev;
        }

        //- Whether the exact tangential contact is on (known from the
        //  first step)
        bool exactTangential() const { return exactTangential_; }

        //- Update ghost g (index >= nLocal)
        void setGhost(int g, const Vec<D>& x, const Vec<D>& v, const Spin& w,
            const Vec<D>& aPrev, const Spin& wdotPrev, int coordination)
        {
            setGhostMotion(g, x, v, w, aPrev);
            wdotPrev_[g] = wdotPrev; coord_[g] = coordination;
        }

        //- The locals in spatial order, as a list of their indices: by
        //  column of width h (along x, and z in 3D), upwards within a
        //  column, ties by global id. A function of the positions and ids
        //  alone (the same order after a restart from a written state);
        //  for permute()
        std::vector<int> spatialOrder(double h) const;

        //- Reorder the locals: new index k holds the particle of old index
        //  order[k] (a permutation of [0, nLocal)); contact histories are
        //  kept (by global id); the next step builds. Neighbours in space
        //  close in memory make the pair loop and the builds cache-friendly
        void permute(const std::vector<int>& order);

        //- Contact histories involving local particle i
        std::vector<HistoryEntry<D>> exportHistory(int i) const;

        //- exportHistory(i) of each local particle listed (by global id,
        //  as exportHistory), in one pass over the lists
        std::vector<std::vector<HistoryEntry<D>>> exportHistory
        (
            const std::vector<int>& which
        ) const;

        //- exportHistory(i) of every local particle, in one pass over the
        //  lists (exportHistory costs a pass each)
        std::vector<std::vector<HistoryEntry<D>>> exportHistories() const;

        //- Import contact histories (applied at the next build)
        void importHistory(const std::vector<HistoryEntry<D>>&);

        //- Force a neighbour-list build at the next step
        void invalidate() { needBuild_ = true; }

        //- Wrap the locals outside the periodic box into it (otherwise
        //  done at the neighbour-list builds); true, and a build at the
        //  next step, if one moved. Before a state is written, so that the
        //  run goes on from the positions a restart reads
        bool wrapLocals();

    // Coupling

        void setFluid(int i, const Vec<D>& uf, double alpha)
        {
            // The drag cache starts afresh with every new gas state (the
            // same beta on a restart or on another processor)
            uf_[i] = uf;
            alpha_[i] = alpha;
            dragUr_[i] = -1;
        }

        //- Drop the cached drag coefficients (after a change of drag law)
        void resetDragCache()
        {
            std::fill(dragUr_.begin(), dragUr_.end(), -1.0);
        }
        const Vec<D>& dragImpulse(int i) const { return dragImpulse_[i]; }
        void resetDragImpulse();

        //- The drag coefficient beta [kg/s] of local particle i at slip
        //  speed magUr: the cache's tangent when magUr is within
        //  dragTolerance of the cache's last evaluation (as the steps use
        //  it), the drag law otherwise; 0 without a drag law
        double dragBeta(int i, double magUr) const;

    // Evolution

        //- One DEM step; with 'sample' the attached sampler sees every
        //  active contact of this step
        void step(bool sample = false);

    // Access

        int nLocal() const { return nLocal_; }
        int size() const { return int(x_.size()); }
        const Settings<D>& settings() const { return set_; }
        const Material& pairMaterial() const { return pairMat_; }
        const Material& wallMaterial() const { return wallMat_; }
        const std::vector<Species>& species() const { return species_; }
        const std::vector<Wall<D>>& walls() const { return walls_; }
        const Stats& stats() const { return stats_; }
        long nPairCandidates() const { return long(pa_.size()); }

        GlobalId id(int i) const { return gid_[i]; }
        int speciesOf(int i) const { return spc_[i]; }
        const Vec<D>& x(int i) const { return x_[i]; }
        const Vec<D>& v(int i) const { return v_[i]; }
        const Spin& w(int i) const { return w_[i]; }
        const Vec<D>& aPrev(int i) const { return aPrev_[i]; }
        const Spin& wdotPrev(int i) const { return wdotPrev_[i]; }
        //- Contacts of particle i at the end of the last step (kept for
        //  the exact tangential contact only; 0 otherwise)
        int coordination(int i) const { return coord_[i]; }
        double radius(int i) const { return r_[i]; }
        //- The largest radius of the species
        double rMax() const { return rMax_; }

        //- The pair cutoff of grains of radii ra, rb and skins sa, sb: a
        //  pair is listed within it
        static double pairCutoff(double ra, double rb, double sa, double sb)
        {
            return ra + rb + 0.5*(sa + sb);
        }

        //- The ghosts' and images' rule, for a face: every grain within
        //  the base range (two of the largest radii and the base skin)
        double baseRange() const { return 2*rMax_ + set_.skin; }

        //- ... and a fast grain (radius r, skin s) within its widest
        //  cutoff, with a partner of the largest radius and the widest
        //  skin sMax (and any grain within the pair cutoff of a fast one)
        double fastReach(double r, double s, double sMax) const
        {
            return pairCutoff(r, rMax_, s, sMax);
        }

        //- The skin of particle i, a local or a ghost, since the last build
        double skinAt(int i) const
        {
            return i < nLocal_ ? skin0_[i] : ghostSkin_[i - nLocal_];
        }
        double mass(int i) const { return speciesMass_[spc_[i]]; }

        //- A fixed grain's step: at rest, its accumulators cleared
        void fixedGrain(int i)
        {
            acc_[i] = Accum<D>::zero();
            v_[i] = Vec<D>::zero();
            aPrev_[i] = Vec<D>::zero();
            wdotPrev_[i] = Rot<D>::zero();
            w_[i] = Rot<D>::zero();
            sacc_[i] = SpinAccum<Spin>::zero();
        }

        //- Whether particle i is of a fixed class
        bool isFixed(int i) const { return invM_[i] == 0; }

        //- Whether some class is fixed
        bool hasFixed() const { return hasFixed_; }

        //- Reflecting planes, and the momentum each has given to this
        //  processor's grains so far [N s]
        int nReflectors() const { return int(reflectors_.size()); }
        const Reflector<D>& reflector(int r) const { return reflectors_[r]; }
        const Vec<D>& reflectorImpulse(int r) const
        {
            return reflectorImpulse_[r];
        }

        void setState(int i, const Vec<D>& x, const Vec<D>& v, const Spin& w)
        {
            x_[i] = x; v_[i] = v; w_[i] = w; needBuild_ = true;
        }

        //- Add a velocity increment (coupling correction); no rebuild
        void kick(int i, const Vec<D>& dv) { v_[i] += dv; }

        //- Mean acceleration of the previous step (part of the exact
        //  restart state: the contact predictor uses it)
        void setAPrev(int i, const Vec<D>& a) { aPrev_[i] = a; }

        //- Mean spin rate of the previous step (part of the exact restart
        //  state: the exact tangential contact's predictor uses it)
        void setWdotPrev(int i, const Spin& a) { wdotPrev_[i] = a; }
};

} // End namespace dem
} // End namespace aeolian

#endif
