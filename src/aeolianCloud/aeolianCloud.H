/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Class
    Foam::aeolianCloud

Description
    The Lagrangian cloud of soft spheres coupled to the gas.

    The scene's dimension comes from the mesh: one cell thick in z with
    empty front and back patches is a 2D scene in x-y (the engine's Engine<2>:
    spin about z, no z arithmetic); a mesh without empty patches is a 3D
    scene (Engine<3>), its horizontal directions x and z cyclic or bounded
    by walls or reflectors. The choice is made once, at construction; each
    function that touches the engine is a template on the dimension (D),
    called through the scene's.

    An OpenFOAM Cloud of aeolianParcel (so lagrangian files, foamToVTK,
    ParaView, decomposePar and reconstructPar see it) that owns the DEM
    engine (src/DEM). Per gas step (evolve()):
      - each particle's cell is located once (hinted walk, tree fallback);
      - the gas velocity and fluid fraction of that cell are handed to the
        engine, which runs nSubSteps DEM steps with the drag model evaluated
        at the particle's current velocity;
      - the momentum the particles received from the gas is gathered per
        cell for the gas momentum source SU().
    After the gas solve, correctCoupling() applies the implicit part of the
    exchange to the particles, so that the momentum exchanged closes to
    round-off.

    Settings: constant/<cloudName>Properties (see the tutorial).

SourceFiles
    aeolianCloud.C

\*---------------------------------------------------------------------------*/

#ifndef aeolianCloud_H
#define aeolianCloud_H

#include "Cloud.H"
#include "aeolianParcel.H"
#include "volFields.H"
#include "fvMatrices.H"
#include "IOdictionary.H"
#include "OFstream.H"
#include "aeolianDragModel.H"
#include "aeolianContactModel.H"
#include "demEngine.H"
#include "aeolianGhostExchange.H"
#include "aeolianSampler.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

/*---------------------------------------------------------------------------*\
                        Class aeolianCloud Declaration
\*---------------------------------------------------------------------------*/

