/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "aeolianParcel.H"
#include "IOField.H"
#include "CompactIOField.H"
#include "Cloud.H"
#include "IOdictionary.H"

namespace Foam
{
    defineTemplateTypeNameAndDebug(Cloud<aeolianParcel>, 0);
}

const Foam::word Foam::aeolianParcel::stateDictName("cloudState");

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::aeolianParcel::aeolianParcel
(
    const polyMesh& mesh,
    const vector& position,
    const label celli,
    const scalar d,
    const scalar rho,
    const label id
)
:
    particle(mesh, position, celli),
    d_(d),
    rho_(rho),
    U_(Zero),
    omega_(Zero),
    id_(id),
    aPrev_(Zero),
    wdotPrev_(Zero),
    fixed_(0),
    centre_(position)
{}


Foam::aeolianParcel::aeolianParcel
(
    const polyMesh& mesh,
    Istream& is,
    bool readFields,
    bool newFormat
)
:
    particle(mesh, is, readFields, newFormat),
    d_(0),
    rho_(0),
    U_(Zero),
    omega_(Zero),
    id_(-1),
    aPrev_(Zero),
    wdotPrev_(Zero),
    fixed_(0),
    centre_(position())
{
    if (readFields)
    {
        // Field by field, in ASCII and binary alike (the contact lists
        // have a variable length)
        is  >> d_ >> rho_ >> U_ >> omega_ >> id_ >> aPrev_ >> wdotPrev_ >> fixed_
            >> contactIds_ >> contactState_ >> centre_;
    }
    is.check(FUNCTION_NAME);
}


// * * * * * * * * * * * * * * * Member functions  * * * * * * * * * * * * * //

void Foam::aeolianParcel::transformProperties(const tensor& T)
{
    particle::transformProperties(T);
    U_ = transform(T, U_);
    omega_ = transform(T, omega_);
    aPrev_ = transform(T, aPrev_);
    wdotPrev_ = transform(T, wdotPrev_);
}


void Foam::aeolianParcel::transformProperties(const vector& separation)
{
    particle::transformProperties(separation);
}


