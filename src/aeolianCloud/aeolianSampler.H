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
    aeolian::dem::ContactSample<2> or <3>, as the scene's dimension), then
    endSample. A sampler that asks for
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

//- Read-only view of this processor's grains (x horizontal, y up; z the
//  span in 3D, 0 in 2D), of a 2D or a 3D engine
class aeolianGrains
{
    const aeolian::dem::Engine<2>* e2_;
    const aeolian::dem::Engine<3>* e3_;

    // (the engine's arrays: D doubles per grain)
    const double* x_;
    const double* v_;
    int D_;

public:

    explicit aeolianGrains(const aeolian::dem::Engine<2>& e)
    :
        e2_(&e), e3_(nullptr),
        x_(e.nLocal() ? e.x(0).c : nullptr),
        v_(e.nLocal() ? e.v(0).c : nullptr),
        D_(2)
    {}

    explicit aeolianGrains(const aeolian::dem::Engine<3>& e)
    :
        e2_(nullptr), e3_(&e),
        x_(e.nLocal() ? e.x(0).c : nullptr),
        v_(e.nLocal() ? e.v(0).c : nullptr),
        D_(3)
    {}

    //- The dimension of the scene: 2 or 3
    int dim() const { return D_; }

    //- Number of grains of this processor
    int size() const { return e2_ ? e2_->nLocal() : e3_->nLocal(); }

    //- The positions, D doubles per grain (nullptr without grains)
    const double* positions() const { return x_; }

    //- Position [m]
    double x(int i) const { return x_[D_*i]; }
    double y(int i) const { return x_[D_*i + 1]; }
    double z(int i) const { return D_ == 3 ? x_[3*i + 2] : 0; }

    //- Velocity [m/s]
    double u(int i) const { return v_[D_*i]; }
    double v(int i) const { return v_[D_*i + 1]; }
    double w(int i) const { return D_ == 3 ? v_[3*i + 2] : 0; }

    //- Mass [kg] and diameter [m]
    double mass(int i) const { return e2_ ? e2_->mass(i) : e3_->mass(i); }

    //- A glued grain of a rough bed (part of the bottom: it never moves)
    bool fixed(int i) const
    {
        return e2_ ? e2_->isFixed(i) : e3_->isFixed(i);
    }
    double d(int i) const
    {
        return 2*(e2_ ? e2_->radius(i) : e3_->radius(i));
    }

    //- Reflecting planes: their number, the height of one whose plane is
    //  horizontal (nan if it is not), and the momentum [N s] it has given
    //  to this processor's grains so far (component 0 x, 1 y, 2 z)
    int nReflectors() const
    {
        return e2_ ? e2_->nReflectors() : e3_->nReflectors();
    }
    double reflectorHeight(int r) const
    {
        if (e2_)
        {
            const auto& rf = e2_->reflector(r);
            return std::abs(rf.n[0]) < 1e-12 ? rf.p[1] : std::nan("");
        }
        const auto& rf = e3_->reflector(r);
        return std::abs(rf.n[0]) < 1e-12 && std::abs(rf.n[2]) < 1e-12
            ? rf.p[1] : std::nan("");
    }
    double reflectorImpulse(int r, int dir) const
    {
        if (e2_) return dir < 2 ? e2_->reflectorImpulse(r)[dir] : 0;
        return e3_->reflectorImpulse(r)[dir];
    }
};


/*---------------------------------------------------------------------------*\
                        Class aeolianSampler Declaration
\*---------------------------------------------------------------------------*/

class aeolianSampler
:
    public aeolian::dem::ContactSampler<2>,
    public aeolian::dem::ContactSampler<3>
{
public:

    virtual ~aeolianSampler() = default;

    //- Every active contact of a sampled step (2D and 3D scenes)
    using aeolian::dem::ContactSampler<2>::contact;
    using aeolian::dem::ContactSampler<3>::contact;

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
