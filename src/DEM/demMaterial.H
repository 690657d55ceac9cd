/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    The engine's particle classes and contact-law coefficients, and the
    global id of a particle.

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demMaterial_H
#define aeolianDEM_demMaterial_H

#include <cstdint>

namespace aeolian
{
namespace dem
{

typedef std::int64_t GlobalId;

//- The contact laws
enum class ContactLaw
{
    linearSpringDashpot,    // the paper's: exact over a step
    hertzMindlin            // Hertz-Mindlin, LIGGGHTS's 'hertz' conventions
};

//- Contact law coefficients (the law, its coefficients, Coulomb friction)
struct Material
{
    ContactLaw law = ContactLaw::linearSpringDashpot;
    double kn = 1500;        // normal stiffness [N/m]
    double etan = 0.002;     // normal damping [N s/m]
    double kt = 1500;        // tangential stiffness [N/m]
    double etat = 0.002;     // tangential damping [N s/m]
    double mu = 0.4;         // Coulomb friction coefficient
    bool clampNormal = false;// no attractive normal force (not the paper's)
    double muR = 0;          // rolling friction: a constant torque
                             // muR R_eff |f_n| against the relative
                             // rolling, never reversing it (0: off)

    // hertzMindlin (kn, etan, kt, etat unused): the material of the
    // grains (a pair law) or of the wall (a wall law; the grains' own
    // material is the pair law's)
    double youngsModulus = 0;   // [Pa]
    double poissonsRatio = 0;
    double restitution = 0;     // e of LIGGGHTS's damping coefficient
    double impactVelocity = 0;  // [m/s] the fastest head-on impact the
                                // time-step check resolves
};

//- A particle class: diameter and density; a fixed class does not move
//  (glued grains of a rough bed: no gravity, drag or contact force moves
//  them; their contacts with moving grains act as those of a body of
//  infinite mass)
struct Species
{
    double d;
    double rho;
    bool fixed;
    double mass() const { return rho*3.14159265358979323846*d*d*d/6.0; }
    double inertia() const { return 0.1*mass()*d*d; }
};

} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
