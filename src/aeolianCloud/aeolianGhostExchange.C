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

using namespace aeolian;

namespace
{
    typedef Foam::aeolianGhostExchange::V2 V2;

    V2 mk(Foam::scalar x, Foam::scalar y)
    {
        V2 r; r[0] = x; r[1] = y;
        return r;
    }

    // Per-particle scalar record of a ghost: x - shift, v, w, aPrev
    const int nGhostScalars = 7;

    struct State { V2 x, v; Foam::scalar w; V2 a; };

    //- Append the record of local particle i, seen through shift s
    void packState
    (
        Foam::DynamicList<Foam::scalar>& S,
        const aeolian::dem::Engine<2>& e, Foam::label i, const V2& s
    )
    {
        const V2 x = e.x(i) - s;
        S.append(x[0]); S.append(x[1]);
        S.append(e.v(i)[0]); S.append(e.v(i)[1]);
        S.append(e.w(i));
        S.append(e.aPrev(i)[0]); S.append(e.aPrev(i)[1]);
    }

    //- Read the record at S[ps] and advance ps past it
    State unpackState(const Foam::List<Foam::scalar>& S, Foam::label& ps)
    {
        State st;
        st.x = mk(S[ps], S[ps + 1]);
        st.v = mk(S[ps + 2], S[ps + 3]);
        st.w = S[ps + 4];
        st.a = mk(S[ps + 5], S[ps + 6]);
        ps += nGhostScalars;
        return st;
    }
}


// * * * * * * * * * * * * * * * * Constructor  * * * * * * * * * * * * * * //

Foam::aeolianGhostExchange::aeolianGhostExchange
(
    const boundBox& myBox,
    scalar Lx,
    scalar Ly,
    scalar range
)
:
    boxes_(Pstream::nProcs()),
    Lx_(Lx),
    Ly_(Ly),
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
    // One gather of the regions at set-up; nothing global afterwards but
    // the rebuild flag and the lost-particle count
    boxes_[Pstream::myProcNo()] = myBox;
    Pstream::gatherList(boxes_);
    Pstream::scatterList(boxes_);

    const boundBox& mine = boxes_[Pstream::myProcNo()];
    DynamicList<Link> links;
    forAll(boxes_, proci)
    {
        Link l;
        l.proc = proci;
        DynamicList<V2> shifts;
        for (int sx = -1; sx <= 1; ++sx)
        {
            if (sx && !(Lx_ > 0)) continue;
            for (int sy = -1; sy <= 1; ++sy)
            {
                if (sy && !(Ly_ > 0)) continue;
                if (proci == Pstream::myProcNo() && !sx && !sy) continue;
                const V2 s = mk(sx*Lx_, sy*Ly_);
                // Its region shifted by s, grown by the range, meets ours
                boundBox b = boxes_[proci];
                b.min() += vector(s[0], s[1], 0);
                b.max() += vector(s[0], s[1], 0);
                b.inflate(0);
                b.min() -= vector(range, range, 0);
                b.max() += vector(range, range, 0);
                if
                (
                    b.min().x() <= mine.max().x() && b.max().x() >= mine.min().x()
                 && b.min().y() <= mine.max().y() && b.max().y() >= mine.min().y()
                )
                {
                    shifts.append(s);
                }
            }
        }
        if (shifts.size())
        {
            l.shifts = shifts;
            l.sendIdx.setSize(shifts.size());
            links.append(l);
        }
    }
    links_ = links;

    label nOthers = 0;
    for (const Link& l : links_) if (l.proc != Pstream::myProcNo()) ++nOthers;
    allNeighbours_ =
        returnReduce(nOthers == Pstream::nProcs() - 1, andOp<bool>());
}


// * * * * * * * * * * * * * * Private functions * * * * * * * * * * * * * * //

bool Foam::aeolianGhostExchange::near
(
    const boundBox& b, const V2& x, scalar r
)
{
    return
        x[0] >= b.min().x() - r && x[0] <= b.max().x() + r
     && x[1] >= b.min().y() - r && x[1] <= b.max().y() + r;
}


template<class T>
void Foam::aeolianGhostExchange::exchange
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

Foam::aeolianGhostExchange::~aeolianGhostExchange()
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


bool Foam::aeolianGhostExchange::reduceOr(bool b)
{
    return returnReduce(b, orOp<bool>());
}


double Foam::aeolianGhostExchange::reduceMax(double x)
{
    return returnReduce(x, maxOp<scalar>());
}


