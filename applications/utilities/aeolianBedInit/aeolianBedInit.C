/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Application
    aeolianBedInit

Description
    Creates the initial sand bed: N grains on a loose lattice above the
    bottom wall, settled under gravity with the wind off (DEM alone), and
    written as the cloud of the start time. In 2D the lattice's rows run
    along x on the slab's mid-plane; in 3D each row is a layer of sites in
    x and z (the span), filled along x first.

    With -glueBottomRow the start time's bed instead gets its bottom row
    glued where it lies; with -windOnly it keeps its bed and gets the
    initial wind below over its bed surface (the two may be combined).

    Reads the sub-dictionary 'bedInit' of constant/cloudProperties:
        bedInit
        {
            nParticles  7000;    // grains
            spacing     1.2;     // lattice spacing / d
            firstRow    0.5e-3;  // gap below the lowest row [m]
            jitter      0.05;    // random x (and z in 3D) offset / d
            seed        1;
            settleTime  0.1;     // [s]

            // Optional: the bed's bottom. none (the default): the grains
            // lie on the soft-sphere wall. regular: a row of glued grains
            // on the wall, touching (evenly spread over the width), of the
            // bed's own sizes; random: the same at random gaps (their sum
            // a fifth of the width). In 3D such rows along x lie side by
            // side across the span, a largest diameter or a little more
            // apart. The loose lattice starts above the layer's top.
            // Glued grains never move; their contacts with the others are
            // those of a body of infinite mass.
            fixedLayer  none;
            // Optional, with fixedLayer regular or random: the layer's
            // rows one above the other (default 1). Regular rows nest in
            // the hollows of the row below (every second row shifted by
            // half a spacing); random rows lie a largest diameter apart.
            // No more rows than the moving bed fills above them.
            fixedRows   1;

            // Optional: start the wind from the log law above the settled
            // bed surface y_s instead of from rest (the gas needs ~20 s to
            // develop from rest). Above y_s: U = uStar/kappa ln((y-y_s+z0)/z0),
            // k = uStar^2/sqrt(Cmu), epsilon = uStar^3/(kappa (y-y_s+z0)),
            // nut = kappa uStar (y-y_s+z0); below: U = 0.
            initialWind
            {
                // u* [m/s]; default: the square root of the kinematic
                // shear stress of U's fixedShearStress patch (the top)
                uStar   3.5;
                z0      1.1e-5;  // [m], default d/30
            }
        }

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "aeolianCloud.H"
#include "aeolianWind.H"
#include "Random.H"

//- Boundary values from the adjacent cells (uncoupled patches)
template<class FieldType>
static void patchValues(FieldType& fld)
{
    auto& bf = fld.boundaryFieldRef();
    forAll(bf, patchi)
    {
        if (!bf[patchi].coupled())
        {
            bf[patchi] == bf[patchi].patchInternalField();
        }
    }
}


//- bedInit's initialWind: the log law of the top's shear stress above a bed
//  surface. Its entries are read and checked at construction, before
//  anything is written
class logLawWind
{
    const fvMesh& mesh_;
    const word phase_;
    autoPtr<volVectorField> U_;
    scalar uStar_, z0_, kappa_, Cmu_;

    IOobject io(const word& name) const
    {
        return IOobject
        (
            IOobject::groupName(name, phase_), mesh_.time().timeName(), mesh_,
            IOobject::MUST_READ, IOobject::NO_WRITE
        );
    }

public:

