/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Description
    Gas momentum, per unit gas density:
        d(alpha U)/dt + div(alpha phi U) - U [d(alpha)/dt + div(alpha phi)]
      + div(alpha R_eff) = SU/rho - grad(p) + g        (p, g: see pEqn.H)
    The continuity term removes the part of the convection that the
    discrete continuity error would add. SU carries only its implicit
    coefficient here; its explicit part and gravity are face fluxes.
\*---------------------------------------------------------------------------*/

fvVectorMatrix UcEqn
(
    fvm::ddt(alphac, Uc)
  + fvm::div(alphaPhic, Uc)
  - fvm::Sp(fvc::ddt(alphac) + fvc::div(alphaPhic), Uc)
  + continuousPhaseTurbulence->divDevRhoReff(Uc)
 ==
    (1.0/rhocValue)*cloudSU
);

UcEqn.relax();

// Inverse diagonal (includes the implicit drag coefficient)
volScalarField rAUc(1.0/UcEqn.A());
surfaceScalarField rAUcf("Dp", fvc::interpolate(rAUc));

// Face flux of the explicit body forces: particle drag and gravity
surfaceScalarField phicSUSu
(
    fvc::flux(rAUc*cloudVolSUSu/rhocValue)
  + rAUcf*(g & mesh.Sf())
);

if (pimple.momentumPredictor())
{
    solve
    (
        UcEqn
     ==
        reconstructFlux(phicSUSu/rAUcf - fvc::snGrad(p)*mesh.magSf())
    );
}
