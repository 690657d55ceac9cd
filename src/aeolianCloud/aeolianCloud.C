/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "aeolianCloud.H"
#include "fvm.H"
#include "cyclicPolyPatch.H"
#include "processorCyclicPolyPatch.H"
#include "aeolianGhostExchange.H"
#include "wallPolyPatch.H"
#include "clockTime.H"
#include "mathematicalConstants.H"
#include "zeroGradientFvPatchFields.H"
#include "emptyPolyPatch.H"
#include "HashSet.H"
#include "aeolianEntries.H"
#include "aeolianContactModel.H"
#include "aeolianDim.H"
#include <unordered_map>
#include <vector>

namespace Foam
{
    defineTypeNameAndDebug(aeolianCloud, 0);
}

using namespace aeolian;

namespace
{
    //- Run engine code; a C++ exception (the engine refusing a state) stops
    //  the run as a FatalError naming the time, never as an abort
    template<class Fn>
    void guarded(const Foam::Time& t, const char* what, const Fn& fn)
    {
        try
        {
            fn();
        }
        catch (const std::exception& ex)
        {
            using namespace Foam;
            FatalErrorInFunction
                << "DEM " << what << " at time " << t.timeName() << " s: "
                << ex.what() << "." << exit(FatalError);
        }
    }

    //- The engine and the exchange of the settings' dimension
    template<int D>
    using EnginePtr = Foam::autoPtr<aeolian::dem::Engine<D>>;
    template<int D>
    using ExchangePtr = Foam::autoPtr<Foam::aeolianGhostExchange<D>>;

    void makeEngine
    (
        EnginePtr<2>& e2, EnginePtr<3>&, const dem::Settings<2>& s,
        const dem::Material& pair, const dem::Material& wall
    )
    {
        e2.reset(new aeolian::dem::Engine<2>(s, pair, wall));
    }

    void makeEngine
    (
        EnginePtr<2>&, EnginePtr<3>& e3, const dem::Settings<3>& s,
        const dem::Material& pair, const dem::Material& wall
    )
    {
        e3.reset(new aeolian::dem::Engine<3>(s, pair, wall));
    }

    void makeExchange
    (
        ExchangePtr<2>& x2, ExchangePtr<3>&, const Foam::boundBox& box,
        const dem::Vec<2>& L, const Foam::scalar range
    )
    {
        x2.reset(new Foam::aeolianGhostExchange<2>(box, L, range));
    }

    void makeExchange
    (
        ExchangePtr<2>&, ExchangePtr<3>& x3, const Foam::boundBox& box,
        const dem::Vec<3>& L, const Foam::scalar range
    )
    {
        x3.reset(new Foam::aeolianGhostExchange<3>(box, L, range));
    }

    using Foam::aeolianDim::toVec;
    using Foam::aeolianDim::toVector;
    using Foam::aeolianDim::spinVector;
    using Foam::aeolianEntries::positive;
    using Foam::aeolianEntries::nonNegative;
}


// * * * * * * * * * * * * * * * * Constructor  * * * * * * * * * * * * * * //

