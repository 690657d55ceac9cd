/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Class
    Foam::functionObjects::stressProfiles

Description
    Horizontally and time-averaged profiles of the stresses of a wind-blown
    sand bed (the paper's section 3): per height bin particle count, rho_m,
    u, v, u'v', R_xy = -rho_m u'v', R_mean = -rho_m u v (the grains'
    mean-flow momentum flux), mass flux, collision pairs, drag force
    density, gas velocity and fluid fraction; per plane (bin edge) the
    collision stress of the straddling contacts, the gas shear stress
    alpha_f rho (nu + nu_t) dU_x/dy, and their sum with R_xy. Every mean
    has a standard error from batch means and a sample count. The math is
    in aeolian::StressProfileBins (mesh-free, unit tested).

    Usage (system/controlDict functions, or #includeFunc-style file):
    \verbatim
    stressProfiles1
    {
        type            stressProfiles;
        libs            ("libaeolianFunctionObjects.so");
        writeControl    writeTime;      // profiles.dat at write times
        cloud           cloud;          // name of the aeolianCloud
        U               U.air;
        nut             nut.air;        // absent: laminar
        rho             1.2;            // default: rho.air, transportProperties
        nu              1.4875e-5;      // default: nu, transportProperties
        timeStart       3;
        timeEnd         9;
        sampleInterval  10;             // DEM steps between particle samples
        nBatches        10;             // batches for the standard errors
        topStress       14.7;           // [Pa] for the budget (header only)

        // bins: one of
        nBins 100; y0 0; y1 0.35;       // equal bins
        // edges (0 1e-3 2e-3 ...);     // explicit
        // grading geometric; firstHeight 1e-4; nBins 40; y0 0; y1 0.35;
    }
    \endverbatim

    Input: an entry not listed above, nor one that OpenFOAM reads for a
    functionObject (type, libs, log, enabled, region, subRegion, the
    write/execute controls, the trigger and time-step ramp controls), is
    refused (a misspelt one would be ignored); so are timeEnd <= timeStart,
    nBins, sampleInterval or nBatches < 1, y1 <= y0, a firstHeight outside
    (0, (y1 - y0)/nBins], edges that do not increase strictly, rho or
    nu <= 0, a grading other than uniform or geometric and numbers that are
    not finite. -postProcess: a saved time without grains while another
    saved time has them (its lagrangian data lost) is an error.

    Sign conventions (see stressProfileBins.H): sigma_xy is the x-force of
    the upper bodies on the lower ones per area (tension-positive, like the
    gas shear stress); sigma_yy = minus the y-force of the upper on the
    lower bodies per area (compression-positive: a resting bed gives its
    weight above h). A wall is the lower body of its contacts.

    Gas shear: on every mesh face with a y normal (internal faces and the
    wall and top patches) the x-momentum flux of the solver's own viscous
    term, tau_f = rho [(alpha nu_eff)_f snGrad(U_x) + (alpha nu_eff
    dev2(T(grad U)))_f,yx], with the face interpolation the momentum
    equation uses, summed per face height; the profile is interpolated
    linearly in height to the bin edges (clamped at the ends): between two
    face levels, inside one row of cells, where the gas of a cell counts
    by volume on either side of a plane. R_gas = -rho alpha_f U_x U_y on
    the same faces (the resolved gas momentum flux). dPdt: rate of change of
    the x-momentum (gas and particles) above h per area, from the first and
    last gas sample of each batch: in any state, not only the steady one,
    topStress - dPdt = total + R_gas + R_mean_h, where R_mean_h is the
    grains' mean-flow flux -rho_m u v at the plane (the particle analogue of
    R_gas; R_xy holds only the fluctuations about each bin's window mean).
    In a steady state v = 0, R_mean_h and dPdt vanish and the paper's
    budget total = topStress remains. (Not included: the x pressure
    gradient alpha_f dp/dx, zero on average in a periodic channel.)

    The plane budget (method of planes, stressProfileBins.H): every DEM
    step of the window, the grains whose centres cross a bin edge give
    their momentum to K_xy (x) and K_yy (y); each gas step, the drag of
    every grain with its cell's reaction gives D_x (the drag between the
    gas below a plane and the grains above it, or the other way) and
    Fy_above. The column plane = (tau_gas - D_x) + R_gas + sigma_xy + K_xy
    + dPdt equals the top stress at every plane in any state, also through
    the rows of a bed; planeY = sigma_yy + K_yy + Fy_above + Fy_reflect
    - dPydt = W_above (the weight of the grains above h per area, dPydt
    the rate of their vertical momentum above h, Fy_reflect the push of
    horizontal reflecting planes such as a specular top) checks the
    collision stress through the rows. It costs about 3 % of the time
    loop of the tutorial while the window is open (the crossings' pass over
    the grains every DEM step). -postProcess sees saved times only: no
    crossings, no plane budget.

    Drag per bin: force density on the particles, from the cloud's exchange
    (explicit part UTrans/dt plus the implicit correction), cells split
    among bins by their height overlap.

    Output: postProcessing/<name>/<startTime>/profiles.dat: block 0 (bins)
    and block 1 (edges), separated by two blank lines (gnuplot index).
    Post-processing of saved times:
    \verbatim
    aeolianDPMFoam -postProcess -func stressProfiles -time '3:9'
    aeolianDPMFoam -postProcess -time '3:9'   # the controlDict's functions
    \endverbatim
    (-func reads system/stressProfiles, a dictionary like the one above.)
    Each saved time in the window is one sample (one batch in nBatches):
    the particles as saved, the contact forces of one DEM step from the
    saved state (positions, velocities, contact histories) in the saved gas
    field, the gas stresses of the saved fields, the drag of that step.
    The averages start afresh (the run's state is not read) and go to
    postProcessing/<name>/<first time processed>/profiles.dat.
    Restart: the sums are kept in the functionObject state
    (uniform/functionObjects/functionObjectProperties); the master keeps the
    totals in parallel. Costs nothing when absent; when present, a pass over
    the particles every sampleInterval DEM steps and over the contacts of
    that step, and a pass over the faces per gas step.

SourceFiles
    stressProfiles.C

\*---------------------------------------------------------------------------*/

#ifndef functionObjects_stressProfiles_H
#define functionObjects_stressProfiles_H

#include "fvMeshFunctionObject.H"
#include "aeolianCloud.H"
#include "stressProfileBins.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace functionObjects
{

class stressProfiles
:
    public fvMeshFunctionObject,
    public aeolianSampler
{
    // Private data

        word cloudName_, UName_, nutName_;
        scalar rho_, nu_;
        scalar timeStart_, timeEnd_;
        label sampleInterval_;
        label nBatches_;
        scalar topStress_;

        //- topStress given in the dictionary (else rho |tau| of U's
        //  fixedShearStress patch, aeolianTopShear)
        bool topStressGiven_ = false;
        bool topStressChecked_ = false;

        //- topStress_ from U's fixedShearStress patch unless given (then a
        //  warning if the two disagree)
        void topStressFromWind();

        autoPtr<aeolian::StressProfileBins> bins_;

        aeolianCloud* cloud_;

        //- Horizontal faces: internal (face, level, sign) and boundary
        //  (patch, face, level, sign)
        labelList ifFace_, ifLevel_;
        scalarList ifSign_;
        labelList bfPatch_, bfFace_, bfLevel_;
        scalarList bfSign_;
        //- Global distinct face heights and the edge interpolation
        scalarList levels_;
        labelList edgeL0_, edgeL1_;
        scalarList edgeW_;

        //- Cell-bin overlaps (cell, bin, fraction of the cell)
        labelList cbCell_, cbBin_;
        scalarList cbFrac_;
        //- Cell height extents
        scalarList cellYmin_, cellYmax_;
        //- ... and the side of each cell's lower face
        labelList cellSideLo_;


        bool geometryDone_;

        //- Reference gas step: that of the window's first gas sample; each
        //  gas sample weighs its step over it (1 for a fixed step), so the
        //  gas profiles are time means with an adjustable step too
        //  (-1: none yet)
        scalar gasDeltaT_;

        //- The step changed inside the window (reported once)
        bool gasStepVaried_;

        //- -postProcess: the first saved time processed (output folder)
        word postStart_;

        //- -postProcess: the last saved time processed (its value)
        scalar postLast_;

        //- Side of each grain (StressProfileBins::side) during a gas step
        std::vector<int> side_;
        //- ... and the heights that bound it, [lo, hi) (-inf and +inf
        //  outside the edges): a grain still between them did not cross
        std::vector<double> sideLo_, sideHi_;
        //- Whether side_ holds the grains' sides now (from beginGasStep
        //  to the end of the gas step)
        bool sideCurrent_ = false;

        //- Grain i's side to k (and its bounds)
        void setSide(const int i, const int k);

        //- Whether side_ holds the sides of these grains (current: within
        //  the gas step's DEM steps or just after them)
        bool sidesKnown(const bool current, const aeolianGrains&) const;

        //- Momentum given by each reflecting plane so far (y), at the
        //  last step; a plane that is not horizontal warned about once
        std::vector<double> reflected_;
        bool reflectWarned_ = false;

        //- The momentum above each edge at the latest gas sample (this
        //  processor's part) and its time: the next batch's baseline
        bool havePrev_;
        std::vector<double> Pprev_;
        scalar tPrev_;

        //- The grains' momentum above each edge at the start of the gas
        //  step of time index startGrainsTime_ (the window's first)
        std::vector<double> startGrains_;
        label startGrainsTime_ = -1;


    // Private member functions

        void readBins(const dictionary&);

        //- One contact of a 2D or a 3D scene
        template<int D>
        void contactD(const aeolian::dem::ContactSample<D>&);

        bool findCloud();
        //- -postProcess: FatalError if this saved time has no grains while
        //  its cloud folder, or that of another saved time, has them, or
        //  if a saved time of the window since the last one processed has
        //  no cloud data (the cloud refused it: skipped with a warning)
        void checkSavedCloud() const;
        void buildGeometry();
        void setBatchOf(const scalar t);
        //- The x-momentum (gas and grains) above each edge, this
        //  processor's part, then the grains' y-momentum (2 nEdges)
        void momentumAbove(std::vector<double>& P) const;
        //- The gas's part of it (added to P[0, nEdges))
        void gasMomentumAbove
        (
            const volVectorField& U, const volScalarField& alpha,
            std::vector<double>& P
        ) const;
        //- The grains' part (added to P)
        void grainMomentumAbove
        (
            const aeolianGrains&, std::vector<double>& P
        ) const;
        void writeProfiles();
        void storeState();
        void restoreState();

        stressProfiles(const stressProfiles&) = delete;
        void operator=(const stressProfiles&) = delete;


public:

    TypeName("stressProfiles");


    stressProfiles
    (
        const word& name,
        const Time& runTime,
        const dictionary& dict
    );

    virtual ~stressProfiles();


    // functionObject

        virtual bool read(const dictionary&);
        virtual bool execute();
        virtual bool write();
        virtual bool end();

    // aeolianSampler

        virtual label interval() const { return sampleInterval_; }
        virtual bool active(const scalar t) const
        {
            return t >= timeStart_ && t <= timeEnd_;
        }
        virtual void beginSample(const aeolianGrains&);
        virtual void contact(const aeolian::dem::ContactSample<2>&);
        virtual void contact(const aeolian::dem::ContactSample<3>&);
        virtual void endSample() {}
        virtual bool everyStep() const
        {
            return !functionObject::postProcess;
        }
        virtual void beginGasStep(const aeolianGrains&);
        virtual void afterStep(const aeolianGrains&, const scalar dt);
};


} // End namespace functionObjects
} // End namespace Foam

#endif
