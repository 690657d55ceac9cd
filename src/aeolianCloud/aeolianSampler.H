/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Class
    Foam::aeolianGrains
    Foam::aeolianSampler

Description
    The narrow sampling interface of the cloud. A sampler registered with
    aeolianCloud::addSampler sees, every interval() DEM steps, the grains
    at the start of a step (beginSample, through aeolianGrains: position,
    velocity, mass and diameter of each grain of this processor) and then
    every active contact of that step (contact, with the step-mean forces;
    aeolian::dem::ContactSample), then endSample. Nothing is recorded when
    no sampler is registered or none is active.

\*---------------------------------------------------------------------------*/

#ifndef aeolianSampler_H
#define aeolianSampler_H

#include "scalar.H"
#include "label.H"
#include "demEngine.H"

namespace Foam
{

/*---------------------------------------------------------------------------*\
                        Class aeolianGrains Declaration
\*---------------------------------------------------------------------------*/

//- Read-only view of this processor's grains (2D: x horizontal, y up)
class aeolianGrains
{
    const aeolian::dem::Engine<2>& e_;

public:

    explicit aeolianGrains(const aeolian::dem::Engine<2>& e) : e_(e) {}

    //- Number of grains of this processor
    int size() const { return e_.nLocal(); }

    //- Position [m]
    double x(int i) const { return e_.x(i)[0]; }
    double y(int i) const { return e_.x(i)[1]; }

    //- Velocity [m/s]
    double u(int i) const { return e_.v(i)[0]; }
    double v(int i) const { return e_.v(i)[1]; }

    //- Mass [kg] and diameter [m]
    double mass(int i) const { return e_.mass(i); }
    double d(int i) const { return 2*e_.radius(i); }
};


/*---------------------------------------------------------------------------*\
                        Class aeolianSampler Declaration
\*---------------------------------------------------------------------------*/

class aeolianSampler
:
    public aeolian::dem::ContactSampler<2>
{
public:

    virtual ~aeolianSampler() = default;

    //- Sampling interval in DEM steps; <= 0: not sampling now
    virtual label interval() const = 0;

    //- Whether this sampler wants a sample at this (gas) time
    virtual bool active(const scalar time) const = 0;

    //- The grains at the start of a sampled step
    virtual void beginSample(const aeolianGrains&) = 0;

    //- After the step's contacts
    virtual void endSample() = 0;
};

} // End namespace Foam

#endif

// ************************************************************************* //
