/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).
\*---------------------------------------------------------------------------*/

#include "bandedCholesky.H"
#include "cyclicLduInterface.H"
#include "processorLduInterface.H"
#include "polyMesh.H"
#include "Pstream.H"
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

    bool sameBits(const std::vector<double>& a, const std::vector<double>& b)
    {
        return sameBits(a, b.data(), b.size());
    }

    //- The coupled interfaces of a solver's matrix that the factor covers:
    //  cyclic ones, and (gathered) processor ones
    std::vector<Foam::label> coupledPatches
    (
        const Foam::lduMatrix::solver& sol,
        const bool processors
    )
    {
        using namespace Foam;
        std::vector<label> p;
        const lduInterfaceFieldPtrsList& interfaces = sol.interfaces();
        forAll(interfaces, patchi)
        {
            if (!interfaces.set(patchi)) continue;
            const lduInterface& i = interfaces[patchi].interface();
            if
            (
                dynamic_cast<const cyclicLduInterface*>(&i)
             || (processors && dynamic_cast<const processorLduInterface*>(&i))
            )
            {
                p.push_back(patchi);
            }
        }
        return p;
    }

    //- Byte sizes and offsets of per-processor blocks of counts[p] items
    void layout
    (
        const Foam::labelList& counts,
        const std::size_t itemBytes,
        Foam::List<int>& bytes,
        Foam::List<int>& offsets
    )
    {
        // (as many offsets as processors: UPstream::scatter insists)
        bytes.setSize(counts.size());
        offsets.setSize(counts.size());
        int o = 0;
        forAll(counts, p)
        {
            bytes[p] = int(counts[p]*itemBytes);
            offsets[p] = o;
            o += bytes[p];
        }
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

bool Foam::bandedCholesky::gatheredMode
(
    const lduMatrix::solver& sol,
    const dictionary& controls
)
{
    const word mode = controls.getOrDefault<word>("parallel", "gathered");
    if (mode != "gathered" && mode != "blockJacobi")
    {
        FatalIOErrorInFunction(controls)
            << "Preconditioner bandedCholesky of the solver of '"
            << sol.fieldName() << "' (system/fvSolution): 'parallel' "
            << mode << " is not known. Use gathered (the default: the"
            << " matrix of all processors factorised on the master, PCG"
            << " converges in one iteration as in serial) or blockJacobi"
            << " (each processor its own cells, PCG iterates over the"
            << " processor couplings)." << exit(FatalIOError);
    }
    return Pstream::parRun() && mode == "gathered";
}


Foam::bandedCholesky::Slot& Foam::bandedCholesky::factorise
(
    const lduMatrix::solver& sol,
    const dictionary& controls,
    const bool gathered
)
{
    const label maxBandwidth =
        controls.getOrDefault<label>("maxBandwidth", 1000);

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

    if (gathered)
    {
        return factoriseGathered(sol, controls, maxBandwidth, reuseIterations);
    }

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
    const std::vector<label>& cRow = key.cRow;
    const std::vector<label>& cCol = key.cCol;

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

    slot.factor = makeFactor(std::move(key), n, b, sol.fieldName());
    slot.maxIterations = 0;
    return slot;
}


std::shared_ptr<const Foam::bandedCholesky::Factor>
Foam::bandedCholesky::makeFactor
(
    Key&& key,
    const label n,
    const label b,
    const word& fieldName
)
{
    const std::vector<double>& diag = key.diag;
    const std::vector<double>& coupled = key.coupled;
    const std::vector<label>& cRow = key.cRow;
    const std::vector<label>& cCol = key.cCol;
    const std::vector<label>& l = key.lower;
    const std::vector<label>& u = key.upperAddr;
    const label nFaces = label(l.size());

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
                << fieldName << "' (system/fvSolution): the matrix is"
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
        Info<< "bandedCholesky: factorised " << fieldName << " (" << n
            << " cells, bandwidth " << b << ", " << cRow.size()
            << " cyclic couplings)" << endl;
    }

    F->key = std::move(key);
    return F;
}


// * * * * * * * * * * * * * Decomposed cases  * * * * * * * * * * * * * * //

