/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Class
    Foam::contactModels::hertzMindlin

Description
    Hertz normal contact with Mindlin's no-slip tangential stiffness and
    the damping of a chosen restitution, in LIGGGHTS's 'hertz' conventions
    (aeolian::dem::HertzMindlin), with Coulomb friction; stepped explicitly
    (leapfrog), so it needs more steps per contact than the exact linear
    law (docs/contactModels.md).

        contactModel    hertzMindlin;
        hertzMindlinCoeffs
        {
            youngsModulus   5e6;    // [Pa] of the grains
            poissonsRatio   0.3;    // in (-1, 0.5)
            restitution     0.5;    // e of LIGGGHTS's damping, in (0, 1]
            mu              0.4;    // Coulomb friction
            impactVelocity  10;     // [m/s] the fastest head-on impact the
                                    // time-step check resolves (default 10)
            clampNormal     false;  // no attraction before release
            rollingFriction 0;      // optional, in [0, 1]
            wall                    // optional: the wall's material
            {
                youngsModulus   5e6;
                poissonsRatio   0.3;
            }
        }

\*---------------------------------------------------------------------------*/

#ifndef contactModels_hertzMindlin_H
#define contactModels_hertzMindlin_H

#include "aeolianContactModel.H"

namespace Foam
{
namespace contactModels
{

class hertzMindlin
:
    public aeolianContactModel
{
protected:

    virtual aeolian::dem::Material read
    (
        const dictionary& dict, const dictionary* parent
    ) const;

    virtual wordList entries() const;


public:

    TypeName("hertzMindlin");

    explicit hertzMindlin(const dictionary& coeffs);

    virtual string title() const { return "Hertz-Mindlin"; }
    virtual string describe(const aeolian::dem::Material& m) const;
};

} // End namespace contactModels
} // End namespace Foam

#endif

// ************************************************************************* //
