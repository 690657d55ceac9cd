/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Class
    Foam::aeolianGhostExchange

Description
    Ghosts and migration between processors for the DEM engine.

    Each processor's region is its bounding box (in x-y in 2D; D is the
    engine's dimension, taken from the mesh). Two processors are
    neighbours (for a periodic shift s, 0 included) when one's box shifted
    by s comes within the interaction range of the other's; a processor can
    be its own neighbour across a periodic boundary. The neighbour set is
    fixed at set-up (one gather of the boxes); afterwards messages go only
    to neighbours:
      - at each neighbour-list build, the local particles that a
        neighbour's particles may pair with before the next build are sent
        to it (to each such neighbour: near the corner of four processors
        in 3D, to all three) as plain data (id, species, position in the
        receiver's frame, velocity, spin, last acceleration, skin) and
        become ghosts there. A pair is listed within r_a + r_b + (s_a +
        s_b)/2 (radii, skins), and only the fast grains have the wide
        skins, so this goes in two rounds: first each fast grain within
        its own widest cutoff of the neighbour's shifted box (its radius
        and half its skin, the largest radius and half the widest skin);
        then every other grain within the base range (two of the largest
        radii and the base skin) of that box, or within the pair cutoff of
        a fast grain the neighbour sent in the first round. The ghost bands
        are then the base range deep, not the widest skin's, except around
        the few fast grains near a face;
      - at every other DEM step the same ghosts are refreshed, in the same
        order, with their position, velocity, spin and acceleration;
      - once per gas step, particles that left the processor's cells move to
        the neighbour whose box contains them, with their contact histories
        (keyed by global id).
    Pairs with a ghost are evaluated on both processors in the canonical
    orientation (lower id first), so both compute bit-identical forces and
    each keeps its own particle's share: no pair is missed, none counted
    twice, and no reverse communication is needed.

    The engine's rebuild decision is made global (any processor that needs
    a build makes all build), since builds exchange ghosts. When every
    processor neighbours all the others (two or three slabs) the flag
    travels in the refresh messages themselves: one message per neighbour
    and DEM step, no reduction.

\*---------------------------------------------------------------------------*/

#ifndef aeolianGhostExchange_H
#define aeolianGhostExchange_H

#include "demEngine.H"
#include "boundBox.H"
#include "DynamicList.H"
#include "labelList.H"
#include "aeolianDim.H"
#include <functional>
#include <vector>

