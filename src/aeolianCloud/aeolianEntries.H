/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Namespace
    Foam::aeolianEntries

Description
    Checked dictionary entries of the cloud and its models: a number out of
    its range is a FatalIOError naming the entry, its dictionary, the range
    and the value (dictionary::getCheck says only "invalid input").

\*---------------------------------------------------------------------------*/

#ifndef aeolianEntries_H
#define aeolianEntries_H

#include "dictionary.H"

namespace Foam
{
namespace aeolianEntries
{

//- A positive finite entry; optional when deflt >= 0 (its default)
scalar positive(const dictionary& dict, const word& key, scalar deflt = -1);

//- A finite entry >= 0
scalar nonNegative(const dictionary& dict, const word& key);

//- A finite entry in (lo, hi) or [lo, hi] (closed ends as said), with the
//  meaning of the range in the message (why)
scalar inRange
(
    const dictionary& dict, const word& key, scalar lo, bool loClosed,
    scalar hi, bool hiClosed, const char* why
);

//- The dictionary to read key from: dict if it has the entry or parent
//  is null, otherwise parent (the wall's own entries over the grains')
inline const dictionary& from
(
    const dictionary& dict, const dictionary* parent, const word& key
)
{
    return (!parent || dict.found(key)) ? dict : *parent;
}

} // End namespace aeolianEntries
} // End namespace Foam

#endif

// ************************************************************************* //
