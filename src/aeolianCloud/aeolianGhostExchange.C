/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "aeolianGhostExchange.H"
#include "Pstream.H"
#include "UOPstream.H"
#include "UIPstream.H"
#include "PstreamReduceOps.H"
#include "labelVector.H"
#include "labelPair.H"
#include "demPointBins.H"

#include <unordered_set>

using namespace aeolian;


// * * * * * * * * * * * * * * * * Constructor  * * * * * * * * * * * * * * //

template<int D>
Foam::aeolianGhostExchange<D>::aeolianGhostExchange
(
    const boundBox& myBox,
    const VecD& L,
    scalar range
)
:
    boxes_(Pstream::nProcs()),
    L_(L),
    linkRange_(0),
    allNeighbours_(false),
    debugBuild_(std::getenv("AEOLIAN_DEBUG_EXCHANGE") != nullptr),
    nMsgBuild_(0),
    nBytesBuild_(0),
    nMsgForward_(0),
    nBytesForward_(0),
    nBuilds_(0),
    nForwards_(0),
    nForwardsBuilt_(0),
    totMsg_(0),
    totBytes_(0)
{
    // One gather of the regions at set-up
    boxes_[Pstream::myProcNo()] = myBox;
    Pstream::gatherList(boxes_);
    Pstream::scatterList(boxes_);

    makeLinks(range);
}


// * * * * * * * * * * * * * * Private functions * * * * * * * * * * * * * * //

template<int D>
void Foam::aeolianGhostExchange<D>::makeLinks(const scalar range)
{
    linkRange_ = range;
    const boundBox& mine = boxes_[Pstream::myProcNo()];
    DynamicList<Link> links;
    forAll(boxes_, proci)
    {
        Link l;
        l.proc = proci;
        DynamicList<VecD> shifts;
        // (each periodic direction shifted by -1, 0 or +1 period; x the
        // slowest, the last direction the fastest)
        const int nS = D == 3 ? 27 : 9;
        for (int si = 0; si < nS; ++si)
        {
            int sk[3];
            for (int k = D - 1, r = si; k >= 0; --k, r /= 3) sk[k] = r % 3 - 1;
            bool zero = true, fixedDir = false;
            for (int k = 0; k < D; ++k)
            {
                zero = zero && !sk[k];
                fixedDir = fixedDir || (sk[k] && !(L_[k] > 0));
            }
            if (fixedDir || (proci == Pstream::myProcNo() && zero)) continue;
            VecD s;
            for (int k = 0; k < D; ++k) s[k] = sk[k]*L_[k];
            // Its region shifted by s, grown by the range, meets ours
            // (in 2D the boxes' z extents are those of the one-cell slab)
            const boundBox& b = boxes_[proci];
            bool meets = true;
            for (int k = 0; k < D; ++k)
            {
                meets = meets
                    && b.min()[k] + s[k] - range <= mine.max()[k]
                    && b.max()[k] + s[k] + range >= mine.min()[k];
            }
            if (meets) shifts.append(s);
        }
        if (shifts.size())
        {
            l.shifts = shifts;
            links.append(l);
        }
    }
    links_ = links;

    label nOthers = 0;
    for (const Link& l : links_) if (l.proc != Pstream::myProcNo()) ++nOthers;
    allNeighbours_ =
        returnReduce(nOthers == Pstream::nProcs() - 1, andOp<bool>());
}


template<int D>
bool Foam::aeolianGhostExchange<D>::near
(
    const boundBox& b, const VecD& x, scalar r
)
{
    for (int k = 0; k < D; ++k)
    {
        if (!(x[k] >= b.min()[k] - r && x[k] <= b.max()[k] + r)) return false;
    }
    return true;
}


template<int D>
Foam::scalar* Foam::aeolianGhostExchange<D>::putState
(
    scalar* p, const engineType& e, label i, const VecD& s, const bool full
)
{
    const VecD x = e.x(i) - s;
    for (int k = 0; k < D; ++k) *p++ = x[k];
    for (int k = 0; k < D; ++k) *p++ = e.v(i)[k];
    p = aeolianDim::put(p, e.w(i));
    for (int k = 0; k < D; ++k) *p++ = e.aPrev(i)[k];
    if (!full) return p;
    p = aeolianDim::put(p, e.wdotPrev(i));
    *p++ = e.coordination(i);
    return p;
}