void Foam::aeolianParcel::readFields(Cloud<aeolianParcel>& c)
{
    const bool valid = c.size();

    particle::readFields(c);

    IOField<scalar> d(c.fieldIOobject("d", IOobject::MUST_READ), valid);
    c.checkFieldIOobject(c, d);
    IOField<scalar> rho(c.fieldIOobject("rho", IOobject::MUST_READ), valid);
    c.checkFieldIOobject(c, rho);
    IOField<vector> U(c.fieldIOobject("U", IOobject::MUST_READ), valid);
    c.checkFieldIOobject(c, U);
    IOField<vector> omega(c.fieldIOobject("omega", IOobject::MUST_READ), valid);
    c.checkFieldIOobject(c, omega);
    IOField<label> id(c.fieldIOobject("id", IOobject::MUST_READ), valid);
    c.checkFieldIOobject(c, id);

    // An optional field that is present must have a value per particle
    auto checkSize = [&c](const regIOobject& f, label n, const char* fix)
    {
        if (n == c.size()) return;
        FatalIOErrorInFunction(f.objectPath())
            << "The file " << f.objectPath() << " holds " << n
            << " values for " << c.size() << " particles: the time directory"
            << " is damaged (an interrupted write?). Restart from an earlier"
            << " time" << fix << "." << exit(FatalIOError);
    };

    // Optional: absent in a bed written by hand; if present, complete
    IOobject aIO(c.fieldIOobject("aPrev", IOobject::READ_IF_PRESENT));
    const bool hasAPrev = valid && aIO.typeHeaderOk<IOField<vector>>(true);
    IOField<vector> aPrev(aIO, hasAPrev);
    if (hasAPrev)
    {
        checkSize
        (
            aPrev, aPrev.size(), ", or remove the file (the first step then"
            " starts without the previous accelerations)"
        );
    }

    IOobject wIO(c.fieldIOobject("wdotPrev", IOobject::READ_IF_PRESENT));
    const bool hasWdot = valid && wIO.typeHeaderOk<IOField<vector>>(true);
    IOField<vector> wdotPrev(wIO, hasWdot);
    if (hasWdot)
    {
        checkSize
        (
            wdotPrev, wdotPrev.size(), ", or remove the file (the first step"
            " then starts without the previous spin rates)"
        );
    }

    // The contact histories: both files or none, one entry per particle and
    // two (2D) or four (3D) state values per contact. (Existence only: in ASCII the compact
    // field's header names the plain field-of-fields class.)
    IOobject ciIO(c.fieldIOobject("contactIds", IOobject::READ_IF_PRESENT));
    IOobject csIO(c.fieldIOobject("contactState", IOobject::READ_IF_PRESENT));
    const bool hasIds =
        valid && ciIO.typeHeaderOk<CompactIOField<Field<label>, label>>(false);
    const bool hasState =
        valid && csIO.typeHeaderOk<CompactIOField<Field<scalar>, scalar>>(false);
    if (hasIds != hasState)
    {
        FatalIOErrorInFunction(hasIds ? csIO.objectPath() : ciIO.objectPath())
            << "The contact history of " << c.time().timeName() << " is"
            << " incomplete: " << (hasIds ? ciIO : csIO).objectPath()
            << " exists but " << (hasIds ? csIO : ciIO).objectPath()
            << " does not (an interrupted write?). Restart from an earlier"
            << " time, or remove both files to start without contact"
            << " histories." << exit(FatalIOError);
    }
    const bool hasContacts = hasIds && hasState;

    // Optional: the fixed grains of a rough bed (absent: none)
    IOobject fIO(c.fieldIOobject("fixed", IOobject::READ_IF_PRESENT));
    const bool hasFixed = valid && fIO.typeHeaderOk<IOField<label>>(true);
    IOField<label> fixed(fIO, hasFixed);
    if (hasFixed) checkSize(fixed, fixed.size(), "");

    CompactIOField<Field<label>, label> cIds(ciIO, hasContacts);
    CompactIOField<Field<scalar>, scalar> cState(csIO, hasContacts);
    if (hasContacts)
    {
        label bad = -1;
        if (cIds.size() == c.size() && cState.size() == c.size())
        {
            // (per contact: the tangential displacement, one value in 2D
            // and three in 3D, the last normal force, the last mean
            // tangential force and the line of centres it acted along
            // (absent in a state written without them: 2 or 4 values);
            // one layout for all; the cloud checks it against the scene's
            // dimension)
            label stride = 0;
            forAll(cIds, i)
            {
                const label n = cIds[i].size(), m = cState[i].size();
                if (!n && !m) continue;
                const label si = n ? m/n : 0;
                if
                (
                    !n || si*n != m
                 || (si != 2 && si != 4 && si != 5 && si != 10)
                 || (stride && si != stride)
                )
                {
                    bad = i;
                    break;
                }
                stride = si;
            }
        }
        else
        {
            bad = 0;
        }
        if (bad >= 0)
        {
            FatalIOErrorInFunction(cState.objectPath())
                << "The contact history of " << c.time().timeName()
                << " does not fit its particles: " << cIds.objectPath()
                << " has " << cIds.size() << " entries and "
                << cState.objectPath() << " " << cState.size() << " for "
                << c.size() << " particles"
                << (cIds.size() == c.size() && cState.size() == c.size()
                    ? " (their contacts differ at particle " + name(bad) + ")"
                    : std::string()).c_str()
                << ". The files come from different times or an interrupted"
                << " write: restart from an earlier time, or remove both"
                << " files to start without contact histories."
                << exit(FatalIOError);
        }
    }

    // Optional: the engine's centres (absent: position(); the cloud
    // checks each against position())
    IOobject xIO(c.fieldIOobject("centre", IOobject::READ_IF_PRESENT));
    const bool hasCentre = valid && xIO.typeHeaderOk<IOField<vector>>(true);
    IOField<vector> centre(xIO, hasCentre);
    if (hasCentre) checkSize(centre, centre.size(), "");

    label i = 0;
    for (aeolianParcel& p : c)
    {
        p.centre_ = hasCentre ? centre[i] : p.position();
        p.d_ = d[i];
        p.rho_ = rho[i];
        p.U_ = U[i];
        p.omega_ = omega[i];
        p.id_ = id[i];
        if (hasAPrev) p.aPrev_ = aPrev[i];
        if (hasWdot) p.wdotPrev_ = wdotPrev[i];
        if (hasFixed) p.fixed_ = fixed[i] != 0;
        if (hasContacts)
        {
            p.contactIds_ = cIds[i];
            p.contactState_ = cState[i];
        }
        ++i;
    }
}


