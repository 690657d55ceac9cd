/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Class
    Foam::aeolianContactModel

Description
    Run-time selectable contact law of the grains and the walls: reads its
    coefficients into the engine's aeolian::dem::Material, whose law the
    engine's contact pass is instantiated for (the hot loop stays inline).

    Selected in constant/cloudProperties:
        contactModel    linearSpringDashpot;    // or hertzMindlin
        linearSpringDashpotCoeffs
        {
            kn 1500; etan 0.002; kt 1500; etat 0.002; mu 0.4;
            // the wall's law: entries that differ from the grains'
            wall { mu 0.5; }
        }

\*---------------------------------------------------------------------------*/

#ifndef aeolianContactModel_H
#define aeolianContactModel_H

#include "dictionary.H"
#include "runTimeSelectionTables.H"
#include "autoPtr.H"
#include "demMaterial.H"

namespace Foam
{

class aeolianContactModel
{
protected:

        //- The model's coefficients (<type>Coeffs)
        const dictionary coeffs_;

        //- The laws of the grains' pairs and of a grain against a wall
        aeolian::dem::Material pair_, wall_;

        //- Read the law from dict, the entries it lacks from parent (the
        //  wall's dictionary over the grains'; parent null: the grains')
        virtual aeolian::dem::Material read
        (
            const dictionary& dict, const dictionary* parent
        ) const = 0;

        //- The entries the model reads (for the key check)
        virtual wordList entries() const = 0;

        //- The law's name and one law's coefficients, for summary()
        virtual string title() const = 0;
        virtual string describe(const aeolian::dem::Material& m) const = 0;

        //- Check the keys and read pair_ and wall_ (the derived
        //  constructors call it)
        void readLaws();

        //- The friction and rolling friction entries, common to the models
        static void readFriction
        (
            aeolian::dem::Material& m, const dictionary& dict,
            const dictionary* parent
        );


public:

    TypeName("aeolianContactModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        aeolianContactModel,
        dictionary,
        (const dictionary& coeffs),
        (coeffs)
    );

    explicit aeolianContactModel(const dictionary& coeffs);

    //- Select from the cloud's dictionary (contactModel, <type>Coeffs)
    static autoPtr<aeolianContactModel> New(const dictionary& cloudDict);

    //- FatalIOError with the new form if the cloud's dictionary has the
    //  former 'contact' or 'wallContact' dictionaries
    static void refuseFormerForm(const dictionary& cloudDict);

    //- Whether a cloud dictionary entry is a contact model's Coeffs
    //  dictionary (the selected one or another a case keeps to switch to)
    static bool isCoeffsEntry(const word& key);

    virtual ~aeolianContactModel() = default;

    const aeolian::dem::Material& pair() const { return pair_; }
    const aeolian::dem::Material& wall() const { return wall_; }

    //- Warn about set-ups the law cannot do well (mLightest: the lightest
    //  grain's mass)
    virtual void check(const scalar mLightest, const bool hasWalls) const
    {}

    //- The law's name and coefficients for the log (and the wall's where
    //  they differ)
    string summary() const;
};

} // End namespace Foam

#endif

// ************************************************************************* //
