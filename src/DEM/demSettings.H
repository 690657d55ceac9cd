/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    The engine's settings (time step, skins, guards, gravity, periodic box).

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demSettings_H
#define aeolianDEM_demSettings_H

#include "demVector.H"

namespace aeolian
{
namespace dem
{

//- Engine settings
template<int D>
struct Settings
{
    double dt = 2e-6;                   // DEM time step [s]
    double skin = 0.1e-3;               // neighbour-list skin [m]
    // Fast grains get a wider skin of their own, sized to last skinSteps
    // steps at their speed, up to maxSkin x skin (1: off)
    double maxSkin = 8;
    int skinSteps = 20;
    // The skins and the displacement test in the frame moving with the
    // locals' median velocity along the walls (false: the box's frame): a
    // bed sliding as a block keeps its base skin
    bool movingFrame = false;
    double minStepsPerContact = 5;      // stability guard
    double dragTolerance = 0.02;        // relative slip change to re-evaluate drag
    double dragSlipFloor = 0;           // slip below which beta is constant [m/s]
    double overlapWarn = 0.1;           // max overlap/d that is reported
    double overlapAbort = 0.4;          // max overlap/d that stops the run
    bool exactTangential = false;       // the linear law's tangential
                                        // contact and spins stepped exactly
                                        // (TangentialOscillator); false:
                                        // the explicit spring, the
                                        // spin implicit in its own dashpots
    bool vectorisePairs = true;         // several pairs at a time in
                                        // vector lanes (AVX2 or SSE2) and,
                                        // in 2D, the grains' update with
                                        // x, y in one register, bitwise the
                                        // same as the plain loops
    Vec<D> g = Vec<D>::zero();          // gravity [m/s^2]
    bool periodic[D] = {};              // periodic directions
    Vec<D> lo = Vec<D>::zero();         // periodic box (periodic dirs only)
    Vec<D> hi = Vec<D>::zero();
};

} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