void Foam::aeolianGhostExchange::build(engineType& e, double range)
{
    nMsgBuild_ = nBytesBuild_ = 0;
    const label n = e.nLocal();

    List<DynamicList<label>> sendL(links_.size());
    List<DynamicList<scalar>> sendS(links_.size());
    forAll(links_, k)
    {
        Link& l = links_[k];
        const boundBox& b = boxes_[l.proc];
        sendL[k].append(l.shifts.size());
        forAll(l.shifts, si)
        {
            DynamicList<label>& idx = l.sendIdx[si];
            idx.clear();
            const V2& s = l.shifts[si];
            for (label i = 0; i < n; ++i)
            {
                if (near(b, e.x(i) - s, range)) idx.append(i);
            }
            sendL[k].append(idx.size());
            for (const label i : idx)
            {
                sendL[k].append(label(e.id(i)));
                sendL[k].append(e.speciesOf(i));
                packState(sendS[k], e, i, s);
                sendS[k].append(e.skinOf(i));
            }
        }
    }

    List<List<label>> recvL;
    List<List<scalar>> recvS;
    exchange(sendL, recvL, false, nMsgBuild_, nBytesBuild_);
    exchange(sendS, recvS, false, nMsgBuild_, nBytesBuild_);
    ++nBuilds_;
    totMsg_ += nMsgBuild_;
    totBytes_ += nBytesBuild_;

    forAll(links_, k)
    {
        Link& l = links_[k];
        l.recvGhost.clear();
        const List<label>& L = recvL[k];
        const List<scalar>& S = recvS[k];
        label pl = 0, ps = 0;
        const label nShifts = L.size() ? L[pl++] : 0;
        for (label si = 0; si < nShifts; ++si)
        {
            const label cnt = L[pl++];
            for (label c = 0; c < cnt; ++c)
            {
                const label id = L[pl++], sp = L[pl++];
                const State g = unpackState(S, ps);
                const scalar skin = S[ps++];
                l.recvGhost.append
                (
                    e.addGhost(id, sp, g.x, g.v, g.w, g.a, skin)
                );
            }
        }
    }
    if (debugBuild_)
    {
        forAll(links_, k)
        {
            Pout<< "ghost exchange: link to " << links_[k].proc << " shifts "
                << links_[k].shifts.size() << " sent";
            forAll(links_[k].shifts, si)
            {
                Pout<< " (" << links_[k].shifts[si][0] << ": "
                    << links_[k].sendIdx[si].size() << ")";
            }
            Pout<< " received " << links_[k].recvGhost.size() << endl;
        }
        debugBuild_ = false;
    }
}


void Foam::aeolianGhostExchange::forward(engineType& e)
{
    refresh(e, nullptr);
}


bool Foam::aeolianGhostExchange::forwardOr(engineType& e, bool rebuild)
{
    if (!allNeighbours_)
    {
        return aeolian::dem::GhostExchange<2>::forwardOr(e, rebuild);
    }
    return refresh(e, &rebuild);
}


bool Foam::aeolianGhostExchange::refresh(engineType& e, const bool* flag)
{
    // With a flag, each message leads with the sender's flag (0 or 1) and
    // the ghosts are set only when no processor asked for a build
    const label lead = flag ? 1 : 0;
    nMsgForward_ = nBytesForward_ = 0;
    List<DynamicList<scalar>> sendS(links_.size());
    forAll(links_, k)
    {
        const Link& l = links_[k];
        if (flag) sendS[k].append(*flag ? 1 : 0);
        forAll(l.shifts, si)
        {
            const V2& s = l.shifts[si];
            for (const label i : l.sendIdx[si])
            {
                packState(sendS[k], e, i, s);
            }
        }
    }
    List<List<scalar>> recvS(links_.size());
    forAll(links_, k)
    {
        recvS[k].setSize(lead + nGhostScalars*links_[k].recvGhost.size());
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
            const State st = unpackState(S, ps);
            e.setGhost(g, st.x, st.v, st.w, st.a);
        }
    }
    return false;
}


Foam::label Foam::aeolianGhostExchange::migrate
(
    engineType& e,
    const labelList& leaving,
    const std::function<bool(const V2&)>& accept
)
{
    label nMsg = 0, nBytes = 0;
    List<DynamicList<label>> sendL(links_.size());
    List<DynamicList<scalar>> sendS(links_.size());

    for (const label i : leaving)
    {
        const auto hist = e.exportHistory(int(i));
        forAll(links_, k)
        {
            const Link& l = links_[k];
            forAll(l.shifts, si)
            {
                const V2 x = e.x(i) - l.shifts[si];
                if (!near(boxes_[l.proc], x, 0)) continue;
                sendL[k].append(label(e.id(i)));
                sendL[k].append(e.speciesOf(i));
                sendL[k].append(label(hist.size()));
                packState(sendS[k], e, i, l.shifts[si]);
                for (const auto& h : hist)
                {
                    sendL[k].append(label(h.a)); sendL[k].append(label(h.b));
                    sendS[k].append(h.deltaT); sendS[k].append(h.fnPrev);
                }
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

    label kept = 0;
    std::vector<dem::HistoryEntry<2>> hist;
    forAll(links_, k)
    {
        const List<label>& L = recvL[k];
        const List<scalar>& S = recvS[k];
        label pl = 0, ps = 0;
        while (pl < L.size())
        {
            const label id = L[pl++], sp = L[pl++], nh = L[pl++];
            const State st = unpackState(S, ps);
            const bool mine = accept(st.x);
            if (mine)
            {
                const int j = e.add(id, sp, st.x, st.v, st.w);
                e.setAPrev(j, st.a);
                ++kept;
            }
            for (label h = 0; h < nh; ++h)
            {
                dem::HistoryEntry<2> en;
                en.a = L[pl++]; en.b = L[pl++];
                en.deltaT = S[ps++]; en.fnPrev = S[ps++];
                if (mine) hist.push_back(en);
            }
        }
    }
    e.importHistory(hist);

    const label nLeft = returnReduce(leaving.size(), sumOp<label>());
    const label nKept = returnReduce(kept, sumOp<label>());
    return nLeft - nKept;
}


void Foam::aeolianGhostExchange::shareHistory
(
    std::vector<dem::HistoryEntry<2>>& h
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
            sendS[k].append(en.deltaT); sendS[k].append(en.fnPrev);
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
            dem::HistoryEntry<2> en;
            en.a = recvL[k][2*j]; en.b = recvL[k][2*j + 1];
            en.deltaT = recvS[k][2*j]; en.fnPrev = recvS[k][2*j + 1];
            h.push_back(en);
        }
    }
}