    logLawWind
    (
        const fvMesh& mesh, const word& phase, const dictionary& wd,
        const scalar d
    )
    :
        mesh_(mesh),
        phase_(phase),
        U_(new volVectorField(io("U"), mesh)),
        uStar_(0),
        z0_(wd.getOrDefault<scalar>("z0", d/30)),
        kappa_(wd.getOrDefault<scalar>("kappa", 0.41)),
        Cmu_(wd.getOrDefault<scalar>("Cmu", 0.09))
    {
        // The wind's one parameter: the top's shear stress u*^2 (0/U),
        // unless uStar is given (then the two must agree)
        const scalar tauTop = aeolianTopShear(U_());
        if (wd.found("uStar"))
        {
            uStar_ = wd.get<scalar>("uStar");
            if
            (
                tauTop >= 0 && std::isfinite(uStar_)
             && mag(sqr(uStar_) - tauTop) > 1e-9*max(sqr(uStar_), tauTop)
            )
            {
                FatalIOErrorInFunction(wd)
                    << "Entry 'uStar' " << uStar_ << " m/s of " << wd.name()
                    << " disagrees with the shear stress " << tauTop
                    << " m2/s2 (u* = " << std::sqrt(tauTop) << " m/s) that "
                    << U_().objectPath() << " prescribes at its"
                    << " fixedShearStress patch: the initial wind would not"
                    << " be the one the run drives. Remove uStar (it then"
                    << " follows the patch) or make the two agree."
                    << exit(FatalIOError);
            }
        }
        else if (tauTop >= 0)
        {
            uStar_ = std::sqrt(tauTop);
        }
        else
        {
            FatalIOErrorInFunction(wd)
                << "initialWind of " << wd.name() << " needs 'uStar' [m/s]:"
                << " no patch of " << U_().objectPath() << " is"
                << " fixedShearStress to take it from." << exit(FatalIOError);
        }
        auto check = [&](const char* key, scalar v, bool ok, const char* range)
        {
            if (ok && std::isfinite(v)) return;
            FatalIOErrorInFunction(wd)
                << "Entry '" << key << "' in " << wd.name() << " is " << v
                << "; it must be " << range << "." << exit(FatalIOError);
        };
        check("uStar", uStar_, uStar_ >= 0, "zero or positive [m/s]");
        check("z0", z0_, z0_ > 0, "positive [m] (default d/30)");
        check("kappa", kappa_, kappa_ > 0, "positive (von Karman, default 0.41)");
        check("Cmu", Cmu_, Cmu_ > 0, "positive (k-epsilon, default 0.09)");
    }

    //- Write U, k, epsilon and nut of the log law above the bed surface ys
    void write(const scalar ys)
    {
        volVectorField& U = U_();
        volScalarField k(io("k"), mesh_);
        volScalarField epsilon(io("epsilon"), mesh_);
        volScalarField nut(io("nut"), mesh_);

        const vectorField& C = mesh_.C().primitiveField();
        forAll(C, celli)
        {
            const scalar eta = max(C[celli].y() - ys, 0.0) + z0_;
            U[celli] = vector
            (
                C[celli].y() > ys ? uStar_/kappa_*std::log(eta/z0_) : 0, 0, 0
            );
            k[celli] = sqr(uStar_)/std::sqrt(Cmu_);
            epsilon[celli] = pow3(uStar_)/(kappa_*eta);
            nut[celli] = kappa_*uStar_*eta;
        }
        // The boundary conditions need the turbulence model (the solver
        // evaluates them); their stored values are set from the adjacent
        // cells, so that e.g. fixedShearStress starts from the right nu_t
        patchValues(U); patchValues(k); patchValues(epsilon); patchValues(nut);
        U.write(); k.write(); epsilon.write(); nut.write();
        Info<< "Initial wind: log law with u* " << uStar_ << " m/s, z0 " << z0_
            << " m above y_s = " << ys << " m" << nl << endl;
    }
};


