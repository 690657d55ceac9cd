/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "stressProfiles.H"
#include "aeolianEntries.H"
#include "addToRunTimeSelectionTable.H"
#include "fvc.H"
#include "OFstream.H"
#include "OSspecific.H"
#include "IOdictionary.H"
#include "aeolianWind.H"
#include <algorithm>
#include <limits>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <cctype>
#include <cmath>

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace functionObjects
{
    defineTypeNameAndDebug(stressProfiles, 0);
    addToRunTimeSelectionTable(functionObject, stressProfiles, dictionary);
}
}


// * * * * * * * * * * * * * * * Local Functions * * * * * * * * * * * * * * //

namespace
{
    // (the project's checked entries: src/aeolianCloud/aeolianEntries.H)
    using Foam::aeolianEntries::number;
    using Foam::aeolianEntries::outOfRange;
    using Foam::aeolianEntries::integer;
    using Foam::aeolianEntries::finite;
    using Foam::aeolianEntries::positive;
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::functionObjects::stressProfiles::readBins(const dictionary& dict)
{
    typedef aeolian::StressProfileBins SPB;

    std::vector<double> e;
    if (dict.found("edges"))
    {
        const scalarList l(dict.get<scalarList>("edges"));
        if (l.size() < 2)
        {
            FatalIOErrorInFunction(dict)
                << "Entry 'edges' in " << dict.name() << " has " << l.size()
                << " values: at least two edges (one bin) are needed"
                << exit(FatalIOError);
        }
        forAll(l, i)
        {
            if (!std::isfinite(l[i]))
            {
                FatalIOErrorInFunction(dict)
                    << "Entry 'edges' in " << dict.name() << ": edge " << i
                    << " is " << l[i] << "; the edges must be finite"
                    << exit(FatalIOError);
            }
            if (i > 0 && !(l[i] > l[i-1]))
            {
                FatalIOErrorInFunction(dict)
                    << "Entry 'edges' in " << dict.name() << ": edge " << i
                    << " = " << l[i] << " is not above edge " << i - 1
                    << " = " << l[i-1] << "; the edges must increase"
                    << " strictly" << exit(FatalIOError);
            }
        }
        e.assign(l.begin(), l.end());
    }
    else
    {
        const label n = integer(dict, "nBins", 1, 1000000);
        const scalar y0 = finite(dict, "y0");
        const scalar y1 = finite(dict, "y1");
        if (!(y1 > y0))
        {
            FatalIOErrorInFunction(dict)
                << "Entries 'y0' = " << y0 << " and 'y1' = " << y1 << " in "
                << dict.name() << ": the bins need y1 > y0"
                << exit(FatalIOError);
        }
        const word g = dict.lookupOrDefault<word>("grading", "uniform");
        if (g != "uniform" && g != "geometric")
        {
            FatalIOErrorInFunction(dict)
                << "Entry 'grading' = " << g << " in " << dict.name()
                << " is unknown: valid grading uniform or geometric"
                << exit(FatalIOError);
        }
        scalar h1 = 0;
        if (g == "geometric")
        {
            // (growth ratio >= 1: the first bin is the smallest)
            h1 = finite(dict, "firstHeight");
            if (!(h1 > 0) || h1*n > y1 - y0)
            {
                OStringStream r;
                r << "in (0, (y1 - y0)/nBins] = (0, " << (y1 - y0)/n
                    << "] m";
                outOfRange(dict, "firstHeight", h1, r.str());
            }
        }
        try
        {
            e =
                g == "uniform"
              ? SPB::uniformEdges(y0, y1, n)
              : SPB::gradedEdges(y0, y1, h1, n);
        }
        catch (const std::exception& ex)
        {
            FatalIOErrorInFunction(dict) << ex.what() << exit(FatalIOError);
        }
    }

    // The sums: nBatches x (bins x bin sums + edges x edge sums) doubles
    const scalar nSums =
        scalar(nBatches_)
       *(scalar(e.size() - 1)*SPB::nBinSums + scalar(e.size())*SPB::nEdgeSums);
    if (nSums > 1e8)
    {
        FatalIOErrorInFunction(dict)
            << "Entries 'nBatches' = " << nBatches_ << " and "
            << (dict.found("edges") ? "'edges'" : "'nBins'") << " ("
            << label(e.size()) - 1 << " bins) in " << dict.name()
            << " need " << nSums << " sums (" << 8e-9*nSums << " GB): at most"
            << " 1e8; use fewer bins or batches" << exit(FatalIOError);
    }

    const boundBox& bb = mesh_.bounds();
    const scalar tol = 1e-9*bb.span().y();
    if
    (
        e.size() < 2
     || e.front() < bb.min().y() - tol
     || e.back() > bb.max().y() + tol
    )
    {
        FatalIOErrorInFunction(dict)
            << "The bins of " << dict.name() << " (entries y0/y1 or edges)"
            << " span [" << (e.size() ? e.front() : 0) << ", "
            << (e.size() ? e.back() : 0) << "] m; they must lie inside the"
            << " mesh, y in [" << bb.min().y() << ", " << bb.max().y()
            << "] m, with at least one bin." << exit(FatalIOError);
    }
    // (the horizontal area: Lx times the slab's thickness in 2D, times
    // the span Lz in 3D)
    const scalar thickness = bb.span().z();
    const scalar area = bb.span().x()*thickness;
    try
    {
        bins_.reset(new aeolian::StressProfileBins(e, area, nBatches_));
    }
    catch (const std::exception& ex)
    {
        FatalIOErrorInFunction(dict) << ex.what() << exit(FatalIOError);
    }
}


bool Foam::functionObjects::stressProfiles::findCloud()
{
    if (functionObject::postProcess)
    {
        // -postProcess: a new cloud for every saved time, sampled by
        // execute() (sampleState), not attached to its sub-steps
        cloud_ =
            mesh_.foundObject<aeolianCloud>(cloudName_)
          ? &mesh_.lookupObjectRef<aeolianCloud>(cloudName_)
          : nullptr;
        return cloud_;
    }
    if (cloud_) return true;
    if (!mesh_.foundObject<aeolianCloud>(cloudName_)) return false;
    cloud_ = &mesh_.lookupObjectRef<aeolianCloud>(cloudName_);
    cloud_->addSampler(this);
    return true;
}


void Foam::functionObjects::stressProfiles::checkSavedCloud() const
{
    const fileName rel(cloud::prefix/cloudName_);

    // What a saved time lacks of its cloud (empty: nothing) on this
    // processor
    auto lacks = [&](const fileName& timeDir) -> std::string
    {
        const fileName dir(timeDir/rel);
        if (!isDir(dir)) return "the folder " + dir + " is missing";
        if (!isFile(dir/"coordinates") && !isFile(dir/"positions"))
        {
            return "the file " + dir/"coordinates" + " (or positions) is"
                " missing";
        }
        return "";
    };
    // A time has cloud data if a processor has its folder with positions
    // (a processor without grains writes none)
    auto saved = [&](const word& timeName)
    {
        return returnReduce
        (
            lacks(time().path()/timeName).empty(), orOp<bool>()
        );
    };

    // The saved times of the window since the last one processed: the
    // cloud refuses a damaged one (a warning under -postProcess, and the
    // time is skipped), which would leave a gap in the averages
    if (!postStart_.empty() && saved(time().timeName()))
    {
        for (const instant& i : time().times())
        {
            if
            (
                i.name() == time().constant()
             || i.value() <= postLast_ || i.value() >= time().value()
             || i.value() < timeStart_ || i.value() > timeEnd_
             || saved(i.name())
            )
            {
                continue;
            }
            FatalErrorInFunction
                << name() << ": the saved time " << i.name() << " ("
                << time().path()/i.name() << "), between the processed"
                << " times " << postLast_ << " and " << time().timeName()
                << ", has no grains of the cloud '" << cloudName_ << "': "
                << lacks(time().path()/i.name()).c_str() << "." << nl
                << "    It was not processed (a saved time that the cloud"
                << " refuses is skipped with the warning above); a damaged or"
                << " incomplete saved time would leave a gap in the averages:"
                << " restore its lagrangian data, remove the time directory,"
                << " or leave it out of the window (timeStart, timeEnd)"
                << exit(FatalError);
        }
    }

    if (cloud_->nParticles() > 0) return;

    // No grains at this saved time: an empty bed if no saved time has a
    // cloud folder (an empty cloud writes none), else a damaged state
    const bool hereSaved =
        returnReduce(isDir(time().timePath()/rel), orOp<bool>());
    word other;
    for (const instant& i : time().times())
    {
        if (i.name() == time().constant() || i.name() == time().timeName())
        {
            continue;
        }
        if (saved(i.name()))
        {
            other = i.name();
            break;
        }
    }
    if (!hereSaved && other.empty()) return;

    std::string what = lacks(time().timePath());
    if (what.empty())
    {
        what = "the positions in " + time().timePath()/rel + " hold none";
    }
    FatalErrorInFunction
        << name() << ": the saved time " << time().timeName() << " ("
        << time().timePath() << ") has no grains of the cloud '"
        << cloudName_ << "': " << what.c_str();
    if (!other.empty())
    {
        FatalError<< ", while the saved time " << other << " has a cloud";
    }
    FatalError
        << "." << nl << "    A damaged or incomplete saved time would count"
        << " as an empty bed in the profiles: restore its lagrangian data,"
        << " remove the time directory, or leave it out of the window"
        << " (timeStart, timeEnd)" << exit(FatalError);
}


void Foam::functionObjects::stressProfiles::buildGeometry()
{
    if (geometryDone_) return;
    geometryDone_ = true;

    const scalar tol = 1e-9*mesh_.bounds().mag();
    const vectorField& Cf = mesh_.faceCentres();
    const vectorField& Sf = mesh_.faceAreas();

    // Local face heights of the horizontal faces
    DynamicList<scalar> ys;
    auto horizontal = [&](const vector& s)
    {
        return mag(s.y()) > 0.99*mag(s);
    };
    for (label f = 0; f < mesh_.nInternalFaces(); ++f)
    {
        if (horizontal(Sf[f])) ys.append(Cf[f].y());
    }
    const polyBoundaryMesh& pbm = mesh_.boundaryMesh();
    forAll(pbm, patchi)
    {
        const polyPatch& pp = pbm[patchi];
        if (pp.coupled() || isA<emptyPolyPatch>(pp)) continue;
        forAll(pp, i)
        {
            if (horizontal(pp.faceAreas()[i])) ys.append(pp.faceCentres()[i].y());
        }
    }

    // Global distinct heights
    List<scalarList> all(Pstream::nProcs());
    all[Pstream::myProcNo()] = ys;
    Pstream::gatherList(all);
    Pstream::scatterList(all);
    std::vector<double> v;
    for (const scalarList& l : all) v.insert(v.end(), l.begin(), l.end());
    std::sort(v.begin(), v.end());
    DynamicList<scalar> lev;
    for (double y : v)
    {
        if (lev.empty() || y - lev.last() > tol) lev.append(y);
    }
    levels_ = lev;

    auto levelOf = [&](scalar y)
    {
        const auto it = std::lower_bound(levels_.begin(), levels_.end(), y - tol);
        return label(it - levels_.begin());
    };

    DynamicList<label> iff, ifl;
    DynamicList<scalar> ifs;
    for (label f = 0; f < mesh_.nInternalFaces(); ++f)
    {
        if (!horizontal(Sf[f])) continue;
        iff.append(f);
        ifl.append(levelOf(Cf[f].y()));
        ifs.append(sign(Sf[f].y()));
    }
    ifFace_ = iff; ifLevel_ = ifl; ifSign_ = ifs;

    DynamicList<label> bp, bf, bl;
    DynamicList<scalar> bs;
    forAll(pbm, patchi)
    {
        const polyPatch& pp = pbm[patchi];
        if (pp.coupled() || isA<emptyPolyPatch>(pp)) continue;
        forAll(pp, i)
        {
            if (!horizontal(pp.faceAreas()[i])) continue;
            bp.append(patchi);
            bf.append(i);
            bl.append(levelOf(pp.faceCentres()[i].y()));
            bs.append(sign(pp.faceAreas()[i].y()));
        }
    }
    bfPatch_ = bp; bfFace_ = bf; bfLevel_ = bl; bfSign_ = bs;

    // Edge interpolation between levels (clamped)
    const std::vector<double>& e = bins_->edges();
    const label ne = label(e.size());
    edgeL0_.setSize(ne); edgeL1_.setSize(ne); edgeW_.setSize(ne);
    for (label k = 0; k < ne; ++k)
    {
        const scalar h = e[k];
        if (levels_.empty())
        {
            edgeL0_[k] = edgeL1_[k] = -1; edgeW_[k] = 0; continue;
        }
        const label up = label
        (
            std::upper_bound(levels_.begin(), levels_.end(), h)
          - levels_.begin()
        );
        if (up == 0) { edgeL0_[k] = edgeL1_[k] = 0; edgeW_[k] = 0; }
        else if (up == levels_.size())
        {
            edgeL0_[k] = edgeL1_[k] = up - 1; edgeW_[k] = 0;
        }
        else
        {
            edgeL0_[k] = up - 1; edgeL1_[k] = up;
            edgeW_[k] = (h - levels_[up-1])/(levels_[up] - levels_[up-1]);
        }
    }

    // Cell extents and cell-bin overlaps
    const pointField& pts = mesh_.points();
    cellYmin_.setSize(mesh_.nCells());
    cellYmax_.setSize(mesh_.nCells());
    cellSideLo_.setSize(mesh_.nCells());
    DynamicList<label> cc, cb;
    DynamicList<scalar> cf;
    forAll(mesh_.cells(), c)
    {
        const labelList cp(mesh_.cellPoints(c));
        scalar lo = GREAT, hi = -GREAT;
        for (label p : cp) { lo = min(lo, pts[p].y()); hi = max(hi, pts[p].y()); }
        cellYmin_[c] = lo; cellYmax_[c] = hi;
        cellSideLo_[c] = bins_->side(lo);
        for (label b = 0; b < bins_->nBins(); ++b)
        {
            const scalar ov = min(hi, scalar(e[b+1])) - max(lo, scalar(e[b]));
            if (ov > 0)
            {
                cc.append(c); cb.append(b); cf.append(ov/(hi - lo));
            }
        }
    }
    cbCell_ = cc; cbBin_ = cb; cbFrac_ = cf;

    if (cloud_) bins_->setGravity(mag(cloud_->g()));
}


void Foam::functionObjects::stressProfiles::gasMomentumAbove
(
    const volVectorField& U,
    const volScalarField& alpha,
    std::vector<double>& P
) const
{
    // The gas's x-momentum above each edge (cells split by height)
    const scalarField& V = mesh_.V();
    const std::vector<double>& e = bins_->edges();
    const int ne = bins_->nEdges();
    forAll(V, c)
    {
        const scalar pc = rho_*alpha[c]*U[c].x()*V[c];
        const scalar lo = cellYmin_[c], hi = cellYmax_[c];
        for (int k = 0; k < ne; ++k)
        {
            if (e[k] <= lo) P[k] += pc;
            else if (e[k] < hi) P[k] += pc*(hi - e[k])/(hi - lo);
        }
    }
}


void Foam::functionObjects::stressProfiles::grainMomentumAbove
(
    const aeolianGrains& grains,
    std::vector<double>& P
) const
{
    // The grains' x- (P[k]) and y-momentum (P[ne + k]) above each edge k
    // (a grain at y is above the edges at or below y, as side() counts)
    const int ne = bins_->nEdges();
    std::vector<double> Pb(ne + 1, 0.0), Pv(ne + 1, 0.0);
    for (int i = 0; i < grains.size(); ++i)
    {
        const int k = bins_->side(grains.y(i));
        Pb[k] += grains.mass(i)*grains.u(i);
        Pv[k] += grains.mass(i)*grains.v(i);
    }
    double run = 0, runV = 0;
    for (int k = ne; k >= 1; --k)
    {
        run += Pb[k];
        runV += Pv[k];
        P[k-1] += run;
        P[ne + k-1] += runV;
    }
}


void Foam::functionObjects::stressProfiles::momentumAbove
(
    std::vector<double>& P
) const
{
    P.assign(2*bins_->nEdges(), 0.0);
    gasMomentumAbove
    (
        lookupObject<volVectorField>(UName_), cloud_->alphac(), P
    );
    grainMomentumAbove(cloud_->grains(), P);
}


void Foam::functionObjects::stressProfiles::setBatchOf(const scalar t)
{
    scalar t0 = timeStart_, t1 = min(timeEnd_, time().endTime().value());
    if (functionObject::postProcess)
    {
        // The batches split the span of the saved times in the window
        t0 = GREAT; t1 = -GREAT;
        for (const instant& i : time().times())
        {
            if (i.value() >= timeStart_ && i.value() <= timeEnd_)
            {
                t0 = min(t0, i.value());
                t1 = max(t1, i.value());
            }
        }
    }
    const scalar len = (t1 - t0)/nBatches_;
    label k = 0;
    if (len > 0) k = label(std::floor((t - t0)/len));
    bins_->setBatch(int(k));
}


void Foam::functionObjects::stressProfiles::storeState()
{
    // Parallel: the master keeps the totals, the others start again from
    // zero, so that the sum over processors stays the total
    scalarList b(bins_->binSums().begin(), bins_->binSums().end());
    scalarList e(bins_->edgeSums().begin(), bins_->edgeSums().end());
    if (Pstream::parRun())
    {
        Pstream::listCombineGather(b, plusEqOp<scalar>());
        Pstream::listCombineGather(e, plusEqOp<scalar>());
        if (Pstream::master())
        {
            std::copy(b.begin(), b.end(), bins_->binSums().begin());
            std::copy(e.begin(), e.end(), bins_->edgeSums().begin());
        }
        else
        {
            bins_->zeroSums();
            b = Zero; e = Zero;
        }
    }
    auto L = [](const std::vector<double>& v)
    {
        return scalarList(v.begin(), v.end());
    };
    setProperty("edges", L(bins_->edges()));
    // (the window the sums belong to: a restart with another window
    // starts new averages)
    setProperty("timeStart", timeStart_);
    setProperty("timeEnd", timeEnd_);
    setProperty("binSums", b);
    setProperty("edgeSums", e);
    setProperty("nSamples", L(bins_->sampleCounts()));
    setProperty("nGas", L(bins_->gasCounts()));
    setProperty("gasWeights", L(bins_->gasWeights()));
    setProperty("gasDeltaT", gasDeltaT_);
    setProperty("tFirst", L(bins_->firstTimes()));
    setProperty("tLast", L(bins_->lastTimes()));
    setProperty("tCrossings", L(bins_->crossingTimes()));
    setProperty("baselines", L(bins_->baselines()));
    // the momentum above at this time, the next step's baseline (summed
    // over processors to the master, as the sums)
    if (havePrev_)
    {
        scalarList P(Pprev_.begin(), Pprev_.end());
        if (Pstream::parRun())
        {
            Pstream::listCombineGather(P, plusEqOp<scalar>());
            if (!Pstream::master()) P = Zero;
        }
        setProperty("Pprev", P);
        setProperty("tPrev", tPrev_);
    }
}


void Foam::functionObjects::stressProfiles::restoreState()
{
    scalarList e, b, es, s, g, t0, t1;
    if
    (
        !getProperty("edges", e) || !getProperty("binSums", b)
     || !getProperty("edgeSums", es) || !getProperty("nSamples", s)
     || !getProperty("nGas", g) || !getProperty("tFirst", t0)
     || !getProperty("tLast", t1)
    )
    {
        return;
    }
    const std::vector<double>& edges = bins_->edges();
    bool same =
        e.size() == label(edges.size())
     && b.size() == label(bins_->binSums().size())
     && es.size() == label(bins_->edgeSums().size())
     && s.size() == nBatches_;
    // (the stored edges carry the write precision: each is compared to a
    // thousandth of the narrower of its bins)
    scalar maxDiff = 0;
    const label ne = label(edges.size());
    for (label i = 0; same && i < e.size(); ++i)
    {
        scalar w = GREAT;
        if (i > 0) w = min(w, edges[i] - edges[i-1]);
        if (i + 1 < ne) w = min(w, edges[i+1] - edges[i]);
        maxDiff = max(maxDiff, mag(e[i] - edges[i]));
        same = mag(e[i] - edges[i]) <= 1e-3*w;
    }
    // The window: its batches divide it, so sums of another window do not
    // belong to this one (state written before the window was stored:
    // taken as this window)
    scalar ts = timeStart_, te = timeEnd_;
    getProperty("timeStart", ts);
    getProperty("timeEnd", te);
    const scalar tol = 1e-9*max(mag(timeEnd_ - timeStart_), SMALL);
    if (same && (mag(ts - timeStart_) > tol || mag(te - timeEnd_) > tol))
    {
        WarningInFunction
            << name() << ": stored averages are of the window [" << ts
            << ", " << te << "] s, the dictionary's is [" << timeStart_
            << ", " << timeEnd_ << "] s; starting new averages" << endl;
        return;
    }
    if (!same)
    {
        WarningInFunction
            << name() << ": stored averages have other bins or batches ("
            << e.size() - 1 << " bins, " << s.size() << " batches, "
            << b.size() << " + " << es.size() << " sums; now "
            << label(edges.size()) - 1 << ", " << nBatches_ << ", "
            << bins_->binSums().size() << " + " << bins_->edgeSums().size()
            << ", edges differ by up to " << maxDiff
            << " m); starting new averages" << endl;
        return;
    }
    // The sums on the master only (storeState leaves them there): a case
    // decomposed from a serial one, or re-decomposed, has a copy of the
    // totals on every processor
    if (!Pstream::parRun() || Pstream::master())
    {
        std::copy(b.begin(), b.end(), bins_->binSums().begin());
        std::copy(es.begin(), es.end(), bins_->edgeSums().begin());
    }
    std::copy(s.begin(), s.end(), bins_->sampleCounts().begin());
    std::copy(g.begin(), g.end(), bins_->gasCounts().begin());
    // (state written before the weights: samples of a fixed step)
    scalarList gw;
    if (!getProperty("gasWeights", gw) || gw.size() != g.size()) gw = g;
    std::copy(gw.begin(), gw.end(), bins_->gasWeights().begin());
    scalar dtRef;
    if (getProperty("gasDeltaT", dtRef) && dtRef > 0) gasDeltaT_ = dtRef;
    std::copy(t0.begin(), t0.end(), bins_->firstTimes().begin());
    std::copy(t1.begin(), t1.end(), bins_->lastTimes().begin());
    scalarList tk, bl, P;
    if (getProperty("tCrossings", tk) && tk.size() == s.size())
    {
        std::copy(tk.begin(), tk.end(), bins_->crossingTimes().begin());
    }
    if (getProperty("baselines", bl) && bl.size() == s.size())
    {
        std::copy(bl.begin(), bl.end(), bins_->baselines().begin());
    }
    scalar tp;
    if
    (
        getProperty("Pprev", P) && P.size() == 2*label(edges.size())
     && getProperty("tPrev", tp)
    )
    {
        // (the master holds the total, the others none: their sum is it)
        Pprev_.assign(P.begin(), P.end());
        if (Pstream::parRun() && !Pstream::master())
        {
            std::fill(Pprev_.begin(), Pprev_.end(), 0.0);
        }
        tPrev_ = tp;
        havePrev_ = true;
    }
    Info<< name() << ": continuing the stored averages ("
        << sum(s) << " particle samples, " << sum(g) << " gas samples)"
        << endl;
}


void Foam::functionObjects::stressProfiles::topStressFromWind()
{
    if (topStressChecked_ || !foundObject<volVectorField>(UName_)) return;
    topStressChecked_ = true;
    const scalar tau = aeolianTopShear(lookupObject<volVectorField>(UName_));
    if (tau < 0) return;
    if (!topStressGiven_)
    {
        topStress_ = rho_*tau;
    }
    else if (mag(topStress_ - rho_*tau) > 1e-6*mag(rho_*tau))
    {
        WarningInFunction
            << type() << ' ' << name() << ": topStress " << topStress_
            << " Pa differs from rho |tau| = " << rho_*tau << " Pa of the"
            << " fixedShearStress patch of " << UName_ << " (the stress the"
            << " run drives); the profiles are written against "
            << topStress_ << " Pa. Remove topStress to follow the patch."
            << endl;
    }
}


void Foam::functionObjects::stressProfiles::writeProfiles()
{
    typedef aeolian::StressProfileBins SPB;

    topStressFromWind();

    // Totals over processors (the local sums are left as they are)
    SPB tot(*bins_);
    if (Pstream::parRun())
    {
        scalarList b(tot.binSums().begin(), tot.binSums().end());
        scalarList e(tot.edgeSums().begin(), tot.edgeSums().end());
        Pstream::listCombineGather(b, plusEqOp<scalar>());
        Pstream::listCombineGather(e, plusEqOp<scalar>());
        std::copy(b.begin(), b.end(), tot.binSums().begin());
        std::copy(e.begin(), e.end(), tot.edgeSums().begin());
    }
    if (!Pstream::master()) return;

    std::vector<SPB::Stat> br, er;
    tot.results(br, er);

    const fileName dir =
        time().globalPath()/functionObject::outputPrefix/name()
       /(
            postStart_.empty()
          ? time().timeName(time().startTime().value())
          : postStart_
        );
    mkDir(dir);
    OFstream os(dir/"profiles.dat");
    os.precision(8);

    scalar S = 0, G = 0, Gw = 0;
    for (double x : tot.sampleCounts()) S += x;
    for (double x : tot.gasCounts()) G += x;
    for (double x : tot.gasWeights()) Gw += x;

    os  << "# stressProfiles " << name() << " (aeolianDPMFoam), time "
        << time().timeName() << nl
        << "# window [" << timeStart_ << ", " << timeEnd_ << "] s, "
        << "sampleInterval " << sampleInterval_ << " DEM steps, "
        << S << " particle samples, " << G << " gas samples, "
        << nBatches_ << " batches" << nl;
    if (functionObject::postProcess)
    {
        os  << "# gas samples (saved times) weighted alike" << nl;
    }
    else if (gasDeltaT_ > 0)
    {
        os  << "# gas samples weighted by their step: " << Gw*gasDeltaT_
            << " s of gas time (reference step " << gasDeltaT_ << " s)" << nl;
    }
    os  << "# area Lx*" << (cloud_ && cloud_->dim() == 3 ? "Lz " : "thickness ")
        << tot.area() << " m2, topStress "
        << topStress_ << " Pa" << nl
        << "# each quantity: value, its standard error (batch means), its"
        << " sample count (_n)" << nl
        << "# u'v': number-weighted about the window mean of the bin"
        << " (eqs 19-20); R_xy = -rho_m u'v' (eq 21)" << nl
        << "# sigma_xy: x-force of the upper on the lower bodies of the"
        << " contacts straddling h per area (tension-positive);"
        << " sigma_yy: minus the y-force (compression-positive)" << nl
        << "# R_mean = -rho_m u v: the grains' mean-flow x-momentum flux"
        << " (u, v the bin means; zero in a steady state, v = 0)" << nl
        << "# R_xy_h, R_mean_h: R_xy, R_mean interpolated linearly between"
        << " bin centres;"
        << " total = tau_gas + R_xy_h + sigma_xy (the paper's steady budget);"
        << " dPdt: rate of x-momentum above h per area" << nl
        << "# any state: total + R_gas + R_mean_h + dPdt = the top stress" << nl
        << "# the plane budget: K_xy, K_yy = the grains' x- and y-momentum"
        << " carried across the plane by their centres (every crossing, per"
        << " area and time); D_x = the drag across the plane inside its"
        << " cell; plane = tau_gas - D_x + R_gas + sigma_xy + K_xy + dPdt"
        << " (= the top stress in any state); planeY = sigma_yy + K_yy"
        << " + Fy_above + Fy_reflect - dPydt (the grains' vertical momentum"
        << " above h; Fy_reflect the reflecting planes' push) = W_above"
        << " (their weight above h per area)" << nl;

    // Block 0: bins
    os  << "# block 0: bins" << nl
        << "# 1:y[m] 2:y_lo[m] 3:y_hi[m]";
    label col = 4;
    for (int r = 0; r < SPB::nBinResults; ++r)
    {
        const word n(SPB::binResultName(r));
        os  << ' ' << col << ':' << n << '[' << SPB::binResultUnit(r) << ']'
            << ' ' << col + 1 << ':' << n << "_se"
            << ' ' << col + 2 << ':' << n << "_n";
        col += 3;
    }
    os  << nl;
    const int nb = tot.nBins(), ne = tot.nEdges();
    for (int i = 0; i < nb; ++i)
    {
        os  << tot.centre(i) << ' ' << tot.edges()[i] << ' '
            << tot.edges()[i+1];
        for (int r = 0; r < SPB::nBinResults; ++r)
        {
            const SPB::Stat& s = br[std::size_t(r)*nb + i];
            os  << ' ' << s.value << ' ' << s.stdErr << ' ' << s.n;
        }
        os  << nl;
    }
    os  << nl << nl;

    // Block 1: edges
    os  << "# block 1: planes (bin edges)" << nl
        << "# 1:h[m]";
    col = 2;
    for (int r = 0; r < SPB::nEdgeResults; ++r)
    {
        const word n(SPB::edgeResultName(r));
        os  << ' ' << col << ':' << n << '[' << SPB::edgeResultUnit(r) << ']'
            << ' ' << col + 1 << ':' << n << "_se"
            << ' ' << col + 2 << ':' << n << "_n";
        col += 3;
    }
    os  << nl;
    for (int k = 0; k < ne; ++k)
    {
        os  << tot.edges()[k];
        for (int r = 0; r < SPB::nEdgeResults; ++r)
        {
            const SPB::Stat& s = er[std::size_t(r)*ne + k];
            os  << ' ' << s.value << ' ' << s.stdErr << ' ' << s.n;
        }
        os  << nl;
    }
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::functionObjects::stressProfiles::stressProfiles
(
    const word& name,
    const Time& runTime,
    const dictionary& dict
)
:
    fvMeshFunctionObject(name, runTime, dict),
    cloudName_("cloud"),
    UName_("U.air"),
    nutName_("nut.air"),
    rho_(1),
    nu_(0),
    timeStart_(-GREAT),
    timeEnd_(GREAT),
    sampleInterval_(10),
    nBatches_(10),
    topStress_(0),
    cloud_(nullptr),
    geometryDone_(false),
    gasDeltaT_(-1),
    gasStepVaried_(false),
    postLast_(-GREAT),
    havePrev_(false),
    tPrev_(0)
{
    read(dict);
    // -postProcess starts its own averages over the saved times
    if (!functionObject::postProcess)
    {
        restoreState();
        findCloud();
    }
}


Foam::functionObjects::stressProfiles::~stressProfiles()
{
    if (cloud_) cloud_->removeSampler(this);
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

bool Foam::functionObjects::stressProfiles::read(const dictionary& dict)
{
    fvMeshFunctionObject::read(dict);

    // Every entry read here, and those OpenFOAM (v1912) reads for a
    // functionObject of this kind: functionObject (type, libs, log),
    // functionObjectList (enabled), regionFunctionObject (region,
    // subRegion), timeControl (the write/execute controls, the window and
    // the trigger and time-step ramp controls). Not the writeFile entries
    // (writePrecision, writeToFile, useUserTime): this class does not read
    // them
    aeolianCloud::checkKeys
    (
        dict,
        wordList
        ({
            "cloud", "U", "nut", "rho", "nu", "timeStart", "timeEnd",
            "sampleInterval", "nBatches", "topStress", "edges", "nBins", "y0",
            "y1", "grading", "firstHeight",
            "type", "libs", "functionObjectLibs", "log", "enabled", "region",
            "subRegion", "writeControl", "writeInterval", "executeControl",
            "executeInterval", "outputControl", "outputInterval",
            "triggerStart", "triggerEnd", "controlMode", "deltaTCoeff",
            "nStepsToStartTimeChange"
        })
    );

    cloudName_ = dict.lookupOrDefault<word>("cloud", "cloud");
    UName_ = dict.lookupOrDefault<word>("U", "U.air");
    nutName_ = dict.lookupOrDefault<word>("nut", "nut.air");
    timeStart_ = finite(dict, "timeStart", -GREAT);
    timeEnd_ = finite(dict, "timeEnd", GREAT);
    if (!(timeEnd_ > timeStart_))
    {
        FatalIOErrorInFunction(dict)
            << "Entries 'timeStart' = " << timeStart_ << " and 'timeEnd' = "
            << timeEnd_ << " in " << dict.name() << ": the averaging window"
            << " [timeStart, timeEnd] is empty; timeEnd must be > timeStart"
            << exit(FatalIOError);
    }
    sampleInterval_ = integer(dict, "sampleInterval", 10, 1, labelMax);
    nBatches_ = integer(dict, "nBatches", 10, 1, 1000000);
    topStressGiven_ = dict.found("topStress");
    topStress_ = finite(dict, "topStress", 0);
    topStressChecked_ = false;

    const bool rhoGiven = dict.found("rho"), nuGiven = dict.found("nu");
    if (rhoGiven) rho_ = positive(dict, "rho");
    if (nuGiven) nu_ = positive(dict, "nu");
    if (!rhoGiven || !nuGiven)
    {
        IOdictionary tp
        (
            IOobject
            (
                "transportProperties", time().constant(), mesh_,
                IOobject::MUST_READ, IOobject::NO_WRITE, false
            )
        );
        if (!rhoGiven) rho_ = tp.get<scalar>("rho.air");
        if (!nuGiven) nu_ = tp.get<scalar>("nu");
    }

    readBins(dict);
    geometryDone_ = false;

    Info<< type() << ' ' << name() << ": " << bins_->nBins() << " bins over ["
        << bins_->edges().front() << ", " << bins_->edges().back()
        << "] m, window [" << timeStart_ << ", " << timeEnd_ << "] s, every "
        << sampleInterval_ << " DEM steps, " << nBatches_ << " batches"
        << endl;
    return true;
}


bool Foam::functionObjects::stressProfiles::execute()
{
    // (the gas step's DEM steps are over: the grains' sides are those of
    // their positions now, for the drag below)
    const bool sidesNow = sideCurrent_;
    sideCurrent_ = false;
    const scalar t = time().value();
    if (t < timeStart_ || t > timeEnd_) return true;
    if (!findCloud())
    {
        WarningInFunction
            << name() << ": no aeolianCloud " << cloudName_ << endl;
        return false;
    }
    buildGeometry();
    setBatchOf(t);
    if (functionObject::postProcess)
    {
        checkSavedCloud();
        if (postStart_.empty()) postStart_ = time().timeName();
        postLast_ = t;
        cloud_->sampleState(*this);
    }

    // Each gas sample weighs its step over the window's first (exactly 1
    // for a fixed step): time means with an adjustable step too. The saved
    // times of -postProcess weigh alike.
    const scalar dt = time().deltaTValue();
    scalar w = 1;
    if (!functionObject::postProcess)
    {
        if (gasDeltaT_ < 0) gasDeltaT_ = dt;
        w = dt/gasDeltaT_;
        if (w != 1 && !gasStepVaried_)
        {
            gasStepVaried_ = true;
            Info<< name() << ": the gas step changed inside the window at t = "
                << t << " s (" << gasDeltaT_ << " -> " << dt << " s); the"
                << " gas samples are weighted by their step" << endl;
        }
    }
    // The storage of a batch spans exactly the steps of its gas samples:
    // it starts from the momentum above at the end of the previous gas
    // step; at the window's first step, from that at the start of this
    // step (the solver's old-time gas fields, the grains as this step's
    // DEM steps began). Without those (and after a restart without the
    // state) this step gives only the baseline.
    if (!functionObject::postProcess && !havePrev_)
    {
        const word alphaName
        (
            IOobject::groupName("alpha", IOobject::group(UName_))
        );
        const volVectorField& U0 = lookupObject<volVectorField>(UName_);
        if
        (
            startGrainsTime_ == time().timeIndex()
         && U0.nOldTimes() > 0 && foundObject<volScalarField>(alphaName)
         && lookupObject<volScalarField>(alphaName).nOldTimes() > 0
        )
        {
            Pprev_ = startGrains_;
            gasMomentumAbove
            (
                U0.oldTime(),
                lookupObject<volScalarField>(alphaName).oldTime(),
                Pprev_
            );
            tPrev_ = t - time().deltaTValue();
            havePrev_ = true;
        }
        else
        {
            momentumAbove(Pprev_);
            tPrev_ = t;
            havePrev_ = true;
            if (t + time().deltaTValue() > timeEnd_)
            {
                writeProfiles();
                storeState();
            }
            return true;
        }
    }
    const bool first = !bins_->batchHasGas();
    if (first && !functionObject::postProcess)
    {
        bins_->gasBaseline(tPrev_, Pprev_);
    }
    bins_->countGas(t, w);

    const volVectorField& U = lookupObject<volVectorField>(UName_);
    if (functionObject::postProcess)
    {
        // Fields read from a saved time: conditions that do not store
        // their value (fixedShearStress at the top) are evaluated first
        const_cast<volVectorField&>(U).correctBoundaryConditions();
    }
    const volScalarField& alpha = cloud_->alphac();
    tmp<volScalarField> tnuEff;
    if (foundObject<volScalarField>(nutName_))
    {
        tnuEff = lookupObject<volScalarField>(nutName_)
          + dimensionedScalar("nu", dimViscosity, nu_);
    }
    else
    {
        tnuEff = volScalarField::New
        (
            "nuEff", mesh_, dimensionedScalar("nu", dimViscosity, nu_)
        );
    }
    // The solver's viscous flux (divDevRhoReff of the phase's turbulence
    // model): the laplacian's coefficient alpha nu_eff interpolated to the
    // faces, and the explicit part alpha nu_eff dev2(T(grad U))
    const volScalarField alphaNuEff(alpha*tnuEff());
    const surfaceScalarField alphaNuf(fvc::interpolate(alphaNuEff));
    const surfaceTensorField explicitf
    (
        fvc::interpolate(alphaNuEff*dev2(T(fvc::grad(U))))
    );
    const surfaceScalarField alphaf(fvc::interpolate(alpha));
    const surfaceVectorField Uf(fvc::interpolate(U));
    const surfaceVectorField snGradU(fvc::snGrad(U));
    const surfaceScalarField& magSf = mesh_.magSf();

    // Gas shear and resolved flux per face height (x-momentum flux down
    // through a horizontal face: rho [alpha nu_eff dU_x/dy + (explicit)_yx])
    scalarList tauL(levels_.size(), Zero), advL(levels_.size(), Zero);
    forAll(ifFace_, j)
    {
        const label f = ifFace_[j];
        tauL[ifLevel_[j]] +=
            rho_*magSf[f]
           *(alphaNuf[f]*ifSign_[j]*snGradU[f].x() + explicitf[f].yx());
        advL[ifLevel_[j]] -= rho_*alphaf[f]*magSf[f]*Uf[f].x()*Uf[f].y();
    }
    forAll(bfFace_, j)
    {
        const label p = bfPatch_[j], f = bfFace_[j];
        const scalar S = magSf.boundaryField()[p][f];
        tauL[bfLevel_[j]] +=
            rho_*S
           *(
                alphaNuf.boundaryField()[p][f]*bfSign_[j]
               *snGradU.boundaryField()[p][f].x()
              + explicitf.boundaryField()[p][f].yx()
            );
        const vector& u = Uf.boundaryField()[p][f];
        advL[bfLevel_[j]] -= rho_*alphaf.boundaryField()[p][f]*S*u.x()*u.y();
    }
    for (int k = 0; k < bins_->nEdges(); ++k)
    {
        if (edgeL0_[k] < 0) continue;
        const scalar f = edgeW_[k];
        bins_->edgeSum(aeolian::StressProfileBins::eTau, k) +=
            w*((1 - f)*tauL[edgeL0_[k]] + f*tauL[edgeL1_[k]]);
        bins_->edgeSum(aeolian::StressProfileBins::eAdv, k) +=
            w*((1 - f)*advL[edgeL0_[k]] + f*advL[edgeL1_[k]]);
    }

    // Drag force density on the particles (explicit + implicit parts),
    // gas velocity and fluid fraction per bin
    const scalarField& V = mesh_.V();
    const vectorField fp
    (
        -cloud_->SUexplicit()().field()
      + cloud_->SUimplicit()().field()*U.primitiveField()
    );
    forAll(cbCell_, j)
    {
        const label c = cbCell_[j], b = cbBin_[j];
        const scalar wV = w*cbFrac_[j]*V[c];
        bins_->binSum(aeolian::StressProfileBins::bDrag, b) += wV*fp[c].x();
        bins_->binSum(aeolian::StressProfileBins::bUgas, b) += wV*U[c].x();
        bins_->binSum(aeolian::StressProfileBins::bAlpha, b) += wV*alpha[c];
    }

    // The drag of this gas step across the planes: each grain's force
    // from its cell's gas, the reaction spread over the cell
    if (!functionObject::postProcess)
    {
        const aeolianGrains grains(cloud_->grains());
        const bool sides = sidesKnown(sidesNow, grains);
        label c;
        vector f;
        for (int i = 0; i < grains.size(); ++i)
        {
            if (!cloud_->gasStepDrag(i, c, f)) break;
            const double y = grains.y(i);
            if (sides)
            {
                // (the sides of min(y, lower face) and of y, known)
                const double lo = cellYmin_[c];
                bins_->dragOnSides
                (
                    y <= lo ? side_[i] : cellSideLo_[c], side_[i],
                    y, lo, cellYmax_[c], f.x(), f.y(), w
                );
            }
            else
            {
                bins_->drag(y, cellYmin_[c], cellYmax_[c], f.x(), f.y(), w);
            }
        }
    }

    std::vector<double> P;
    momentumAbove(P);
    bins_->momentumAbove(P, first);
    Pprev_ = P;
    tPrev_ = t;

    // (-postProcess: this time's cloud is deleted before the next time)
    if (functionObject::postProcess) cloud_ = nullptr;

    // The last step of the window: OpenFOAM calls neither write() nor end()
    // of an instance outside its [timeStart, timeEnd], so the final
    // averages are written (and kept for a restart) now
    else if (t + time().deltaTValue() > timeEnd_)
    {
        writeProfiles();
        storeState();
    }
    return true;
}


namespace
{
    //- Whether a grain of [i0, i1) (heights: every D-th double from 1) is
    //  outside its [lo, hi) (or not a number)
    template<int D>
    inline bool leftBounds
    (
        const double* __restrict x, const double* __restrict lo,
        const double* __restrict hi, const int i0, const int i1
    )
    {
        int out = 0;
        int i = i0;
#ifdef __SSE2__
        if (D == 2)
        {
            // (two grains at a time: their heights from their two records)
            __m128d o = _mm_setzero_pd();
            for (; i + 1 < i1; i += 2)
            {
                const __m128d y = _mm_unpackhi_pd
                (
                    _mm_loadu_pd(x + 2*i), _mm_loadu_pd(x + 2*i + 2)
                );
                o = _mm_or_pd
                (
                    o,
                    _mm_or_pd
                    (
                        _mm_cmplt_pd(y, _mm_loadu_pd(lo + i)),
                        _mm_cmpnlt_pd(y, _mm_loadu_pd(hi + i))
                    )
                );
            }
            out = _mm_movemask_pd(o);
        }
#endif
        for (; i < i1; ++i)
        {
            const double y = x[D*i + 1];
            out |= int(y < lo[i]) | int(!(y < hi[i]));
        }
        return out != 0;
    }
}


bool Foam::functionObjects::stressProfiles::sidesKnown
(
    const bool current,
    const aeolianGrains& grains
) const
{
    return current && int(side_.size()) == grains.size();
}


void Foam::functionObjects::stressProfiles::setSide(const int i, const int k)
{
    const std::vector<double>& e = bins_->edges();
    side_[i] = k;
    sideLo_[i] = k == 0 ? -std::numeric_limits<double>::infinity() : e[k-1];
    sideHi_[i] =
        k == bins_->nEdges() ? std::numeric_limits<double>::infinity() : e[k];
}


void Foam::functionObjects::stressProfiles::beginSample
(
    const aeolianGrains& grains
)
{
    setBatchOf(time().value());
    bins_->countSample();
    // (during a gas step's DEM steps the grains' sides are those of
    // afterStep, at the start of this step)
    const bool sides = sidesKnown(sideCurrent_, grains);
    for (int i = 0; i < grains.size(); ++i)
    {
        // (a glued grain is part of the bottom, as the wall is)
        if (grains.fixed(i)) continue;
        const int s = sides ? side_[i] : bins_->side(grains.y(i));
        bins_->particleOnSide(s, grains.mass(i), grains.u(i), grains.v(i));
    }
}


void Foam::functionObjects::stressProfiles::beginGasStep
(
    const aeolianGrains& grains
)
{
    // (the batch of this gas step's crossings: its time, the end of the
    // step, as the gas sample's)
    setBatchOf(time().value());
    sideCurrent_ = true;
    side_.resize(grains.size());
    sideLo_.resize(grains.size());
    sideHi_.resize(grains.size());
    for (int i = 0; i < grains.size(); ++i)
    {
        setSide(i, bins_->side(grains.y(i)));
    }
    if (!havePrev_)
    {
        // (the storage's first baseline: the grains at the start of the
        // window's first step)
        startGrains_.assign(2*bins_->nEdges(), 0.0);
        grainMomentumAbove(grains, startGrains_);
        startGrainsTime_ = time().timeIndex();
    }
    reflected_.resize(grains.nReflectors());
    for (int r = 0; r < grains.nReflectors(); ++r)
    {
        reflected_[r] = grains.reflectorImpulse(r, 1);
    }
}


void Foam::functionObjects::stressProfiles::afterStep
(
    const aeolianGrains& grains,
    const scalar dt
)
{
    if (int(side_.size()) != grains.size())
    {
        // (a grain removed by a guard, counted and reported by the cloud:
        // the order changed, the crossings of this step are not known)
        beginGasStep(grains);
        return;
    }
    const double* lo = sideLo_.data();
    const double* hi = sideHi_.data();
    auto one = [&](const int i)
    {
        const double y = grains.y(i);
        // (still between the same two edges: the usual case)
        if (y >= lo[i] && y < hi[i]) return;
        const int k1 = bins_->side(y);
        bins_->crossing
        (
            side_[i], k1, grains.mass(i), grains.u(i), grains.v(i)
        );
        setSide(i, k1);
    };
    // (a block of grains that all stayed between their edges is passed
    // over after one branch-free test; the others one by one, in order)
    const int n = grains.size();
    const double* X = grains.positions();
    const int block = 16;
    for (int i0 = 0; i0 < n; i0 += block)
    {
        const int i1 = std::min(n, i0 + block);
        const bool left = grains.dim() == 2
            ? leftBounds<2>(X, lo, hi, i0, i1)
            : leftBounds<3>(X, lo, hi, i0, i1);
        if (!left) continue;
        for (int i = i0; i < i1; ++i) one(i);
    }
    for (int r = 0; r < grains.nReflectors(); ++r)
    {
        const double J = grains.reflectorImpulse(r, 1);
        if (J == reflected_[r]) continue;
        const double h = grains.reflectorHeight(r);
        if (std::isfinite(h))
        {
            bins_->reflection(h, J - reflected_[r]);
        }
        else if (!reflectWarned_)
        {
            reflectWarned_ = true;
            WarningInFunction
                << name() << ": a reflecting plane that is not horizontal"
                << " turned grains back; its push is in neither plane budget"
                << " (plane, planeY)" << endl;
        }
        reflected_[r] = J;
    }
    bins_->countCrossingTime(dt);
}


template<int D>
void Foam::functionObjects::stressProfiles::contactD
(
    const aeolian::dem::ContactSample<D>& c
)
{
    // (the x and y components: sigma_xy and sigma_yy act on horizontal
    // planes, of area Lx*thickness in 2D and Lx*Lz in 3D)
    const aeolian::dem::Vec<D> F = c.fn + c.ft;
    if (c.b < 0)
    {
        bins_->wallContact(c.xa[1], c.xb[1], F[0], F[1]);
    }
    else if (c.fixedA || c.fixedB)
    {
        // A glued grain is part of the bottom: its contact with a moving
        // grain as a wall's (the force on the moving one, at the midpoint)
        const double w = c.shared ? 0.5 : 1;
        const double y = c.fixedA ? c.xb[1] : c.xa[1];
        const double s = c.fixedA ? -1 : 1;
        bins_->wallContact(y, 0.5*(c.xa[1] + c.xb[1]), s*F[0], s*F[1], w);
    }
    else
    {
        // (a pair across processors is sampled on both: half on each)
        const double w = c.shared ? 0.5 : 1;
        // Contact point: midpoint of the centres (equal radii)
        bins_->pairContact
        (
            c.xa[1], c.xb[1], 0.5*(c.xa[1] + c.xb[1]), F[0], F[1], w
        );
    }
}


void Foam::functionObjects::stressProfiles::contact
(
    const aeolian::dem::ContactSample<2>& c
)
{
    contactD(c);
}


void Foam::functionObjects::stressProfiles::contact
(
    const aeolian::dem::ContactSample<3>& c
)
{
    contactD(c);
}


bool Foam::functionObjects::stressProfiles::write()
{
    writeProfiles();
    if (time().writeTime()) storeState();
    return true;
}


bool Foam::functionObjects::stressProfiles::end()
{
    writeProfiles();
    return true;
}


// ************************************************************************* //
