/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Class
    Foam::aeolianDragModel

Description
    Run-time selectable drag on one grain, F = beta (u_f - u_p), seen by the
    DEM engine through aeolian::dem::DragLaw.

    Selected in constant/cloudProperties:
        drag
        {
            type    DiFelice;       // or SchillerNaumann
        }

\*---------------------------------------------------------------------------*/

#ifndef aeolianDragModel_H
#define aeolianDragModel_H

#include "dictionary.H"
#include "runTimeSelectionTables.H"
#include "autoPtr.H"
#include "demEngine.H"

namespace Foam
{

class aeolianDragModel
:
    public aeolian::dem::DragLaw
{
protected:

        //- Gas density [kg/m^3] and dynamic viscosity [Pa s]
        const scalar rhoc_;
        const scalar muc_;

        //- Standard sphere drag coefficient (Schiller-Naumann; 0.44 above
        //  Re = 1000) times Re, finite as Re -> 0
        static scalar CdRe(const scalar Re)
        {
            return Re < 1000 ? 24*(1 + 0.15*std::pow(Re, 0.687)) : 0.44*Re;
        }


public:

    TypeName("aeolianDragModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        aeolianDragModel,
        dictionary,
        (const dictionary& dict, const scalar rhoc, const scalar muc),
        (dict, rhoc, muc)
    );

    aeolianDragModel(const dictionary&, const scalar rhoc, const scalar muc)
    :
        rhoc_(rhoc), muc_(muc)
    {}

    //- Select from the 'drag' sub-dictionary (its 'type' entry)
    static autoPtr<aeolianDragModel> New
    (
        const dictionary& dict, const scalar rhoc, const scalar muc
    );

    virtual ~aeolianDragModel() = default;
};

} // End namespace Foam

#endif
