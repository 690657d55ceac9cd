/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Class
    Foam::aeolianParcel

Description
    A soft sphere of the aeolian cloud: diameter, density, velocity, spin,
    a stable global id, the mean acceleration of its last DEM step (part of
    the exact restart state) and the contact histories it owns (those with
    a partner of higher id, and its wall contacts).

    Between writes the DEM engine holds the state; the parcel is brought up
    to date before every write (aeolianCloud::writeObject).

\*---------------------------------------------------------------------------*/

#ifndef aeolianParcel_H
#define aeolianParcel_H

#include "particle.H"
#include "IOstream.H"
#include "autoPtr.H"
#include "labelList.H"
#include "scalarList.H"

namespace Foam
{

class aeolianParcel;
Ostream& operator<<(Ostream&, const aeolianParcel&);

class aeolianParcel
:
    public particle
{
    // Private data

        scalar d_;
        scalar rho_;
        vector U_;
        vector omega_;
        label id_;
        vector aPrev_;
        //- The mean spin rate of the last step [1/s^2]
        vector wdotPrev_;

        //- Of a fixed class (a glued grain of a rough bed): 0 or 1
        label fixed_;

        //- Owned contact histories: partner id (wall w: -(w+1)) and state
        //  (tangential displacement, previous normal force) per entry
        labelList contactIds_;
        scalarList contactState_;

        //- The centre as the engine holds it, to the last bit (the
        //  barycentric coordinates of OpenFOAM's particle round it, and
        //  between its neighbour-list builds the engine keeps a grain that
        //  crossed a periodic boundary on the far side): the field
        //  'centre'; the cloud uses it where its periodic image is
        //  position()
        vector centre_;


public:

    //- Name of the dictionary (time/uniform/lagrangian/<cloud>/) holding
    //  the particle count of a saved state, written after the fields
    static const word stateDictName;

    friend class Cloud<aeolianParcel>;

    // Constructors

        //- From position and cell
        aeolianParcel
        (
            const polyMesh& mesh,
            const vector& position,
            const label celli,
            const scalar d,
            const scalar rho,
            const label id
        );

        //- From stream
        aeolianParcel
        (
            const polyMesh& mesh,
            Istream& is,
            bool readFields = true,
            bool newFormat = true
        );

        virtual autoPtr<particle> clone() const
        {
            return autoPtr<particle>(new aeolianParcel(*this));
        }

        class iNew
        {
            const polyMesh& mesh_;

        public:

            iNew(const polyMesh& mesh) : mesh_(mesh) {}

            autoPtr<aeolianParcel> operator()(Istream& is) const
            {
                return autoPtr<aeolianParcel>::New(mesh_, is, true);
            }
        };


    // Member functions

        scalar d() const { return d_; }
        scalar rho() const { return rho_; }
        const vector& U() const { return U_; }
        const vector& omega() const { return omega_; }
        label id() const { return id_; }
        const vector& aPrev() const { return aPrev_; }
        const vector& wdotPrev() const { return wdotPrev_; }

        //- The centre [m]: the engine's, to the last bit, when it was
        //  written with the parcel (position() otherwise)
        const vector& centre() const { return centre_; }
        void setCentre(const vector& x) { centre_ = x; }
        bool fixed() const { return fixed_ != 0; }
        void setFixed(const bool f) { fixed_ = f; }
        const labelList& contactIds() const { return contactIds_; }
        const scalarList& contactState() const { return contactState_; }

        void setState
        (
            const vector& U, const vector& omega, const vector& aPrev,
            const vector& wdotPrev
        )
        {
            U_ = U; omega_ = omega; aPrev_ = aPrev; wdotPrev_ = wdotPrev;
        }

        void setContacts(const labelList& ids, const scalarList& state)
        {
            contactIds_ = ids; contactState_ = state;
        }

        //- Velocities follow a transformation (cyclic patches)
        virtual void transformProperties(const tensor& T);
        virtual void transformProperties(const vector& separation);


    // I-O

        static void readFields(Cloud<aeolianParcel>& c);
        static void writeFields(const Cloud<aeolianParcel>& c);

        friend Ostream& operator<<(Ostream&, const aeolianParcel&);
};

} // End namespace Foam

#endif