void Foam::bandedCholesky::makePlan
(
    const lduMatrix::solver& sol,
    GatherPlan& plan
)
{
    static label generations = 0;

    const lduMatrix& A = sol.matrix();
    const lduAddressing& addr = A.lduAddr();
    const label comm = A.mesh().comm();
    const label nProcs = Pstream::nProcs(comm);
    const label me = Pstream::myProcNo(comm);
    const bool master = Pstream::master(comm);
    const label n = A.diag().size();
    const label nFaces = A.hasUpper() ? A.upper().size() : 0;
    const labelUList& l = addr.lowerAddr();
    const labelUList& u = addr.upperAddr();
    const lduInterfaceFieldPtrsList& interfaces = sol.interfaces();

    plan = GatherPlan();
    plan.generation = generations++;
    plan.nCells = n;
    plan.nFaces = nFaces;
    plan.patches = coupledPatches(sol, true);

    // Global cell numbers: the processors' cells one after the other
    labelList nCellsOf(nProcs, 0);
    nCellsOf[me] = n;
    Pstream::gatherList(nCellsOf, Pstream::msgType(), comm);
    Pstream::scatterList(nCellsOf, Pstream::msgType(), comm);
    label offset = 0;
    for (label p = 0; p < me; ++p) offset += nCellsOf[p];

    // The neighbour's global cell number of each face of a processor
    // interface (its faces are in the same order on both sides)
    std::vector<labelList> remote(interfaces.size());
    std::vector<std::pair<label, const processorLduInterface*>> procs;
    for (const label patchi : plan.patches)
    {
        const processorLduInterface* pp =
            dynamic_cast<const processorLduInterface*>
            (
                &interfaces[patchi].interface()
            );
        if (pp) procs.emplace_back(patchi, pp);
    }
    const label request0 = UPstream::nRequests();
    for (const auto& p : procs)
    {
        const labelUList& fc = addr.patchAddr(p.first);
        labelList g(fc.size());
        forAll(fc, f) g[f] = offset + fc[f];
        p.second->send(Pstream::commsTypes::nonBlocking, g);
    }
    UPstream::waitRequests(request0);
    for (const auto& p : procs)
    {
        remote[p.first].setSize(addr.patchAddr(p.first).size());
        p.second->receive(Pstream::commsTypes::nonBlocking, remote[p.first]);
    }

    // This processor's coefficients, in the order they are sent at every
    // solve (diagonal, faces, couplings): global row, column, kind
    std::vector<label> entries;
    entries.reserve(3*(n + nFaces));
    auto add = [&entries](label r, label c, label k)
    {
        entries.push_back(r); entries.push_back(c); entries.push_back(k);
    };
    for (label i = 0; i < n; ++i) add(offset + i, offset + i, 0);
    for (label f = 0; f < nFaces; ++f) add(offset + l[f], offset + u[f], 1);
    plan.nCoupled = 0;
    for (const label patchi : plan.patches)
    {
        const labelUList& fc = addr.patchAddr(patchi);
        const cyclicLduInterface* cyc =
            dynamic_cast<const cyclicLduInterface*>
            (
                &interfaces[patchi].interface()
            );
        const labelUList* nfc =
            cyc ? &addr.patchAddr(cyc->neighbPatchID()) : nullptr;
        forAll(fc, f)
        {
            add(offset + fc[f], nfc ? offset + (*nfc)[f] : remote[patchi][f], 2);
        }
        plan.nCoupled += fc.size();
    }

    // The cell centres, if the matrix is a mesh's (to order the cells)
    const polyMesh* mesh = dynamic_cast<const polyMesh*>(&A.mesh());
    bool centres = mesh && mesh->nCells() == n;
    reduce(centres, andOp<bool>(), Pstream::msgType(), comm);

    // Gathered on the master
    labelList nValuesOf(nProcs, 0);
    nValuesOf[me] = n + nFaces + plan.nCoupled;
    Pstream::gatherList(nValuesOf, Pstream::msgType(), comm);
    labelList nEntriesOf(nProcs), nCoordsOf(nProcs);
    forAll(nEntriesOf, p)
    {
        nEntriesOf[p] = 3*nValuesOf[p];
        nCoordsOf[p] = 3*nCellsOf[p];
    }
    List<int> eBytes, eOffsets, xBytes, xOffsets;
    layout(nEntriesOf, sizeof(label), eBytes, eOffsets);
    layout(nCoordsOf, sizeof(double), xBytes, xOffsets);
    layout(nCellsOf, sizeof(double), plan.cellBytes, plan.cellOffsets);
    layout(nValuesOf, sizeof(double), plan.valueBytes, plan.valueOffsets);

    label nAll = 0, nValues = 0;
    forAll(nCellsOf, p) { nAll += nCellsOf[p]; nValues += nValuesOf[p]; }
    std::vector<label> allEntries(master ? 3*nValues : 0);
    UPstream::gather
    (
        reinterpret_cast<const char*>(entries.data()),
        int(entries.size()*sizeof(label)),
        reinterpret_cast<char*>(allEntries.data()), eBytes, eOffsets, comm
    );
    std::vector<double> x(centres ? 3*n : 0), allX(master && centres ? 3*nAll : 0);
    if (centres)
    {
        const pointField& C = mesh->cellCentres();
        for (label i = 0; i < n; ++i)
        {
            for (int k = 0; k < 3; ++k) x[3*i + k] = C[i][k];
        }
        UPstream::gather
        (
            reinterpret_cast<const char*>(x.data()), int(x.size()*sizeof(double)),
            reinterpret_cast<char*>(allX.data()), xBytes, xOffsets, comm
        );
    }

    if (!master)
    {
        // (the others keep their counts and interfaces only)
        plan.cellBytes.clear(); plan.cellOffsets.clear();
        plan.valueBytes.clear(); plan.valueOffsets.clear();
        return;
    }

    // The order of the narrowest band: the gathered order, or the cells
    // sorted by their centres (quantised to 1e-6 of the mesh's extent, so
    // that a row of cells is one row whatever the round-off), by each
    // order of the axes
    auto bandwidth = [&](const std::vector<label>& pos)
    {
        label b = 0;
        for (label v = 0; v < nValues; ++v)
        {
            const label r = allEntries[3*v], c = allEntries[3*v + 1];
            b = max(b, mag(pos[r] - pos[c]));
        }
        return b;
    };
    std::vector<label> best(nAll);
    for (label g = 0; g < nAll; ++g) best[g] = g;
    label bestB = bandwidth(best);
    if (centres && nAll > 0)
    {
        double lo[3], hi[3];
        for (int k = 0; k < 3; ++k) { lo[k] = allX[k]; hi[k] = allX[k]; }
        for (label g = 0; g < nAll; ++g)
        {
            for (int k = 0; k < 3; ++k)
            {
                lo[k] = std::min(lo[k], allX[3*g + k]);
                hi[k] = std::max(hi[k], allX[3*g + k]);
            }
        }
        double extent = 0;
        for (int k = 0; k < 3; ++k) extent = std::max(extent, hi[k] - lo[k]);
        const double tol = extent > 0 ? 1e-6*extent : 1;
        std::vector<long long> q(3*nAll);
        for (label g = 0; g < nAll; ++g)
        {
            for (int k = 0; k < 3; ++k)
            {
                q[3*g + k] = std::llround((allX[3*g + k] - lo[k])/tol);
            }
        }
        const int axes[6][3] =
            {{1, 0, 2}, {0, 1, 2}, {2, 1, 0}, {1, 2, 0}, {0, 2, 1}, {2, 0, 1}};
        std::vector<label> order(nAll), pos(nAll);
        for (const auto& ax : axes)
        {
            for (label g = 0; g < nAll; ++g) order[g] = g;
            std::stable_sort
            (
                order.begin(), order.end(),
                [&](label a, label b)
                {
                    for (int k = 0; k < 3; ++k)
                    {
                        const long long qa = q[3*a + ax[k]], qb = q[3*b + ax[k]];
                        if (qa != qb) return qa < qb;
                    }
                    return false;
                }
            );
            for (label r = 0; r < nAll; ++r) pos[order[r]] = r;
            const label b = bandwidth(pos);
            if (b < bestB) { bestB = b; best = pos; }
        }
    }

    plan.n = nAll;
    plan.b = bestB;
    plan.pos = best;
    plan.row.resize(nValues);
    plan.col.resize(nValues);
    plan.kind.resize(nValues);
    for (label v = 0; v < nValues; ++v)
    {
        plan.row[v] = best[allEntries[3*v]];
        plan.col[v] = best[allEntries[3*v + 1]];
        plan.kind[v] = char(allEntries[3*v + 2]);
    }
    if (debug)
    {
        Info<< "bandedCholesky: gathering " << sol.fieldName() << " from "
            << nProcs << " processors (" << nAll << " cells, bandwidth "
            << bestB << ")" << endl;
    }
}


