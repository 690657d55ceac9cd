/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Class
    Foam::faceFluxReconstruct

Description
    fvc::reconstruct of a face flux field with the mesh's part computed
    once: the result is the same expression as OpenFOAM's,
        inv(surfaceSum(SfHat*Sf)) & surfaceSum(SfHat*ssf),
    with extrapolatedCalculated patches, but SfHat = Sf/|Sf| and the
    inverse of the cell tensor, which only depend on the (static) mesh, are
    kept instead of being rebuilt in each of the three calls per gas step.

\*---------------------------------------------------------------------------*/

#ifndef faceFluxReconstruct_H
#define faceFluxReconstruct_H

#include "fvCFD.H"
#include "extrapolatedCalculatedFvPatchFields.H"

namespace Foam
{

class faceFluxReconstruct
{
    const fvMesh& mesh_;
    const surfaceVectorField SfHat_;
    const volTensorField invT_;

public:

    explicit faceFluxReconstruct(const fvMesh& mesh)
    :
        mesh_(mesh),
        SfHat_(mesh.Sf()/mesh.magSf()),
        invT_(inv(fvc::surfaceSum(SfHat_*mesh.Sf())))
    {
        if (mesh.moving() || mesh.changing())
        {
            FatalErrorInFunction
                << "aeolianDPMFoam keeps the reconstruction tensors of a"
                << " static mesh; this mesh moves or changes"
                << exit(FatalError);
        }
    }

    tmp<volVectorField> operator()(const surfaceScalarField& ssf) const
    {
        tmp<volVectorField> tr
        (
            new volVectorField
            (
                IOobject
                (
                    "volIntegrate(" + ssf.name() + ')',
                    ssf.instance(),
                    mesh_,
                    IOobject::NO_READ,
                    IOobject::NO_WRITE
                ),
                invT_ & fvc::surfaceSum(SfHat_*ssf),
                extrapolatedCalculatedFvPatchField<vector>::typeName
            )
        );
        tr.ref().correctBoundaryConditions();
        return tr;
    }

    tmp<volVectorField> operator()(const tmp<surfaceScalarField>& tssf) const
    {
        tmp<volVectorField> tr((*this)(tssf()));
        tssf.clear();
        return tr;
    }
};

} // End namespace Foam

#endif