template<int D>
void Foam::aeolianGhostExchange<D>::packState
(
    DynamicList<scalar>& S, const engineType& e, label i, const VecD& s,
    const bool full
)
{
    const label n0 = S.size();
    S.resize(n0 + (full ? nGhostScalars : nMotionScalars));
    putState(S.begin() + n0, e, i, s, full);
}


template<int D>
typename Foam::aeolianGhostExchange<D>::State
Foam::aeolianGhostExchange<D>::unpackState
(
    const List<scalar>& S, label& ps, const bool full
)
{
    State st;
    const scalar* p = S.cdata() + ps;
    for (int k = 0; k < D; ++k) st.x[k] = p[k];
    for (int k = 0; k < D; ++k) st.v[k] = p[D + k];
    st.w = aeolianDim::readTangent<D>(p + 2*D);
    const int a = 2*D + aeolianDim::Sizes<D>::spin;
    for (int k = 0; k < D; ++k) st.a[k] = p[a + k];
    if (full)
    {
        st.wd = aeolianDim::readTangent<D>(p + a + D);
        st.nc = label(p[a + D + aeolianDim::Sizes<D>::spin]);
    }
    else
    {
        st.wd = aeolian::dem::Rot<D>::zero();
        st.nc = 0;
    }
    ps += full ? nGhostScalars : nMotionScalars;
    return st;
}


template<int D>
template<class T>
void Foam::aeolianGhostExchange<D>::exchange
(
    const List<DynamicList<T>>& send,
    List<List<T>>& recv,
    const bool sizesKnown,
    label& nMsg,
    label& nBytes
) const
{
    const label me = Pstream::myProcNo();
    const int tag = UPstream::msgType() + 17;
    recv.setSize(links_.size());

    // Sizes first (only to neighbours), unless the receiver knows them
    if (!sizesKnown)
    {
        List<label> sendSize(links_.size()), recvSize(links_.size(), 0);
        const label start = UPstream::nRequests();
        forAll(links_, k)
        {
            sendSize[k] = send[k].size();
            const label p = links_[k].proc;
            if (p == me) { recvSize[k] = sendSize[k]; continue; }
            UIPstream::read
            (
                UPstream::commsTypes::nonBlocking, p,
                reinterpret_cast<char*>(&recvSize[k]), sizeof(label), tag
            );
        }
        forAll(links_, k)
        {
            const label p = links_[k].proc;
            if (p == me) continue;
            UOPstream::write
            (
                UPstream::commsTypes::nonBlocking, p,
                reinterpret_cast<const char*>(&sendSize[k]), sizeof(label),
                tag
            );
        }
        UPstream::waitRequests(start);
        forAll(links_, k) recv[k].setSize(recvSize[k]);
    }

    const label start = UPstream::nRequests();
    forAll(links_, k)
    {
        const label p = links_[k].proc;
        if (p == me)
        {
            recv[k] = send[k];
            continue;
        }
        if (recv[k].size())
        {
            UIPstream::read
            (
                UPstream::commsTypes::nonBlocking, p,
                reinterpret_cast<char*>(recv[k].data()),
                recv[k].size()*sizeof(T), tag + 1
            );
        }
    }
    forAll(links_, k)
    {
        const label p = links_[k].proc;
        if (p == me || !send[k].size()) continue;
        UOPstream::write
        (
            UPstream::commsTypes::nonBlocking, p,
            reinterpret_cast<const char*>(send[k].cdata()),
            send[k].size()*sizeof(T), tag + 1
        );
        ++nMsg;
        nBytes += send[k].size()*sizeof(T);
    }
    UPstream::waitRequests(start);
}


// * * * * * * * * * * * * * * * Member functions  * * * * * * * * * * * * * //