Foam::bandedCholesky::Slot& Foam::bandedCholesky::factoriseGathered
(
    const lduMatrix::solver& sol,
    const dictionary& controls,
    const label maxBandwidth,
    const label reuseIterations
)
{
    const lduMatrix& A = sol.matrix();
    const label comm = A.mesh().comm();
    const bool master = Pstream::master(comm);
    const label n = A.diag().size();
    const label nFaces = A.hasUpper() ? A.upper().size() : 0;
    const FieldField<Field, scalar>& bou = sol.interfaceBouCoeffs();

    Slot& slot = cache()[sol.fieldName()];
    GatherPlan& plan = slot.plan;

    // A new plan where any processor's cells, faces or couplings changed
    bool changed =
        plan.generation < 0 || plan.nCells != n || plan.nFaces != nFaces
     || plan.patches != coupledPatches(sol, true);
    label nCoupled = 0;
    if (!changed)
    {
        for (const label patchi : plan.patches) nCoupled += bou[patchi].size();
        changed = nCoupled != plan.nCoupled;
    }
    reduce(changed, orOp<bool>(), Pstream::msgType(), comm);
    if (changed) makePlan(sol, plan);

    // The coefficients, on the master
    std::vector<double> values;
    values.reserve(n + nFaces + plan.nCoupled);
    values.insert(values.end(), A.diag().cbegin(), A.diag().cend());
    if (nFaces)
    {
        values.insert(values.end(), A.upper().cbegin(), A.upper().cend());
    }
    for (const label patchi : plan.patches)
    {
        values.insert(values.end(), bou[patchi].cbegin(), bou[patchi].cend());
    }
    std::vector<double> all(master ? plan.row.size() : 0);
    UPstream::gather
    (
        reinterpret_cast<const char*>(values.data()),
        int(values.size()*sizeof(double)),
        reinterpret_cast<char*>(all.data()),
        plan.valueBytes, plan.valueOffsets, comm
    );
    if (!master) return slot;

    if (plan.b > maxBandwidth)
    {
        FatalIOErrorInFunction(controls)
            << "Preconditioner bandedCholesky of the solver of '"
            << sol.fieldName() << "' (system/fvSolution): the cells of all"
            << " processors, ordered by their centres, give the matrix a"
            << " bandwidth of " << plan.b << " cells, above 'maxBandwidth' "
            << maxBandwidth << " (the factorisation on the master costs"
            << " n b^2/2 = "
            << 0.5*double(plan.n)*double(plan.b)*double(plan.b)
            << " multiply-adds). Use 'parallel blockJacobi' (each"
            << " processor its own cells), raise maxBandwidth, or use GAMG"
            << " for this mesh." << exit(FatalIOError);
    }

    // The matrix of all cells in the banded order
    Key key;
    key.diag.assign(plan.n, 0);
    for (std::size_t v = 0; v < all.size(); ++v)
    {
        const label r = plan.row[v], c = plan.col[v];
        switch (plan.kind[v])
        {
            case 0: key.diag[r] = all[v]; break;
            case 1:
                key.lower.push_back(min(r, c));
                key.upperAddr.push_back(max(r, c));
                key.upper.push_back(all[v]);
                break;
            default:
                key.cRow.push_back(r);
                key.cCol.push_back(c);
                key.coupled.push_back(all[v]);
        }
    }

    const bool samePlan =
        slot.factor && slot.factorGeneration == plan.generation;
    if
    (
        samePlan
     && sameBits(slot.factor->key.diag, key.diag)
     && sameBits(slot.factor->key.upper, key.upper)
     && sameBits(slot.factor->key.coupled, key.coupled)
    )
    {
        ++nReused;
        return slot;
    }
    if (reuseIterations > 0 && samePlan && slot.maxIterations <= reuseIterations)
    {
        ++nReusedStale;
        return slot;
    }
    slot.factor = makeFactor(std::move(key), plan.n, plan.b, sol.fieldName());
    slot.factorGeneration = plan.generation;
    slot.maxIterations = 0;
    return slot;
}


