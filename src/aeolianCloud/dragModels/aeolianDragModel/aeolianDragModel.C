/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "aeolianDragModel.H"
#include "error.H"

namespace Foam
{
    defineTypeNameAndDebug(aeolianDragModel, 0);
    defineRunTimeSelectionTable(aeolianDragModel, dictionary);
}


Foam::autoPtr<Foam::aeolianDragModel> Foam::aeolianDragModel::New
(
    const dictionary& dict,
    const scalar rhoc,
    const scalar muc
)
{
    const word modelType(dict.get<word>("type"));

    auto cstrIter = dictionaryConstructorTablePtr_->cfind(modelType);

    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(dict)
            << "Unknown drag model type " << modelType
            << " in " << dict.name() << nl << nl
            << "Valid drag model types:" << nl
            << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }

    return autoPtr<aeolianDragModel>(cstrIter()(dict, rhoc, muc));
}