template<int D>
Foam::aeolianGhostExchange<D>::~aeolianGhostExchange()
{
    const label steps = nBuilds_ + nForwards_ - nForwardsBuilt_;
    if (steps)
    {
        label nbr = 0;
        for (const Link& l : links_) if (l.proc != Pstream::myProcNo()) ++nbr;
        Pout<< "Ghost exchange: " << nbr << " neighbour processor(s), "
            << steps << " DEM steps (" << nBuilds_ << " builds): "
            << totMsg_/steps << " messages and " << totBytes_/steps
            << " bytes sent per DEM step" << endl;
    }
}


template<int D>
bool Foam::aeolianGhostExchange<D>::reduceOr(bool b)
{
    return returnReduce(b, orOp<bool>());
}


template<int D>
double Foam::aeolianGhostExchange<D>::reduceMax(double x)
{
    return returnReduce(x, maxOp<scalar>());
}


template<int D>
void Foam::aeolianGhostExchange<D>::packGhost
(
    Link& l, label si, const engineType& e, label i,
    DynamicList<label>& L, DynamicList<scalar>& S, bool withShift
)
{
    const VecD& s = l.shifts[si];
    l.sendIdx.append(i);
    l.sendShift.append(si);
    L.append(label(e.id(i)));
    L.append(e.speciesOf(i));
    packState(S, e, i, s, true);
    S.append(e.skinOf(i));
    if (withShift) for (int k = 0; k < D; ++k) S.append(s[k]);
}


template<int D>
template<class F>
void Foam::aeolianGhostExchange<D>::addGhosts
(
    engineType& e,
    const List<List<label>>& recvL,
    const List<List<scalar>>& recvS,
    const bool withShift,
    const F& f
)
{
    forAll(links_, k)
    {
        const List<label>& L = recvL[k];
        const List<scalar>& S = recvS[k];
        label ps = 0;
        for (label pl = 0; pl < L.size(); pl += 2)
        {
            const State g = unpackState(S, ps, true);
            const scalar skin = S[ps++];
            const label gi = e.addGhost
            (
                L[pl], L[pl + 1], g.x, g.v, g.w, g.a, g.wd, int(g.nc), skin
            );
            links_[k].recvGhost.append(gi);
            VecD sh = VecD::zero();
            if (withShift) for (int d = 0; d < D; ++d) sh[d] = S[ps++];
            f(k, gi, g, skin, sh);
        }
    }
}