void Foam::bandedCholesky::solve(const Factor& F, double* x, const double* r)
{
    const label n = F.n, b = F.b;
    const double* __restrict L = F.L.data();
    const double* __restrict invD = F.invD.data();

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


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::bandedCholesky::bandedCholesky
(
    const lduMatrix::solver& sol,
    const dictionary& preconditionerControls
)
:
    lduMatrix::preconditioner(sol),
    factor_(),
    gathered_(gatheredMode(sol, preconditionerControls)),
    slot_(&factorise(sol, preconditionerControls, gathered_)),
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
    if (!gathered_)
    {
        solve(*factor_, wA.data(), rA.cdata());
        return;
    }

    // The master solves for all processors
    const GatherPlan& plan = slot_->plan;
    const label comm = solver_.matrix().mesh().comm();
    const bool master = Pstream::master(comm);
    const label n = rA.size();
    std::vector<double> all(master ? plan.n : 0);
    UPstream::gather
    (
        reinterpret_cast<const char*>(rA.cdata()), int(n*sizeof(double)),
        reinterpret_cast<char*>(all.data()), plan.cellBytes, plan.cellOffsets,
        comm
    );
    if (master)
    {
        std::vector<double> rb(plan.n), xb(plan.n);
        for (label g = 0; g < plan.n; ++g) rb[plan.pos[g]] = all[g];
        solve(*factor_, xb.data(), rb.data());
        for (label g = 0; g < plan.n; ++g) all[g] = xb[plan.pos[g]];
    }
    UPstream::scatter
    (
        reinterpret_cast<const char*>(all.data()), plan.cellBytes,
        plan.cellOffsets, reinterpret_cast<char*>(wA.data()),
        int(n*sizeof(double)), comm
    );
}


// ************************************************************************* //
