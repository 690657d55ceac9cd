/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Description
    Gas fields, transport and turbulence models, and the particle cloud.
    Gas field names carry the phase name (continuousPhase in
    constant/transportProperties, "air" in the tutorial): U.air, phi.air,
    alpha.air, k.air, ...; the pressure p is kinematic (p/rho).
\*---------------------------------------------------------------------------*/

// (post-processing with -time selecting no saved time falls back on
// 'constant', where no field is)
if (runTime.timeName() == runTime.constant())
{
    FatalErrorInFunction
        << "No saved time of " << runTime.path() << " is selected (the"
        << " time options select none, e.g. -time '1:' beyond the last"
        << " time): see foamListTimes for the times there are."
        << exit(FatalError);
}

#include "readGravitationalAcceleration.H"

const word continuousPhaseName
(
    IOdictionary
    (
        IOobject
        (
            "transportProperties",
            runTime.constant(),
            mesh,
            IOobject::MUST_READ,
            IOobject::NO_WRITE,
            false
        )
    ).get<word>("continuousPhase")
);

Info<< "Reading field " << IOobject::groupName("U", continuousPhaseName)
    << nl << endl;
volVectorField Uc
(
    IOobject
    (
        IOobject::groupName("U", continuousPhaseName),
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);

Info<< "Reading field p\n" << endl;
volScalarField p
(
    IOobject
    (
        "p",
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);

// Face flux of the gas velocity U (the gas volume flux is alphacf*phic)
surfaceScalarField phic
(
    IOobject
    (
        IOobject::groupName("phi", continuousPhaseName),
        runTime.timeName(),
        mesh,
        IOobject::READ_IF_PRESENT,
        IOobject::AUTO_WRITE
    ),
    fvc::flux(Uc)
);

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, pimple.dict(), pRefCell, pRefValue);
mesh.setFluxRequired(p.name());

Info<< "Reading transport properties\n" << endl;
singlePhaseTransportModel continuousPhaseTransport(Uc, phic);

// Uniform gas density and viscosity (the cloud's drag needs both)
const dimensionedScalar rhocValue
(
    IOobject::groupName("rho", continuousPhaseName),
    dimDensity,
    continuousPhaseTransport
);

const dimensionedScalar mucValue
(
    IOobject::groupName("mu", continuousPhaseName),
    rhocValue
   *dimensionedScalar("nu", dimViscosity, continuousPhaseTransport)
);

Info<< "Constructing the particle cloud\n" << endl;
aeolianCloud cloud
(
    args.getOrDefault<word>("cloudName", "cloud"),
    Uc, rhocValue, mucValue, g
);

// Fluid fraction alpha_f, from the particles (1 without particles)
volScalarField alphac
(
    IOobject
    (
        IOobject::groupName("alpha", continuousPhaseName),
        runTime.timeName(),
        mesh,
        IOobject::NO_READ,
        IOobject::AUTO_WRITE
    ),
    cloud.alphac()
);
alphac.correctBoundaryConditions();

surfaceScalarField alphacf("alphacf", fvc::interpolate(alphac));

surfaceScalarField alphaPhic
(
    IOobject::groupName("alphaPhi", continuousPhaseName),
    alphacf*phic
);

// Explicit part of the particle momentum source per volume [N/m^3]
volVectorField cloudVolSUSu
(
    IOobject
    (
        "cloudVolSUSu",
        runTime.timeName(),
        mesh
    ),
    mesh,
    dimensionedVector(dimForce/dimVolume, Zero),
    zeroGradientFvPatchVectorField::typeName
);

Info<< "Creating turbulence model\n" << endl;
autoPtr<PhaseIncompressibleTurbulenceModel<singlePhaseTransportModel>>
continuousPhaseTurbulence
(
    PhaseIncompressibleTurbulenceModel<singlePhaseTransportModel>::New
    (
        alphac,
        Uc,
        alphaPhic,
        phic,
        continuousPhaseTransport
    )
);

// fvc::reconstruct with the mesh's tensors computed once (static mesh)
const faceFluxReconstruct reconstructFlux(mesh);
