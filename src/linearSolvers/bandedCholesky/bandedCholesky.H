/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Class
    Foam::bandedCholesky

Description
    Exact banded LDL^T (Cholesky without square roots) factorisation of a
    symmetric lduMatrix, used as a preconditioner of PCG.

    The factor covers the matrix's own cells and its cyclic couplings; on
    one processor it is therefore the exact inverse and PCG converges in
    one iteration (to round-off, whatever the tolerance). Couplings of
    other kinds (cyclicAMI, ...) are left out.

    In a decomposed case ('parallel gathered', the default) the matrix of
    all processors, processor and cyclic couplings included, is gathered
    on the master, ordered by cell centres for the narrowest band and
    factorised there; each preconditioning gathers the residual on the
    master, which solves and scatters the result: PCG converges in one
    iteration as in serial, for two small messages per iteration.
    'parallel blockJacobi' leaves the processor couplings out instead:
    each processor applies the exact inverse of its own cells and PCG
    iterates over the couplings (tens of iterations for a tight tolerance).

    Meant for the small 2D meshes of bed and saltation cases, where the
    cell numbering of blockMesh gives a narrow band (one row of cells):
    on the 30 x 60 tutorial mesh (bandwidth 30) a factorisation costs
    about n b^2/2 = 0.8 million multiply-adds and a solve 2 n b. The
    factor is kept between solves and reused as long as the matrix
    coefficients are bitwise the same (the pressure matrix of PISO's
    correctors within a time step), so a time step factorises once.

    With reuseIterations N > 0 the factor of an earlier matrix of the same
    field (the same cells, faces and couplings; other coefficients) is
    kept as the preconditioner while the solves with it converge in at
    most N PCG iterations: it is the exact inverse of a nearby symmetric
    definite matrix, so PCG still converges, to the solver's tolerance
    instead of round-off, in a few iterations while the matrix drifts
    slowly from one time step to the next. The first solve that needs more
    than N iterations makes the next one factorise again. N = 0 (the
    default) factorises every new matrix.

    Usage (system/fvSolution):
    \verbatim
    p
    {
        solver          PCG;
        preconditioner  bandedCholesky;
        // or: preconditioner { preconditioner bandedCholesky;
        //         maxBandwidth 1000; reuseIterations 0;
        //         parallel gathered; }
        tolerance       1e-6;
        relTol          0;
    }
    \endverbatim

    maxBandwidth (default 1000) guards against meshes whose numbering gives
    a wide band (the work grows as the square of the bandwidth): above it
    the run stops with advice (renumberMesh, or GAMG).

SourceFiles
    bandedCholesky.C

\*---------------------------------------------------------------------------*/

#ifndef aeolian_bandedCholesky_H
#define aeolian_bandedCholesky_H

#include "lduMatrix.H"
#include <memory>
#include <vector>

namespace Foam
{

class bandedCholesky
:
    public lduMatrix::preconditioner
{
public:

    //- The matrix a factor is made from: its coefficients and where they
    //  stand (the cyclic couplings as row, column, lduMatrix coefficient)
    struct Key
    {
        std::vector<double> diag, upper, coupled;
        std::vector<label> lower, upperAddr, cRow, cCol;

        //- Whether matrix A, whose cyclic couplings are those of c, is
        //  this one (the coefficients bitwise; compared in place)
        bool matches(const lduMatrix& A, const Key& c) const;

        //- Whether A (cyclic couplings of c) has this one's cells, faces
        //  and couplings, whatever its coefficients
        bool sameStructure(const lduMatrix& A, const Key& c) const;
    };

    //- A factorisation, with the matrix it was made from
    struct Factor
    {
        Key key;
        label n = 0, b = 0;
        std::vector<double> L;                     // n x b, row-wise band
        std::vector<double> invD;
    };

    //- How the matrix of a decomposed case is gathered on the master
    //  ('parallel gathered'): its structure, found once per field (the
    //  mesh does not change), then its coefficients at every solve
    struct GatherPlan
    {
        //- Generation (a new plan: a new structure)
        label generation = -1;
        //- This processor's counts: cells, faces, couplings (cyclic and
        //  processor faces, in the order of the interfaces)
        label nCells = -1, nFaces = -1, nCoupled = -1;
        //- This processor's coupled interfaces (cyclic and processor), in
        //  the order their coefficients are sent
        std::vector<label> patches;
        //- Master: bytes of each processor's cell and coefficient fields
        List<int> cellBytes, cellOffsets, valueBytes, valueOffsets;
        //- Master: all cells, the bandwidth in the banded order
        label n = 0, b = 0;
        //- Master: banded position of each gathered cell (processors'
        //  cells one after the other)
        std::vector<label> pos;
        //- Master: per gathered coefficient, its banded row and column
        //  and kind (0 diagonal, 1 face, 2 coupling seen from its row)
        std::vector<label> row, col;
        std::vector<char> kind;
    };

    //- The cached factor of a field, and the most PCG iterations a solve
    //  has needed with it
    struct Slot
    {
        std::shared_ptr<const Factor> factor;
        label maxIterations = 0;
        //- Decomposed case, 'parallel gathered': the plan (every
        //  processor) and the generation the factor was made for
        GatherPlan plan;
        label factorGeneration = -1;
    };

private:

    std::shared_ptr<const Factor> factor_;

    //- Decomposed case, 'parallel gathered': the whole matrix is
    //  factorised on the master, which solves for every processor
    //  (before slot_: factorise() is told it)
    bool gathered_;

    //- This field's slot of the cache (the solve's iterations are counted
    //  into it)
    Slot* slot_;

    //- Applications of this preconditioner (= PCG iterations)
    mutable label nApplied_;

    //- Whether the controls ask for the gathered solve in a parallel run
    //  ('parallel': gathered, the default, or blockJacobi; checked)
    static bool gatheredMode
    (
        const lduMatrix::solver& sol,
        const dictionary& controls
    );

    //- The factor of this solver's matrix (cached or new) in its slot
    static Slot& factorise
    (
        const lduMatrix::solver& sol,
        const dictionary& controls,
        const bool gathered
    );

    //- The same for a decomposed case: the matrix of all processors is
    //  gathered on the master and factorised there (collective)
    static Slot& factoriseGathered
    (
        const lduMatrix::solver& sol,
        const dictionary& controls,
        const label maxBandwidth,
        const label reuseIterations
    );

    //- The plan of the gathering (collective): the processors'
    //  couplings, the cell order of the narrowest band
    static void makePlan(const lduMatrix::solver& sol, GatherPlan& plan);

    //- The factor of the matrix of a Key (LDL^T of the band b)
    static std::shared_ptr<const Factor> makeFactor
    (
        Key&& key,
        const label n,
        const label b,
        const word& fieldName
    );

    //- x = (LDL^T)^-1 r
    static void solve(const Factor& F, double* x, const double* r);


public:

    TypeName("bandedCholesky");

    //- Number of factorisations, of reuses of the factor of the same
    //  matrix and of an earlier one (reuseIterations; for tests and logs)
    static label nFactorised;
    static label nReused;
    static label nReusedStale;

    bandedCholesky
    (
        const lduMatrix::solver& sol,
        const dictionary& preconditionerControls
    );

    //- Records the solve's iterations in the field's slot
    virtual ~bandedCholesky();

    //- wA = (LDL^T)^-1 rA
    virtual void precondition
    (
        solveScalarField& wA,
        const solveScalarField& rA,
        const direction cmpt = 0
    ) const;
};

} // End namespace Foam

#endif
