/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "hertzMindlin.H"
#include "aeolianEntries.H"
#include "addToRunTimeSelectionTable.H"
#include "OStringStream.H"

namespace Foam
{
namespace contactModels
{
    defineTypeNameAndDebug(hertzMindlin, 0);
    addToRunTimeSelectionTable(aeolianContactModel, hertzMindlin, dictionary);
}
}


Foam::contactModels::hertzMindlin::hertzMindlin(const dictionary& coeffs)
:
    aeolianContactModel(coeffs)
{
    readLaws();
}


Foam::wordList Foam::contactModels::hertzMindlin::entries() const
{
    return wordList
    ({
        "youngsModulus", "poissonsRatio", "restitution", "mu",
        "impactVelocity", "clampNormal", "rollingFriction"
    });
}


aeolian::dem::Material Foam::contactModels::hertzMindlin::read
(
    const dictionary& dict, const dictionary* parent
) const
{
    using namespace aeolianEntries;
    aeolian::dem::Material m;
    m.law = aeolian::dem::ContactLaw::hertzMindlin;
    m.youngsModulus =
        positive(from(dict, parent, "youngsModulus"), "youngsModulus");
    m.poissonsRatio = inRange
    (
        from(dict, parent, "poissonsRatio"), "poissonsRatio", -1, false,
        0.5, false, "an isotropic elastic solid; sand grains 0.2-0.3"
    );
    m.restitution = inRange
    (
        from(dict, parent, "restitution"), "restitution", 0, false, 1, true,
        "1: no damping"
    );
    m.impactVelocity =
        positive(from(dict, parent, "impactVelocity"), "impactVelocity", 10);
    readFriction(m, dict, parent);
    return m;
}


Foam::string Foam::contactModels::hertzMindlin::describe
(
    const aeolian::dem::Material& m
) const
{
    OStringStream os;
    os  << "Young's modulus " << m.youngsModulus << " Pa, Poisson's ratio "
        << m.poissonsRatio << ", restitution " << m.restitution
        << ", mu " << m.mu << ", impactVelocity " << m.impactVelocity
        << " m/s";
    if (m.muR > 0) os << ", rollingFriction " << m.muR;
    if (m.clampNormal) os << ", clampNormal";
    return os.str();
}


// ************************************************************************* //
