/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "aeolianEntries.H"
#include "error.H"
#include <cmath>

Foam::scalar Foam::aeolianEntries::positive
(
    const dictionary& dict, const word& key, const scalar deflt
)
{
    scalar v = deflt;
    if (deflt < 0 || dict.found(key)) v = dict.get<scalar>(key);
    if (!(v > 0) || !std::isfinite(v))
    {
        FatalIOErrorInFunction(dict)
            << "Entry '" << key << "' in " << dict.name()
            << " must be a positive number; it is " << v << "."
            << exit(FatalIOError);
    }
    return v;
}


Foam::scalar Foam::aeolianEntries::nonNegative
(
    const dictionary& dict, const word& key
)
{
    const scalar v = dict.get<scalar>(key);
    if (!(v >= 0) || !std::isfinite(v))
    {
        FatalIOErrorInFunction(dict)
            << "Entry '" << key << "' in " << dict.name()
            << " must be zero or positive; it is " << v << "."
            << exit(FatalIOError);
    }
    return v;
}


Foam::scalar Foam::aeolianEntries::inRange
(
    const dictionary& dict, const word& key, const scalar lo,
    const bool loClosed, const scalar hi, const bool hiClosed,
    const char* why
)
{
    const scalar v = dict.get<scalar>(key);
    const bool ok =
        (loClosed ? v >= lo : v > lo) && (hiClosed ? v <= hi : v < hi);
    if (!ok || !std::isfinite(v))
    {
        FatalIOErrorInFunction(dict)
            << "Entry '" << key << "' in " << dict.name() << " must lie in "
            << (loClosed ? "[" : "(") << lo << ", " << hi
            << (hiClosed ? "]" : ")") << " (" << why << "); it is " << v
            << "." << exit(FatalIOError);
    }
    return v;
}

// ************************************************************************* //
