/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "bandedCholesky.H"
#include "cyclicLduInterface.H"
#include "addToRunTimeSelectionTable.H"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>

namespace Foam
{
    defineTypeNameAndDebug(bandedCholesky, 0);

    lduMatrix::preconditioner::
        addsymMatrixConstructorToTable<bandedCholesky>
        addbandedCholeskySymMatrixConstructorToTable_;

    label bandedCholesky::nFactorised = 0;
    label bandedCholesky::nReused = 0;
    label bandedCholesky::nReusedStale = 0;
}


namespace
{
    // The last factor per field name (a case has one pressure field; a
    // multi-region case alternates and refactorises, which is correct)
    // (unordered_map: a slot's address stays valid as others are added)
    std::unordered_map<std::string, Foam::bandedCholesky::Slot>& cache()
    {
        static std::unordered_map<std::string, Foam::bandedCholesky::Slot> c;
        return c;
    }

    bool sameBits(const std::vector<double>& a, const double* b, std::size_t n)
    {
        return a.size() == n
            && (n == 0 || std::memcmp(a.data(), b, n*sizeof(double)) == 0);
    }
}


bool Foam::bandedCholesky::Key::sameStructure
(
    const lduMatrix& A,
    const Key& c
) const
{
    const label nFaces = A.hasUpper() ? A.upper().size() : 0;
    const labelUList& l = A.lduAddr().lowerAddr();
    const labelUList& u = A.lduAddr().upperAddr();
    return diag.size() == std::size_t(A.diag().size())
        && lower.size() == std::size_t(nFaces)
        && std::equal(lower.begin(), lower.end(), l.cbegin())
        && std::equal(upperAddr.begin(), upperAddr.end(), u.cbegin())
        && cRow == c.cRow && cCol == c.cCol;
}


bool Foam::bandedCholesky::Key::matches(const lduMatrix& A, const Key& c) const
{
    const label nFaces = A.hasUpper() ? A.upper().size() : 0;
    return sameStructure(A, c)
        && sameBits(diag, A.diag().cdata(), A.diag().size())
        && sameBits(upper, nFaces ? A.upper().cdata() : nullptr, nFaces)
        && sameBits(coupled, c.coupled.data(), c.coupled.size());
}


// * * * * * * * * * * * * * * * * Factorisation * * * * * * * * * * * * * * //