template<int D>
void Foam::aeolianGhostExchange<D>::build(engineType& e, double range)
{
    nMsgBuild_ = nBytesBuild_ = 0;
    const label n = e.nLocal();
    const scalar rMax = e.rMax();
    const scalar skin = e.settings().skin;
    // (range: two of the largest radii and the widest skin of all
    // processors)
    const scalar sMax = max(range - 2*rMax, skin);
    // (the regions are the processors' cells; a grain leaves its region
    // within a gas step and migrates at the next. At a build between, a
    // grain outside its region goes with the fast grains in the first
    // round, within its own reach of each region; a region that receives
    // it sends back its grains within the pair cutoff of it. A pair of a
    // grain p of A and q of B:
    // - neither fast nor outside: both lie within the base range of the
    //   other's region (round 2);
    // - q fast or outside, p neither: q reaches A's region, where p lies,
    //   and A sends p back;
    // - both fast or outside: p lies within its pair cutoff of q, and q at
    //   most as far outside B's region as the farthest grain of all lies
    //   outside its own: p's first-round reach is widened by that much
    //   (and q's likewise). On two processors not at all: a grain outside
    //   its region lies in the other's.
    // On more than two, A and B may then be farther apart than the links'
    // range: their boxes come within the two excursions and the pair
    // cutoff of each other, and the links are remade for that. None
    // outside at the builds right after a migration)
    const bool two = Pstream::nProcs() == 2;
    List<char> outside(n, char(0));
    scalar widen = 0;
    {
        const boundBox& mine = boxes_[Pstream::myProcNo()];
        for (label i = 0; i < n; ++i)
        {
            const VecD& x = e.x(i);
            for (int k = 0; k < D; ++k)
            {
                const scalar o =
                    max(mine.min()[k] - x[k], x[k] - mine.max()[k]);
                if (o > 0) outside[i] = 1;
                widen = max(widen, o);
            }
        }
        // (the same test on every processor: no reduction on two)
        if (two) widen = 0;
        else reduce(widen, maxOp<scalar>());
    }
    const scalar base = e.baseRange();
    {
        const scalar need = 2*widen + 2*rMax + sMax;
        if (need > linkRange_)
        {
            makeLinks(max(need, 1.5*linkRange_));
            Info<< "Ghost exchange: a grain " << widen << " m outside its"
                << " processor's region: the regions within "
                << linkRange_ << " m of each other now linked" << endl;
        }
    }

    // What a link's shift sent: 0 not yet, 1 wanted by a fast ghost of
    // the neighbour, 2 sent in the first round
    List<List<List<char>>> mark(links_.size());
    forAll(links_, k)
    {
        links_[k].sendIdx.clear();
        links_[k].sendShift.clear();
        links_[k].recvGhost.clear();
        mark[k].setSize(links_[k].shifts.size());
    }
    auto marks = [&](label k, label si) -> List<char>&
    {
        List<char>& m = mark[k][si];
        if (m.size() != n) { m.setSize(n); m = 0; }
        return m;
    };

    // First round: the fast grains and those outside their region,
    // within their widest cutoff
    List<DynamicList<label>> sendL(links_.size());
    List<DynamicList<scalar>> sendS(links_.size());
    forAll(links_, k)
    {
        Link& l = links_[k];
        const boundBox& b = boxes_[l.proc];
        forAll(l.shifts, si)
        {
            for (label i = 0; i < n; ++i)
            {
                const scalar si_ = e.skinOf(i);
                if (!(si_ > skin) && !outside[i]) continue;
                const scalar reach =
                    e.fastReach(e.radius(i), si_, sMax) + widen;
                if (near(b, e.x(i) - l.shifts[si], reach))
                {
                    packGhost(l, si, e, i, sendL[k], sendS[k], true);
                    marks(k, si)[i] = 2;
                }
            }
        }
    }
    List<List<label>> recvL;
    List<List<scalar>> recvS;
    exchange(sendL, recvL, false, nMsgBuild_, nBytesBuild_);
    exchange(sendS, recvS, false, nMsgBuild_, nBytesBuild_);

    // The neighbours' fast grains: ghosts here, and the locals within
    // their pair cutoff wanted back through the opposite shift. (The
    // locals binned at the base range for the search)
    const bool anyFast = [&]()
    {
        forAll(recvL, k) if (recvL[k].size()) return true;
        return false;
    }();
    aeolian::dem::PointBins<D> bins;
    scalar sLocalMax = skin;
    if (anyFast && n)
    {
        for (label i = 0; i < n; ++i) sLocalMax = max(sLocalMax, e.skinOf(i));
        bins.build(n, [&](int i) -> const VecD& { return e.x(i); }, base);
    }

    addGhosts
    (
        e, recvL, recvS, true,
        [&](label k, label gi, const State& g, scalar sg, const VecD& sh)
        {
            const Link& l = links_[k];
            if (!n) return;

            // Our shift opposite to the sender's (the links are symmetric)
            label tgt = -1;
            forAll(l.shifts, si)
            {
                bool same = true;
                for (int d = 0; d < D; ++d)
                {
                    same = same
                        && mag(l.shifts[si][d] + sh[d]) <= 1e-9*(mag(sh[d]) + SMALL);
                }
                if (same) { tgt = si; break; }
            }
            if (tgt < 0)
            {
                FatalErrorInFunction
                    << "A ghost from processor " << l.proc << " came through"
                    << " a periodic shift (" << sh[0] << ' ' << sh[1]
                    << (D == 3 ? ' ' + std::to_string(sh[D - 1]) : "")
                    << ") that has no opposite"
                    << " among this processor's links to it"
                    << abort(FatalError);
            }
            List<char>& m = marks(k, tgt);

            // The locals within its pair cutoff
            const scalar rg = e.radius(gi);
            const scalar reach = e.fastReach(rg, sg, sLocalMax);
            VecD lo = g.x, hi = g.x;
            for (int d = 0; d < D; ++d) { lo[d] -= reach; hi[d] += reach; }
            bins.visit(lo, hi, [&](int i)
            {
                if (m[i]) return;
                const scalar rc =
                    engineType::pairCutoff(e.radius(i), rg, e.skinOf(i), sg);
                if (aeolian::dem::magSqr(e.x(i) - g.x) < rc*rc) m[i] = 1;
            });
        }
    );

    // Second round: every other grain within the base range, and those a
    // neighbour's fast grain wants
    forAll(links_, k)
    {
        Link& l = links_[k];
        const boundBox& b = boxes_[l.proc];
        sendL[k].clear();
        sendS[k].clear();
        forAll(l.shifts, si)
        {
            const List<char>& m = mark[k][si];
            const bool hasMarks = m.size() == n;
            for (label i = 0; i < n; ++i)
            {
                const char mi = hasMarks ? m[i] : 0;
                if (mi == 2) continue;
                if (mi == 1 || near(b, e.x(i) - l.shifts[si], base))
                {
                    packGhost(l, si, e, i, sendL[k], sendS[k], false);
                }
            }
        }
    }
    exchange(sendL, recvL, false, nMsgBuild_, nBytesBuild_);
    exchange(sendS, recvS, false, nMsgBuild_, nBytesBuild_);
    ++nBuilds_;
    totMsg_ += nMsgBuild_;
    totBytes_ += nBytesBuild_;

    addGhosts
    (
        e, recvL, recvS, false,
        [](label, label, const State&, scalar, const VecD&) {}
    );
    if (debugBuild_)
    {
        forAll(links_, k)
        {
            Pout<< "ghost exchange: link to " << links_[k].proc << " shifts "
                << links_[k].shifts.size() << " sent "
                << links_[k].sendIdx.size() << " received "
                << links_[k].recvGhost.size() << endl;
        }
        debugBuild_ = false;
    }
}