namespace Foam
{

template<int D>
class aeolianGhostExchange
:
    public aeolian::dem::GhostExchange<D>
{
public:

    typedef aeolian::dem::Engine<D> engineType;
    typedef aeolian::dem::Vec<D> VecD;
    typedef aeolian::dem::HistoryEntry<D> historyEntry;

    //- Scalars of a ghost's record: x - shift, v, w, aPrev, wdotPrev and
    //  its contacts of the last step
    static const int nGhostScalars = 3*D + 2*aeolianDim::Sizes<D>::spin + 1;

    //- Scalars of a ghost's motion alone: x - shift, v, w, aPrev (the
    //  refresh without the exact tangential contact)
    static const int nMotionScalars = 3*D + aeolianDim::Sizes<D>::spin;

    //- A neighbouring processor (possibly this one, across a periodic
    //  boundary) and the shifts that bring its region next to ours: a
    //  particle of ours at x appears to it at x - shift
    struct Link
    {
        label proc;
        List<VecD> shifts;
        //- Local indices sent at the last build, in sent order, and the
        //  shift of each
        DynamicList<label> sendIdx;
        DynamicList<label> sendShift;
        //- Ghost indices received at the last build, in received order
        DynamicList<label> recvGhost;
    };

private:

        //- Per-processor regions
        List<boundBox> boxes_;

        //- Periodic lengths (0: not periodic)
        VecD L_;

        List<Link> links_;

        //- The range the links were made for: the regions whose boxes,
        //  grown by it, meet ours
        scalar linkRange_;

        //- Every processor is a neighbour of every other: the or of the
        //  neighbours' flags is the global one (forwardOr)
        bool allNeighbours_;

        //- Print the links at the first build (AEOLIAN_DEBUG_EXCHANGE set)
        mutable bool debugBuild_;

        //- Traffic of the last build and of the last forward (this rank)
        label nMsgBuild_, nBytesBuild_, nMsgForward_, nBytesForward_;

        //- Totals over the run (this rank): builds, forwards (those whose
        //  flag then called for a build among them), messages, bytes
        label nBuilds_, nForwards_, nForwardsBuilt_;
        double totMsg_, totBytes_;

        //- Exchange one buffer per link; sizes are sent first unless known
        template<class T>
        void exchange
        (
            const List<DynamicList<T>>& send,
            List<List<T>>& recv,
            const bool sizesKnown,
            label& nMsg,
            label& nBytes
        ) const;

        //- Make the links to the regions (and their periodic images)
        //  whose boxes come within range of ours (collective)
        void makeLinks(scalar range);

        //- Refresh the ghosts; with a flag, it travels in the messages
        //  and the result is the or over this processor and its
        //  neighbours (the ghosts are then set only if it is false)
        bool refresh(engineType&, const bool* flag);

        //- Whether point x lies within r of box b
        static bool near(const boundBox& b, const VecD& x, scalar r);

        //- Append local particle i, seen through shift si of link l, to
        //  the build's messages (and with the shift itself: the first
        //  round's fast grains)
        static void packGhost
        (
            Link& l, label si, const engineType& e, label i,
            DynamicList<label>& L, DynamicList<scalar>& S, bool withShift
        );

        //- Write the record of local particle i, seen through shift s
        //  (full: with its last spin rate and contacts), at p; returns
        //  its end
        static scalar* putState
        (
            scalar* p, const engineType& e, label i, const VecD& s, bool full
        );

        //- Append the record of local particle i, seen through shift s
        //  (full: with its last spin rate and contacts)
        static void packState
        (
            DynamicList<scalar>& S, const engineType& e, label i, const VecD& s,
            bool full
        );

        struct State
        {
            VecD x, v; typename engineType::Spin w; VecD a;
            typename engineType::Spin wd;
            label nc;
        };

        //- Read the record at S[ps] and advance ps past it
        static State unpackState
        (
            const List<scalar>& S, label& ps, bool full
        );

        //- Add the ghosts of a build's records received from each link
        //  (id and species in recvL, state, skin and, withShift, the
        //  sender's shift in recvS), in order, to the engine and the
        //  link's recvGhost; f(link, ghost index, state, skin, shift)
        //  after each
        template<class F>
        void addGhosts
        (
            engineType& e, const List<List<label>>& recvL,
            const List<List<scalar>>& recvS, bool withShift, const F& f
        );


public:

    //- Set up from this processor's region and the periodic lengths
    //  (0: not periodic); range: the largest interaction range the engine
    //  will use
    aeolianGhostExchange(const boundBox& myBox, const VecD& L, scalar range);

    //- Prints this rank's traffic per DEM step (messages, bytes, links)
    virtual ~aeolianGhostExchange();

    // GhostExchange interface

        virtual void build(engineType&, double range);
        virtual void forward(engineType&);
        virtual bool reduceOr(bool);
        virtual double reduceMax(double);
        virtual bool forwardOr(engineType&, bool rebuild);

    //- Move the local particles listed in 'leaving' to the neighbours
    //  whose region contains them, with their contact histories; the
    //  receiver keeps a particle if accept(position) says it lies in its
    //  cells (called once per record received, in order), and where
    //  several do (a particle on the face, edge or corner their regions
    //  share), the lowest rank keeps it. Removes the leavers from e;
    //  returns the global number of leavers that found no owner.
    label migrate
    (
        engineType& e,
        const labelList& leaving,
        const std::function<bool(const VecD&)>& accept
    );

    //- Append the neighbours' contact history entries to h
    void shareHistory(std::vector<historyEntry>& h) const;

};

} // End namespace Foam

#endif