Foam::bandedCholesky::Slot& Foam::bandedCholesky::factorise
(
    const lduMatrix::solver& sol,
    const dictionary& controls
)
{
    const lduMatrix& A = sol.matrix();
    const lduAddressing& addr = A.lduAddr();
    const label n = A.diag().size();
    const scalarField& diag = A.diag();
    const label nFaces = A.hasUpper() ? A.upper().size() : 0;
    const labelUList& l = addr.lowerAddr();
    const labelUList& u = addr.upperAddr();

    // The cyclic couplings of this matrix, in the lduMatrix convention
    // (Amul subtracts bouCoeff x psi[neighbour]); the rest of the key is
    // copied only for a new factor
    Key key;
    const FieldField<Field, scalar>& bou = sol.interfaceBouCoeffs();
    const lduInterfaceFieldPtrsList& interfaces = sol.interfaces();
    forAll(interfaces, patchi)
    {
        if (!interfaces.set(patchi)) continue;
        const cyclicLduInterface* cyc =
            dynamic_cast<const cyclicLduInterface*>
            (
                &interfaces[patchi].interface()
            );
        if (!cyc) continue;     // processor and others: block Jacobi
        const labelUList& fc = addr.patchAddr(patchi);
        const labelUList& nfc = addr.patchAddr(cyc->neighbPatchID());
        const scalarField& c = bou[patchi];
        forAll(fc, f)
        {
            key.coupled.push_back(c[f]);
            key.cRow.push_back(fc[f]);
            key.cCol.push_back(nfc[f]);
        }
    }
    const std::vector<double>& coupled = key.coupled;
    const std::vector<label>& cRow = key.cRow;
    const std::vector<label>& cCol = key.cCol;

    const label maxBandwidth =
        controls.getOrDefault<label>("maxBandwidth", 1000);

    // Bandwidth of the lower triangle (checked first: a setting is
    // checked whether or not the factor is reused)
    label b = 0;
    for (label f = 0; f < nFaces; ++f) b = max(b, mag(u[f] - l[f]));
    for (std::size_t k = 0; k < cRow.size(); ++k)
    {
        b = max(b, mag(cRow[k] - cCol[k]));
    }
    if (b > maxBandwidth)
    {
        FatalIOErrorInFunction(controls)
            << "Preconditioner bandedCholesky of the solver of '"
            << sol.fieldName() << "' (system/fvSolution): the cell numbering"
            << " of this mesh gives the matrix a bandwidth of " << b
            << " cells, above 'maxBandwidth' " << maxBandwidth
            << " (the factorisation costs n b^2/2 = "
            << 0.5*double(n)*double(b)*double(b) << " multiply-adds)."
            << " Renumber the mesh (renumberMesh -overwrite), raise"
            << " maxBandwidth in a preconditioner sub-dictionary, or use"
            << " GAMG for this mesh." << exit(FatalIOError);
    }

    const label reuseIterations =
        controls.getOrDefault<label>("reuseIterations", 0);
    if (reuseIterations < 0)
    {
        FatalIOErrorInFunction(controls)
            << "Preconditioner bandedCholesky of the solver of '"
            << sol.fieldName() << "' (system/fvSolution): 'reuseIterations' "
            << reuseIterations << " is negative. It is the most PCG"
            << " iterations for which the factor of an earlier matrix is kept"
            << " (0: factorise every new matrix; 2-4 for a matrix that drifts"
            << " slowly between time steps)." << exit(FatalIOError);
    }

    // Reuse the last factor if the matrix is bitwise the same, or (with
    // reuseIterations) if it is of the same structure and the solves with
    // it have converged within reuseIterations iterations
    Slot& slot = cache()[sol.fieldName()];
    if (slot.factor && slot.factor->key.matches(A, key))
    {
        ++nReused;
        return slot;
    }
    if
    (
        reuseIterations > 0
     && slot.factor
     && slot.maxIterations <= reuseIterations
     && slot.factor->key.sameStructure(A, key)
    )
    {
        ++nReusedStale;
        return slot;
    }
    key.diag.assign(diag.cbegin(), diag.cend());
    if (nFaces) key.upper.assign(A.upper().cbegin(), A.upper().cend());
    key.lower.assign(l.cbegin(), l.cbegin() + nFaces);
    key.upperAddr.assign(u.cbegin(), u.cbegin() + nFaces);

    auto F = std::make_shared<Factor>();
    F->n = n;
    F->b = b;
    F->L.assign(std::size_t(n)*std::size_t(max(b, label(1))), 0.0);
    F->invD.resize(n);

    // Assemble: row i keeps columns i-b .. i-1 at positions 0 .. b-1
    std::vector<double> d(key.diag);
    const std::vector<double>& upper = key.upper;
    double* __restrict L = F->L.data();
    auto lowerEntry = [&](label r, label c) -> double&
    {
        return L[std::size_t(r)*b + (c - (r - b))];
    };
    for (label f = 0; f < nFaces; ++f)
    {
        // symmetric: A(u, l) = A(l, u) = upper
        lowerEntry(u[f], l[f]) += upper[f];
    }
    for (std::size_t k = 0; k < cRow.size(); ++k)
    {
        const double a = -coupled[k];
        if (cCol[k] < cRow[k]) lowerEntry(cRow[k], cCol[k]) += a;
        else if (cCol[k] == cRow[k]) d[cRow[k]] += a;
        // (cCol > cRow: the same entry from the other side of the cyclic)
    }

    // LDL^T in place, right-looking: once pivot k is final, column k
    // becomes L(i,k) = A(i,k)/D(k) and the rows below take the update
    // A(i,j) -= L(i,k) A(j,k) for k < j <= i. The updates of one k are
    // independent and contiguous along a row (no chain through the
    // previous columns, as a row-by-row factorisation would have).
    double* __restrict invD = F->invD.data();
    std::vector<double> cv(std::size_t(max(b, label(1))));
    double* __restrict c = cv.data();
    double sign = 0;
    for (label k = 0; k < n; ++k)
    {
        const double dk = d[k];

        // A symmetric definite matrix (either sign: OpenFOAM's Laplacians
        // are negative definite) has pivots of one sign, well away from 0
        const double scale = std::abs(diag[k]);
        if
        (
            !std::isfinite(dk)
         || std::abs(dk) <= 1e-13*scale
         || (sign != 0 && dk*sign < 0)
        )
        {
            FatalErrorInFunction
                << "Preconditioner bandedCholesky of the solver of '"
                << sol.fieldName() << "' (system/fvSolution): the matrix is"
                << " singular or indefinite (pivot " << dk << " at cell "
                << k << ", diagonal " << diag[k] << "). A pressure equation"
                << " without a fixed value anywhere needs a reference"
                << " (pRefCell/pRefValue); a matrix that is not definite"
                << " needs another preconditioner (DIC) or solver (GAMG)."
                << exit(FatalError);
        }
        if (sign == 0) sign = dk > 0 ? 1 : -1;
        const double ik = 1.0/dk;
        invD[k] = ik;

        // Column k below the pivot: c = A(i,k) (= L(i,k) D(k)), then L
        const label iEnd = min(n - 1, k + b);
        const label m = iEnd - k;
        for (label q = 0; q < m; ++q)
        {
            double& a = L[std::size_t(k + 1 + q)*b + (b - 1 - q)];
            c[q] = a;
            a *= ik;
        }

        // The rows below: A(i, k+1 .. i-1) -= L(i,k) c, D(i) -= L(i,k) c_i
        for (label q = 0; q < m; ++q)
        {
            const label i = k + 1 + q;
            double* __restrict Ai = L + std::size_t(i)*b + (b - q);
            const double lik = Ai[-1];
            for (label r = 0; r < q; ++r) Ai[r] -= lik*c[r];
            d[i] -= lik*c[q];
        }
    }

    ++nFactorised;
    if (debug)
    {
        Info<< "bandedCholesky: factorised " << sol.fieldName() << " (" << n
            << " cells, bandwidth " << b << ", " << cRow.size()
            << " cyclic couplings)" << endl;
    }

    F->key = std::move(key);
    slot.factor = F;
    slot.maxIterations = 0;
    return slot;
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::bandedCholesky::bandedCholesky
(
    const lduMatrix::solver& sol,
    const dictionary& preconditionerControls
)
:
    lduMatrix::preconditioner(sol),
    factor_(),
    slot_(&factorise(sol, preconditionerControls)),
    nApplied_(0)
{
    factor_ = slot_->factor;
}


// * * * * * * * * * * * * * * * * Destructor  * * * * * * * * * * * * * * * //

Foam::bandedCholesky::~bandedCholesky()
{
    // (the slot still holds this factor unless a solve of the same field
    // factorised again in between)
    if (slot_->factor == factor_)
    {
        slot_->maxIterations = max(slot_->maxIterations, nApplied_);
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::bandedCholesky::precondition
(
    solveScalarField& wA,
    const solveScalarField& rA,
    const direction
) const
{
    ++nApplied_;
    const Factor& F = *factor_;
    const label n = F.n, b = F.b;
    const double* __restrict L = F.L.data();
    const double* __restrict invD = F.invD.data();
    double* __restrict x = wA.data();
    const double* __restrict r = rA.cdata();

    // L y = r
    for (label i = 0; i < n; ++i)
    {
        const double* __restrict Li = L + std::size_t(i)*b;
        const label o = i - b;
        double s = r[i];
        for (label k = max(label(0), o); k < i; ++k) s -= Li[k - o]*x[k];
        x[i] = s;
    }
    // D z = y
    for (label i = 0; i < n; ++i) x[i] *= invD[i];
    // L^T x = z (row i's band scattered once x_i is final)
    for (label i = n - 1; i >= 0; --i)
    {
        const double* __restrict Li = L + std::size_t(i)*b;
        const label o = i - b;
        const double xi = x[i];
        for (label k = max(label(0), o); k < i; ++k) x[k] -= Li[k - o]*xi;
    }
}


// ************************************************************************* //
