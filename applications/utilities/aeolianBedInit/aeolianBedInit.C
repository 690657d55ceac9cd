/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Application
    aeolianBedInit

Description
    Creates the initial sand bed: N grains on a loose lattice above the
    bottom wall, settled under gravity with the wind off (DEM alone), and
    written as the cloud of the start time.

    Reads the sub-dictionary 'bedInit' of constant/cloudProperties:
        bedInit
        {
            nParticles  7000;    // grains
            spacing     1.2;     // lattice spacing / d
            firstRow    0.5e-3;  // gap below the lowest row [m]
            jitter      0.05;    // random x offset / d
            seed        1;
            settleTime  0.1;     // [s]
        }

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "aeolianCloud.H"
#include "Random.H"

int main(int argc, char *argv[])
{
    argList::addNote("Create and settle the initial sand bed");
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

    aeolianCloud cloud
    (
        "cloud", Uc, rhoc, rhoc*nuc, dimensionedVector(g), false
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

    if (N < 0 || !(spacing >= 1) || !(settleTime >= 0))
    {
        FatalIOErrorInFunction(bd)
            << "bedInit needs nParticles >= 0, spacing >= 1 (in diameters)"
            << " and settleTime >= 0." << exit(FatalIOError);
    }

    const boundBox& bb = mesh.bounds();
    const scalar Lx = bb.span().x();
    const label perRow = max(label(1), label(Lx/(spacing*d)));
    const scalar dx = Lx/perRow;
    const scalar zMid = 0.5*(bb.min().z() + bb.max().z());

    for (label i = 0; i < N; ++i)
    {
        const label row = i/perRow, col = i % perRow;
        const point x
        (
            bb.min().x() + (col + 0.5)*dx + jitter*d*(2*rnd.sample01<scalar>() - 1),
            bb.min().y() + firstRow + 0.5*d + row*spacing*d,
            zMid
        );
        const label celli = mesh.findCell(x);
        if (celli < 0)
        {
            FatalIOErrorInFunction(bd)
                << "Lattice point " << x << " of grain " << i + 1
                << " lies outside the mesh: fewer grains or a taller mesh."
                << exit(FatalIOError);
        }
        cloud.addParticle(new aeolianParcel(mesh, x, celli, d, rho, i + 1));
    }
    Info<< "Created " << N << " grains in " << (N + perRow - 1)/perRow
        << " rows of " << perRow << nl << endl;

    cloud.reload();
    cloud.settle(settleTime);
    cloud.write();

    Info<< "End\n" << endl;
    return 0;
}
