/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Namespace
    Foam::aeolianEntries

Description
    Checked dictionary entries of the cloud, its models and the
    functionObjects. An entry that is not one number (or one integer), or
    lies outside its range, is a FatalIOError naming the entry, its value,
    its dictionary and the valid range:
        Entry 'kn' = -1 in ".../cloudProperties.linearSpringDashpotCoeffs"
        is out of range: valid kn > 0 (finite)
    (dictionary::getCheck of v1912 says only "with invalid input").

\*---------------------------------------------------------------------------*/

#ifndef aeolianEntries_H
#define aeolianEntries_H

#include "dictionary.H"
#include <string>

namespace Foam
{
namespace aeolianEntries
{

//- The value of a mandatory entry that must be one number (an integer if
//  integer)
scalar number(const dictionary& dict, const word& key, bool integer);

//- FatalIOError: entry key = val is outside its valid range (range: the
//  valid values, as "> 0" or "in [1, 10]")
void outOfRange
(
    const dictionary& dict, const word& key, scalar val,
    const std::string& range
);

//- A mandatory integer entry in [lo, hi]
label integer(const dictionary& dict, const word& key, label lo, label hi);

//- An optional integer entry in [lo, hi]
label integer
(
    const dictionary& dict, const word& key, label deflt, label lo, label hi
);

//- A mandatory finite entry
scalar finite(const dictionary& dict, const word& key);

//- An optional finite entry
scalar finite(const dictionary& dict, const word& key, scalar deflt);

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
