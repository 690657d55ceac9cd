/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    A grain's step accumulators, as two records: its impulse and position
    moment (Accum), and its angular impulse and the spin's own damping
    (SpinAccum). A contact adds to each record of each of its grains with
    one vector operation (2D: 4 and 2 doubles; 3D: 6 and 4) instead of one
    per quantity. The records are kept in arrays aligned to a cache line
    (AlignedVector), so that no record of 2D straddles two lines.

\*---------------------------------------------------------------------------*/

#ifndef aeolianDEM_demAccumulators_H
#define aeolianDEM_demAccumulators_H

#include "demVector.H"

#include <cstdlib>
#include <new>
#include <vector>

namespace aeolian
{
namespace dem
{

//- An allocator of memory aligned to A bytes (C++11 has no aligned new)
template<class T, std::size_t A>
struct AlignedAllocator
{
    typedef T value_type;
    template<class U> struct rebind { typedef AlignedAllocator<U, A> other; };

    AlignedAllocator() = default;
    template<class U>
    AlignedAllocator(const AlignedAllocator<U, A>&) {}

    T* allocate(std::size_t n)
    {
        void* p = nullptr;
        if (posix_memalign(&p, A, n*sizeof(T) + (n == 0)) != 0)
        {
            throw std::bad_alloc();
        }
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t) { std::free(p); }

    template<class U>
    bool operator==(const AlignedAllocator<U, A>&) const { return true; }
    template<class U>
    bool operator!=(const AlignedAllocator<U, A>&) const { return false; }
};

//- A vector whose storage starts on a cache line
template<class T>
using AlignedVector = std::vector<T, AlignedAllocator<T, 64>>;

//- A grain's impulse and position moment of the step
template<int D>
struct Accum
{
    Vec<D> imp, mom;

    static Accum zero() { return Accum{Vec<D>::zero(), Vec<D>::zero()}; }
};

//- A grain's angular impulse of the step and the spin's own damping (the
//  sum of eta_t l^2 tIn over its sticking contacts)
template<class Spin>
struct SpinAccum
{
    Spin timp;
    double tdamp;

    //- (Spin(): a value-initialised scalar or vector, zero)
    static SpinAccum zero() { return SpinAccum{Spin(), 0}; }
};

} // End namespace dem
} // End namespace aeolian

#endif