template<int D>
void Foam::aeolianGhostExchange<D>::forward(engineType& e)
{
    refresh(e, nullptr);
}


template<int D>
bool Foam::aeolianGhostExchange<D>::forwardOr(engineType& e, bool rebuild)
{
    if (!allNeighbours_)
    {
        return aeolian::dem::GhostExchange<D>::forwardOr(e, rebuild);
    }
    return refresh(e, &rebuild);
}


template<int D>
bool Foam::aeolianGhostExchange<D>::refresh(engineType& e, const bool* flag)
{
    // With a flag, each message leads with the sender's flag (0 or 1) and
    // the ghosts are set only when no processor asked for a build
    const label lead = flag ? 1 : 0;
    // (the last step's spin rates and contacts only for the exact
    // tangential contact, the one reader of a ghost's)
    const bool full = e.exactTangential();
    const label nRec = full ? nGhostScalars : nMotionScalars;
    nMsgForward_ = nBytesForward_ = 0;
    List<DynamicList<scalar>> sendS(links_.size());
    forAll(links_, k)
    {
        const Link& l = links_[k];
        sendS[k].resize(lead + nRec*l.sendIdx.size());
        scalar* p = sendS[k].begin();
        if (flag) *p++ = *flag ? 1 : 0;
        forAll(l.sendIdx, m)
        {
            p = putState(p, e, l.sendIdx[m], l.shifts[l.sendShift[m]], full);
        }
    }
    List<List<scalar>> recvS(links_.size());
    forAll(links_, k)
    {
        recvS[k].setSize(lead + nRec*links_[k].recvGhost.size());
    }
    exchange(sendS, recvS, true, nMsgForward_, nBytesForward_);
    ++nForwards_;
    totMsg_ += nMsgForward_;
    totBytes_ += nBytesForward_;

    bool any = flag && *flag;
    if (flag)
    {
        forAll(links_, k) any = any || recvS[k][0] != 0;
        if (any)
        {
            ++nForwardsBuilt_;
            return true;
        }
    }

    forAll(links_, k)
    {
        const List<scalar>& S = recvS[k];
        label ps = lead;
        for (const label g : links_[k].recvGhost)
        {
            const State st = unpackState(S, ps, full);
            if (full)
            {
                e.setGhost(g, st.x, st.v, st.w, st.a, st.wd, int(st.nc));
            }
            else
            {
                e.setGhostMotion(g, st.x, st.v, st.w, st.a);
            }
        }
    }
    return false;
}