int main(int argc, char *argv[])
{
    argList::addNote("Create and settle the initial sand bed");
    argList::addOption
    (
        "cloudName", "name",
        "The cloud's name (default: cloud): its settings in"
        " constant/<name>Properties, its grains in <time>/lagrangian/<name>"
    );
    argList::addBoolOption
    (
        "glueBottomRow",
        "Glue the bottom row of the start time's bed instead of making a"
        " bed: the grains whose centres lie within a largest diameter of"
        " the bottom become fixed (at rest), the start time is rewritten"
    );
    argList::addBoolOption
    (
        "windOnly",
        "Keep the start time's bed and set bedInit's initialWind (the log"
        " law of the top's shear stress) over its bed surface: a new wind"
        " over a developed bed (with -glueBottomRow: after the glueing)"
    );
    #include "setRootCase.H"
    #include "createTime.H"
    #include "createMesh.H"

    IOdictionary transport
    (
        IOobject("transportProperties", runTime.constant(), mesh,
            IOobject::MUST_READ)
    );
    const word phase(transport.get<word>("continuousPhase"));
    const dimensionedScalar rhoc
    (
        "rho", dimDensity, transport.get<scalar>(IOobject::groupName("rho", phase))
    );
    const dimensionedScalar nuc("nu", dimViscosity, transport.get<scalar>("nu"));

    // The gas is at rest while the bed settles
    volVectorField Uc
    (
        IOobject(IOobject::groupName("Usettle", phase), runTime.timeName(),
            mesh, IOobject::NO_READ, IOobject::NO_WRITE),
        mesh,
        dimensionedVector(dimVelocity, Zero)
    );

    uniformDimensionedVectorField g
    (
        IOobject("g", runTime.constant(), mesh, IOobject::MUST_READ)
    );

    if (args.found("glueBottomRow") || args.found("windOnly"))
    {
        // The start time's bed as it is: a rough fixed bottom of the bed's
        // own grains glued where they lie, and/or a new wind over it
        aeolianCloud bed
        (
            args.getOrDefault<word>("cloudName", "cloud"),
            Uc, rhoc, rhoc*nuc, dimensionedVector(g), true
        );
        autoPtr<logLawWind> wind;
        if (args.found("windOnly"))
        {
            const dictionary& bd = bed.dict().subDict("bedInit");
            const dictionary* wdPtr = bd.findDict("initialWind");
            if (!wdPtr)
            {
                FatalIOErrorInFunction(bd)
                    << "aeolianBedInit -windOnly sets the wind of the"
                    << " sub-dictionary 'initialWind' of " << bd.name()
                    << ", which it lacks. Add 'initialWind { }' (u* then"
                    << " follows the top's fixedShearStress)."
                    << exit(FatalIOError);
            }
            wind.reset
            (
                new logLawWind
                (
                    mesh, phase, *wdPtr,
                    bed.dict().subDict("particle").get<scalar>("d")
                )
            );
        }
        if (args.found("glueBottomRow"))
        {
            scalar dMax = 0;
            for (const Pair<scalar>& c : bed.classes()) dMax = max(dMax, c.first());
            const scalar y0 = mesh.bounds().min().y();
            label n = 0, nBefore = 0;
            for (aeolianParcel& p : bed)
            {
                nBefore += p.fixed();
                if (!p.fixed() && p.position().y() - y0 < dMax)
                {
                    p.setFixed(true);
                    p.setState(Zero, Zero, Zero, Zero);
                    ++n;
                }
            }
            reduce(n, sumOp<label>());
            reduce(nBefore, sumOp<label>());
            bed.reload();
            bed.write();
            Info<< "Glued " << n << " grains (centres below " << y0 + dMax
                << " m) of time " << runTime.timeName() << " to the bottom";
            if (nBefore) Info<< " (" << nBefore << " were glued already)";
            Info<< nl << endl;
        }
        if (wind)
        {
            bed.reload();
            wind->write(bed.bedSurface());
        }
        Info<< "End\n" << endl;
        return 0;
    }

    // A new bed replaces the start time's cloud: its files are removed
    // first (they may be of another mesh, and fields such as the contact
    // histories or 'fixed' of another bed would outlive it)
    const word cloudName(args.getOrDefault<word>("cloudName", "cloud"));
    {
        const fileName old(runTime.timePath()/cloud::prefix/cloudName);
        bool found = isDir(old);
        reduce(found, orOp<bool>());
        if (found)
        {
            Info<< "Replacing the cloud of time " << runTime.timeName()
                << " (" << cloud::prefix/cloudName << ") with a new bed"
                << nl << endl;
            rmDir(old);
        }
    }
    aeolianCloud cloud
    (
        cloudName, Uc, rhoc, rhoc*nuc, dimensionedVector(g), false
    );

    const dictionary& bd = cloud.dict().subDict("bedInit");
    const dictionary& pd = cloud.dict().subDict("particle");
    const scalar d = pd.get<scalar>("d");
    const scalar rho = pd.get<scalar>("rho");
    const label N = bd.get<label>("nParticles");
    const scalar spacing = bd.getOrDefault<scalar>("spacing", 1.2);
    const scalar firstRow = bd.getOrDefault<scalar>("firstRow", 0.5e-3);
    const scalar jitter = bd.getOrDefault<scalar>("jitter", 0.05);
    const scalar settleTime = bd.get<scalar>("settleTime");
    Random rnd(bd.getOrDefault<label>("seed", 1));

    if (N < 0 || !(spacing >= 1) || !std::isfinite(spacing) || !(settleTime >= 0))
    {
        FatalIOErrorInFunction(bd)
            << "bedInit needs nParticles >= 0, spacing >= 1 (in diameters)"
            << " and settleTime >= 0; they are " << N << ", " << spacing
            << " and " << settleTime << "." << exit(FatalIOError);
    }
    // Neighbours in a row are spacing*d apart: a larger random offset than
    // half the gap could make them overlap at the start
    const scalar jitterMax = 0.5*(spacing - 1);
    if (!(jitter >= 0) || jitter > jitterMax*(1 + 1e-12))
    {
        FatalIOErrorInFunction(bd)
            << "Entry 'jitter' in " << bd.name() << " (the random x offset of"
            << " a lattice grain, in diameters) is " << jitter << "; it must"
            << " lie in [0, (spacing - 1)/2] = [0, " << jitterMax << "], so"
            << " that neighbours in a row cannot overlap. Reduce jitter or"
            << " raise spacing." << exit(FatalIOError);
    }
    if (!std::isfinite(firstRow))
    {
        FatalIOErrorInFunction(bd)
            << "Entry 'firstRow' in " << bd.name() << " must be a finite"
            << " height [m]; it is " << firstRow << "." << exit(FatalIOError);
    }

    // The initial wind's entries, checked before anything is written
    autoPtr<logLawWind> wind;
    if (const dictionary* wdPtr = bd.findDict("initialWind"))
    {
        wind.reset(new logLawWind(mesh, phase, *wdPtr, d));
    }

    // The size classes: counts from the mass fractions (number fraction
    // f_k/d_k^3), in a random order; the lattice spaced by the largest
    const List<Pair<scalar>>& cls = cloud.classes();
    scalar dMax = 0;
    for (const Pair<scalar>& c : cls) dMax = max(dMax, c.first());
    labelList classOf(max(N, label(0)), Zero);
    if (cls.size() > 1)
    {
        scalarField nf(cls.size());
        forAll(cls, k) nf[k] = cls[k].second()/pow3(cls[k].first());
        nf /= sum(nf);
        label given = 0;
        labelList count(cls.size());
        forAll(cls, k)
        {
            count[k] = label(std::floor(nf[k]*N));
            given += count[k];
        }
        // (the rest to the largest remainders)
        while (given < N)
        {
            label best = 0;
            scalar rem = -1;
            forAll(cls, k)
            {
                const scalar r = nf[k]*N - count[k];
                if (r > rem) { rem = r; best = k; }
            }
            ++count[best];
            ++given;
        }
        label i = 0;
        forAll(cls, k)
        {
            for (label j = 0; j < count[k]; ++j) classOf[i++] = k;
        }
        for (label j = N - 1; j > 0; --j)
        {
            const label r = rnd.position<label>(0, j);
            Swap(classOf[j], classOf[r]);
        }
    }

    const boundBox& bb = mesh.bounds();
    const bool threeD = cloud.dim() == 3;
    const scalar Lx = bb.span().x();
    const scalar Lz = bb.span().z();
    const label perX = max(label(1), label(Lx/(spacing*dMax)));
    const label perZ = threeD ? max(label(1), label(Lz/(spacing*dMax))) : 1;
    const label perRow = perX*perZ;
    const scalar dx = Lx/perX;
    const scalar dz = Lz/perZ;
    const scalar zMid = 0.5*(bb.min().z() + bb.max().z());
    // (3D: the rows of the fixed layer across the span)
    const label nFixedRows = threeD ? max(label(1), label(Lz/dMax)) : 1;

    // The fixed layer: fixedRows rows of glued grains on the wall
    const word& layer = cloud.fixedLayer();
    const label fixedRows = bd.getOrDefault<label>("fixedRows", 1);
    if (bd.found("fixedRows") && layer == "none")
    {
        FatalIOErrorInFunction(bd)
            << "Entry 'fixedRows' in " << bd.name() << " is the thickness of"
            << " the fixed layer, but 'fixedLayer' is none (the wall alone)."
            << " Remove fixedRows or choose fixedLayer regular or random."
            << exit(FatalIOError);
    }
    // (the moving bed's full rows of perRow lattice sites)
    const label movingRows = N/perRow;
    if (layer != "none" && (fixedRows < 1 || movingRows < fixedRows))
    {
        FatalIOErrorInFunction(bd)
            << "Entry 'fixedRows' " << fixedRows << " in " << bd.name()
            << " (rows of glued grains, fixedLayer " << layer << "): it must"
            << " be at least 1, and the fixed layer no thicker than the bed"
            << " above it, whose nParticles " << N << " grains fill "
            << movingRows << " full rows of " << perRow
            << (movingRows < 1 ? " (less than one row)" : "")
            << ". Fewer fixed rows, more grains, or fixedLayer none."
            << exit(FatalIOError);
    }
    DynamicList<scalar> fixedX, fixedY, fixedZ, fixedD;
    scalar layerTop = 0;
    if (layer != "none")
    {
        // Sizes by the number fractions of the classes, until they fill
        // the width (regular) or four fifths of it (random)
        scalarField nf(cls.size());
        forAll(cls, k) nf[k] = cls[k].second()/pow3(cls[k].first());
        nf /= sum(nf);
        const scalar fill = layer == "regular" ? 1.0 : 0.8;
        // Vertically: level 0 lies on the wall; a regular level nests in
        // the hollows of the one below (shifted by half the first row's
        // mean spacing s, its centres sqrt(dMax^2 - s^2/4) higher); a
        // random level lies a largest diameter higher
        scalar rise = dMax;
        for (label level = 0; level < fixedRows; ++level)
        {
            for (label row = 0; row < nFixedRows; ++row)
            {
                DynamicList<scalar> rowD;
                scalar width = 0;
                while (true)
                {
                    scalar u = rnd.sample01<scalar>();
                    label k = 0;
                    while (k < cls.size() - 1 && u > nf[k]) { u -= nf[k]; ++k; }
                    const scalar dk = cls[k].first();
                    if (width + dk > fill*Lx) break;
                    rowD.append(dk);
                    width += dk;
                }
                // The gaps: equal (regular) or random (random), summing to
                // the rest of the width (the last gap wraps to the first)
                const label M = rowD.size();
                scalarField gap(M, 1.0);
                if (layer == "random")
                {
                    forAll(gap, k) gap[k] = rnd.sample01<scalar>();
                }
                gap *= (Lx - width)/max(sum(gap), VSMALL);
                if (level == 0 && row == 0 && layer == "regular")
                {
                    const scalar sp = Lx/max(M, label(1));
                    rise = std::sqrt(max(sqr(dMax) - 0.25*sqr(sp), 0.0));
                }
                const scalar shift =
                    layer == "regular" && level % 2
                  ? 0.5*Lx/max(M, label(1)) : 0;
                scalar xk = bb.min().x() + shift;
                forAll(rowD, k)
                {
                    scalar xc = xk + 0.5*rowD[k];
                    if (xc >= bb.max().x()) xc -= Lx;
                    fixedX.append(xc);
                    // (on the wall: the centre a radius above it, by a
                    // hair; above it the levels' centres rise by 'rise')
                    fixedY.append
                    (
                        bb.min().y()
                      + (
                            level == 0
                          ? 0.5*rowD[k]
                          : 0.5*dMax + level*rise
                        )*(1 + 1e-9)
                    );
                    fixedZ.append
                    (
                        threeD ? bb.min().z() + (row + 0.5)*Lz/nFixedRows : zMid
                    );
                    fixedD.append(rowD[k]);
                    xk += rowD[k] + gap[k];
                }
            }
        }
        layerTop = dMax + (fixedRows - 1)*rise;
    }
    const scalar lift = layer != "none" ? layerTop : 0;

    for (label i = 0; i < N; ++i)
    {
        const label row = i/perRow, col = i % perX, colZ = (i % perRow)/perX;
        const scalar xi =
            bb.min().x() + (col + 0.5)*dx
          + jitter*dMax*(2*rnd.sample01<scalar>() - 1);
        const scalar zi =
            threeD
          ? bb.min().z() + (colZ + 0.5)*dz
          + jitter*dMax*(2*rnd.sample01<scalar>() - 1)
          : zMid;
        const point x
        (
            xi,
            bb.min().y() + lift + firstRow + 0.5*dMax + row*spacing*dMax,
            zi
        );
        const label celli = mesh.findCell(x);
        if (celli < 0)
        {
            FatalIOErrorInFunction(bd)
                << "Lattice point " << x << " of grain " << i + 1
                << " lies outside the mesh: fewer grains or a taller mesh."
                << exit(FatalIOError);
        }
        cloud.addParticle
        (
            new aeolianParcel(mesh, x, celli, cls[classOf[i]].first(), rho, i + 1)
        );
    }
    forAll(fixedX, k)
    {
        const point x(fixedX[k], fixedY[k], fixedZ[k]);
        const label celli = mesh.findCell(x);
        aeolianParcel* p =
            new aeolianParcel(mesh, x, celli, fixedD[k], rho, N + k + 1);
        p->setFixed(true);
        cloud.addParticle(p);
    }
    Info<< "Created " << N << " grains in " << (N + perRow - 1)/perRow
        << " rows of " << perRow;
    if (threeD) Info<< " (" << perX << " in x by " << perZ << " in z)";
    if (fixedX.size())
    {
        Info<< ", above a fixed layer (" << layer << ") of " << fixedX.size()
            << " glued grains in " << fixedRows << " row(s), its top "
            << layerTop << " m above the bottom";
    }
    Info<< nl << endl;

    cloud.reload();
    cloud.settle(settleTime);
    cloud.write();

    const scalar ys = cloud.bedSurface();
    Info<< "Bed surface after settling: " << ys << " m" << nl << endl;

    if (wind)
    {
        wind->write(ys);
    }

    Info<< "End\n" << endl;
    return 0;
}
