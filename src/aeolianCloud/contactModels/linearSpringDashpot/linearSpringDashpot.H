/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Class
    Foam::contactModels::linearSpringDashpot

Description
    The paper's contact law (SPEC eqs 12-18): linear normal spring-dashpot,
    integrated exactly over a step (onset and release inside the step),
    linear tangential spring-dashpot with Coulomb friction, optional
    constant-torque rolling friction.

        contactModel    linearSpringDashpot;
        linearSpringDashpotCoeffs
        {
            kn              1500;   // normal stiffness [N/m]
            etan            0.002;  // normal damping [N s/m]
            kt              1500;   // tangential stiffness (default kn)
            etat            0.002;  // tangential damping (default etan)
            mu              0.4;    // Coulomb friction
            clampNormal     false;  // no attraction before release
            rollingFriction 0;      // optional, in [0, 1]
            wall { }                // optional: the wall's differing entries
        }

\*---------------------------------------------------------------------------*/

#ifndef contactModels_linearSpringDashpot_H
#define contactModels_linearSpringDashpot_H

#include "aeolianContactModel.H"

namespace Foam
{
namespace contactModels
{

class linearSpringDashpot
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

    TypeName("linearSpringDashpot");

    explicit linearSpringDashpot(const dictionary& coeffs);

    //- Warn about an over-damped law (no rebound; with the paper's normal
    //  force no release)
    virtual void check(const scalar mLightest, const bool hasWalls) const;

    virtual string title() const { return "linear spring-dashpot"; }
    virtual string describe(const aeolian::dem::Material& m) const;
};

} // End namespace contactModels
} // End namespace Foam

#endif

// ************************************************************************* //
