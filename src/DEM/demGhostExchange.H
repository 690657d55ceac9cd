/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    The hook for ghosts of particles owned by other processors.

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demGhostExchange_H
#define aeolianDEM_demGhostExchange_H


namespace aeolian
{
namespace dem
{

template<int D> class Engine;

//- Hook for ghosts of particles owned by other processors
template<int D>
class GhostExchange
{
public:
    virtual ~GhostExchange() {}
    //- Append ghosts within 'range' of this processor's boundaries
    virtual void build(Engine<D>&, double range) = 0;
    //- Refresh the ghosts' state after a step
    virtual void forward(Engine<D>&) = 0;
    //- Global 'or' of a flag (builds exchange ghosts, so every processor
    //  builds when one needs to)
    virtual bool reduceOr(bool) = 0;
    //- Global maximum (the widest skin sets the ghost range everywhere)
    virtual double reduceMax(double x) { return x; }
    //- The step's one exchange: the global 'or' of the rebuild flag and,
    //  when it is false, the ghosts refreshed. An exchange that can carry
    //  the flag in the refresh messages themselves (one message per
    //  neighbour and step, no separate reduction) may refresh in either
    //  case: a build follows a true result and drops the ghosts.
    virtual bool forwardOr(Engine<D>& e, bool rebuild)
    {
        rebuild = reduceOr(rebuild);
        if (!rebuild) forward(e);
        return rebuild;
    }
};

} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
