/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Description
    Tests of the bandedCholesky preconditioner on pressure-like matrices
    fvm::laplacian(gamma, p) with a varying gamma, a reference cell and a
    random source, on the tutorial's mesh (30 x 60, graded, cyclic in x),
    on a one-column mesh whose cyclic couples each cell with itself, and on
    a 3D box cyclic in x and z (4 x 12 x 3 cells, the 3D tutorial's kind):
    - PCG with it converges in one iteration, and OpenFOAM's own residual
      b - A x (fvMatrix::residual, its Amul with the cyclic interfaces) is
      at round-off: the factor is the exact inverse;
    - the solution equals PCG + DIC converged to 1e-14;
    - a matrix bitwise the same reuses the factor, a changed one does not;
    - with reuseIterations the factor of an earlier matrix is kept while
      PCG converges with it (to the tolerance) within that many
      iterations, and the solve after one that needed more factorises;
    - a too wide band and a singular matrix stop with a message.
    Each case is written to a temporary directory and meshed by blockMesh.
    With -parallel (mpirun, on a decomposed case: tests/cases/
    parallelPressure) it checks 'parallel gathered' instead: one
    iteration to round-off across the processors, the converged DIC
    solution, the factor reused and remade; 'blockJacobi' iterates.

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "bandedCholesky.H"
#include "aeolianTest.H"

#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>

using namespace Foam;

namespace
{

const char* header(const char* cls, const char* loc, const char* obj)
{
    static std::string s;
    s = std::string("FoamFile { version 2.0; format ascii; class ") + cls
      + "; location \"" + loc + "\"; object " + obj + "; }\n";
    return s.c_str();
}

enum class MeshKind { tutorial, oneColumn, box3D };

// A case directory with a mesh: the tutorial's blockMeshDict, a one-column
// box with nY cells, or a 3D box (4 x nY x 3) cyclic in x and z
std::string makeCase(MeshKind kind, int nY)
{
    char tmpl[] = "/tmp/aeolianTestBandedCholesky.XXXXXX";
    const char* dir = mkdtemp(tmpl);
    if (!dir) throw std::runtime_error("mkdtemp failed");
    const std::string d(dir);
    std::system(("mkdir -p " + d + "/system " + d + "/constant").c_str());
    std::ofstream(d + "/system/controlDict")
        << header("dictionary", "system", "controlDict")
        << "application none; startFrom startTime; startTime 0;"
           " stopAt endTime; endTime 1; deltaT 1; writeControl timeStep;"
           " writeInterval 1;\n";
    std::ofstream(d + "/system/fvSchemes")
        << header("dictionary", "system", "fvSchemes")
        << "ddtSchemes { default Euler; } gradSchemes { default Gauss linear; }"
           " divSchemes { default none; }"
           " laplacianSchemes { default Gauss linear uncorrected; }"
           " interpolationSchemes { default linear; }"
           " snGradSchemes { default uncorrected; }\n";
    // (uncorrected: blockMesh's round-off leaves faces non-orthogonal by
    // ~1e-9, whose explicit correction fvc would apply and fvm not)
    std::ofstream(d + "/system/fvSolution")
        << header("dictionary", "system", "fvSolution") << "solvers {}\n";
    if (kind == MeshKind::tutorial)
    {
        const char* top = std::getenv("AEOLIAN_PROJECT_DIR");
        if (!top) throw std::runtime_error("AEOLIAN_PROJECT_DIR not set");
        std::system
        (
            ("cp " + std::string(top)
           + "/tutorials/aeolianBed/system/blockMeshDict " + d
           + "/system/").c_str()
        );
    }
    else if (kind == MeshKind::box3D)
    {
        std::ofstream(d + "/system/blockMeshDict")
            << header("dictionary", "system", "blockMeshDict")
            << "convertToMeters 1; vertices ((0 0 0) (0.01 0 0) (0.01 0.1 0)"
               " (0 0.1 0) (0 0 0.006) (0.01 0 0.006) (0.01 0.1 0.006)"
               " (0 0.1 0.006));\n"
               "blocks (hex (0 1 2 3 4 5 6 7) (4 " << nY << " 3)"
               " simpleGrading (1 5 1));\n"
               "boundary ( bottom { type wall; faces ((0 1 5 4)); }"
               " top { type patch; faces ((3 7 6 2)); }"
               " left { type cyclic; neighbourPatch right; faces ((0 4 7 3)); }"
               " right { type cyclic; neighbourPatch left; faces ((1 2 6 5)); }"
               " back { type cyclic; neighbourPatch front; faces ((0 3 2 1)); }"
               " front { type cyclic; neighbourPatch back; faces ((4 5 6 7)); } );\n";
    }
    else
    {
        std::ofstream(d + "/system/blockMeshDict")
            << header("dictionary", "system", "blockMeshDict")
            << "convertToMeters 1; vertices ((0 0 0) (0.01 0 0) (0.01 0.1 0)"
               " (0 0.1 0) (0 0 0.001) (0.01 0 0.001) (0.01 0.1 0.001)"
               " (0 0.1 0.001));\n"
               "blocks (hex (0 1 2 3 4 5 6 7) (1 " << nY << " 1)"
               " simpleGrading (1 5 1));\n"
               "boundary ( bottom { type wall; faces ((0 1 5 4)); }"
               " top { type patch; faces ((3 7 6 2)); }"
               " left { type cyclic; neighbourPatch right; faces ((0 4 7 3)); }"
               " right { type cyclic; neighbourPatch left; faces ((1 2 6 5)); }"
               " frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); } );\n";
    }
    if (std::system(("blockMesh -case " + d + " > " + d
        + "/log.blockMesh 2>&1").c_str()) != 0)
    {
        throw std::runtime_error("blockMesh failed in " + d);
    }
    return d;
}

dictionary dict(const char* s)
{
    IStringStream is(s);
    return dictionary(is);
}

struct Problem
{
    autoPtr<Time> runTime;
    autoPtr<fvMesh> mesh;
    autoPtr<volScalarField> p, gamma, b;

    explicit Problem(const std::string& dir)
    {
        const fileName d(dir);
        runTime.reset(new Time(Time::controlDictName, fileName(d.path()), fileName(d.name())));
        init();
    }

    //- On the case of the command line (-case, -parallel)
    explicit Problem(const argList& args)
    {
        runTime.reset(new Time(Time::controlDictName, args));
        init();
    }

    void init()
    {
        mesh.reset
        (
            new fvMesh
            (
                IOobject
                (
                    fvMesh::defaultRegion, runTime->timeName(), *runTime,
                    IOobject::MUST_READ
                )
            )
        );
        auto io = [&](const char* name)
        {
            return IOobject(name, runTime->timeName(), *mesh,
                IOobject::NO_READ, IOobject::NO_WRITE);
        };
        p.reset(new volScalarField(io("p"), *mesh,
            dimensionedScalar(dimless, Zero), "zeroGradient"));
        gamma.reset(new volScalarField(io("gamma"), *mesh,
            dimensionedScalar(dimless, Zero), "zeroGradient"));
        b.reset(new volScalarField(io("b"), *mesh,
            dimensionedScalar(dimless/dimArea, Zero), "zeroGradient"));

        // gamma in [0.2, 1.8] varying in x and y; a random source
        std::mt19937_64 rng(7);
        std::uniform_real_distribution<double> U(-1, 1);
        const volVectorField& C = mesh->C();
        forAll(C, i)
        {
            (*gamma)[i] = 1 + 0.8*std::sin(300*C[i].x())*std::cos(90*C[i].y());
            (*b)[i] = U(rng);
        }
        gamma->correctBoundaryConditions();
    }

    //- Solve laplacian(gamma, p) = b with pRefCell 0; returns the solver
    //  performance and, in relRes, the largest |fvc::laplacian(gamma, p)
    //  - b| of the cells other than the reference cell (the finite-volume
    //  operator itself, cyclic faces included) relative to the largest
    //  sum of the absolute face fluxes of a cell over its volume (the
    //  size of the terms that cancel, where round-off is measured)
    solverPerformance solve(const dictionary& controls, scalar& relRes,
        bool reference = true)
    {
        // (the reference cell is the master's cell 0)
        const bool refHere = reference && Pstream::master();
        *p = dimensionedScalar(dimless, Zero);
        const surfaceScalarField gammaf(fvc::interpolate(*gamma));
        fvScalarMatrix eq(fvm::laplacian(gammaf, *p) == *b);
        // (collective: setReference asks whether p needs a reference)
        if (reference) eq.setReference(refHere ? 0 : -1, 0.0);
        const solverPerformance sp = eq.solve(controls);
        const scalarField res
        (
            (fvc::laplacian(gammaf, *p) - *b)().primitiveField()
        );
        const scalarField terms
        (
            fvc::surfaceSum(mag(gammaf*fvc::snGrad(*p)*mesh->magSf()))()
           .primitiveField()/mesh->V()
        );
        scalar m = 0;
        for (label i = refHere ? 1 : 0; i < res.size(); ++i)
        {
            m = max(m, mag(res[i]));
        }
        relRes = returnReduce(m, maxOp<scalar>())/gMax(terms);
        return sp;
    }
};

//- One solve that must be exact: one PCG iteration, round-off residual and
//  (where the factorisations are counted, on the master) one new factor
solverPerformance checkExactSolve
(
    Problem& P,
    const dictionary& controls,
    const bool countFactor,
    scalar& relRes
)
{
    const label f0 = bandedCholesky::nFactorised;
    const solverPerformance sp = P.solve(controls, relRes);
    CHECK(sp.nIterations() == 1, "%d iterations (1 expected)",
        int(sp.nIterations()));
    CHECK(relRes < 1e-12, "max |b - A x| = %g of the terms", relRes);
    if (countFactor)
    {
        CHECK(bandedCholesky::nFactorised == f0 + 1,
            "%d factorisations (1 expected)",
            int(bandedCholesky::nFactorised - f0));
    }
    return sp;
}

} // namespace


//- Decomposed case (mpirun -np N testBandedCholesky -parallel -case DIR,
//  tests/cases/parallelPressure): 'parallel gathered' is the exact inverse
//  across the processors, equals converged DIC, reuses its factor;
//  'blockJacobi' needs more iterations for the same solution
int parallelTests(int argc, char* argv[])
{
    argList args(argc, argv);
    Problem P(args);
    const label n = returnReduce(P.mesh->nCells(), sumOp<label>());
    const dictionary gathered(dict
    (
        "solver PCG; preconditioner bandedCholesky; tolerance 1e-12;"
        " relTol 0; maxIter 1;"
    ));
    const dictionary blockJacobi(dict
    (
        "solver PCG; preconditioner { preconditioner bandedCholesky;"
        " parallel blockJacobi; } tolerance 1e-12; relTol 0; maxIter 1000;"
    ));
    const dictionary reference(dict
    (
        "solver PCG; preconditioner DIC; tolerance 1e-14; relTol 0;"
        " maxIter 10000;"
    ));
    const bool master = Pstream::master();
    // (every processor runs each test; they agree, the master reports)
    auto report = [master](const char* name, const std::function<void()>& f)
    {
        if (master) { aeolianTest::run(name, f); return; }
        aeolianTest::failMsg().clear();
        f();
    };

    report("parallelExactInverse", [&]
    {
        scalar relRes = 0;
        const solverPerformance sp =
            checkExactSolve(P, gathered, master, relRes);
        if (master) std::printf("  %d processors, %d cells: %d iteration, residual %.2e\n",
            int(Pstream::nProcs()), int(n), int(sp.nIterations()), relRes);
    });

    report("parallelSameAsConvergedDIC", [&]
    {
        scalar r1 = 0, r2 = 0, r3 = 0;
        P.solve(gathered, r1);
        const scalarField x1(P.p->primitiveField());
        const solverPerformance spJ = P.solve(blockJacobi, r3);
        const scalarField x3(P.p->primitiveField());
        const solverPerformance sp = P.solve(reference, r2);
        const scalarField& x2 = P.p->primitiveField();
        const scalar s = gMax(mag(x2)());
        const scalar diff = gMax(mag(x1 - x2)())/s;
        const scalar diffJ = gMax(mag(x3 - x2)())/s;
        CHECK(s > 0, "zero solution");
        CHECK(diff < 1e-9, "gathered: max |x - x_DIC|/max |x_DIC| = %g", diff);
        CHECK(diffJ < 1e-9, "blockJacobi: max |x - x_DIC|/max |x_DIC| = %g",
            diffJ);
        // (the processor couplings matter: without them PCG iterates)
        CHECK(spJ.nIterations() > 3, "blockJacobi: %d iterations (> 3"
            " expected: the couplings left out)", int(spJ.nIterations()));
        if (master) std::printf("  gathered: residual %.2e, difference %.2e; blockJacobi: %d"
            " iterations, difference %.2e; DIC %d iterations\n", r1, diff,
            int(spJ.nIterations()), diffJ, int(sp.nIterations()));
    });

    report("parallelFactorReuse", [&]
    {
        scalar r = 0;
        P.solve(gathered, r);
        const label f0 = bandedCholesky::nFactorised;
        const label r0 = bandedCholesky::nReused;
        forAll(*P.b, i) (*P.b)[i] = std::cos(1.0 + i);
        const solverPerformance sp1 = P.solve(gathered, r);
        CHECK(sp1.nIterations() == 1 && r < 1e-12,
            "same matrix, new source: %d iterations, residual %g",
            int(sp1.nIterations()), r);
        if (master)
        {
            CHECK(bandedCholesky::nFactorised == f0
               && bandedCholesky::nReused == r0 + 1,
                "same matrix: %d factorisations, %d reuses (0, 1 expected)",
                int(bandedCholesky::nFactorised - f0),
                int(bandedCholesky::nReused - r0));
        }
        // a coefficient of the last processor's cells changed
        if (Pstream::myProcNo() == Pstream::nProcs() - 1)
        {
            (*P.gamma)[P.mesh->nCells()/2] *= 1 + 1e-12;
        }
        P.gamma->correctBoundaryConditions();
        const solverPerformance sp2 = P.solve(gathered, r);
        CHECK(sp2.nIterations() == 1 && r < 1e-12,
            "changed matrix: %d iterations, residual %g",
            int(sp2.nIterations()), r);
        if (master)
        {
            CHECK(bandedCholesky::nFactorised == f0 + 1,
                "changed matrix: %d factorisations (1 expected)",
                int(bandedCholesky::nFactorised - f0));
        }
    });

    // (a failure on another processor than the master is reported there)
    label nFail = aeolianTest::nFail() + (aeolianTest::failMsg().empty() ? 0 : 1);
    reduce(nFail, sumOp<label>());
    if (master) return aeolianTest::summary();
    return nFail ? 1 : 0;
}


int main(int argc, char* argv[])
{
    for (int i = 1; i < argc; ++i)
    {
        if (std::string(argv[i]) == "-parallel")
        {
            return parallelTests(argc, argv);
        }
    }

    FatalError.throwExceptions();
    FatalIOError.throwExceptions();

    const dictionary banded(dict
    (
        "solver PCG; preconditioner bandedCholesky; tolerance 1e-12;"
        " relTol 0; maxIter 1;"
    ));
    const dictionary reference(dict
    (
        "solver PCG; preconditioner DIC; tolerance 1e-14; relTol 0;"
        " maxIter 10000;"
    ));

    for
    (
        const MeshKind kind
      : {MeshKind::tutorial, MeshKind::oneColumn, MeshKind::box3D}
    )
    {
        const bool tutorialMesh = kind == MeshKind::tutorial;
        const std::string dir = makeCase(kind, kind == MeshKind::box3D ? 12 : 40);
        Problem P(dir);
        const label n = P.mesh->nCells();
        const std::string tag =
            tutorialMesh ? "tutorial mesh"
          : kind == MeshKind::oneColumn ? "one column" : "3D box cyclic in x and z";

        aeolianTest::run(("exactInverse, " + tag).c_str(), [&]
        {
            scalar relRes = 0;
            const solverPerformance sp =
                checkExactSolve(P, banded, true, relRes);
            std::printf("  %s: %d cells, %d iterations, residual %.2e\n",
                tag.c_str(), int(n), int(sp.nIterations()), relRes);
        });

        aeolianTest::run(("sameAsConvergedDIC, " + tag).c_str(), [&]
        {
            scalar r1 = 0, r2 = 0;
            P.solve(banded, r1);
            const scalarField x1(P.p->primitiveField());
            const solverPerformance sp = P.solve(reference, r2);
            const scalarField& x2 = P.p->primitiveField();
            const scalar diff = gMax(mag(x1 - x2)())/gMax(mag(x2)());
            CHECK(diff < 1e-9, "max |x - x_DIC|/max |x_DIC| = %g"
                " (DIC: %d iterations, residual %g)", diff,
                int(sp.nIterations()), r2);
            std::printf("  %s: residual %.2e (PCG+DIC: %.2e, %d"
                " iterations), max difference %.2e\n", tag.c_str(), r1, r2,
                int(sp.nIterations()), diff);
            CHECK(gMax(mag(x2)()) > 0, "zero solution");
        });

        aeolianTest::run(("factorReuse, " + tag).c_str(), [&]
        {
            scalar r = 0;
            P.solve(banded, r);
            const label f0 = bandedCholesky::nFactorised;
            const label r0 = bandedCholesky::nReused;
            // the same matrix, another source: reused
            forAll(*P.b, i) (*P.b)[i] = std::cos(1.0 + i);
            P.solve(banded, r);
            CHECK(bandedCholesky::nFactorised == f0
               && bandedCholesky::nReused == r0 + 1,
                "same matrix: %d factorisations, %d reuses (0, 1 expected)",
                int(bandedCholesky::nFactorised - f0),
                int(bandedCholesky::nReused - r0));
            CHECK(r < 1e-12, "reused factor: residual %g", r);
            // one coefficient changed by 1e-12: factorised again
            (*P.gamma)[n/2] *= 1 + 1e-12;
            P.solve(banded, r);
            CHECK(bandedCholesky::nFactorised == f0 + 1,
                "changed matrix: %d factorisations (1 expected)",
                int(bandedCholesky::nFactorised - f0));
            CHECK(r < 1e-12, "new factor: residual %g", r);
        });

        aeolianTest::run(("staleFactorReuse, " + tag).c_str(), [&]
        {
            // reuseIterations 6: the factor of an earlier matrix is kept
            // while PCG converges with it in at most 6 iterations; the
            // first solve that needs more makes the next one factorise
            const dictionary stale(dict
            (
                "solver PCG; preconditioner { preconditioner bandedCholesky;"
                " reuseIterations 6; } tolerance 1e-10; relTol 0;"
                " maxIter 200;"
            ));
            const scalarField gamma0(P.gamma->primitiveField());
            (*P.gamma)[0] *= 1 + 1e-9;      // a matrix not yet factorised
            scalar r = 0;
            P.solve(stale, r);
            const label f0 = bandedCholesky::nFactorised;
            const label s0 = bandedCholesky::nReusedStale;
            CHECK(r < 1e-8, "first solve: residual %g", r);

            // 1 % smooth change of the coefficients: the old factor, a
            // few iterations, converged to the tolerance
            const volVectorField& C = P.mesh->C();
            forAll(C, i)
            {
                (*P.gamma)[i] = gamma0[i]*(1 + 0.01*std::sin(200*C[i].y()));
            }
            const solverPerformance sp1 = P.solve(stale, r);
            CHECK(bandedCholesky::nFactorised == f0
               && bandedCholesky::nReusedStale == s0 + 1,
                "1 %% change: %d factorisations, %d stale reuses (0, 1)",
                int(bandedCholesky::nFactorised - f0),
                int(bandedCholesky::nReusedStale - s0));
            CHECK(sp1.nIterations() > 1 && sp1.nIterations() <= 6
               && sp1.converged() && r < 1e-8,
                "1 %% change: %d iterations (2-6 expected), residual %g",
                int(sp1.nIterations()), r);

            // growing changes until a solve needs more than 6 iterations
            label it = sp1.nIterations();
            int k = 0;
            for (; k < 20 && it <= 6; ++k)
            {
                const scalar amp = 0.02*(k + 2);
                forAll(C, i)
                {
                    (*P.gamma)[i] =
                        gamma0[i]*(1 + amp*std::sin(200*C[i].y() + k));
                }
                const solverPerformance sp = P.solve(stale, r);
                CHECK(sp.converged() && r < 1e-8,
                    "stale factor, change %g: %d iterations, residual %g",
                    amp, int(sp.nIterations()), r);
                it = sp.nIterations();
            }
            CHECK(it > 6, "no solve needed more than 6 iterations");
            CHECK(bandedCholesky::nFactorised == f0,
                "factorised while the solves took <= 6 iterations");
            // the next solve, of another matrix, factorises: 1 iteration
            (*P.gamma)[0] *= 1 + 1e-9;
            const solverPerformance sp2 = P.solve(stale, r);
            CHECK(bandedCholesky::nFactorised == f0 + 1
               && sp2.nIterations() == 1 && r < 1e-12,
                "after %d iterations: %d factorisations (1), then %d"
                " iterations (1), residual %g", int(it),
                int(bandedCholesky::nFactorised - f0),
                int(sp2.nIterations()), r);
            std::printf("  %s: 1 %% change %d iterations with the old factor;"
                " refactorised after a solve of %d iterations\n", tag.c_str(),
                int(sp1.nIterations()), int(it));
            P.gamma->primitiveFieldRef() = gamma0;
            P.gamma->correctBoundaryConditions();
        });

        if (tutorialMesh)
        {
            // The message of the error a solve with these preconditioner
            // entries stops with ("" if none)
            auto refusal = [&](const char* entries)
            {
                scalar r = 0;
                std::string msg;
                try
                {
                    P.solve(dict((std::string("solver PCG; preconditioner {"
                        " preconditioner bandedCholesky; ") + entries
                      + " } tolerance 1e-9; relTol 0;").c_str()), r);
                }
                catch (const Foam::error& e) { msg = e.message(); }
                return msg;
            };

            aeolianTest::run("negativeReuseIterationsRefused", [&]
            {
                const std::string msg = refusal("reuseIterations -1;");
                CHECK(msg.find("reuseIterations") != std::string::npos,
                    "no error naming reuseIterations: '%s'", msg.c_str());
            });

            aeolianTest::run("unknownParallelModeRefused", [&]
            {
                const std::string msg = refusal("parallel sideways;");
                CHECK(msg.find("'parallel' sideways") != std::string::npos,
                    "no error naming 'parallel' and its value: '%s'",
                    msg.c_str());
            });

            aeolianTest::run("wideBandRefused", [&]
            {
                const std::string msg = refusal("maxBandwidth 10;");
                CHECK(msg.find("maxBandwidth") != std::string::npos
                   && msg.find("bandwidth of 30") != std::string::npos,
                    "no error naming maxBandwidth and the bandwidth 30: '%s'",
                    msg.c_str());
            });

            aeolianTest::run("singularRefused", [&]
            {
                // all-Neumann and cyclic, no reference: p is defined only
                // up to a constant
                scalar r = 0;
                std::string msg;
                try { P.solve(banded, r, false); }
                catch (const Foam::error& e) { msg = e.message(); }
                CHECK(msg.find("singular") != std::string::npos,
                    "no error about a singular matrix: '%s'", msg.c_str());
            });
        }

        std::system(("rm -rf " + dir).c_str());
    }

    return aeolianTest::summary();
}


// ************************************************************************* //
