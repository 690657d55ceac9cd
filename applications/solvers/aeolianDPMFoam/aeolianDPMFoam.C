/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Application
    aeolianDPMFoam

Description
    Transient solver for the volume-averaged incompressible gas (fluid
    fraction alpha_f, phase-incompressible RAS/LES turbulence, gravity)
    two-way coupled to a soft-sphere DEM cloud (aeolianCloud).

    Per gas time step:
      1. the cloud runs its DEM sub-steps in the current gas field;
      2. alpha_f and the semi-implicit drag source are read back;
      3. PIMPLE for the gas; the explicit part of the drag and gravity
         enter the face flux (DPMFoam's form), the implicit part the
         matrix diagonal;
      4. the cloud receives the implicit part of the drag exchange.

    The DEM step is controlDict deltaT/nSubSteps. The gas step is that
    deltaT, or with adjustTimeStep a whole number of DEM steps set by maxCo
    and maxDeltaT (setGasDeltaT.H). Without particles alpha_f = 1 and
    this is a plain single-phase PIMPLE solver.

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "singlePhaseTransportModel.H"
#include "PhaseIncompressibleTurbulenceModel.H"
#include "pimpleControl.H"
#include "aeolianCloud.H"
#include "faceFluxReconstruct.H"
#include "heapPolicy.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    keepFreedHeap();

    argList::addNote
    (
        "Gas (volume-averaged, incompressible, turbulent) coupled to a DEM"
        " cloud of soft spheres: wind-blown sand."
    );

    argList::addOption
    (
        "cloudName", "name",
        "The cloud's name (default: cloud): its settings in"
        " constant/<name>Properties, its grains in <time>/lagrangian/<name>"
    );

    #include "postProcess.H"

    #include "addCheckCaseOptions.H"
    #include "setRootCaseLists.H"
    #include "createTime.H"
    #include "createMesh.H"
    #include "createControl.H"
    #include "createFields.H"
    #include "initContinuityErrs.H"

    Info<< "\nStarting time loop\n" << endl;

    bool functionsChecked = false;
    while (runTime.run())
    {
        if (!functionsChecked)
        {
            functionsChecked = true;
            #include "checkFunctionObjects.H"
        }

        // Courant number per second of step of the last flux
        const scalar coPerDt = 0.5*gMax
        (
            fvc::surfaceSum(mag(phic))().primitiveField()/mesh.V().field()
        );
        #include "setGasDeltaT.H"

        ++runTime;

        Info<< "Time = " << runTime.timeName() << nl
            << "Courant Number max: " << coPerDt*runTime.deltaTValue();
        if (runTime.controlDict().getOrDefault<bool>("adjustTimeStep", false))
        {
            Info<< "  deltaT = " << runTime.deltaTValue() << " ("
                << label(std::round(runTime.deltaTValue()/cloud.demDeltaT()))
                << " DEM steps)";
        }
        Info<< endl;

        // --- Particles: DEM sub-steps in the current gas field
        cloud.evolve();

        alphac = cloud.alphac();
        alphac.correctBoundaryConditions();
        alphacf = fvc::interpolate(alphac);
        alphaPhic = alphacf*phic;

        // Momentum source of the particles on the gas [N]: the implicit
        // coefficient stays in the matrix, the explicit part moves to the
        // face flux (cloudVolSUSu, per volume), as in DPMFoam
        fvVectorMatrix cloudSU(cloud.SU(Uc));
        cloudVolSUSu.primitiveFieldRef() = -cloudSU.source()/mesh.V();
        cloudVolSUSu.correctBoundaryConditions();
        cloudSU.source() = Zero;

        // --- Gas: PIMPLE
        while (pimple.loop())
        {
            #include "UcEqn.H"
            #include "pisoCouplingCheck.H"

            while (pimple.correct())
            {
                #include "pEqn.H"
            }

            if (pimple.turbCorr())
            {
                continuousPhaseTurbulence->correct();
            }
        }

        // --- Particles: implicit part of the exchange
        cloud.correctCoupling();

        runTime.write();

        runTime.printExecutionTime(Info);
    }

    Info<< "End\n" << endl;

    return 0;
}


// ************************************************************************* //
