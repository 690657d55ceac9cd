/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "linearSpringDashpot.H"
#include "aeolianEntries.H"
#include "addToRunTimeSelectionTable.H"
#include "OStringStream.H"

namespace Foam
{
namespace contactModels
{
    defineTypeNameAndDebug(linearSpringDashpot, 0);
    addToRunTimeSelectionTable
    (
        aeolianContactModel,
        linearSpringDashpot,
        dictionary
    );
}
}


Foam::contactModels::linearSpringDashpot::linearSpringDashpot
(
    const dictionary& coeffs
)
:
    aeolianContactModel(coeffs)
{
    readLaws();
}


Foam::wordList Foam::contactModels::linearSpringDashpot::entries() const
{
    return wordList
    ({
        "kn", "etan", "kt", "etat", "mu", "clampNormal", "rollingFriction"
    });
}


aeolian::dem::Material Foam::contactModels::linearSpringDashpot::read
(
    const dictionary& dict, const dictionary* parent
) const
{
    using namespace aeolianEntries;
    aeolian::dem::Material m;
    m.law = aeolian::dem::ContactLaw::linearSpringDashpot;
    m.kn = positive(from(dict, parent, "kn"), "kn");
    m.etan = nonNegative(from(dict, parent, "etan"), "etan");
    m.kt = positive(from(dict, parent, "kt"), "kt", m.kn);
    const dictionary& ed = from(dict, parent, "etat");
    m.etat = ed.found("etat") ? nonNegative(ed, "etat") : m.etan;
    readFriction(m, dict, parent);
    return m;
}


void Foam::contactModels::linearSpringDashpot::check
(
    const scalar m, const bool hasWalls
) const
{
    auto check = [&](const aeolian::dem::Material& mat, scalar meff,
        const word& what)
    {
        const scalar etaCrit = 2*std::sqrt(mat.kn*meff);
        if (mat.etan < etaCrit) return;
        WarningInFunction
            << "The " << what << " contact of " << coeffs_.name()
            << " is over-damped: etan = " << mat.etan << " N s/m >= critical "
            << "2 sqrt(kn m*) = " << etaCrit << " N s/m (m* = " << meff
            << " kg), so a collision does not rebound." << nl;
        if (!mat.clampNormal)
        {
            Warning
                << "    With the paper's normal force (clampNormal false) an"
                << " over-damped contact never releases by itself: the"
                << " overlap decays as exp(-t kn/etan) (time constant "
                << mat.etan/mat.kn << " s) and the dashpot pulls the grains"
                << " together (attractive normal force) until other forces"
                << " part them; such pairs stay glued and are counted as"
                << " contacts. Set clampNormal true to release a contact when"
                << " its normal force reaches zero." << nl;
        }
        Warning<< endl;
    };
    check(pair_, 0.5*m, "particle-particle");
    if (hasWalls) check(wall_, m, "particle-wall");
}


Foam::string Foam::contactModels::linearSpringDashpot::describe
(
    const aeolian::dem::Material& m
) const
{
    OStringStream os;
    os  << "kn " << m.kn << " N/m, etan " << m.etan << " N s/m, kt "
        << m.kt << " N/m, etat " << m.etat << " N s/m, mu " << m.mu;
    if (m.muR > 0) os << ", rollingFriction " << m.muR;
    if (m.clampNormal) os << ", clampNormal";
    return os.str();
}


// ************************************************************************* //