template<int D>
Foam::label Foam::aeolianGhostExchange<D>::migrate
(
    engineType& e,
    const labelList& leaving,
    const std::function<bool(const VecD&)>& accept
)
{
    label nMsg = 0, nBytes = 0;
    List<DynamicList<label>> sendL(links_.size());
    List<DynamicList<scalar>> sendS(links_.size());

    // (the leavers' histories in one pass over the lists)
    std::vector<int> which(leaving.begin(), leaving.end());
    const auto hists = e.exportHistory(which);
    forAll(leaving, li)
    {
        const label i = leaving[li];
        const auto& hist = hists[li];
        // The regions' boxes (link, shift) that hold it: more than one
        // where it lies on their shared face, edge or corner, or where the
        // boxes overlap; then several receivers may find it in their cells
        DynamicList<labelPair> to;
        forAll(links_, k)
        {
            const Link& l = links_[k];
            forAll(l.shifts, si)
            {
                if (near(boxes_[l.proc], e.x(i) - l.shifts[si], 0))
                {
                    to.append(labelPair(k, si));
                }
            }
        }
        for (const labelPair& ks : to)
        {
            const label k = ks.first();
            const VecD& s = links_[k].shifts[ks.second()];
            sendL[k].append(label(e.id(i)));
            sendL[k].append(e.speciesOf(i));
            sendL[k].append(label(hist.size()));
            sendL[k].append(label(to.size() > 1));
            packState(sendS[k], e, i, s, true);
            for (const auto& h : hist)
            {
                sendL[k].append(label(h.a)); sendL[k].append(label(h.b));
                aeolianDim::append(sendS[k], h.deltaT);
                sendS[k].append(h.fnPrev);
                aeolianDim::append(sendS[k], h.gPrev);
                for (int d = 0; d < D; ++d) sendS[k].append(h.nPrev[d]);
            }
        }
    }

    // Remove the leavers (highest index first: removal moves the last)
    labelList sorted(leaving);
    Foam::sort(sorted);
    forAllReverse(sorted, j)
    {
        e.remove(int(sorted[j]));
    }

    List<List<label>> recvL;
    List<List<scalar>> recvS;
    exchange(sendL, recvL, false, nMsg, nBytes);
    exchange(sendS, recvS, false, nMsg, nBytes);

    // The arrivals this processor's cells hold, in the order received;
    // those sent to several regions are only added once it is known that
    // no lower rank (or earlier record here) holds them too
    struct Arrival
    {
        label id, sp;
        State st;
        bool shared;
        std::vector<historyEntry> hist;
    };
    std::vector<Arrival> arrivals;
    label nShared = 0;
    forAll(links_, k)
    {
        const List<label>& L = recvL[k];
        const List<scalar>& S = recvS[k];
        label pl = 0, ps = 0;
        while (pl < L.size())
        {
            Arrival a;
            a.id = L[pl++];
            a.sp = L[pl++];
            const label nh = L[pl++];
            a.shared = L[pl++];
            a.st = unpackState(S, ps, true);
            const bool mine = accept(a.st.x);
            for (label h = 0; h < nh; ++h)
            {
                historyEntry en;
                en.a = L[pl++]; en.b = L[pl++];
                en.deltaT = aeolianDim::readTangent<D>(S.cdata() + ps);
                ps += aeolianDim::Sizes<D>::tangent;
                en.fnPrev = S[ps++];
                en.gPrev = aeolianDim::readTangent<D>(S.cdata() + ps);
                ps += aeolianDim::Sizes<D>::tangent;
                for (int d = 0; d < D; ++d) en.nPrev[d] = S[ps++];
                if (mine) a.hist.push_back(en);
            }
            if (mine)
            {
                nShared += a.shared;
                arrivals.push_back(std::move(a));
            }
        }
    }

    // (one reduction: leavers, arrivals, arrivals that may be doubled)
    const labelVector n = returnReduce
    (
        labelVector(leaving.size(), label(arrivals.size()), nShared),
        sumOp<labelVector>()
    );
    std::vector<char> keep(arrivals.size(), 1);
    label nDropped = 0;
    if (n.z() > 0)
    {
        // A grain on the shared face of two regions (or in two overlapping
        // boxes) may be held by both: the lowest rank keeps it, and within
        // a rank the first record
        List<labelList> held(Pstream::nProcs());
        {
            DynamicList<label> ids;
            for (const Arrival& a : arrivals) if (a.shared) ids.append(a.id);
            held[Pstream::myProcNo()] = ids;
        }
        Pstream::gatherList(held);
        Pstream::scatterList(held);
        std::unordered_set<label> lower, seen;
        for (label p = 0; p < Pstream::myProcNo(); ++p)
        {
            for (const label id : held[p]) lower.insert(id);
        }
        for (std::size_t j = 0; j < arrivals.size(); ++j)
        {
            const Arrival& a = arrivals[j];
            if (!a.shared) continue;
            if (lower.count(a.id) || !seen.insert(a.id).second)
            {
                keep[j] = 0;
                ++nDropped;
            }
        }
        nDropped = returnReduce(nDropped, sumOp<label>());
    }

    std::vector<historyEntry> hist;
    for (std::size_t j = 0; j < arrivals.size(); ++j)
    {
        if (!keep[j]) continue;
        const Arrival& a = arrivals[j];
        const int i = e.add(a.id, a.sp, a.st.x, a.st.v, a.st.w);
        e.setAPrev(i, a.st.a);
        e.setWdotPrev(i, a.st.wd);
        hist.insert(hist.end(), a.hist.begin(), a.hist.end());
    }
    e.importHistory(hist);

    return n.x() - (n.y() - nDropped);
}


