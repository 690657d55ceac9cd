/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "aeolianContactModel.H"
#include "aeolianCloud.H"
#include "aeolianEntries.H"
#include "Switch.H"
#include "error.H"

namespace Foam
{
    defineTypeNameAndDebug(aeolianContactModel, 0);
    defineRunTimeSelectionTable(aeolianContactModel, dictionary);
}


Foam::aeolianContactModel::aeolianContactModel(const dictionary& coeffs)
:
    coeffs_(coeffs)
{}


void Foam::aeolianContactModel::refuseFormerForm(const dictionary& d)
{
    for (const word former : {"contact", "wallContact"})
    {
        if (d.found(former))
        {
            FatalIOErrorInFunction(d)
                << "Entry '" << former << "' in " << d.name() << " is the"
                << " former form of the contact law. Select the law and give"
                << " its coefficients as" << nl
                << "    contactModel    linearSpringDashpot;" << nl
                << "    linearSpringDashpotCoeffs" << nl
                << "    {" << nl
                << "        kn ...; etan ...; kt ...; etat ...; mu ...;" << nl
                << "        wall { ... }    // the wall's entries that differ"
                << " (was 'wallContact')" << nl
                << "    }" << exit(FatalIOError);
        }
    }
}


Foam::autoPtr<Foam::aeolianContactModel> Foam::aeolianContactModel::New
(
    const dictionary& d
)
{
    refuseFormerForm(d);

    const word modelType(d.get<word>("contactModel"));
    auto cstrIter = dictionaryConstructorTablePtr_->cfind(modelType);
    if (!cstrIter.found())
    {
        FatalIOErrorInFunction(d)
            << "Unknown contactModel " << modelType << " in " << d.name()
            << nl << nl << "Valid contact models:" << nl
            << dictionaryConstructorTablePtr_->sortedToc()
            << exit(FatalIOError);
    }
    const word coeffsName(modelType + "Coeffs");
    if (!d.isDict(coeffsName))
    {
        FatalIOErrorInFunction(d)
            << "contactModel " << modelType << " in " << d.name()
            << " needs its coefficients in a dictionary '" << coeffsName
            << "' (not found)." << exit(FatalIOError);
    }
    return autoPtr<aeolianContactModel>(cstrIter()(d.subDict(coeffsName)));
}


bool Foam::aeolianContactModel::isCoeffsEntry(const word& key)
{
    if (!dictionaryConstructorTablePtr_) return false;
    for (const word& t : dictionaryConstructorTablePtr_->sortedToc())
    {
        if (key == t + "Coeffs") return true;
    }
    return false;
}


void Foam::aeolianContactModel::readLaws()
{
    const wordList allowed(entries());
    wordList withWall(allowed);
    withWall.append("wall");
    aeolianCloud::checkKeys(coeffs_, withWall);
    pair_ = read(coeffs_, nullptr);
    if (coeffs_.found("wall"))
    {
        const dictionary& wd = coeffs_.subDict("wall");
        aeolianCloud::checkKeys(wd, allowed);
        wall_ = read(wd, &coeffs_);
    }
    else
    {
        wall_ = pair_;
    }
}


Foam::string Foam::aeolianContactModel::summary() const
{
    const string p = describe(pair_), w = describe(wall_);
    return title() + " (" + p + ")"
        + (w == p ? string("") : string("; the wall: (" + w + ")"));
}


void Foam::aeolianContactModel::readFriction
(
    aeolian::dem::Material& m, const dictionary& dict, const dictionary* parent
)
{
    using namespace aeolianEntries;
    m.mu = nonNegative(from(dict, parent, "mu"), "mu");
    m.clampNormal =
        from(dict, parent, "clampNormal")
       .getOrDefault<Switch>("clampNormal", false);
    const dictionary& rd = from(dict, parent, "rollingFriction");
    m.muR = rd.found("rollingFriction") ? nonNegative(rd, "rollingFriction") : 0;
    if (m.muR > 1 || (m.muR > 0 && !(m.mu > 0)))
    {
        FatalIOErrorInFunction(rd)
            << "Entry 'rollingFriction' in " << rd.name() << " is "
            << m.muR << ": the rolling friction coefficient (a torque"
            << " muR R_eff |f_n| against the rolling) must lie in [0, 1]"
            << " (sand: 0.01-0.1), and needs 'mu' > 0 (a rolling grain"
            << " must grip)." << exit(FatalIOError);
    }
}

// ************************************************************************* //