Foam::aeolianCloud::aeolianCloud
(
    const word& cloudName,
    const volVectorField& Uc,
    const dimensionedScalar& rhoc,
    const dimensionedScalar& muc,
    const dimensionedVector& g,
    const bool readFields
)
:
    Cloud<aeolianParcel>(Uc.mesh(), cloudName, false),
    mesh_(Uc.mesh()),
    dict_
    (
        IOobject
        (
            cloudName + "Properties",
            Uc.mesh().time().constant(),
            Uc.mesh(),
            IOobject::MUST_READ_IF_MODIFIED,
            IOobject::NO_WRITE
        )
    ),
    rhoc_(rhoc),
    muc_(muc),
    Uc_(Uc),
    g_(g.value()),
    nSubSteps_(10),
    sortInterval_(50),
    alphaMin_(0.2),
    thickness_(0),
    zMid_(0),
    L_(Zero),
    origin_(Zero),
    width_(0),
    localBounds_(Uc.mesh().points(), false),
    alphac_
    (
        IOobject
        (
            cloudName + ":alpha",
            Uc.mesh().time().timeName(),
            Uc.mesh(),
            IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        Uc.mesh(),
        dimensionedScalar("one", dimless, 1.0),
        zeroGradientFvPatchScalarField::typeName
    ),
    UTrans_
    (
        IOobject
        (
            cloudName + ":UTrans",
            Uc.mesh().time().timeName(),
            Uc.mesh(),
            IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        Uc.mesh(),
        dimensionedVector(dimMass*dimVelocity, Zero)
    ),
    UCoeff_
    (
        IOobject
        (
            cloudName + ":UCoeff",
            Uc.mesh().time().timeName(),
            Uc.mesh(),
            IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        Uc.mesh(),
        dimensionedScalar(dimMass/dimTime, Zero)
    ),
    UcSeen_(Uc.mesh().nCells(), Zero),
    demStep_(0),
    exchangeMismatch_(0),
    nLost_(0),
    nAlphaFloor_(0),
    cpuDEM_(0),
    cpuCoupling_(0)
{
    // (in parallel the other ranks' copy comes from the master's stream and
    // would be named "IOstream": the messages name the file on every rank)
    if (Pstream::parRun())
    {
        const Time& t = mesh_.time();
        static_cast<dictionary&>(dict_).name() =
            t.rootPath()/t.globalCaseName()/t.constant()
           /(cloudName + "Properties");
    }
    if (readFields)
    {
        aeolianParcel::readFields(*this);
    }
    readSettings();
    if (readFields)
    {
        checkStartState();
    }
    buildEngine();
    if (divided_) setUpDivided();
    loadParcels();
    checkGrainsApart();
}


// * * * * * * * * * * * * * * Private functions * * * * * * * * * * * * * * //

void Foam::aeolianCloud::readSettings()
{
    const dictionary& d = dict_;

    // A misspelt entry would otherwise be ignored silently
    checkSettingsKeys();

    nSubSteps_ = d.getOrDefault<label>("nSubSteps", 10);
    if (nSubSteps_ < 1)
    {
        FatalIOErrorInFunction(d)
            << "Entry 'nSubSteps' in " << d.name() << " must be at least 1"
            << " (DEM steps per gas step; the paper uses 10); it is "
            << nSubSteps_ << "." << exit(FatalIOError);
    }
    sortInterval_ = d.getOrDefault<label>("sortInterval", 50);
    if (sortInterval_ < 0)
    {
        FatalIOErrorInFunction(d)
            << "Entry 'sortInterval' in " << d.name() << " (gas steps between"
            << " spatial sorts of the grains; 0: never) must not be negative;"
            << " it is " << sortInterval_ << "." << exit(FatalIOError);
    }
    {
        const word vf = d.getOrDefault<word>("voidFraction", "centre");
        if (vf != "centre" && vf != "divided" && vf != "spread")
        {
            FatalIOErrorInFunction(d)
                << "Entry 'voidFraction' in " << d.name() << " is '" << vf
                << "': the models are 'centre' (each grain's volume in the"
                << " cell of its centre, the paper's eq 4; the default),"
                << " 'divided' (spread over the cells its sphere overlaps)"
                << " and 'spread' (as divided in x, evenly over a height"
                << " spreadCoeffs/height in y)." << exit(FatalIOError);
        }
        divided_ = vf == "divided" || vf == "spread";
        spreadHeight_ = 0;
        if (vf == "spread")
        {
            scalar dMax = 0;
            for (const Pair<scalar>& c : grainClasses(d.subDict("particle")))
            {
                dMax = max(dMax, c.first());
            }
            const dictionary& sc = d.optionalSubDict("spreadCoeffs");
            if (&sc != &d) checkKeys(sc, wordList({"height"}));
            spreadHeight_ = sc.getOrDefault<scalar>("height", 3*dMax);
            if (!(spreadHeight_ >= dMax) || !std::isfinite(spreadHeight_))
            {
                FatalIOErrorInFunction(sc)
                    << "Entry 'height' of spreadCoeffs in " << d.name()
                    << " (the height over which a grain's volume is spread,"
                    << " default 3 diameters) is " << spreadHeight_ << " m:"
                    << " it must be at least the largest grain diameter ("
                    << dMax << " m); for less, 'voidFraction divided;'"
                    << " spreads each grain over its own sphere."
                    << exit(FatalIOError);
            }
        }
        else if (d.found("spreadCoeffs"))
        {
            FatalIOErrorInFunction(d)
                << "Entry 'spreadCoeffs' in " << d.name() << " belongs to"
                << " 'voidFraction spread;' (the model is '" << vf << "')."
                << " Remove it or select spread." << exit(FatalIOError);
        }
    }
    fixedLayer_ = "none";
    if (const dictionary* bd = d.findDict("bedInit"))
    {
        fixedLayer_ = bd->getOrDefault<word>("fixedLayer", "none");
        if
        (
            fixedLayer_ != "none" && fixedLayer_ != "regular"
         && fixedLayer_ != "random"
        )
        {
            FatalIOErrorInFunction(*bd)
                << "Entry 'fixedLayer' in " << bd->name() << " is '"
                << fixedLayer_ << "': the bed's bottom is the wall alone"
                << " ('none', the default), or a row of glued grains on it,"
                << " touching ('regular') or at random gaps ('random')."
                << exit(FatalIOError);
        }
    }
    alphaMin_ = d.getOrDefault<scalar>("alphaMin", 0.2);
    if (!(alphaMin_ > 0 && alphaMin_ < 1))
    {
        FatalIOErrorInFunction(d)
            << "Entry 'alphaMin' in " << d.name() << " (floor of the fluid"
            << " fraction) must lie in (0, 1); it is " << alphaMin_ << "."
            << exit(FatalIOError);
    }

    maxLost_ = d.getOrDefault<label>("maxLost", 0);
    if (maxLost_ < -1)
    {
        FatalIOErrorInFunction(d)
            << "Entry 'maxLost' in " << d.name() << " (particles allowed to"
            << " leave the mesh before the run stops) must be >= 0, or -1"
            << " for no limit; it is " << maxLost_ << "." << exit(FatalIOError);
    }
    alphaFloorWarn_ = d.getOrDefault<scalar>("alphaFloorWarn", 0.05);
    if (!(alphaFloorWarn_ > 0 && alphaFloorWarn_ <= 1))
    {
        FatalIOErrorInFunction(d)
            << "Entry 'alphaFloorWarn' in " << d.name() << " (fraction of"
            << " the cells holding grains that may sit at alphaMin before"
            << " the log warns) must lie in (0, 1]; it is " << alphaFloorWarn_
            << "." << exit(FatalIOError);
    }

    startEmpty_ = d.getOrDefault<Switch>("startEmpty", false);

    // The gas: density and viscosity enter the drag (a negative density
    // would reverse it, a zero viscosity divide by zero)
    if
    (
        !(rhoc_.value() > 0) || !std::isfinite(rhoc_.value())
     || !(muc_.value() > 0) || !std::isfinite(muc_.value())
    )
    {
        FatalErrorInFunction
            << "The gas of " << mesh_.time().constant()/"transportProperties"
            << " has density " << rhoc_.value() << " kg/m3 (entry '"
            << rhoc_.name() << "') and dynamic viscosity " << muc_.value()
            << " Pa s (rho times entry 'nu'): both must be positive and"
            << " finite (air: rho 1.2, nu 1.5e-05)." << exit(FatalError);
    }

    // The dimension from the mesh: one cell thick in z between empty
    // front and back patches (2D in x-y), or no empty patch (3D)
    const boundBox& bb = mesh_.bounds();
    thickness_ = bb.span().z();
    zMid_ = 0.5*(bb.min().z() + bb.max().z());
    wordList emptyPatches;
    for (const polyPatch& pp : mesh_.boundaryMesh())
    {
        if (isA<emptyPolyPatch>(pp)) emptyPatches.append(pp.name());
    }
    if (mesh_.nSolutionD() == 3)
    {
        dim_ = 3;
    }
    else if (mesh_.nSolutionD() != 2 || mesh_.solutionD()[vector::Z] != -1)
    {
        FatalErrorInFunction
            << "aeolianCloud runs 2D cases in x-y (a mesh one cell thick in"
            << " z with empty front and back patches) and 3D cases (no empty"
            << " patch), but the empty patch(es) " << flatOutput(emptyPatches)
            << " of this mesh take direction(s) other than z out of the"
            << " solution. For 2D, make the mesh one cell thick in z with the"
            << " front and back faces in one empty patch; for 3D, make these"
            << " patches cyclic, wall or patch (and list walls in"
            << " 'walls' or 'reflectors' of " << dict_.name() << ")."
            << exit(FatalError);
    }
    else
    {
        dim_ = 2;
        // (an empty patch also takes a mesh several cells thick out of
        // the solution directions: every point must lie on the front or
        // the back plane)
        const scalar tol = 1e-6*thickness_;
        bool oneCell = thickness_ > 0;
        for (const point& pt : mesh_.points())
        {
            if
            (
                mag(pt.z() - bb.min().z()) > tol
             && mag(pt.z() - bb.max().z()) > tol
            )
            {
                oneCell = false;
                break;
            }
        }
        if (!returnReduce(oneCell, andOp<bool>()))
        {
            FatalErrorInFunction
                << "aeolianCloud runs 2D cases in x-y: the mesh must be one"
                << " cell thick in z, but it has points between its front"
                << " and back planes (z = " << bb.min().z() << " and "
                << bb.max().z() << " m) and its patch(es) "
                << flatOutput(emptyPatches) << " are empty. Make the mesh"
                << " with one cell in z (blockMeshDict: (nx ny 1)) for 2D, or"
                << " make those patches cyclic (or walls) for a 3D scene."
                << exit(FatalError);
        }

        // Gravity must lie in the solution plane (the 2D engine drops z)
        if (mag(g_.z()) > 1e-12*mag(g_))
        {
            FatalErrorInFunction
                << "Gravity " << g_ << " m/s2 of "
                << mesh_.time().constant()/"g" << " has a z component, but"
                << " the 2D cloud moves in x-y (z is the empty direction): the"
                << " grains would be weightless. Give it in the x-y plane,"
                << " e.g. value (0 -9.81 0);" << exit(FatalError);
        }
    }
}


void Foam::aeolianCloud::checkStartState() const
{
    const Time& t = mesh_.time();
    const label n = returnReduce(size(), sumOp<label>());
    const fileName lagDir(t.timePath()/cloud::prefix/name());

    // The per-grain files missing on this processor (or any)
    auto missing = [&]()
    {
        string list;
        for
        (
            const word& f
          : wordList({"coordinates", "d", "rho", "U", "omega", "id"})
        )
        {
            const bool has = isFile(lagDir/f) || isFile(lagDir/f + ".gz");
            if (!has) list += (list.empty() ? "" : ", ") + f;
        }
        if (!isDir(lagDir)) list = "the whole folder";
        // (the first processor's list that is not empty)
        List<string> all(Pstream::nProcs());
        all[Pstream::myProcNo()] = list;
        Pstream::gatherList(all);
        Pstream::scatterList(all);
        for (const string& l : all)
        {
            if (!l.empty()) return l;
        }
        return list;
    };

    IOobject io
    (
        aeolianParcel::stateDictName, t.timeName(),
        "uniform"/cloud::prefix/name(), mesh_,
        IOobject::MUST_READ, IOobject::NO_WRITE, false
    );
    if (io.typeHeaderOk<IOdictionary>(true))
    {
        const IOdictionary sd(io);
        const label n0 = sd.get<label>("nParticles");
        if (n != n0)
        {
            const string miss = missing();
            // (FatalError, not FatalIOError: post-processing skips a time
            // with an IOerror as a warning, and this time is damaged)
            FatalErrorInFunction
                << "Time " << t.timeName() << " was saved with " << n0
                << " grains (" << sd.objectPath() << "), but " << n
                << " were read from " << lagDir
                << (miss.empty() ? std::string() : " (missing: " + miss + ")").c_str()
                << ". The time directory is damaged or incomplete (an"
                << " interrupted write?): start from an earlier complete time"
                << " (startFrom/startTime in system/controlDict, or remove"
                << " this time directory), or remake the bed (aeolianBedInit)."
                << exit(FatalError);
        }
    }
    else if (n == 0 && !startEmpty_)
    {
        const string miss = missing();
        FatalErrorInFunction
            << "No grains at the start time " << t.timeName() << ": "
            << lagDir << " holds no cloud"
            << (miss.empty() ? std::string() : " (missing: " + miss + ")").c_str()
            << ". Make the bed first (aeolianBedInit), start from a time that"
            << " has grains, or, for a run that starts without grains on"
            << " purpose, set 'startEmpty true;' in " << dict_.name() << "."
            << exit(FatalError);
    }
}


template<>
Foam::aeolianCloud::engineD<2>& Foam::aeolianCloud::eng<2>() const
{
    return const_cast<engineD<2>&>(engine2_());
}


template<>
Foam::aeolianCloud::engineD<3>& Foam::aeolianCloud::eng<3>() const
{
    return const_cast<engineD<3>&>(engine3_());
}


template<>
Foam::aeolianGhostExchange<2>* Foam::aeolianCloud::exch<2>() const
{
    return const_cast<aeolianGhostExchange<2>*>(exchange2_.get());
}


template<>
Foam::aeolianGhostExchange<3>* Foam::aeolianCloud::exch<3>() const
{
    return const_cast<aeolianGhostExchange<3>*>(exchange3_.get());
}


void Foam::aeolianCloud::checkGrainsApart() const
{
    dim_ == 3 ? checkGrainsApartD<3>() : checkGrainsApartD<2>();
}


template<int D>
void Foam::aeolianCloud::checkGrainsApartD() const
{
    typedef dem::Vec<D> VecD;
    const engineD<D>& e = eng<D>();
    const label n = e.nLocal();

    // Duplicate ids over all processors (the contact histories are keyed
    // by id); collective, so also on a processor without grains
    {
        labelList ids(n);
        for (label i = 0; i < n; ++i) ids[i] = label(e.id(int(i)));
        List<labelList> all(Pstream::nProcs());
        all[Pstream::myProcNo()] = ids;
        Pstream::gatherList(all);
        label dup = -1;
        if (Pstream::master())
        {
            labelHashSet seen;
            for (const labelList& l : all)
            {
                for (const label id : l)
                {
                    if (!seen.insert(id)) { dup = id; break; }
                }
                if (dup != -1) break;
            }
        }
        Pstream::scatter(dup);
        if (dup != -1)
        {
            FatalErrorInFunction
                << "Particle id " << dup << " appears more than once in the"
                << " state of time " << mesh_.time().timeName() << " ("
                << mesh_.time().timePath()/cloud::prefix/name()/"id"
                << "): every grain needs its own id (the contact histories"
                << " are keyed by it)." << exit(FatalError);
        }
    }

    if (!n) return;

    // Pairs closer than the overlap guard allows (on this processor; the
    // first DEM step checks the pairs across processors): binned by the
    // largest diameter, the neighbouring bins searched
    scalar dMax = 0;
    for (label i = 0; i < n; ++i) dMax = max(dMax, 2*e.radius(int(i)));
    const scalar h = dMax;
    std::unordered_map<long long, std::vector<int>> bins;
    auto key = [&](const VecD& x, int di, int dj, int dk)
    {
        const long long ix = static_cast<long long>(std::floor(x[0]/h)) + di;
        const long long iy = static_cast<long long>(std::floor(x[1]/h)) + dj;
        const long long iz =
            D == 3 ? static_cast<long long>(std::floor(x[D - 1]/h)) + dk : 0;
        return (iz*2000003LL + ix)*2000003LL + iy;
    };
    for (label i = 0; i < n; ++i)
    {
        bins[key(e.x(int(i)), 0, 0, 0)].push_back(int(i));
    }
    const scalar abortRatio = e.settings().overlapAbort;
    for (label i = 0; i < n; ++i)
    {
        const VecD& xi = e.x(int(i));
        for (int dn = 0; dn < (D == 3 ? 27 : 9); ++dn)
        {
            const int di = dn % 3 - 1, dj = (dn/3) % 3 - 1, dk = dn/9 - 1;
            {
                const auto it = bins.find(key(xi, di, dj, dk));
                if (it == bins.end()) continue;
                for (const int j : it->second)
                {
                    if (j <= i) continue;
                    const VecD dx = e.x(j) - xi;
                    const scalar rs = e.radius(int(i)) + e.radius(j);
                    const scalar dist = std::sqrt(dem::magSqr(dx));
                    if ((rs - dist)/rs > abortRatio)
                    {
                        FatalErrorInFunction
                            << "Particles " << label(e.id(int(i))) << " at "
                            << toVector(xi) << " and " << label(e.id(j))
                            << " at " << toVector(e.x(j)) << " (time "
                            << mesh_.time().timeName() << ") overlap by "
                            << (rs - dist)/rs << " of their diameter, more"
                            << " than overlapAbort = " << abortRatio << " of "
                            << dict_.name() << (dist > 1e-6*rs ? "" : " (they lie at"
                            " the same point, to 1e-6 of their diameter)") << ": the contact would shoot"
                            << " them apart. Correct the state (or the bed"
                            << " settings: bedInit spacing, jitter)."
                            << exit(FatalError);
                    }
                }
            }
        }
    }
}


void Foam::aeolianCloud::buildEngine()
{
    dim_ == 3 ? buildEngineD<3>() : buildEngineD<2>();
}


template<int D>
void Foam::aeolianCloud::buildEngineD()
{
    typedef dem::Vec<D> VecD;
    const dictionary& d = dict_;
    // The DEM step: deltaT of the controlDict over nSubSteps (the gas step
    // of a restart may have been adjusted: adjustTimeStep in the solver)
    const scalar dtGas =
        mesh_.time().controlDict().get<scalar>("deltaT");

    dem::Settings<D> s;
    s.dt = dtGas/nSubSteps_;
    s.g = toVec<D>(g_);
    s.minStepsPerContact = positive(d, "minStepsPerContact", 5);
    s.dragTolerance = d.getOrDefault<scalar>("dragTolerance", 0.02);
    if (!(s.dragTolerance >= 0 && s.dragTolerance < 1))
    {
        FatalIOErrorInFunction(d)
            << "Entry 'dragTolerance' in " << d.name() << " (relative slip"
            << " change before the drag law is re-evaluated) must lie in"
            << " [0, 1); it is " << s.dragTolerance << "." << exit(FatalIOError);
    }
    s.overlapWarn = positive(d, "overlapWarn", 0.1);
    s.overlapAbort = positive(d, "overlapAbort", 0.4);
    if (!(s.overlapWarn <= s.overlapAbort && s.overlapAbort < 1))
    {
        FatalIOErrorInFunction(d)
            << "Entries 'overlapWarn' (" << s.overlapWarn << ") and"
            << " 'overlapAbort' (" << s.overlapAbort << ") in " << d.name()
            << " are thresholds of the maximum overlap/d: they need"
            << " 0 < overlapWarn <= overlapAbort < 1." << exit(FatalIOError);
    }

    const dictionary& partDict = d.subDict("particle");
    const scalar dRef = positive(partDict, "d");
    positive(partDict, "rho");
    s.skin = dRef*positive(d, "skin", 0.3);
    // (the largest grain class sets the ranges)
    classes_ = grainClasses(partDict);
    scalar dMax = dRef;
    for (const Pair<scalar>& c : classes_)
    {
        dMax = max(dMax, c.first());
    }
    if (D == 2 && dMax > thickness_*(1 + 1e-6))
    {
        FatalIOErrorInFunction(partDict)
            << "Entry 'd' in " << partDict.name() << " (or its largest"
            << " size class) is " << dMax << " m,"
            << " more than the mesh thickness " << thickness_ << " m: in 2D"
            << " each grain must fit in the slab (its volume over the cell"
            << " volume gives alpha_f). Make the mesh at least one diameter"
            << " thick in z (the paper: exactly one)." << exit(FatalIOError);
    }
    // A grain that would use up the skin within skinSteps DEM steps gets a
    // wider one of its own, up to maxSkin x skin (1: one skin for all)
    s.maxSkin = d.getOrDefault<scalar>("maxSkin", 8);
    s.skinSteps = d.getOrDefault<label>("skinSteps", 20);
    if (!(s.maxSkin >= 1) || s.skinSteps < 1)
    {
        FatalIOErrorInFunction(d)
            << "Entries 'maxSkin' (" << s.maxSkin << ", the widest skin of a"
            << " fast grain in units of 'skin') and 'skinSteps' ("
            << s.skinSteps << ", the DEM steps a grain's skin should last)"
            << " in " << d.name() << " need maxSkin >= 1 and skinSteps >= 1."
            << exit(FatalIOError);
    }
    // The frame the skins are measured in: the box's, or moving with the
    // grains' median velocity along the walls (a bed that slides as a
    // block: its grains keep the base skin)
    {
        const word f = d.getOrDefault<word>("skinFrame", "fixed");
        if (f != "fixed" && f != "moving")
        {
            FatalIOErrorInFunction(d)
                << "Entry 'skinFrame' in " << d.name() << " is '" << f
                << "': the frames are 'fixed' (the skins and the lists'"
                << " displacement test in the box's frame; the default) and"
                << " 'moving' (in the frame of the grains' median velocity"
                << " along the walls, for a bed that slides)."
                << exit(FatalIOError);
        }
        s.movingFrame = f == "moving";
    }
    // Below Re = 1e-4 the drag coefficient is Stokes' to 3e-4 and Di
    // Felice's exponent is constant: the slip speed of that Re
    s.dragSlipFloor = 1e-4*muc_.value()/(rhoc_.value()*dRef);


    // Periodic directions from the cyclic patches (on a processor mesh a
    // cyclic split between processors becomes processorCyclic patches)
    const boundBox bb(mesh_.points(), true);   // the whole domain
    bool periodic[3] = {false, false, false};
    for (const polyPatch& pp : mesh_.boundaryMesh())
    {
        if
        (
            (isA<cyclicPolyPatch>(pp) || isA<processorCyclicPolyPatch>(pp))
         && pp.size()
        )
        {
            const vector n = pp.faceNormals()[0];
            const direction k = findMax(cmptMag(n));
            if (k >= D || mag(n[k]) < 1 - 1e-6)
            {
                FatalErrorInFunction
                    << "Cyclic patch " << pp.name() << " is not normal to x"
                    << (D == 3 ? ", y or z" : " or y") << ": the periodic"
                    << " directions of the cloud are the axes. Make its faces"
                    << " normal to an axis (blockMesh: the box's faces)."
                    << exit(FatalError);
            }
            periodic[k] = true;
        }
    }
    for (direction k = 0; k < D; ++k)
    {
        reduce(periodic[k], orOp<bool>());
        // In parallel the exchange makes the periodic images
        s.periodic[k] = periodic[k] && !Pstream::parRun();
        s.lo[k] = bb.min()[k];
        s.hi[k] = bb.max()[k];
    }
    for (direction k = 0; k < D; ++k)
    {
        // A grain must not meet its own periodic image: the box at least
        // twice the interaction range (the base skin; fast grains' wider
        // skins are capped by the engine)
        const scalar L = bb.span()[k];
        if (periodic[k] && L < 2*(dMax + s.skin))
        {
            FatalIOErrorInFunction(d)
                << "The periodic length in " << "xyz"[k] << " is " << L
                << " m, less than twice the interaction range d + skin = "
                << dMax + s.skin << " m (entries 'skin' of " << d.name()
                << " and 'd' of its 'particle'): a grain would meet its own"
                << " image. Widen the mesh or reduce 'skin'."
                << exit(FatalIOError);
        }
    }
    width_ = bb.span().x();
    for (direction k = 0; k < 3; ++k)
    {
        L_[k] = periodic[k] ? bb.span()[k] : 0;
    }
    origin_ = bb.min();

    contactModel_ = aeolianContactModel::New(d);
    const dem::Material& pair = contactModel_->pair();
    const dem::Material& wall = contactModel_->wall();

    // The tangential contact's time integration
    {
        const word ts = d.getOrDefault<word>("tangentialScheme", "explicit");
        if (ts != "explicit" && ts != "exact")
        {
            FatalIOErrorInFunction(d)
                << "Entry 'tangentialScheme' in " << d.name() << " is '" << ts
                << "': the schemes are 'explicit' (the tangential spring"
                << " stepped explicitly, the spin implicit in its own"
                << " dashpots; the default) and 'exact' (the linear law's"
                << " tangential spring-dashpot and Coulomb cap integrated in"
                << " closed form over the step, like the normal contact)."
                << exit(FatalIOError);
        }
        s.exactTangential = ts == "exact";
        if (s.exactTangential && pair.law != dem::ContactLaw::linearSpringDashpot)
        {
            FatalIOErrorInFunction(d)
                << "Entry 'tangentialScheme exact' in " << d.name() << " needs"
                << " the linear spring-dashpot contact model (the closed form"
                << " is that of a linear oscillator); contactModel "
                << contactModel_->type() << " has none. Use"
                << " 'tangentialScheme explicit'." << exit(FatalIOError);
        }
        if (s.exactTangential && !(pair.kt > 0 && wall.kt > 0))
        {
            FatalIOErrorInFunction(d)
                << "Entry 'tangentialScheme exact' in " << d.name() << " needs"
                << " a tangential spring (kt > 0) for the grains and the"
                << " walls. Use 'tangentialScheme explicit'."
                << exit(FatalIOError);
        }
    }

    try
    {
        makeEngine(engine2_, engine3_, s, pair, wall);
    }
    catch (const std::exception& ex)
    {
        FatalIOErrorInFunction(d)
            << "The DEM engine refuses the settings of " << d.name() << ": "
            << ex.what() << "." << exit(FatalIOError);
    }
    engineD<D>& e = eng<D>();
    e.setGuard(&guard_);
    Info<< "Cloud: contactModel " << contactModel_->type() << ": "
        << contactModel_->summary().c_str() << endl;

    if (Pstream::parRun())
    {
        // Ghosts come from the neighbouring processors only: a processor's
        // region must be at least the widest interaction range wide (the
        // largest grain plus the widest fast-grain skin) wherever it does
        // not span the domain, or a grain's partners two regions away
        // would be missed
        const boundBox& mine = localBounds_;
        const scalar range = dMax + s.maxSkin*s.skin;
        {
            bool thin = false;
            scalar thinnest = GREAT;
            for (direction k = 0; k < D; ++k)
            {
                const scalar span = mine.span()[k];
                if (span < range && span < bb.span()[k]*(1 - 1e-9)) thin = true;
                if (span < bb.span()[k]*(1 - 1e-9))
                {
                    thinnest = min(thinnest, span);
                }
            }
            reduce(thinnest, minOp<scalar>());
            if (returnReduce(thin, orOp<bool>()))
            {
                FatalIOErrorInFunction(d)
                    << "The decomposition gives a processor a region "
                    << thinnest << " m across, narrower than the widest"
                    << " interaction range " << range << " m (the largest"
                    << " grain plus maxSkin x skin of " << d.name() << "):"
                    << " ghosts come from neighbouring processors only. Use"
                    << " fewer processors or slabs in another direction"
                    << " (system/decomposeParDict), or lower maxSkin."
                    << exit(FatalIOError);
            }
        }

        // This processor's region; the neighbours within the widest
        // interaction range found from all regions (farther ones linked
        // when grains get farther out of their regions)
        makeExchange(exchange2_, exchange3_, mine, toVec<D>(L_), range);
        e.setExchange(exch<D>());
    }

    // Walls and reflecting planes from named patches
    auto planar = [&](const word& name, VecD& p, VecD& n, const word& what)
    {
        const label patchi = mesh_.boundaryMesh().findPatchID(name);
        if (patchi < 0)
        {
            FatalIOErrorInFunction(d)
                << "Patch '" << name << "' listed in '" << what << "' of "
                << d.name() << " does not exist. Patches: "
                << mesh_.boundaryMesh().names() << exit(FatalIOError);
        }
        // The plane from the processors that hold faces of the patch (in
        // parallel a processor may hold none)
        const polyPatch& pp = mesh_.boundaryMesh()[patchi];
        if (pp.coupled() || isA<emptyPolyPatch>(pp))
        {
            FatalIOErrorInFunction(d)
                << "Patch '" << name << "' listed in '" << what << "' of "
                << d.name() << " is of type " << pp.type() << ": walls and"
                << " reflectors must be planar boundaries of the domain that"
                << " are neither coupled (cyclic, processor) nor empty. Remove"
                << " it from '" << what << "'." << exit(FatalIOError);
        }
        const label nFaces = returnReduce(pp.size(), sumOp<label>());
        if (!nFaces)
        {
            FatalIOErrorInFunction(d)
                << "Patch '" << name << "' has no faces." << exit(FatalIOError);
        }
        const vectorField nf(pp.faceNormals());
        const scalar has = pp.size() ? 1 : 0;
        vector nSum = pp.size() ? nf[0] : Zero;
        vector pSum = pp.size() ? pp.faceCentres()[0] : Zero;
        scalar count = has;
        reduce(nSum, sumOp<vector>());
        reduce(pSum, sumOp<vector>());
        reduce(count, sumOp<scalar>());
        const vector n0 = nSum/mag(nSum);
        bool planarPatch = true;
        for (const vector& ni : nf)
        {
            if ((ni & n0) < 1 - 1e-6) planarPatch = false;
        }
        if (pp.size() && mag((pp.faceCentres()[0] - pSum/count) & n0) > 1e-9)
        {
            planarPatch = false;
        }
        if (!returnReduce(planarPatch, andOp<bool>()))
        {
            FatalIOErrorInFunction(d)
                << "Patch '" << name << "' in '" << what << "' of "
                << d.name() << " is not planar: walls and reflectors are"
                << " planes." << exit(FatalIOError);
        }
        if (D == 2 && mag(n0.z()) > 1e-6)
        {
            FatalIOErrorInFunction(d)
                << "Patch '" << name << "' in '" << what << "' of "
                << d.name() << " is normal to z: in 2D the grains move in"
                << " x-y and z is the empty direction." << exit(FatalIOError);
        }
        p = toVec<D>(pSum/count);
        n = toVec<D>(-n0);
    };

    // No patch twice, none both wall and reflector
    const wordList walls(d.get<wordList>("walls"));
    const wordList refl(d.getOrDefault<wordList>("reflectors", wordList()));
    {
        wordHashSet seen;
        forAll(walls, i)
        {
            const word& name = walls[i];
            if (!seen.insert(name))
            {
                FatalIOErrorInFunction(d)
                    << "Patch '" << name << "' appears twice in 'walls' of "
                    << d.name() << ": list each wall once."
                    << exit(FatalIOError);
            }
        }
        wordHashSet seenR;
        for (const word& name : refl)
        {
            if (seen.found(name))
            {
                FatalIOErrorInFunction(d)
                    << "Patch '" << name << "' is listed both in 'walls' and"
                    << " in 'reflectors' of " << d.name() << ": a boundary is"
                    << " either a soft-sphere wall or a specular reflector."
                    << " Keep it in one of the two lists."
                    << exit(FatalIOError);
            }
            if (!seenR.insert(name))
            {
                FatalIOErrorInFunction(d)
                    << "Patch '" << name << "' appears twice in 'reflectors'"
                    << " of " << d.name() << ": list each reflector once."
                    << exit(FatalIOError);
            }
        }
    }
    // A 3D scene's horizontal boundaries (normal to x or z): cyclic, or
    // walls or reflectors, never open (the grains would leave through them)
    if (D == 3)
    {
        for (const polyPatch& pp : mesh_.boundaryMesh())
        {
            if (pp.coupled() || walls.found(pp.name()) || refl.found(pp.name()))
            {
                continue;
            }
            bool side = false;
            for (const vector& n : pp.faceNormals())
            {
                if (mag(n.x()) > 0.5 || mag(n.z()) > 0.5) side = true;
            }
            if (returnReduce(side, orOp<bool>()))
            {
                FatalIOErrorInFunction(d)
                    << "Patch '" << pp.name() << "' (type " << pp.type()
                    << ") bounds the 3D domain in x or z but is neither"
                    << " cyclic nor listed in 'walls' or 'reflectors' of "
                    << d.name() << ": grains would leave through it. Make it"
                    << " cyclic with its opposite side (blockMeshDict: type"
                    << " cyclic; neighbourPatch ...), or list it in 'walls'"
                    << " (a side wall) or 'reflectors'." << exit(FatalIOError);
            }
        }
    }

    for (const word& name : walls)
    {
        VecD p, n;
        planar(name, p, n, "walls");
        e.addWall(p, n, name);
    }
    for (const word& name : refl)
    {
        VecD p, n;
        planar(name, p, n, "reflectors");
        e.addReflector(p, n, name);
    }

    drag_ = aeolianDragModel::New
    (
        d.subDict("drag"), rhoc_.value(), muc_.value()
    );
    e.setDrag(drag_.get());
}


void Foam::aeolianCloud::loadParcels()
{
    dim_ == 3 ? loadParcelsD<3>() : loadParcelsD<2>();
}


template<int D>
void Foam::aeolianCloud::loadParcelsD()
{
    engineD<D>& e = eng<D>();
    e.clear();

    // Species from the distinct (d, rho) pairs of the parcels and of the
    // settings (the bed initialisation adds parcels of that class)
    // (fixed grains of a rough bed: a fixed class of each, after the
    // moving ones, on every processor in the same order, if the bed asks
    // for a fixed layer or some processor has fixed grains)
    // (the engine keeps its classes across a reload: they are found
    // there, not added again)
    auto speciesOf = [&](scalar d, scalar rho, bool fixed)
    {
        const auto& sp = e.species();
        for (label k = 0; k < label(sp.size()); ++k)
        {
            if (sp[k].d == d && sp[k].rho == rho && sp[k].fixed == fixed)
            {
                return k;
            }
        }
        return label(e.addSpecies(d, rho, fixed));
    };
    bool anyFixed = false;
    for (const aeolianParcel& p : *this) anyFixed = anyFixed || p.fixed();
    reduce(anyFixed, orOp<bool>());
    usesFixed_ = anyFixed || fixedLayer_ != "none";
    {
        const dictionary& pd = dict_.subDict("particle");
        const scalar rho = pd.get<scalar>("rho");
        for (const Pair<scalar>& c : classes_)
        {
            speciesOf(c.first(), rho, false);
        }
        if (usesFixed_)
        {
            for (const Pair<scalar>& c : classes_)
            {
                speciesOf(c.first(), rho, true);
            }
        }
    }

    std::vector<dem::HistoryEntry<D>> hist;
    const scalar centreTol = 1e-9*mag(mesh_.bounds().span());
    cellOf_.setSize(size());
    label i = 0;
    for (const aeolianParcel& p : *this)
    {
        if (!(p.d() > 0) || !(p.rho() > 0))
        {
            FatalErrorInFunction
                << "Particle " << p.id() << " has diameter " << p.d()
                << " and density " << p.rho() << ": both must be positive."
                << exit(FatalError);
        }
        // (the engine's centre, where its periodic image is the parcel's
        // position: one moved by a tool is not used)
        const vector x =
            mag(wrap(p.centre()) - wrap(p.position())) <= centreTol
          ? p.centre() : p.position();
        // Component by component: mag() of a huge value would overflow
        // and trap (FOAM_SIGFPE) before any check
        bool finite = true;
        for (direction k = 0; k < vector::nComponents; ++k)
        {
            finite = finite
                && std::isfinite(p.U()[k]) && std::abs(p.U()[k]) < 1e4
                && std::isfinite(p.omega()[k]) && std::abs(p.omega()[k]) < 1e9;
        }
        if (!finite)
        {
            FatalErrorInFunction
                << "Particle " << p.id() << " at " << x
                << " has a non-finite or absurd velocity " << p.U()
                << " [m/s] or spin " << p.omega() << " [1/s] (allowed: finite,"
                << " components below 1e4 m/s and 1e9 1/s). Check the"
                << " lagrangian U and omega files of the start time."
                << exit(FatalError);
        }
        // A grain inside a wall would be shot out by the stored spring
        for (const dem::Wall<D>& w : e.walls())
        {
            const scalar ratio =
                (0.5*p.d() - dem::dot(toVec<D>(x) - w.p, w.n))/p.d();
            if (ratio > e.settings().overlapWarn)
            {
                FatalIOErrorInFunction(dict_)
                    << "Particle " << p.id() << " at " << x << " (d = "
                    << p.d() << " m) lies inside wall '" << w.name.c_str()
                    << "' at the start: overlap/d = " << ratio << ", more"
                    << " than overlapWarn = " << e.settings().overlapWarn
                    << " of " << dict_.name() << ". The contact spring would"
                    << " shoot it out; start from grains clear of the walls"
                    << " (bedInit: firstRow >= 0)." << exit(FatalIOError);
            }
        }
        const label sp = speciesOf(p.d(), p.rho(), p.fixed());
        const int k = e.add
        (
            p.id(), sp, toVec<D>(x), toVec<D>(p.U()),
            aeolianDim::toSpin<D>(p.omega())
        );
        e.setAPrev(k, toVec<D>(p.aPrev()));
        e.setWdotPrev(k, aeolianDim::toSpin<D>(p.wdotPrev()));
        const labelList& ids = p.contactIds();
        const scalarList& st = p.contactState();
        // (per entry: the tangential displacement, the last normal force,
        // the last mean tangential force and the line of centres it acted
        // along; a state written without the latter two has them zero)
        const label nT = aeolianDim::Sizes<D>::tangent;
        const label nS =
            (ids.size() && st.size() == (nT + 1)*ids.size())
          ? nT + 1 : 2*nT + 1 + D;
        if (st.size() != nS*ids.size())
        {
            FatalErrorInFunction
                << "Particle " << p.id() << " has " << ids.size()
                << " contact histories (contactIds) but " << st.size()
                << " values in contactState: a " << D << "D scene stores "
                << nS << " per contact. The state of time "
                << mesh_.time().timeName() << " was written by a "
                << (D == 2 ? 3 : 2) << "D scene or is damaged: remake the bed"
                << " (aeolianBedInit) or start from a time of this scene."
                << exit(FatalError);
        }
        forAll(ids, c)
        {
            dem::HistoryEntry<D> h;
            h.a = p.id(); h.b = ids[c];
            h.deltaT = aeolianDim::readTangent<D>(st.cdata() + nS*c);
            h.fnPrev = st[nS*c + nT];
            h.gPrev = nS > nT + 1
              ? aeolianDim::readTangent<D>(st.cdata() + nS*c + nT + 1)
              : dem::Rot<D>::zero();
            for (int k = 0; k < D; ++k)
            {
                h.nPrev[k] = nS > nT + 1 ? st[nS*c + 2*nT + 1 + k] : 0;
            }
            hist.push_back(h);
        }
        cellOf_[i++] = p.cell();
    }
    if (exch<D>())
    {
        // A pair across processors is stored once (with its lower id):
        // give the neighbours the entries, the build keeps those it needs
        exch<D>()->shareHistory(hist);
    }
    guarded(mesh_.time(), "history import", [&]{ e.importHistory(hist); });

    try
    {
        e.checkTimeStep();
    }
    catch (const std::exception& ex)
    {
        FatalIOErrorInFunction(dict_)
            << ex.what() << nl
            << "    (DEM time step = deltaT/nSubSteps = "
            << mesh_.time().controlDict().get<scalar>("deltaT") << "/"
            << nSubSteps_
            << "; entries 'nSubSteps', 'contact' and 'minStepsPerContact'"
            << " in " << dict_.name() << ")" << exit(FatalIOError);
    }
    checkDamping();
}


Foam::point Foam::aeolianCloud::wrap(const point& x) const
{
    point r(x);
    for (direction k = 0; k < vector::nComponents; ++k)
    {
        if (L_[k] > 0) r[k] = x[k] - L_[k]*std::floor((x[k] - origin_[k])/L_[k]);
    }
    return r;
}


template<int D>
Foam::point Foam::aeolianCloud::enginePoint(const label i) const
{
    const dem::Vec<D>& x = eng<D>().x(int(i));
    return point(x[0], x[1], D == 3 ? x[D - 1] : zMid_);
}


template<int D>
Foam::point Foam::aeolianCloud::meshPoint(const label i) const
{
    return wrap(enginePoint<D>(i));
}


void Foam::aeolianCloud::locate()
{
    dim_ == 3 ? locateD<3>() : locateD<2>();
}


template<int D>
void Foam::aeolianCloud::locateD()
{
    typedef dem::Vec<D> VecD;
    engineD<D>& e = eng<D>();
    const label n = e.nLocal();
    cellOf_.setSize(n, -1);

    for (label i = 0; i < n; ++i)
    {
        // (the engine wraps periodic positions only at its rebuilds)
        const point x(meshPoint<D>(i));
        label c = cellOf_[i];
        if (c >= 0 && mesh_.pointInCell(x, c, polyMesh::FACE_PLANES))
        {
            continue;
        }
        // Neighbours of the last cell, then the tree
        label found = -1;
        if (c >= 0)
        {
            for (const label nb : mesh_.cellCells()[c])
            {
                if (mesh_.pointInCell(x, nb, polyMesh::FACE_PLANES))
                {
                    found = nb;
                    break;
                }
            }
        }
        // (a point outside this processor's bounding box is in none of its
        // cells: in parallel the grains that left for a neighbour, which
        // findCell would test against every cell)
        if (found < 0 && localBounds_.contains(x))
        {
            found = mesh_.findCell(x);
        }
        cellOf_[i] = found;
    }

    // In parallel the engine does not wrap periodic positions: do it here
    // (a particle that stays on this processor across the boundary)
    if (exch<D>() && cmptMax(L_) > 0)
    {
        for (label i = 0; i < n; ++i)
        {
            VecD x = e.x(i);
            const point xw(meshPoint<D>(i));
            bool moved = false;
            for (int k = 0; k < D; ++k)
            {
                if (xw[k] != x[k]) { x[k] = xw[k]; moved = true; }
            }
            if (moved && cellOf_[i] >= 0)
            {
                e.setState(int(i), x, e.v(i), e.w(i));
            }
        }
    }

    if (exch<D>())
    {
        // Particles that left this processor's cells move to a neighbour
        labelList leaving;
        {
            DynamicList<label> l;
            forAll(cellOf_, i) if (cellOf_[i] < 0) l.append(i);
            leaving = l;
        }
        const scalar z = zMid_;
        const fvMesh& mesh = mesh_;
        // (the cells of the arrivals kept, in the order the engine adds
        // them: located once)
        DynamicList<label> arrivalCells;
        DynamicList<point> arrivalPoints;
        const label lost = exch<D>()->migrate
        (
            e, leaving,
            [&mesh, z, &arrivalCells, &arrivalPoints](const VecD& x)
            {
                const point p(x[0], x[1], D == 3 ? x[D - 1] : z);
                const label c = mesh.findCell(p);
                if (c >= 0)
                {
                    arrivalCells.append(c);
                    arrivalPoints.append(p);
                }
                return c >= 0;
            }
        );
        // Mirror the engine's removals (the last takes the index) and
        // locate the arrivals
        labelList sorted(leaving);
        Foam::sort(sorted);
        forAllReverse(sorted, j)
        {
            const label i = sorted[j];
            cellOf_[i] = cellOf_[cellOf_.size() - 1];
            cellOf_.setSize(cellOf_.size() - 1);
        }
        const label n0 = cellOf_.size();
        cellOf_.setSize(e.nLocal(), -1);
        for (label i = n0; i < e.nLocal(); ++i)
        {
            const label k = i - n0;
            const point p(meshPoint<D>(i));
            cellOf_[i] =
                k < arrivalCells.size() && p == arrivalPoints[k]
              ? arrivalCells[k] : mesh_.findCell(p);
        }
        if (lost)
        {
            WarningInFunction
                << lost << " particle(s) left the mesh at time "
                << mesh_.time().timeName() << ": removed and counted."
                << endl;
        }
        nLost_ += lost;
        return;
    }

    // Particles outside the mesh are removed, counted and reported
    for (label i = n - 1; i >= 0; --i)
    {
        if (cellOf_[i] < 0)
        {
            WarningInFunction
                << "Particle " << e.id(i) << " at " << toVector(e.x(i))
                << " left the mesh at time "
                << mesh_.time().timeName() << ": removed and counted."
                << endl;
            e.remove(int(i));
            cellOf_[i] = cellOf_[e.nLocal()];
            cellOf_.setSize(e.nLocal());
            ++nLost_;
        }
    }
}


template<int D>
void Foam::aeolianCloud::sortGrainsD()
{
    // The grains in columns of 4 diameters, upwards within a column: the
    // partners of a pair lie close in the engine's arrays. The order decays
    // slowly (grains in the bed stay, the airborne few move on); a sort
    // costs one build with the histories looked up by id. Counted by the
    // time index, so a run restarted from a write keeps the schedule (the
    // written order is the engine's: the same results)
    if (sortInterval_ == 0 || mesh_.time().timeIndex() % sortInterval_ != 0)
    {
        return;
    }
    engineD<D>& e = eng<D>();
    scalar dMax = 0;
    for (const dem::Species& sp : e.species()) dMax = max(dMax, sp.d);
    if (e.nLocal() == 0) return;
    const std::vector<int> order = e.spatialOrder(4*dMax);
    e.permute(order);
    labelList cells(cellOf_.size());
    forAll(cells, k) cells[k] = cellOf_[order[k]];
    cellOf_.transfer(cells);
}


namespace
{
    //- Fraction of a sphere's volume (radius R) on the lower side of a
    //  plane at s from its centre (spherical cap: h^2 (3R - h)/(4R^3))
    inline Foam::scalar capFraction(const Foam::scalar s, const Foam::scalar R)
    {
        if (s <= -R) return 0;
        if (s >= R) return 1;
        const Foam::scalar h = s + R;
        return h*h*(3*R - h)/(4*R*R*R);
    }
}


void Foam::aeolianCloud::setUpDivided()
{
    // Cells that are boxes aligned with the axes, at least one grain wide
    // (in x and y, and z in 3D):
    // a grain then overlaps at most two cells in each direction, and its
    // share of a cell is the product of its shares of the cell's x and y
    // ranges (exact where it overlaps one face, the product where it
    // overlaps a corner; the shares sum to one)
    scalar d = 0;
    for (const Pair<scalar>& c : classes_)
    {
        d = max(d, c.first());
    }
    cellBox_.setSize(mesh_.nCells());
    const pointField& pts = mesh_.points();
    label bad = -1;
    scalar minW = GREAT;
    minCellHeight_ = GREAT;
    forAll(cellBox_, c)
    {
        boundBox b(pts, mesh_.cellPoints()[c], false);
        cellBox_[c] = b;
        const vector s = b.span();
        minW = min(minW, min(s.x(), s.y()));
        if (dim_ == 3) minW = min(minW, s.z());
        minCellHeight_ = min(minCellHeight_, s.y());
        if (bad < 0 && mag(s.x()*s.y()*s.z() - mesh_.V()[c]) > 1e-6*mesh_.V()[c])
        {
            bad = c;
        }
    }
    if (returnReduce(bad >= 0, orOp<bool>()))
    {
        FatalIOErrorInFunction(dict_)
            << "Entry 'voidFraction " << (spreadHeight_ > 0 ? "spread" : "divided")
            << "' of " << dict_.name() << " needs"
            << " cells that are boxes aligned with x and y (as blockMesh"
            << " makes them, graded or not)" << (bad >= 0 ? std::string("; cell ") +
            Foam::name(bad) + " is not" : std::string()).c_str() << ". Use"
            << " 'voidFraction centre;' on this mesh." << exit(FatalIOError);
    }
    reduce(minW, minOp<scalar>());
    if (minW < d*(1 - 1e-9))
    {
        FatalIOErrorInFunction(dict_)
            << "Entry 'voidFraction " << (spreadHeight_ > 0 ? "spread" : "divided")
            << "' of " << dict_.name() << " needs"
            << " cells at least one grain diameter (" << d << " m) wide in x"
            << " and y; the narrowest is " << minW << " m. Use coarser cells"
            << " or 'voidFraction centre;'." << exit(FatalIOError);
    }
    if (Pstream::parRun())
    {
        Info<< "Cloud: voidFraction " << (spreadHeight_ > 0 ? "spread" : "divided")
            << " in parallel: the share of a grain"
            << " in the cells of another processor stays in its own cells"
            << nl << endl;
    }
}


template<int D>
void Foam::aeolianCloud::divideGrain
(
    const label i, DynamicList<label>& cells, DynamicList<scalar>& w
) const
{
    const engineD<D>& e = eng<D>();
    const label c = cellOf_[i];
    const scalar R = e.radius(int(i));
    // (spread: half the segment's height in y)
    const scalar Hy = spreadHeight_ > 0 ? 0.5*spreadHeight_ : R;
    const point x(meshPoint<D>(i));
    cells.clear();
    w.clear();
    const boundBox& b = cellBox_[c];
    if
    (
        x.x() - R >= b.min().x() && x.x() + R <= b.max().x()
     && x.y() - Hy >= b.min().y() && x.y() + Hy <= b.max().y()
     && (D == 2 || (x.z() - R >= b.min().z() && x.z() + R <= b.max().z()))
    )
    {
        cells.append(c);
        w.append(1);
        return;
    }

    // The cells of the corners and edge midpoints of the grain's square
    // (the periodic x wrapped), searched around the centre's cell first
    auto cellOfPoint = [&](const point& p)
    {
        if (mesh_.pointInCell(p, c, polyMesh::FACE_PLANES)) return c;
        for (const label nb : mesh_.cellCells()[c])
        {
            if (mesh_.pointInCell(p, nb, polyMesh::FACE_PLANES)) return nb;
            for (const label nb2 : mesh_.cellCells()[nb])
            {
                if (mesh_.pointInCell(p, nb2, polyMesh::FACE_PLANES))
                {
                    return nb2;
                }
            }
        }
        return mesh_.findCell(p);
    };
    cells.append(c);
    // (points in y no farther apart than the least cell height: every
    // row of cells the segment or the sphere reaches)
    const label ny = max(1, label(std::ceil(Hy/(0.5*minCellHeight_))));
    const int nz = D == 3 ? 1 : 0;
    for (int ix = -1; ix <= 1; ++ix)
    {
        for (label iy = -ny; iy <= ny; ++iy)
        {
            for (int iz = -nz; iz <= nz; ++iz)
            {
                if (!ix && !iy && !iz) continue;
                const point p
                (
                    wrap
                    (
                        point
                        (
                            x.x() + ix*R*(1 - 1e-9),
                            x.y() + scalar(iy)/ny*Hy*(1 - 1e-9),
                            D == 3 ? x.z() + iz*R*(1 - 1e-9) : zMid_
                        )
                    )
                );
                // (outside the mesh, e.g. below the bottom wall: no cell)
                if (!mesh_.bounds().contains(p)) continue;
                const label k = cellOfPoint(p);
                if (k >= 0 && !cells.found(k)) cells.append(k);
            }
        }
    }

    // Shares: x and y ranges of each box, relative to the grain's nearest
    // periodic image; normalised (parts outside the mesh, at a wall or on
    // another processor, stay in these cells)
    scalar sum = 0;
    for (const label k : cells)
    {
        const boundBox& bk = cellBox_[k];
        // (the share of the box's range in direction j, the nearest
        // periodic image)
        auto share = [&](const direction j)
        {
            scalar d0 = bk.min()[j] - x[j], d1 = bk.max()[j] - x[j];
            if (L_[j] > 0)
            {
                const scalar mid = 0.5*(d0 + d1);
                const scalar shift = L_[j]*std::round(mid/L_[j]);
                d0 -= shift;
                d1 -= shift;
            }
            return capFraction(d1, R) - capFraction(d0, R);
        };
        const scalar fx = D == 3 ? share(0)*share(2) : share(0);
        const scalar fy =
            spreadHeight_ > 0
          ? max
            (
                min(bk.max().y(), x.y() + Hy) - max(bk.min().y(), x.y() - Hy),
                scalar(0)
            )/(2*Hy)
          : capFraction(bk.max().y() - x.y(), R)
          - capFraction(bk.min().y() - x.y(), R);
        w.append(fx*fy);
        sum += fx*fy;
    }
    forAll(w, j) w[j] /= sum;
}


void Foam::aeolianCloud::computeAlpha()
{
    dim_ == 3 ? computeAlphaD<3>() : computeAlphaD<2>();
}


template<int D>
void Foam::aeolianCloud::computeAlphaD()
{
    const engineD<D>& e = eng<D>();
    scalarField theta(mesh_.nCells(), 0);
    const scalar pi = constant::mathematical::pi;
    if (divided_)
    {
        DynamicList<label> cells;
        DynamicList<scalar> w;
        for (label i = 0; i < e.nLocal(); ++i)
        {
            const scalar d = 2*e.radius(i);
            divideGrain<D>(i, cells, w);
            forAll(cells, j) theta[cells[j]] += w[j]*pi*d*d*d/6;
        }
    }
    else
    {
        for (label i = 0; i < e.nLocal(); ++i)
        {
            const scalar d = 2*e.radius(i);
            theta[cellOf_[i]] += pi*d*d*d/6;
        }
    }
    theta /= mesh_.V().field();

    nAlphaFloor_ = 0;
    scalarField& a = alphac_.primitiveFieldRef();
    forAll(a, celli)
    {
        a[celli] = 1 - theta[celli];
        if (a[celli] < alphaMin_)
        {
            a[celli] = alphaMin_;
            ++nAlphaFloor_;
        }
    }
    alphac_.correctBoundaryConditions();
}


template<int D>
void Foam::aeolianCloud::storeParcelsD()
{
    // Particles that crossed to another processor (or left the mesh)
    // during the sub-steps of this gas step move now, not at the next
    // step, so that every written parcel lies in a local cell (the same
    // migration the next step's locate() would do: results unchanged)
    locateD<D>();

    // (serial: the periodic positions wrapped now, as a restart's first
    // build wraps those it reads, so that the run goes on from the written
    // state and a restart reproduces it bitwise; in parallel locate() has
    // wrapped them)
    if (!exch<D>()) eng<D>().wrapLocals();

    // Rebuild the parcel list from the engine (particles may have been
    // removed, or have moved between processors, since the last write)
    const engineD<D>& e = eng<D>();
    clear();
    for (label i = 0; i < e.nLocal(); ++i)
    {
        const point x(meshPoint<D>(i));
        label c = i < cellOf_.size() ? cellOf_[i] : -1;
        if (c < 0 || !mesh_.pointInCell(x, c, polyMesh::FACE_PLANES))
        {
            c = mesh_.findCell(x);
        }
        aeolianParcel* p = new aeolianParcel
        (
            mesh_, x, c, 2*e.radius(i), e.species()[e.speciesOf(i)].rho,
            e.id(i)
        );
        p->setFixed(e.isFixed(int(i)));
        p->setCentre(enginePoint<D>(i));
        addParticle(p);
    }

    const auto hist = e.exportHistories();
    label i = 0;
    for (aeolianParcel& p : *this)
    {
        p.setState
        (
            toVector(e.v(i)), spinVector(e.w(i)), toVector(e.aPrev(i)),
            spinVector(e.wdotPrev(i))
        );
        const auto& h = hist[i];
        DynamicList<label> ids;
        DynamicList<scalar> st;
        for (const auto& en : h)
        {
            if (en.a == e.id(i))
            {
                ids.append(label(en.b));
                aeolianDim::append(st, en.deltaT);
                st.append(en.fnPrev);
                aeolianDim::append(st, en.gPrev);
                for (int k = 0; k < D; ++k) st.append(en.nPrev[k]);
            }
        }
        p.setContacts(ids, st);
        ++i;
    }
}


// * * * * * * * * * * * * * * * Member functions  * * * * * * * * * * * * * //

template<int D>
void Foam::aeolianCloud::seeGasD()
{
    // Cells, fluid fraction, and the gas each particle sees during the
    // sub-steps (the gas of its cell at the start of the gas step)
    engineD<D>& e = eng<D>();
    stepDragValid_ = false;
    locateD<D>();
    sortGrainsD<D>();
    computeAlphaD<D>();
    UcSeen_ = Uc_.primitiveField();
    for (label i = 0; i < e.nLocal(); ++i)
    {
        const label c = cellOf_[i];
        e.setFluid(int(i), toVec<D>(UcSeen_[c]), alphac_[c]);
    }
    e.resetDragImpulse();
}


void Foam::aeolianCloud::evolve()
{
    dim_ == 3 ? evolveD<3>() : evolveD<2>();
}


template<int D>
void Foam::aeolianCloud::evolveD()
{
    typedef dem::Vec<D> VecD;
    clockTime clock;
    engineD<D>& e = eng<D>();
    const scalar dtGas = mesh_.time().deltaTValue();
    const label nSub = label(std::round(dtGas/e.settings().dt));
    if (nSub < 1 || mag(e.settings().dt*nSub - dtGas) > 1e-9*dtGas)
    {
        FatalErrorInFunction
            << "The gas time step " << dtGas << " s is not a whole number of"
            << " DEM steps of " << e.settings().dt << " s (the DEM step is"
            << " deltaT/nSubSteps of the controlDict; a solver that adjusts"
            << " deltaT must keep it a multiple of the DEM step)."
            << exit(FatalError);
    }

    seeGasD<D>();
    cpuCoupling_ += clock.timeIncrement();

    // In parallel the grains that left a processor's cells migrate, and
    // the lists are rebuilt, at each gas step: a fast grain's skin need
    // last no longer than the gas step's DEM steps (a wider one would only
    // list more pairs and send more ghosts)
    if (exch<D>()) e.setListHorizon(int(nSub));

    // Samplers active at this time
    DynamicList<aeolianSampler*> active;
    for (aeolianSampler* smp : samplers_)
    {
        if (smp->interval() > 0 && smp->active(mesh_.time().value()))
        {
            active.append(smp);
        }
    }

    DynamicList<aeolianSampler*> stepping;
    for (aeolianSampler* smp : active)
    {
        if (smp->everyStep())
        {
            stepping.append(smp);
            smp->beginGasStep(aeolianGrains(e));
        }
    }
    const scalar dtDEM = e.settings().dt;

    for (label s = 0; s < nSub; ++s, ++demStep_)
    {
        DynamicList<aeolianSampler*> now;
        for (aeolianSampler* smp : active)
        {
            if (demStep_ % smp->interval() == 0) now.append(smp);
        }
        if (now.empty())
        {
            guarded(mesh_.time(), "step", [&]{ e.step(); });
        }
        else
        {
            // One sampler per step is attached directly; several share it
            for (aeolianSampler* smp : now) smp->beginSample(aeolianGrains(e));
            multiSampler_.targets = now;
            e.setSampler(&multiSampler_);
            guarded(mesh_.time(), "step", [&]{ e.step(true); });
            e.setSampler(nullptr);
            for (aeolianSampler* smp : now) smp->endSample();
        }
        for (aeolianSampler* smp : stepping)
        {
            smp->afterStep(aeolianGrains(e), dtDEM);
        }
    }
    cpuDEM_ += clock.timeIncrement();

    // Momentum taken from the gas, and the implicit coefficient of the
    // exchange over the gas step: beta_eff = m (1 - exp(-beta dt/m))/dt
    UTrans_.field() = Zero;
    UCoeff_.field() = 0;
    betaEff_.setSize(e.nLocal());
    for (label i = 0; i < e.nLocal(); ++i)
    {
        const label c = cellOf_[i];
        const VecD& I = e.dragImpulse(int(i));
        UTrans_[c] += toVector(I);
        const VecD ur = toVec<D>(UcSeen_[c]) - e.v(i);
        const scalar m = e.mass(i);
        // (beta from the engine's drag cache where it holds, as the last
        // sub-step used it: the law is evaluated only for the grains whose
        // slip moved beyond dragTolerance; the exchange stays exact, the
        // gas and the grains use the same betaEff)
        // (a fixed grain has no drag: it takes nothing from the gas)
        const scalar x =
            e.isFixed(int(i)) ? 0 : e.dragBeta(int(i), dem::mag(ur))*dtGas/m;
        // 1 - exp(-x), by its series for the usual x ~ 1e-4 (error x^4/24)
        const scalar f =
            x < 1e-3 ? x*(1 - 0.5*x*(1 - x/3)) : -std::expm1(-x);
        betaEff_[i] = m*f/dtGas;
        UCoeff_[c] += betaEff_[i];
    }
    cpuCoupling_ += clock.timeIncrement();

    writeLogLineD<D>();
}


void Foam::aeolianCloud::sampleState(aeolianSampler& sampler)
{
    dim_ == 3 ? sampleStateD<3>(sampler) : sampleStateD<2>(sampler);
}


template<int D>
void Foam::aeolianCloud::sampleStateD(aeolianSampler& sampler)
{
    engineD<D>& e = eng<D>();
    seeGasD<D>();

    sampler.beginSample(aeolianGrains(e));
    e.setSampler(static_cast<dem::ContactSampler<D>*>(&sampler));
    guarded(mesh_.time(), "step", [&]{ e.step(true); });
    e.setSampler(nullptr);
    sampler.endSample();

    // The step's drag impulse as the exchange of a gas step (SUexplicit
    // divides by deltaT): the force density of this instant, no implicit
    // part
    const scalar scale = mesh_.time().deltaTValue()/e.settings().dt;
    UTrans_.field() = Zero;
    UCoeff_.field() = 0;
    for (label i = 0; i < e.nLocal(); ++i)
    {
        UTrans_[cellOf_[i]] += scale*toVector(e.dragImpulse(int(i)));
    }
}


void Foam::aeolianCloud::settle(const scalar duration)
{
    dim_ == 3 ? settleD<3>(duration) : settleD<2>(duration);
}


template<int D>
void Foam::aeolianCloud::settleD(const scalar duration)
{
    engineD<D>& e = eng<D>();
    e.setDrag(nullptr);
    const label nSteps = label(std::ceil(duration/e.settings().dt));
    Info<< "Settling " << e.nLocal() << " particles for " << duration
        << " s (" << nSteps << " DEM steps, no gas)" << endl;
    for (label s = 0; s < nSteps; ++s)
    {
        guarded(mesh_.time(), "settling step", [&]{ e.step(); });
        if (s % 10000 == 0 || s == nSteps - 1)
        {
            scalar vmax = 0;
            for (label i = 0; i < e.nLocal(); ++i)
            {
                vmax = max(vmax, dem::mag(e.v(i)));
            }
            Info<< "    step " << s << "  max speed " << vmax
                << " m/s  max overlap/d " << e.stats().maxOverlapRatio
                << endl;
        }
    }
    e.setDrag(drag_.get());
    locateD<D>();
    computeAlphaD<D>();
}


void Foam::aeolianCloud::correctCoupling()
{
    dim_ == 3 ? correctCouplingD<3>() : correctCouplingD<2>();
}


template<int D>
void Foam::aeolianCloud::correctCouplingD()
{
    // The particles felt the gas velocity of the start of the step; the
    // gas solve used an implicit coefficient: give the particles the same
    // implicit part, so the exchange closes exactly
    engineD<D>& e = eng<D>();
    const scalar dtGas = mesh_.time().deltaTValue();
    vector toParticles(Zero);
    for (label i = 0; i < e.nLocal(); ++i)
    {
        const label c = cellOf_[i];
        const vector du = Uc_[c] - UcSeen_[c];
        const scalar f = betaEff_[i]*dtGas/e.mass(i);
        e.kick(int(i), toVec<D>(f*du));
        // Momentum given to the grain by the gas over this gas step
        toParticles += toVector(e.dragImpulse(int(i))) + e.mass(i)*f*du;
    }

    // The same exchange seen by the gas: its momentum source with the
    // final gas velocity, integrated over the cells and the step
    const vectorField toGas
    (
        (SUexplicit()().field() - SUimplicit()().field()*Uc_.primitiveField())
       *mesh_.V().field()*dtGas
    );
    vector gasSum = sum(toGas);
    reduce(toParticles, sumOp<vector>());
    reduce(gasSum, sumOp<vector>());
    const scalar scale = mag(toParticles) + mag(gasSum);
    exchangeMismatch_ = scale > 0 ? mag(toParticles + gasSum)/scale : 0;
    stepDragValid_ = true;
}


bool Foam::aeolianCloud::gasStepDrag
(
    const label i, label& cell, vector& force
) const
{
    const label n = dim_ == 3 ? engine3_->nLocal() : engine2_->nLocal();
    if
    (
        !stepDragValid_ || betaEff_.size() != n
     || cellOf_.size() < n || i < 0 || i >= n
    )
    {
        return false;
    }
    const scalar dtGas = mesh_.time().deltaTValue();
    cell = cellOf_[i];
    const vector I =
        dim_ == 3
      ? toVector(engine3_->dragImpulse(int(i)))
      : toVector(engine2_->dragImpulse(int(i)));
    const vector du = Uc_[cell] - UcSeen_[cell];
    force = I/dtGas + betaEff_[i]*du;
    return true;
}


void Foam::aeolianCloud::removeSampler(aeolianSampler* s)
{
    DynamicList<aeolianSampler*> keep;
    for (aeolianSampler* t : samplers_) if (t != s) keep.append(t);
    samplers_ = keep;
}


Foam::tmp<Foam::volVectorField::Internal>
Foam::aeolianCloud::SUexplicit() const
{
    const scalar dt = mesh_.time().deltaTValue();
    tmp<volVectorField::Internal> t
    (
        new volVectorField::Internal
        (
            IOobject("SUexplicit", mesh_.time().timeName(), mesh_),
            mesh_,
            dimensionedVector(dimForce/dimVolume, Zero)
        )
    );
    t.ref().field() =
        (-UTrans_.field()/dt + UCoeff_.field()*UcSeen_)/mesh_.V().field();
    return t;
}


Foam::tmp<Foam::volScalarField::Internal>
Foam::aeolianCloud::SUimplicit() const
{
    tmp<volScalarField::Internal> t
    (
        new volScalarField::Internal
        (
            IOobject("SUimplicit", mesh_.time().timeName(), mesh_),
            mesh_,
            dimensionedScalar(dimMass/dimVolume/dimTime, Zero)
        )
    );
    t.ref().field() = UCoeff_.field()/mesh_.V().field();
    return t;
}


Foam::tmp<Foam::fvVectorMatrix>
Foam::aeolianCloud::SU(volVectorField& U) const
{
    // S = Su - Sp U  (force per volume on the gas)
    return SUexplicit() - fvm::Sp(SUimplicit(), U);
}


Foam::label Foam::aeolianCloud::nParticles() const
{
    const label n = dim_ == 3 ? engine3_->nLocal() : engine2_->nLocal();
    return returnReduce(n, sumOp<label>());
}


Foam::scalar Foam::aeolianCloud::demDeltaT() const
{
    return dim_ == 3 ? engine3_->settings().dt : engine2_->settings().dt;
}


Foam::aeolianGrains Foam::aeolianCloud::grains() const
{
    return dim_ == 3 ? aeolianGrains(engine3_()) : aeolianGrains(engine2_());
}


Foam::scalar Foam::aeolianCloud::bedSurface() const
{
    return dim_ == 3 ? bedSurfaceD<3>() : bedSurfaceD<2>();
}


template<int D>
Foam::scalar Foam::aeolianCloud::bedSurfaceD() const
{
    const engineD<D>& e = eng<D>();
    const label n = e.nLocal();
    const scalar pi = constant::mathematical::pi;
    const scalar dRef = dict_.subDict("particle").get<scalar>("d");
    const scalar h = 2*dRef;
    const scalar y0 = mesh_.bounds().min().y();
    const label nb = label(mesh_.bounds().span().y()/h) + 1;
    scalarField phi(nb, 0);
    for (label i = 0; i < n; ++i)
    {
        const scalar d = 2*e.radius(i);
        const label b = min(nb - 1, max(label(0), label((e.x(i)[1] - y0)/h)));
        phi[b] += pi*d*d*d/6;
    }
    reduce(phi, sumOp<scalarField>());
    phi /= width_*h*thickness_;
    const label bMax = findMax(phi);
    const scalar thr = 0.5*phi[bMax];
    for (label b = bMax + 1; thr > 0 && b < nb; ++b)
    {
        if (phi[b] < thr)
        {
            const scalar w = (phi[b - 1] - thr)/(phi[b - 1] - phi[b]);
            return y0 + (b - 0.5 + w)*h;
        }
    }
    return y0;
}


template<int D>
void Foam::aeolianCloud::writeLogLineD()
{
    const engineD<D>& e = eng<D>();
    const label nLocal = e.nLocal();

    const scalar dRef = dict_.subDict("particle").get<scalar>("d");
    const scalar surface = bedSurfaceD<D>();
    scalar Q = 0, vmax = 0, airborne = 0;
    // (and per size class, with several: species k < classes is class k)
    scalarList Qk(classes_.size() > 1 ? classes_.size() : 0, Zero);
    for (label i = 0; i < nLocal; ++i)
    {
        const scalar qi = e.mass(i)*e.v(i)[0];
        Q += qi;
        vmax = max(vmax, dem::mag(e.v(i)));
        if (e.x(i)[1] > surface + dRef) airborne += e.mass(i);
        const label k = e.speciesOf(int(i));
        if (k < Qk.size()) Qk[k] += qi;
    }
    // Global values
    if (Qk.size())
    {
        Pstream::listCombineGather(Qk, plusEqOp<scalar>());
        Pstream::listCombineScatter(Qk);
    }
    const label n = returnReduce(nLocal, sumOp<label>());
    reduce(Q, sumOp<scalar>());
    reduce(airborne, sumOp<scalar>());
    reduce(vmax, maxOp<scalar>());
    const scalar maxOverlap =
        returnReduce(e.stats().maxOverlapRatio, maxOp<scalar>());
    const label nFloor = returnReduce(nAlphaFloor_, sumOp<label>());
    const scalar area = width_*thickness_;
    const Time& t = mesh_.time();

    if (!logFile_.valid() && Pstream::master())
    {
        // (the case's postProcessing, also in parallel, named by the start
        // time like a functionObject's output)
        fileName dir
        (
            t.globalPath()/"postProcessing"/name()
           /t.timeName(t.startTime().value())
        );
        mkDir(dir);
        logFile_.reset(new OFstream(dir/"cloudLog.dat"));
        logFile_()
            << "# time[s] nParticles nLost airborneMass[kg/m2]"
            << " bedSurface[m] Q[kg/m/s] maxOverlapByD maxSpeed[m/s]"
            << " alphaMin nCellsAtAlphaFloor";
        forAll(Qk, k)
        {
            // (the size class's mass flux, d in micrometres)
            logFile_()
                << " Q_" << label(std::round(1e6*classes_[k].first()))
                << "um[kg/m/s]";
        }
        logFile_() << nl;
    }
    const scalar aMin = gMin(alphac_.primitiveField());
    if (logFile_.valid())
    {
        logFile_()
            << t.value() << ' ' << n << ' ' << nLost_ << ' '
            << airborne/area << ' ' << surface << ' ' << Q/area << ' '
            << maxOverlap << ' ' << vmax << ' ' << aMin
            << ' ' << nFloor;
        for (const scalar q : Qk) logFile_() << ' ' << q/area;
        logFile_() << nl;
    }

    Info<< "Cloud: n " << n << "  lost " << nLost_
        << "  airborne " << airborne/area << " kg/m2  bed " << surface
        << " m  Q " << Q/area << " kg/m/s  max overlap/d "
        << maxOverlap << "  max |v| " << vmax
        << " m/s  alpha min " << aMin;
    if (nFloor)
    {
        Info<< "  (" << nFloor << " cells at the floor " << alphaMin_
            << ")";
    }
    // Momentum exchange of the previous gas step: what the grains took
    // against what the gas gave, relative (round-off when consistent)
    Info<< nl << "Cloud exchange: momentum mismatch " << exchangeMismatch_;

    // Progress and estimated time to the end
    const scalar t0 = t.startTime().value(), t1 = t.endTime().value();
    const scalar frac = t1 > t0 ? (t.value() - t0)/(t1 - t0) : 1;
    const scalar elapsed = t.elapsedClockTime();
    const typename engineD<D>::Stats& st = e.stats();
    Info<< nl << "Cloud CPU: DEM " << cpuDEM_ << " s  coupling "
        << cpuCoupling_ << " s  progress " << 100*frac << " %  ETA "
        << (frac > 0 ? elapsed*(1 - frac)/frac : 0) << " s  list builds "
        << st.nRebuilds << " in " << st.nSteps << " DEM steps  pairs listed "
        << e.nPairCandidates() << " in contact " << st.nContacts
        << endl;
}


bool Foam::aeolianCloud::writeObject
(
    IOstream::streamFormat fmt,
    IOstream::versionNumber ver,
    IOstream::compressionType cmp,
    const bool valid
) const
{
    aeolianCloud& c = const_cast<aeolianCloud&>(*this);
    dim_ == 3 ? c.storeParcelsD<3>() : c.storeParcelsD<2>();
    return Cloud<aeolianParcel>::writeObject(fmt, ver, cmp, valid);
}


// * * * * * * * * * * * * Input and run-time checks * * * * * * * * * * * * //

void Foam::aeolianCloud::checkKeys
(
    const dictionary& dict,
    const wordList& allowed,
    bool (*alsoAllowed)(const word&)
)
{
    // Edit distance, for a "did you mean" hint
    auto distance = [](const word& a, const word& b)
    {
        labelList prev(b.size() + 1), cur(b.size() + 1);
        forAll(prev, j) prev[j] = j;
        for (label i = 1; i <= label(a.size()); ++i)
        {
            cur[0] = i;
            for (label j = 1; j <= label(b.size()); ++j)
            {
                const bool same =
                    std::tolower(a[i - 1]) == std::tolower(b[j - 1]);
                cur[j] = min(min(prev[j], cur[j - 1]) + 1, prev[j - 1] + !same);
            }
            prev = cur;
        }
        return prev[b.size()];
    };

    for (const word& key : dict.toc())
    {
        if (key == "FoamFile" || allowed.found(key)) continue;
        if (alsoAllowed && alsoAllowed(key)) continue;

        word hint;
        label best = 3;
        for (const word& a : allowed)
        {
            const label dist = distance(key, a);
            if (dist < best) { best = dist; hint = a; }
        }
        const std::string didYouMean =
            hint.size() ? " Did you mean '" + hint + "'?" : "";
        FatalIOErrorInFunction(dict)
            << "Unknown entry '" << key << "' in " << dict.name() << "."
            << didYouMean.c_str() << nl << "    Allowed entries here: " << flatOutput(allowed)
            << nl << "    (unknown entries are refused: a misspelt one would"
            << " otherwise be ignored and its default used)"
            << exit(FatalIOError);
    }
}


Foam::List<Foam::Pair<Foam::scalar>> Foam::aeolianCloud::grainClasses
(
    const dictionary& pd
)
{
    List<Pair<scalar>> cls;
    if (pd.found("sizes") && pd.found("logNormal"))
    {
        FatalIOErrorInFunction(pd)
            << "Give either 'sizes' or 'logNormal' in " << pd.name()
            << ", not both." << exit(FatalIOError);
    }
    if (pd.found("sizes"))
    {
        cls = pd.get<List<Pair<scalar>>>("sizes");
        if (cls.empty())
        {
            FatalIOErrorInFunction(pd)
                << "Entry 'sizes' in " << pd.name() << " is empty: give"
                << " (diameter massFraction) pairs, e.g. ((0.25e-3 0.3)"
                << " (0.33e-3 0.7))." << exit(FatalIOError);
        }
        scalar sum = 0;
        for (const Pair<scalar>& c : cls)
        {
            if (!(c.first() > 0) || !std::isfinite(c.first()) || !(c.second() > 0))
            {
                FatalIOErrorInFunction(pd)
                    << "Entry 'sizes' in " << pd.name() << " has the class ("
                    << c.first() << " " << c.second() << "): each diameter [m]"
                    << " and mass fraction must be positive." << exit(FatalIOError);
            }
            sum += c.second();
        }
        if (mag(sum - 1) > 1e-6)
        {
            FatalIOErrorInFunction(pd)
                << "The mass fractions of 'sizes' in " << pd.name() << " sum to "
                << sum << ", not 1." << exit(FatalIOError);
        }
    }
    else if (pd.found("logNormal"))
    {
        const dictionary& ld = pd.subDict("logNormal");
        checkKeys(ld, wordList({"median", "sigmaG", "min", "max", "nClasses"}));
        const scalar med = ld.get<scalar>("median");
        const scalar sg = ld.get<scalar>("sigmaG");
        const scalar lo = ld.get<scalar>("min"), hi = ld.get<scalar>("max");
        const label n = ld.get<label>("nClasses");
        if
        (
            !(med > 0) || !(sg > 1) || !(lo > 0) || !(hi > lo) || n < 1
         || !std::isfinite(hi) || !std::isfinite(sg)
        )
        {
            FatalIOErrorInFunction(ld)
                << "logNormal of " << pd.name() << " needs median > 0 [m],"
                << " sigmaG > 1 (geometric standard deviation), 0 < min <"
                << " max [m] (the clipped range) and nClasses >= 1; they are "
                << med << ", " << sg << ", " << lo << ", " << hi << ", " << n
                << "." << exit(FatalIOError);
        }
        // Classes at the centres of n equal intervals of ln d over
        // [min, max], each with the mass of the log-normal over its
        // interval (normalised over the clipped range)
        cls.setSize(n);
        const scalar a = std::log(lo), b = std::log(hi), s = std::log(sg);
        auto cdf = [&](const scalar x)
        {
            return 0.5*std::erfc(-(x - std::log(med))/(s*std::sqrt(2.0)));
        };
        scalar sum = 0;
        for (label k = 0; k < n; ++k)
        {
            const scalar x0 = a + (b - a)*k/n, x1 = a + (b - a)*(k + 1)/n;
            cls[k] = Pair<scalar>(std::exp(0.5*(x0 + x1)), cdf(x1) - cdf(x0));
            sum += cls[k].second();
        }
        if (!(sum > 0))
        {
            FatalIOErrorInFunction(ld)
                << "logNormal of " << pd.name() << ": the range [" << lo
                << ", " << hi << "] holds no mass of the distribution"
                << " (median " << med << ")." << exit(FatalIOError);
        }
        for (Pair<scalar>& c : cls) c.second() /= sum;
    }
    else
    {
        cls.setSize(1, Pair<scalar>(pd.get<scalar>("d"), 1));
    }
    return cls;
}


void Foam::aeolianCloud::checkSettingsKeys() const
{
    const dictionary& d = dict_;

    // Every entry the cloud (and aeolianBedInit) reads: extend these lists
    // together with the code that reads a new entry
    aeolianContactModel::refuseFormerForm(d);
    checkKeys
    (
        d,
        wordList
        ({
            "nSubSteps", "sortInterval", "minStepsPerContact", "alphaMin", "skin",
            "maxSkin", "skinSteps", "skinFrame",
            "dragTolerance", "overlapWarn", "overlapAbort", "maxLost",
            "alphaFloorWarn", "particle", "contactModel", "walls",
            "reflectors", "drag", "bedInit", "startEmpty", "voidFraction",
            "spreadCoeffs", "tangentialScheme"
        }),
        // (every contact model's Coeffs: a case may keep another's to
        // switch to; 'contact' is refused with the new form by the model)
        &aeolianContactModel::isCoeffsEntry
    );

    auto sub = [&](const word& name, const wordList& allowed)
    {
        const dictionary* sd = d.findDict(name);
        if (sd) checkKeys(*sd, allowed);
    };
    sub("particle", wordList({"d", "rho", "sizes", "logNormal"}));
    sub("drag", wordList({"type"}));
    sub
    (
        "bedInit",
        wordList
        ({
            "nParticles", "spacing", "firstRow", "jitter", "seed",
            "settleTime", "initialWind", "fixedLayer", "fixedRows"
        })
    );
    if (d.findDict("bedInit"))
    {
        const dictionary* wd = d.subDict("bedInit").findDict("initialWind");
        if (wd) checkKeys(*wd, wordList({"uStar", "z0", "kappa", "Cmu"}));
    }
}


void Foam::aeolianCloud::checkDamping() const
{
    dim_ == 3 ? checkDampingD<3>() : checkDampingD<2>();
}


template<int D>
void Foam::aeolianCloud::checkDampingD() const
{
    const engineD<D>& e = eng<D>();
    if (e.species().empty()) return;

    // The lightest species gives the most damped contacts
    scalar m = GREAT;
    for (const auto& sp : e.species()) m = min(m, scalar(sp.mass()));

    contactModel_->check(m, !e.walls().empty());
}


void Foam::aeolianCloud::checkRunGuards()
{
    const Time& t = mesh_.time();
    if (maxLost_ >= 0 && nLost_ > maxLost_)
    {
        FatalErrorInFunction
            << nLost_ << " particles have left the mesh by time "
            << t.timeName() << " s, more than maxLost = " << maxLost_
            << " (" << dict_.name() << "). Likely causes: grains passing"
            << " through a wall (impacts too fast for the contact stiffness:"
            << " see max overlap/d in the log), a boundary patch missing from"
            << " 'walls' or 'reflectors', or an open boundary. Raise maxLost"
            << " to allow losses (-1: no limit)." << exit(FatalError);
    }

    // alpha_f at its floor: counted once per change of the count
    if (nAlphaFloor_ == guard_.alphaFloorChecked) return;
    guard_.alphaFloorChecked = nAlphaFloor_;
    if (nAlphaFloor_ <= 3*guard_.alphaFloorReported/2) return;

    label nOccupied = 0;
    for (const scalar a : alphac_.primitiveField())
    {
        if (a < 1) ++nOccupied;
    }
    if (nAlphaFloor_ >= max(scalar(1), alphaFloorWarn_*nOccupied))
    {
        guard_.alphaFloorReported = nAlphaFloor_;
        WarningInFunction
            << "At time " << t.timeName() << " s the fluid fraction alpha_f"
            << " is at its floor alphaMin = " << alphaMin_ << " in "
            << nAlphaFloor_ << " of the " << nOccupied << " cells holding"
            << " grains (warning above alphaFloorWarn = " << alphaFloorWarn_
            << " of them; reported again if the count grows by half). There"
            << " the grains are packed denser than 1 - alphaMin, and drag and"
            << " gas see alphaMin instead. Likely causes: a compacted bed or"
            << " overlapping grains (see max overlap/d), alphaMin set above"
            << " the bed's fluid fraction (~0.4), or gas cells smaller than a"
            << " few grain diameters." << endl;
    }
}


void Foam::aeolianCloud::GuardReporter::warning(const std::string& msg)
{
    WarningInFunction
        << "DEM at time " << cloud.mesh_.time().timeName() << " s: "
        << msg.c_str() << endl;
}


void Foam::aeolianCloud::GuardReporter::error(const std::string& msg)
{
    FatalErrorInFunction
        << "DEM at time " << cloud.mesh_.time().timeName() << " s: "
        << msg.c_str() << nl << "    (run-time guard of the DEM engine;"
        << " overlap thresholds: overlapWarn, overlapAbort in "
        << cloud.dict_.name() << ")" << exit(FatalError);
}


void Foam::aeolianCloud::GuardReporter::afterStep()
{
    cloud.checkRunGuards();
}