void Foam::aeolianParcel::writeFields(const Cloud<aeolianParcel>& c)
{
    particle::writeFields(c);

    const label np = c.size();

    IOField<scalar> d(c.fieldIOobject("d", IOobject::NO_READ), np);
    IOField<scalar> rho(c.fieldIOobject("rho", IOobject::NO_READ), np);
    IOField<vector> U(c.fieldIOobject("U", IOobject::NO_READ), np);
    IOField<vector> omega(c.fieldIOobject("omega", IOobject::NO_READ), np);
    IOField<label> id(c.fieldIOobject("id", IOobject::NO_READ), np);
    IOField<vector> aPrev(c.fieldIOobject("aPrev", IOobject::NO_READ), np);
    IOField<vector> wdotPrev
    (
        c.fieldIOobject("wdotPrev", IOobject::NO_READ), np
    );
    IOField<label> fixed(c.fieldIOobject("fixed", IOobject::NO_READ), np);
    IOField<vector> centre(c.fieldIOobject("centre", IOobject::NO_READ), np);
    CompactIOField<Field<label>, label> cIds
    (
        c.fieldIOobject("contactIds", IOobject::NO_READ), np
    );
    CompactIOField<Field<scalar>, scalar> cState
    (
        c.fieldIOobject("contactState", IOobject::NO_READ), np
    );

    label i = 0;
    for (const aeolianParcel& p : c)
    {
        d[i] = p.d_;
        rho[i] = p.rho_;
        U[i] = p.U_;
        omega[i] = p.omega_;
        id[i] = p.id_;
        aPrev[i] = p.aPrev_;
        wdotPrev[i] = p.wdotPrev_;
        fixed[i] = p.fixed_;
        centre[i] = p.centre_;
        cIds[i] = p.contactIds_;
        cState[i] = p.contactState_;
        ++i;
    }

    d.write(np > 0);
    rho.write(np > 0);
    U.write(np > 0);
    omega.write(np > 0);
    id.write(np > 0);
    aPrev.write(np > 0);
    wdotPrev.write(np > 0);
    centre.write(np > 0);
    // (only a cloud with fixed grains on some processor has the file)
    label nFixed = 0;
    forAll(fixed, j) nFixed += fixed[j] != 0;
    if (returnReduce(nFixed, sumOp<label>()) > 0) fixed.write(np > 0);
    // The contact lists are always written in binary: in ASCII their class
    // reads as a plain field of fields, which v1912's reconstructPar skips
    // (it would lose the histories)
    cIds.writeObject
    (
        IOstream::BINARY, IOstream::currentVersion,
        c.time().writeCompression(), np > 0
    );
    cState.writeObject
    (
        IOstream::BINARY, IOstream::currentVersion,
        c.time().writeCompression(), np > 0
    );

    // Written last: the number of particles of the saved state (all
    // processors), which a start from this time checks against what it reads
    IOdictionary state
    (
        IOobject
        (
            stateDictName, c.time().timeName(),
            "uniform"/cloud::prefix/c.name(), c.pMesh(),
            IOobject::NO_READ, IOobject::NO_WRITE, false
        )
    );
    state.add("nParticles", returnReduce(np, sumOp<label>()));
    state.regIOobject::writeObject
    (
        IOstream::ASCII, IOstream::currentVersion,
        c.time().writeCompression(), true
    );
}


// * * * * * * * * * * * * * * * IOstream Operators  * * * * * * * * * * * * //

Foam::Ostream& Foam::operator<<(Ostream& os, const aeolianParcel& p)
{
    os  << static_cast<const particle&>(p)
        << token::SPACE << p.d_
        << token::SPACE << p.rho_
        << token::SPACE << p.U_
        << token::SPACE << p.omega_
        << token::SPACE << p.id_
        << token::SPACE << p.aPrev_
        << token::SPACE << p.wdotPrev_
        << token::SPACE << p.fixed_
        << token::SPACE << p.contactIds_
        << token::SPACE << p.contactState_
        << token::SPACE << p.centre_;

    os.check(FUNCTION_NAME);
    return os;
}
