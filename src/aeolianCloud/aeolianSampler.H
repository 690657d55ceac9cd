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
    aeolian::dem::ContactSample), then endSample. A sampler that asks for
    every step (everyStep) also sees the grains at the start of each gas
    step (beginGasStep) and after each of its DEM steps (afterStep): the
    grains keep their order and number between the two (crossings of
    planes, for example, follow from them without ids). Nothing is
    recorded when no sampler is registered or none is active.

\*---------------------------------------------------------------------------*/

#ifndef aeolianSampler_H
#define aeolianSampler_H

#include "scalar.H"
#include "label.H"
#include "demEngine.H"
#include <cmath>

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

    //- A glued grain of a rough bed (part of the bottom: it never moves)
    bool fixed(int i) const { return e_.isFixed(i); }
    double d(int i) const { return 2*e_.radius(i); }

    //- Reflecting planes: their number, the height of one whose plane is
    //  horizontal (nan if it is not), and the momentum [N s] it has given
    //  to this processor's grains so far (component 0 x, 1 y)
    int nReflectors() const { return e_.nReflectors(); }
    double reflectorHeight(int r) const
    {
        const auto& rf = e_.reflector(r);
        return std::abs(rf.n[0]) < 1e-12 ? rf.p[1] : std::nan("");
    }
    double reflectorImpulse(int r, int dir) const
    {
        return e_.reflectorImpulse(r)[dir];
    }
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

    //- Whether this sampler wants beginGasStep and afterStep
    virtual bool everyStep() const { return false; }

    //- The grains at the start of a gas step's DEM steps
    virtual void beginGasStep(const aeolianGrains&) {}

    //- The grains after one DEM step of length dt
    virtual void afterStep(const aeolianGrains&, const scalar dt) {}
};

} // End namespace Foam

#endif

// ************************************************************************* //
