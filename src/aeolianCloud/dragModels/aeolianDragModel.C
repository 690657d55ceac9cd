/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "aeolianDragModel.H"
#include "error.H"
#include "mathematicalConstants.H"
#include "addToRunTimeSelectionTable.H"

namespace Foam
{
    defineTypeNameAndDebug(aeolianDragModel, 0);
    defineRunTimeSelectionTable(aeolianDragModel, dictionary);


//- Di Felice (1994), SPEC eqs 6-9:
//  F = Cd0/8 pi d^2 rho alpha^2 |ur| ur alpha^-chi
//  chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2/2), Re = alpha rho d |ur|/mu
class DiFelice
:
    public aeolianDragModel
{
public:
    TypeName("DiFelice");

    DiFelice(const dictionary& d, const scalar rhoc, const scalar muc)
    :
        aeolianDragModel(d, rhoc, muc)
    {}

    virtual double beta(double d, double alpha, double magUr) const
    {
        // Cd0 |ur| pi d^2 rho/8 = CdRe mu pi d/(8 alpha); one logarithm
        // of Re serves Re^0.687 and log10(Re)
        const scalar Re = max(alpha*rhoc_*d*magUr/muc_, 1e-12);
        const scalar lnRe = std::log(Re);
        const scalar CdRe =
            Re < 1000 ? 24*(1 + 0.15*std::exp(0.687*lnRe)) : 0.44*Re;
        const scalar l = 1.5 - lnRe/std::log(10.0);
        const scalar chi = 3.7 - 0.65*std::exp(-0.5*l*l);
        const scalar alphaPow =
            alpha == 1 ? 1 : std::exp((2 - chi)*std::log(alpha));
        return CdRe*muc_*constant::mathematical::pi*d/(8*alpha)*alphaPow;
    }
};

//- Schiller-Naumann on an isolated sphere (no fluid-fraction correction)
class SchillerNaumann
:
    public aeolianDragModel
{
public:
    TypeName("SchillerNaumann");

    SchillerNaumann(const dictionary& d, const scalar rhoc, const scalar muc)
    :
        aeolianDragModel(d, rhoc, muc)
    {}

    virtual double beta(double d, double, double magUr) const
    {
        const scalar Re = max(rhoc_*d*magUr/muc_, 1e-12);
        return CdRe(Re)*muc_*constant::mathematical::pi*d/8;
    }
};

//- No drag (for DEM-only runs and tests)
class noDrag
:
    public aeolianDragModel
{
public:
    TypeName("none");

    noDrag(const dictionary& d, const scalar rhoc, const scalar muc)
    :
        aeolianDragModel(d, rhoc, muc)
    {}

    virtual double beta(double, double, double) const { return 0; }
};

defineTypeNameAndDebug(DiFelice, 0);
addToRunTimeSelectionTable(aeolianDragModel, DiFelice, dictionary);
defineTypeNameAndDebug(SchillerNaumann, 0);
addToRunTimeSelectionTable(aeolianDragModel, SchillerNaumann, dictionary);
defineTypeNameAndDebug(noDrag, 0);
addToRunTimeSelectionTable(aeolianDragModel, noDrag, dictionary);

} // End namespace Foam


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
