/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    The receiver of the engine's run-time guard reports.

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demGuardHandler_H
#define aeolianDEM_demGuardHandler_H

#include <string>

namespace aeolian
{
namespace dem
{

//- Receives the run-time guard reports of the engine (the coupling turns
//  them into its own warnings and errors). Without a handler, or when
//  error() returns, the engine throws std::runtime_error with the message;
//  warnings are then dropped.
class GuardHandler
{
public:
    virtual ~GuardHandler() {}
    virtual void warning(const std::string&) {}
    virtual void error(const std::string&) {}
    //- Called at the end of every step (checks of the coupling's own)
    virtual void afterStep() {}
};

} // End namespace dem
} // End namespace aeolian

#endif

// ************************************************************************* //
