/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). Links OpenFOAM (GPL-3.0+).

Description
    The heap keeps what it frees. A gas step creates and destroys a few
    hundred temporary fields; on the paper's mesh (1800 cells) a tensor
    field is 130 kB, just over glibc's default thresholds (128 kB), so the
    allocator hands such blocks back to the kernel and asks for them again
    many times per step (brk/munmap). In a serial run that costs little;
    under MPI, whose progress thread shares the address space, each
    release is a TLB shoot-down across the cores (an inter-processor
    interrupt, expensive in a virtual machine), which slows the gas of a
    decomposed run markedly (bench/parallel/README.md has the figure).
    Freed memory is therefore kept for reuse (trim above 256 MB, 16 MB of
    top pad, mmap only above 64 MB).

    glibc's own settings win: with MALLOC_TRIM_THRESHOLD_,
    MALLOC_MMAP_THRESHOLD_, MALLOC_TOP_PAD_ or GLIBC_TUNABLES in the
    environment nothing is changed.

\*---------------------------------------------------------------------------*/

#ifndef heapPolicy_H
#define heapPolicy_H

#include <cstdlib>
#if defined(__GLIBC__)
    #include <malloc.h>
#endif

namespace Foam
{

inline void keepFreedHeap()
{
    #if defined(__GLIBC__)
    if
    (
        !std::getenv("MALLOC_TRIM_THRESHOLD_")
     && !std::getenv("MALLOC_MMAP_THRESHOLD_")
     && !std::getenv("MALLOC_TOP_PAD_")
     && !std::getenv("GLIBC_TUNABLES")
    )
    {
        mallopt(M_TRIM_THRESHOLD, 256*1024*1024);
        mallopt(M_TOP_PAD, 16*1024*1024);
        mallopt(M_MMAP_THRESHOLD, 64*1024*1024);
    }
    #endif
}

} // End namespace Foam

#endif
