/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Description
    After the function objects have started (the first runTime.run()):
    every enabled entry of the controlDict's 'functions' must have been
    created. OpenFOAM drops an entry with an unknown type or a library that
    does not load with a warning only, and a run would then end without the
    statistics it was set up for.
\*---------------------------------------------------------------------------*/

{
    const dictionary* fdPtr = runTime.controlDict().findDict("functions");
    if (fdPtr && runTime.functionObjects().status())
    {
        for (const entry& fe : *fdPtr)
        {
            if (!fe.isDict()) continue;
            const dictionary& fd = fe.dict();
            if (!fd.getOrDefault<Switch>("enabled", true)) continue;
            if (runTime.functionObjects().findObjectID(fe.keyword()) < 0)
            {
                FatalIOErrorInFunction(fd)
                    << "Function object '" << fe.keyword() << "' of "
                    << fdPtr->name() << " (type '"
                    << fd.getOrDefault<word>("type", "(none)") << "') was not"
                    << " created: an unknown type, a library in 'libs' that"
                    << " did not load, or an error in its entries (see the"
                    << " warning above). Correct it, or set 'enabled false;'"
                    << " to run without it." << exit(FatalIOError);
            }
        }
    }
}

// ************************************************************************* //
