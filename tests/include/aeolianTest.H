/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE).

Description
    The project's small unit-test harness: run("name", body) prints
    "PASS name" or "FAIL name: reasons" (what tests/Alltest counts);
    CHECK(cond, printf-format, ...) records a reason without stopping the
    test; an exception fails the test with its message. End main() with
    return aeolianTest::summary();

\*---------------------------------------------------------------------------*/

#ifndef aeolianTest_H
#define aeolianTest_H

#include <cstdio>
#include <exception>
#include <functional>
#include <string>
#include <fenv.h>

namespace aeolianTest
{
    inline int& nPass() { static int n = 0; return n; }
    inline int& nFail() { static int n = 0; return n; }
    inline std::string& failMsg() { static std::string s; return s; }

    inline void run(const char* name, const std::function<void()>& f)
    {
        failMsg().clear();
        try { f(); }
        catch (const std::exception& e)
        {
            failMsg() += std::string("exception: ") + e.what();
        }
        if (failMsg().empty()) { std::printf("PASS %s\n", name); ++nPass(); }
        else
        {
            std::printf("FAIL %s: %s\n", name, failMsg().c_str());
            ++nFail();
        }
        std::fflush(stdout);
    }

    //- Trap invalid operations, divisions by zero and overflows as
    //  OpenFOAM does (FOAM_SIGFPE): a kernel that computes a square root
    //  of a negative number even in a lane whose result it drops stops the
    //  test (on = false: off again, for a test that makes non-finite
    //  states on purpose)
    inline void trapFloatingPointExceptions(const bool on = true)
    {
        const int e = FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW;
        if (on) feenableexcept(e); else fedisableexcept(e);
    }

    //- Print the closing line; the exit code of main
    inline int summary()
    {
        std::printf("%d passed, %d failed\n", nPass(), nFail());
        return nFail() ? 1 : 0;
    }
}

#define CHECK(cond, ...)                                                     \
    do {                                                                     \
        if (!(cond)) {                                                       \
            char buf_[512]; std::snprintf(buf_, sizeof buf_, __VA_ARGS__);   \
            aeolianTest::failMsg() += std::string(buf_) + "; ";              \
        }                                                                    \
    } while (0)

using aeolianTest::run;

#endif