class aeolianCloud
:
    public Cloud<aeolianParcel>
{
public:

    template<int D> using engineD = aeolian::dem::Engine<D>;

private:

    // Private data

        const fvMesh& mesh_;

        //- Settings dictionary
        IOdictionary dict_;

        //- Gas density, viscosity (uniform), velocity
        const dimensionedScalar rhoc_;
        const dimensionedScalar muc_;
        const volVectorField& Uc_;
        const vector g_;

        //- DEM sub-steps per gas step
        label nSubSteps_;

        //- Gas steps between spatial sorts of the grains (0: never)
        label sortInterval_;

        //- Floor of the fluid fraction
        scalar alphaMin_;

        //- Void fraction model: each grain's volume in the cell of its
        //  centre (false, the paper's eq 4) or divided among the cells its
        //  sphere overlaps (true)
        bool divided_ = false;

        //- Void fraction 'spread': as divided in x, and in y each grain's
        //  volume spread evenly over a segment of height spreadHeight_
        //  centred on it (> 0: this model)
        scalar spreadHeight_ = 0;

        //- Bounding boxes of the cells (divided and spread void fraction),
        //  the least cell height
        List<boundBox> cellBox_;
        scalar minCellHeight_ = 0;

        //- The scene's dimension: 2 (x-y, one cell thick in z) or 3
        int dim_ = 2;

        //- Mesh extent in z: the slab's thickness (2D) or the span (3D),
        //  and its mid-plane
        scalar thickness_, zMid_;

        //- Periodic lengths (0: not periodic) and origin of the domain
        vector L_, origin_;
        scalar width_;

        //- This processor's bounding box (its mesh's points)
        boundBox localBounds_;

        //- Ghosts and migration between processors (parallel runs), of
        //  the scene's dimension
        autoPtr<aeolianGhostExchange<2>> exchange2_;
        autoPtr<aeolianGhostExchange<3>> exchange3_;

        //- The engine of the scene's dimension (the other is not made)
        autoPtr<engineD<2>> engine2_;
        autoPtr<engineD<3>> engine3_;
        autoPtr<aeolianDragModel> drag_;

        //- The contact law (contactModel) the engine is set up with
        autoPtr<aeolianContactModel> contactModel_;

        //- Cell of each engine particle (located once per gas step)
        labelList cellOf_;

        //- Effective implicit drag coefficient per engine particle [kg/s]
        scalarField betaEff_;

        //- The bed's fixed layer (bedInit/fixedLayer: none, regular,
        //  random) and whether the engine has fixed classes (a fixed layer
        //  asked for, or fixed grains in the state)
        word fixedLayer_ = "none";
        bool usesFixed_ = false;

        //- correctCoupling has run since the last evolve (gasStepDrag)
        bool stepDragValid_ = false;

        //- Fields
        volScalarField alphac_;
        volVectorField::Internal UTrans_;   // momentum to particles [kg m/s]
        volScalarField::Internal UCoeff_;   // implicit coefficient [kg/s]

        //- Gas velocity per cell that the particles saw in the sub-steps
        vectorField UcSeen_;

        //- Forwards the contacts of a sampled step to several samplers
        struct MultiSampler
        :
            public aeolian::dem::ContactSampler<2>,
            public aeolian::dem::ContactSampler<3>
        {
            DynamicList<aeolianSampler*> targets;
            virtual void contact(const aeolian::dem::ContactSample<2>& c)
            {
                for (aeolianSampler* t : targets) t->contact(c);
            }
            virtual void contact(const aeolian::dem::ContactSample<3>& c)
            {
                for (aeolianSampler* t : targets) t->contact(c);
            }
        };
        MultiSampler multiSampler_;

        //- Registered samplers (not owned)
        DynamicList<aeolianSampler*> samplers_;

        //- DEM steps done by this cloud
        label demStep_;

        //- Relative mismatch of the momentum exchanged in the last gas
        //  step (grains' gain + gas's gain)/(|gains|)
        scalar exchangeMismatch_;

        //- Counters
        label nLost_;
        label nAlphaFloor_;

        //- Run-time guards: the engine's reports as OpenFOAM warnings and
        //  errors, and the cloud's own checks after every DEM step
        struct GuardReporter
        :
            public aeolian::dem::GuardHandler
        {
            aeolianCloud& cloud;
            label alphaFloorReported = 0;
            label alphaFloorChecked = 0;
            explicit GuardReporter(aeolianCloud& c) : cloud(c) {}
            virtual void warning(const std::string& msg);
            virtual void error(const std::string& msg);
            virtual void afterStep();
        };
        GuardReporter guard_{*this};

        //- Lost particles allowed before the run stops (-1: no limit)
        label maxLost_ = -1;

        //- Fraction of the cells at alphaMin above which the log warns
        scalar alphaFloorWarn_ = 0.05;

        //- The case starts without grains on purpose (cloudProperties
        //  startEmpty): no grains read is then no error
        bool startEmpty_ = false;

        //- The size classes of 'particle' (grainClasses, read once by
        //  buildEngine): the first species of the engine, in this order;
        //  with several, their mass fluxes are logged
        List<Pair<scalar>> classes_;

        //- Log
        autoPtr<OFstream> logFile_;
        scalar cpuDEM_, cpuCoupling_;


    // Private member functions

        //- The engine and the exchange of dimension D (the scene's)
        template<int D> engineD<D>& eng() const;
        template<int D> aeolianGhostExchange<D>* exch() const;

        void readSettings();
        void buildEngine();
        template<int D> void buildEngineD();

        //- The state read at the start against the count it was saved
        //  with (time/uniform/lagrangian/<cloud>/cloudState) and itself:
        //  a damaged or missing state is a FatalError naming the file
        void checkStartState() const;

        //- No two grains closer than (1 - overlapAbort) of their contact
        //  distance, and no duplicate ids (at a start and after the bed is
        //  made): such a state would blow up or divide by zero
        void checkGrainsApart() const;
        template<int D> void checkGrainsApartD() const;
        void loadParcels();
        template<int D> void loadParcelsD();

        //- x (and z in 3D) wrapped into the periodic domain (unchanged
        //  where not periodic)
        point wrap(const point& x) const;

        //- Position of engine particle i as the engine holds it (on the
        //  mid-plane in 2D; outside the periodic box between the engine's
        //  neighbour-list builds), and wrapped into the mesh
        template<int D> point enginePoint(const label i) const;
        template<int D> point meshPoint(const label i) const;

        void locate();
        template<int D> void locateD();
        //- Every sortInterval gas steps: the engine's grains (and cellOf_)
        //  in spatial order
        template<int D> void sortGrainsD();
        void computeAlpha();
        template<int D> void computeAlphaD();

        //- The volume of grain i over the cells its sphere overlaps:
        //  (cell, fraction) pairs, the fractions summing to 1
        template<int D>
        void divideGrain
        (
            label i, DynamicList<label>& cells, DynamicList<scalar>& w
        ) const;

        //- Cell boxes and the checks of the divided model
        void setUpDivided();
        //- locate, computeAlpha, and the gas each particle sees
        template<int D> void seeGasD();
        template<int D> void storeParcelsD();
        template<int D> void evolveD();
        template<int D> void sampleStateD(aeolianSampler& sampler);
        template<int D> void settleD(const scalar duration);
        template<int D> void correctCouplingD();
        template<int D> scalar bedSurfaceD() const;
        template<int D> void writeLogLineD();
        template<int D> void checkDampingD() const;

        // Input and run-time checks (robustness)


            //- All the keys of the settings and its sub-dictionaries
            void checkSettingsKeys() const;

            //- Warn about an over-damped contact law (no release)
            void checkDamping() const;

            //- Stop above maxLost lost particles; warn about alpha_f at
            //  its floor in many cells (called after every DEM step)
            void checkRunGuards();


public:

    //- Refuse the entries of dict that are not in allowed, with a "Did you
    //  mean" hint and the allowed list (a misspelt entry would otherwise be
    //  ignored and its default used), except those alsoAllowed accepts;
    //  the project's dictionaries share it
    static void checkKeys
    (
        const dictionary& dict,
        const wordList& allowed,
        bool (*alsoAllowed)(const word&) = nullptr
    );

    //- The grain classes of the 'particle' dictionary: (diameter, mass
    //  fraction) pairs, the fractions summing to 1. One class d unless
    //  'sizes ((d1 f1) (d2 f2) ...)' or 'logNormal { median; sigmaG; min;
    //  max; nClasses; }' (mass fractions of a log-normal mass distribution
    //  on nClasses log-spaced sizes) is given; checked, FatalIOError
    //  naming the entry otherwise
    static List<Pair<scalar>> grainClasses(const dictionary& particleDict);

    //- Runtime type information
    TypeName("aeolianCloud");


    // Constructors

        aeolianCloud
        (
            const word& cloudName,
            const volVectorField& Uc,
            const dimensionedScalar& rhoc,
            const dimensionedScalar& muc,
            const dimensionedVector& g,
            const bool readFields = true
        );


    //- Destructor
    virtual ~aeolianCloud() = default;


    // Member functions

        //- One gas step: locate, couple, DEM sub-steps
        void evolve();

        //- Re-read the parcels into the engine (after adding parcels)
        void reload()
        {
            loadParcels(); checkGrainsApart(); locate(); computeAlpha();
        }

        //- The scene's dimension: 2 (x-y, one cell thick in z) or 3
        int dim() const { return dim_; }

        //- DEM alone (wind off, no drag) for a given time
        void settle(const scalar duration);

        //- Post-processing of a saved time (-postProcess): the sampler
        //  sees the saved state through one DEM step from it in the saved
        //  gas field (particles at the start of the step, contact forces
        //  averaged over it), and the exchange fields (SUexplicit,
        //  SUimplicit) hold that step's drag. The saved time is not
        //  changed: nothing is written.
        void sampleState(aeolianSampler& sampler);

        //- After the gas solve: implicit part of the drag to the particles
        void correctCoupling();

        //- Fluid fraction alpha_f (floored at alphaMin)
        const volScalarField& alphac() const { return alphac_; }

        //- Gas momentum source [N] as a matrix (semi-implicit)
        tmp<fvVectorMatrix> SU(volVectorField& U) const;

        //- Explicit part of the source per volume [N/m^3] and implicit
        //  coefficient per volume [kg/m^3/s] (for the pressure equation)
        tmp<volVectorField::Internal> SUexplicit() const;
        tmp<volScalarField::Internal> SUimplicit() const;

        //- Settings dictionary
        const dictionary& dict() const { return dict_; }

        //- Register / unregister a sampler
        void addSampler(aeolianSampler* s) { samplers_.append(s); }
        void removeSampler(aeolianSampler* s);

        //- The size classes of 'particle' (diameter, mass fraction)
        const List<Pair<scalar>>& classes() const { return classes_; }

        //- The grains of this processor, as samplers see them
        aeolianGrains grains() const;

        //- After correctCoupling, until the next evolve: the cell of grain
        //  i (as grains() orders them) and the gas's force on it over the
        //  gas step (the sub-steps' drag and the implicit correction: its
        //  sum over a cell's grains is minus the cell's gas source);
        //  false if there is none (no coupled step yet, -postProcess)
        bool gasStepDrag(const label i, label& cell, vector& force) const;

        //- The bed's fixed layer (bedInit/fixedLayer)
        const word& fixedLayer() const { return fixedLayer_; }

        //- Gravity [m/s^2]
        const vector& g() const { return g_; }

        //- Number of particles (global)
        label nParticles() const;

        //- The DEM time step [s] (a gas step is a whole number of them)
        scalar demDeltaT() const;

        //- Bed surface height: where the horizontally averaged solid
        //  fraction (bins two diameters thick) falls below half of its
        //  maximum, interpolated between bin centres
        scalar bedSurface() const;

        //- Relative mismatch of the momentum exchanged in the last gas step
        scalar exchangeMismatch() const { return exchangeMismatch_; }

        //- Particles lost (left the mesh) so far
        label nLost() const { return nLost_; }

        //- Extent in z: the slab thickness of a 2D scene (one particle
        //  diameter in the paper's case), the span of a 3D one
        scalar thickness() const { return thickness_; }

        //- Write: parcels get the engine state first
        virtual bool writeObject
        (
            IOstream::streamFormat fmt,
            IOstream::versionNumber ver,
            IOstream::compressionType cmp,
            const bool valid
        ) const;
};


} // End namespace Foam

#endif
