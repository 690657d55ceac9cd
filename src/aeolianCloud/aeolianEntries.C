/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "aeolianEntries.H"
#include "ITstream.H"
#include "OStringStream.H"
#include "error.H"
#include <cmath>

Foam::scalar Foam::aeolianEntries::number
(
    const dictionary& dict, const word& key, const bool integer
)
{
    const ITstream& is = dict.lookup(key);
    const bool ok =
        is.size() == 1 && (integer ? is[0].isLabel() : is[0].isNumber());
    if (!ok)
    {
        FatalIOErrorInFunction(dict)
            << "Entry '" << key << "' in " << dict.name() << " is '"
            << is.toString().c_str() << "': expected "
            << (integer ? "one integer" : "one number") << exit(FatalIOError);
    }
    return is[0].number();
}


void Foam::aeolianEntries::outOfRange
(
    const dictionary& dict, const word& key, const scalar val,
    const std::string& range
)
{
    FatalIOErrorInFunction(dict)
        << "Entry '" << key << "' = " << val << " in " << dict.name()
        << " is out of range: valid " << key << " " << range.c_str()
        << exit(FatalIOError);
}


Foam::label Foam::aeolianEntries::integer
(
    const dictionary& dict, const word& key, const label lo, const label hi
)
{
    const label v = label(number(dict, key, true));
    if (v < lo || v > hi)
    {
        OStringStream r;
        if (hi == labelMax) r << ">= " << lo;
        else r << "in [" << lo << ", " << hi << "]";
        outOfRange(dict, key, v, r.str());
    }
    return v;
}


Foam::label Foam::aeolianEntries::integer
(
    const dictionary& dict, const word& key, const label deflt,
    const label lo, const label hi
)
{
    return dict.found(key) ? integer(dict, key, lo, hi) : deflt;
}


Foam::scalar Foam::aeolianEntries::finite
(
    const dictionary& dict, const word& key
)
{
    const scalar v = number(dict, key, false);
    if (!std::isfinite(v)) outOfRange(dict, key, v, "finite");
    return v;
}


Foam::scalar Foam::aeolianEntries::finite
(
    const dictionary& dict, const word& key, const scalar deflt
)
{
    return dict.found(key) ? finite(dict, key) : deflt;
}


Foam::scalar Foam::aeolianEntries::positive
(
    const dictionary& dict, const word& key, const scalar deflt
)
{
    if (deflt >= 0 && !dict.found(key)) return deflt;
    const scalar v = finite(dict, key);
    if (!(v > 0)) outOfRange(dict, key, v, "> 0 (finite)");
    return v;
}


Foam::scalar Foam::aeolianEntries::nonNegative
(
    const dictionary& dict, const word& key
)
{
    const scalar v = finite(dict, key);
    if (!(v >= 0)) outOfRange(dict, key, v, ">= 0 (finite)");
    return v;
}


Foam::scalar Foam::aeolianEntries::inRange
(
    const dictionary& dict, const word& key, const scalar lo,
    const bool loClosed, const scalar hi, const bool hiClosed,
    const char* why
)
{
    const scalar v = finite(dict, key);
    const bool ok =
        (loClosed ? v >= lo : v > lo) && (hiClosed ? v <= hi : v < hi);
    if (!ok)
    {
        OStringStream r;
        r   << "in " << (loClosed ? "[" : "(") << lo << ", " << hi
            << (hiClosed ? "]" : ")") << " (" << why << ")";
        outOfRange(dict, key, v, r.str());
    }
    return v;
}

// ************************************************************************* //