template<int D>
void Foam::aeolianGhostExchange<D>::shareHistory
(
    std::vector<historyEntry>& h
) const
{
    label nMsg = 0, nBytes = 0;
    List<DynamicList<label>> sendL(links_.size());
    List<DynamicList<scalar>> sendS(links_.size());
    forAll(links_, k)
    {
        if (links_[k].proc == Pstream::myProcNo()) continue;
        for (const auto& en : h)
        {
            sendL[k].append(label(en.a)); sendL[k].append(label(en.b));
            aeolianDim::append(sendS[k], en.deltaT);
            sendS[k].append(en.fnPrev);
            aeolianDim::append(sendS[k], en.gPrev);
            for (int d = 0; d < D; ++d) sendS[k].append(en.nPrev[d]);
        }
    }
    List<List<label>> recvL;
    List<List<scalar>> recvS;
    exchange(sendL, recvL, false, nMsg, nBytes);
    exchange(sendS, recvS, false, nMsg, nBytes);
    forAll(links_, k)
    {
        for (label j = 0; 2*j < recvL[k].size(); ++j)
        {
            historyEntry en;
            en.a = recvL[k][2*j]; en.b = recvL[k][2*j + 1];
            const label nT = aeolianDim::Sizes<D>::tangent;
            const label nS = 2*nT + 1 + D;
            en.deltaT = aeolianDim::readTangent<D>(recvS[k].cdata() + nS*j);
            en.fnPrev = recvS[k][nS*j + nT];
            en.gPrev =
                aeolianDim::readTangent<D>(recvS[k].cdata() + nS*j + nT + 1);
            for (int d = 0; d < D; ++d)
            {
                en.nPrev[d] = recvS[k][nS*j + 2*nT + 1 + d];
            }
            h.push_back(en);
        }
    }
}


// * * * * * * * * * * * * * * Instantiations  * * * * * * * * * * * * * * //

template class Foam::aeolianGhostExchange<2>;
template class Foam::aeolianGhostExchange<3>;
