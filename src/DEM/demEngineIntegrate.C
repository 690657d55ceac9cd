/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    Engine<D>: the step (build, contacts, guards, update), the grains'
    update with the exact drag relaxation, the drag cache, the specular
    reflection.

\*---------------------------------------------------------------------------*/

#include "demEngineImpl.H"

namespace aeolian
{
namespace dem
{
// * * * * * * * * * * * * * * * * Evolution * * * * * * * * * * * * * * * * //

namespace
{
    //- The sum of a spin's components (the finiteness test: no square
    //  root)
    inline double sumOf(const double w) { return w; }
    inline double sumOf(const Vec<3>& w) { return (w.c[0] + w.c[1]) + w.c[2]; }
}

#ifdef AEOLIAN_DEM_SSE2
namespace
{
    //- The update of the locals in 2D (integrateLocals' second pass) with
    //  the x and y components of each vector in one SSE2 register: the
    //  operations of the plain loop in its order, so bitwise the same
    //  results. notFinite and moved as there (the finiteness sums in
    //  another order: only their being zero counts)
    template<bool Drag>
    inline void updateSSE2
    (
        const int n, const double dt, const double invDt, const double gx,
        const double gy, const double* __restrict invM,
        const int* __restrict spc,
        Vec<2>* __restrict x, Vec<2>* __restrict v, double* __restrict w,
        double* __restrict wdot, Vec<2>* __restrict aPrev,
        Accum<2>* __restrict acc, SpinAccum<double>* __restrict sacc,
        const Vec<2>* __restrict x0,
        const double* __restrict skin0, const Vec<2>* __restrict uf,
        const double* __restrict coef, Vec<2>* __restrict dragImpulse,
        const double* sm, const double* si, double& notFinite,
        double& moved, const bool hasFixed
    )
    {
        const __m128d zero = _mm_setzero_pd();
        const __m128d dtv = _mm_set1_pd(dt);
        const __m128d invDtv = _mm_set1_pd(invDt);
        const __m128d gv = _mm_set_pd(gy, gx);
        const __m128d dtg = _mm_mul_pd(gv, dtv);
        const __m128d hg = _mm_mul_pd(gv, _mm_set1_pd(0.5*dt*dt));
        __m128d nf = zero;
        double nfw = 0, mv = moved;

        // One grain
        auto one = [&](const int i) __attribute__((always_inline))
        {
            if (hasFixed && invM[i] == 0)
            {
                // (a fixed grain: at rest, nothing accumulated moves it)
                _mm_storeu_pd(acc[i].imp.c, zero);
                _mm_storeu_pd(acc[i].mom.c, zero);
                _mm_storeu_pd(v[i].c, zero);
                _mm_storeu_pd(aPrev[i].c, zero);
                w[i] = 0;
                wdot[i] = 0;
                _mm_storeu_pd(&sacc[i].timp, zero);
                return;
            }
            const int sp = spc[i];
            const __m128d im = _mm_set1_pd(invM[i]);
            const __m128d v0 = _mm_loadu_pd(v[i].c);
            // v1 = v0 + dt g + im imp, x1 = x + dt v0 + dt^2/2 g + im mom
            __m128d v1 = _mm_add_pd
            (
                _mm_add_pd(v0, dtg), _mm_mul_pd(_mm_loadu_pd(acc[i].imp.c), im)
            );
            __m128d x1 = _mm_add_pd
            (
                _mm_add_pd
                (
                    _mm_add_pd(_mm_loadu_pd(x[i].c), _mm_mul_pd(v0, dtv)),
                    hg
                ),
                _mm_mul_pd(_mm_loadu_pd(acc[i].mom.c), im)
            );
            _mm_storeu_pd(acc[i].imp.c, zero);
            _mm_storeu_pd(acc[i].mom.c, zero);
            if (Drag)
            {
                const __m128d ur = _mm_sub_pd(_mm_loadu_pd(uf[i].c), v0);
                const __m128d A = _mm_mul_pd(_mm_sub_pd(v1, v0), invDtv);
                const __m128d f = _mm_set1_pd(coef[3*i]);
                const __m128d g1 = _mm_set1_pd(coef[3*i + 1]);
                const __m128d g2 = _mm_set1_pd(coef[3*i + 2]);
                const __m128d dvd =
                    _mm_sub_pd(_mm_mul_pd(ur, f), _mm_mul_pd(A, g1));
                v1 = _mm_add_pd(v1, dvd);
                x1 = _mm_add_pd
                (
                    x1, _mm_add_pd(_mm_mul_pd(ur, g1), _mm_mul_pd(A, g2))
                );
                _mm_storeu_pd
                (
                    dragImpulse[i].c,
                    _mm_add_pd
                    (
                        _mm_loadu_pd(dragImpulse[i].c),
                        _mm_mul_pd(dvd, _mm_set1_pd(sm[sp]))
                    )
                );
            }
            const double w0 = w[i];
            w[i] += (si[sp]/(1 + si[sp]*sacc[i].tdamp))*sacc[i].timp;
            wdot[i] = invDt*(w[i] - w0);
            _mm_storeu_pd(&sacc[i].timp, zero);
            _mm_storeu_pd(aPrev[i].c, _mm_mul_pd(_mm_sub_pd(v1, v0), invDtv));
            _mm_storeu_pd(v[i].c, v1);
            _mm_storeu_pd(x[i].c, x1);

            nf = _mm_add_pd
            (
                nf, _mm_add_pd(_mm_sub_pd(x1, x1), _mm_sub_pd(v1, v1))
            );
            nfw += std::abs(w[i] - w[i]);
            const __m128d d = _mm_sub_pd(x1, _mm_loadu_pd(x0[i].c));
            const __m128d d2 = _mm_mul_pd(d, d);
            const double s0 = skin0[i];
            mv = std::max(mv, ((0 + lane0(d2)) + lane1(d2)) - 0.25*s0*s0);
        };

#ifdef AEOLIAN_DEM_AVX2
        // Two grains at a time, x and y of both in one AVX2 register (the
        // per-grain values broadcast to their halves): each grain's
        // operations those of one() in its order
        const __m256d zero4 = _mm256_setzero_pd();
        const __m256d dt4 = _mm256_set1_pd(dt);
        const __m256d invDt4 = _mm256_set1_pd(invDt);
        const __m256d dtg4 = _mm256_set_m128d(dtg, dtg);
        const __m256d hg4 = _mm256_set_m128d(hg, hg);
        const __m128d one2 = _mm_set1_pd(1.0);
        const __m128d invDt2 = _mm_set1_pd(invDt);
        const __m128d quarter2 = _mm_set1_pd(0.25);
        __m256d nf4 = zero4;
        __m128d nfw2 = zero, mv2 = _mm_set1_pd(mv);
        auto pairOf = [](const double a, const double b)
        {
            return _mm256_set_pd(b, b, a, a);
        };
        auto two = [&](const int i) __attribute__((always_inline))
        {
            const int sp0 = spc[i], sp1 = spc[i + 1];
            const __m256d im = pairOf(invM[i], invM[i + 1]);
            const __m256d v0 = _mm256_loadu_pd(v[i].c);
            // (both grains' impulses, and their moments, from their
            // records {imp, mom})
            const __m256d A0 = _mm256_load_pd(acc[i].imp.c);
            const __m256d A1 = _mm256_load_pd(acc[i + 1].imp.c);
            __m256d v1 = _mm256_add_pd
            (
                _mm256_add_pd(v0, dtg4),
                _mm256_mul_pd(_mm256_permute2f128_pd(A0, A1, 0x20), im)
            );
            __m256d x1 = _mm256_add_pd
            (
                _mm256_add_pd
                (
                    _mm256_add_pd
                    (
                        _mm256_loadu_pd(x[i].c), _mm256_mul_pd(v0, dt4)
                    ),
                    hg4
                ),
                _mm256_mul_pd(_mm256_permute2f128_pd(A0, A1, 0x31), im)
            );
            _mm256_store_pd(acc[i].imp.c, zero4);
            _mm256_store_pd(acc[i + 1].imp.c, zero4);
            if (Drag)
            {
                const __m256d ur =
                    _mm256_sub_pd(_mm256_loadu_pd(uf[i].c), v0);
                const __m256d A =
                    _mm256_mul_pd(_mm256_sub_pd(v1, v0), invDt4);
                const __m256d f = pairOf(coef[3*i], coef[3*i + 3]);
                const __m256d g1 = pairOf(coef[3*i + 1], coef[3*i + 4]);
                const __m256d g2 = pairOf(coef[3*i + 2], coef[3*i + 5]);
                const __m256d dvd = _mm256_sub_pd
                (
                    _mm256_mul_pd(ur, f), _mm256_mul_pd(A, g1)
                );
                v1 = _mm256_add_pd(v1, dvd);
                x1 = _mm256_add_pd
                (
                    x1,
                    _mm256_add_pd(_mm256_mul_pd(ur, g1), _mm256_mul_pd(A, g2))
                );
                _mm256_storeu_pd
                (
                    dragImpulse[i].c,
                    _mm256_add_pd
                    (
                        _mm256_loadu_pd(dragImpulse[i].c),
                        _mm256_mul_pd(dvd, pairOf(sm[sp0], sm[sp1]))
                    )
                );
            }
            const __m128d S = _mm_set_pd(si[sp1], si[sp0]);
            const __m128d w0 = _mm_loadu_pd(w + i);
            // (both grains' {timp, tdamp})
            const __m128d T0 = _mm_load_pd(&sacc[i].timp);
            const __m128d T1 = _mm_load_pd(&sacc[i + 1].timp);
            const __m128d w1 = _mm_add_pd
            (
                w0,
                _mm_mul_pd
                (
                    _mm_div_pd
                    (
                        S,
                        _mm_add_pd
                        (
                            one2, _mm_mul_pd(S, _mm_unpackhi_pd(T0, T1))
                        )
                    ),
                    _mm_unpacklo_pd(T0, T1)
                )
            );
            _mm_storeu_pd(w + i, w1);
            _mm_storeu_pd(wdot + i, _mm_mul_pd(invDt2, _mm_sub_pd(w1, w0)));
            _mm_store_pd(&sacc[i].timp, zero);
            _mm_store_pd(&sacc[i + 1].timp, zero);
            _mm256_storeu_pd
            (
                aPrev[i].c, _mm256_mul_pd(_mm256_sub_pd(v1, v0), invDt4)
            );
            _mm256_storeu_pd(v[i].c, v1);
            _mm256_storeu_pd(x[i].c, x1);

            nf4 = _mm256_add_pd
            (
                nf4,
                _mm256_add_pd(_mm256_sub_pd(x1, x1), _mm256_sub_pd(v1, v1))
            );
            nfw2 = _mm_add_pd
            (
                nfw2,
                _mm_andnot_pd(_mm_set1_pd(-0.0), _mm_sub_pd(w1, w1))
            );
            const __m256d d = _mm256_sub_pd(x1, _mm256_loadu_pd(x0[i].c));
            const __m256d d2 = _mm256_mul_pd(d, d);
            const __m128d lo = _mm256_castpd256_pd128(d2);
            const __m128d hi = _mm256_extractf128_pd(d2, 1);
            // (each grain's (0 + d_x^2) + d_y^2, as one())
            const __m128d s2 = _mm_add_pd
            (
                _mm_add_pd(zero, _mm_unpacklo_pd(lo, hi)),
                _mm_unpackhi_pd(lo, hi)
            );
            const __m128d S0 = _mm_loadu_pd(skin0 + i);
            mv2 = _mm_max_pd
            (
                mv2,
                _mm_sub_pd(s2, _mm_mul_pd(_mm_mul_pd(quarter2, S0), S0))
            );
        };
        // (two grains, or one by one where one of them is fixed)
        auto twoOrOne = [&](const int i) __attribute__((always_inline))
        {
            if (hasFixed && (invM[i] == 0 || invM[i + 1] == 0))
            {
                one(i);
                one(i + 1);
                return;
            }
            two(i);
        };
        int i = 0;
#ifdef AEOLIAN_DEM_AVX512
        // Four grains at a time, x and y of the four in one AVX-512
        // register: each grain's operations those of one() in its order
        const __m512d zero8 = _mm512_setzero_pd();
        const __m512d dt8 = _mm512_set1_pd(dt);
        const __m512d invDt8 = _mm512_set1_pd(invDt);
        const __m512d dtg8 = _mm512_broadcast_f64x2(dtg);
        const __m512d hg8 = _mm512_broadcast_f64x2(hg);
        const __m256d one4 = _mm256_set1_pd(1.0);
        const __m256d invDtQ = _mm256_set1_pd(invDt);
        const __m256d quarter4 = _mm256_set1_pd(0.25);
        // (the four grains' values, each to its x and y)
        const __m512i dup = _mm512_set_epi64(3, 3, 2, 2, 1, 1, 0, 0);
        // (of the records {imp, mom} of the four grains, in two registers)
        const __m512i impOf = _mm512_set_epi64(13, 12, 9, 8, 5, 4, 1, 0);
        const __m512i momOf = _mm512_set_epi64(15, 14, 11, 10, 7, 6, 3, 2);
        // (of the drag's coefficients {f, dt g1, dt^2 g2} of the four)
        const __m512i fOf = _mm512_set_epi64(9, 9, 6, 6, 3, 3, 0, 0);
        const __m512i g1Of = _mm512_set_epi64(10, 10, 7, 7, 4, 4, 1, 1);
        const __m512i g2Of = _mm512_set_epi64(11, 11, 8, 8, 5, 5, 2, 2);
        // (the even and the odd entries, in the low four)
        const __m512i evenOf = _mm512_set_epi64(7, 5, 3, 1, 6, 4, 2, 0);
        const __m512i oddOf = _mm512_set_epi64(6, 4, 2, 0, 7, 5, 3, 1);
        __m512d nf8 = zero8;
        __m256d nfwQ = _mm256_setzero_pd(), mvQ = _mm256_set1_pd(mv);
        auto quadOf = [&](const __m256d a)
        {
            return _mm512_permutexvar_pd(dup, _mm512_castpd256_pd512(a));
        };
        auto low4 = [](const __m512i idx, const __m512d a)
        {
            return _mm512_castpd512_pd256(_mm512_permutexvar_pd(idx, a));
        };
        auto four = [&](const int i) __attribute__((always_inline))
        {
            const int sp0 = spc[i], sp1 = spc[i + 1];
            const int sp2 = spc[i + 2], sp3 = spc[i + 3];
            const __m512d im = quadOf(_mm256_loadu_pd(invM + i));
            const __m512d v0 = _mm512_loadu_pd(v[i].c);
            const __m512d R0 = _mm512_loadu_pd(acc[i].imp.c);
            const __m512d R1 = _mm512_loadu_pd(acc[i + 2].imp.c);
            __m512d v1 = _mm512_add_pd
            (
                _mm512_add_pd(v0, dtg8),
                _mm512_mul_pd(_mm512_permutex2var_pd(R0, impOf, R1), im)
            );
            __m512d x1 = _mm512_add_pd
            (
                _mm512_add_pd
                (
                    _mm512_add_pd
                    (
                        _mm512_loadu_pd(x[i].c), _mm512_mul_pd(v0, dt8)
                    ),
                    hg8
                ),
                _mm512_mul_pd(_mm512_permutex2var_pd(R0, momOf, R1), im)
            );
            _mm512_storeu_pd(acc[i].imp.c, zero8);
            _mm512_storeu_pd(acc[i + 2].imp.c, zero8);
            if (Drag)
            {
                const __m512d ur =
                    _mm512_sub_pd(_mm512_loadu_pd(uf[i].c), v0);
                const __m512d A =
                    _mm512_mul_pd(_mm512_sub_pd(v1, v0), invDt8);
                const __m512d C0 = _mm512_loadu_pd(coef + 3*i);
                const __m512d C1 = _mm512_maskz_loadu_pd(0x0F, coef + 3*i + 8);
                const __m512d f = _mm512_permutex2var_pd(C0, fOf, C1);
                const __m512d g1 = _mm512_permutex2var_pd(C0, g1Of, C1);
                const __m512d g2 = _mm512_permutex2var_pd(C0, g2Of, C1);
                const __m512d dvd = _mm512_sub_pd
                (
                    _mm512_mul_pd(ur, f), _mm512_mul_pd(A, g1)
                );
                v1 = _mm512_add_pd(v1, dvd);
                x1 = _mm512_add_pd
                (
                    x1,
                    _mm512_add_pd(_mm512_mul_pd(ur, g1), _mm512_mul_pd(A, g2))
                );
                const __m512d SM =
                    quadOf(_mm256_set_pd(sm[sp3], sm[sp2], sm[sp1], sm[sp0]));
                _mm512_storeu_pd
                (
                    dragImpulse[i].c,
                    _mm512_add_pd
                    (
                        _mm512_loadu_pd(dragImpulse[i].c),
                        _mm512_mul_pd(dvd, SM)
                    )
                );
            }
            const __m256d S = _mm256_set_pd(si[sp3], si[sp2], si[sp1], si[sp0]);
            const __m256d w0 = _mm256_loadu_pd(w + i);
            // (the four grains' records {timp, tdamp})
            const __m512d TT = _mm512_loadu_pd(&sacc[i].timp);
            const __m256d w1 = _mm256_add_pd
            (
                w0,
                _mm256_mul_pd
                (
                    _mm256_div_pd
                    (
                        S,
                        _mm256_add_pd
                        (
                            one4, _mm256_mul_pd(S, low4(oddOf, TT))
                        )
                    ),
                    low4(evenOf, TT)
                )
            );
            _mm256_storeu_pd(w + i, w1);
            _mm256_storeu_pd(wdot + i, _mm256_mul_pd(invDtQ, _mm256_sub_pd(w1, w0)));
            _mm512_storeu_pd(&sacc[i].timp, zero8);
            _mm512_storeu_pd
            (
                aPrev[i].c, _mm512_mul_pd(_mm512_sub_pd(v1, v0), invDt8)
            );
            _mm512_storeu_pd(v[i].c, v1);
            _mm512_storeu_pd(x[i].c, x1);

            nf8 = _mm512_add_pd
            (
                nf8,
                _mm512_add_pd(_mm512_sub_pd(x1, x1), _mm512_sub_pd(v1, v1))
            );
            nfwQ = _mm256_add_pd
            (
                nfwQ,
                _mm256_andnot_pd(_mm256_set1_pd(-0.0), _mm256_sub_pd(w1, w1))
            );
            const __m512d d = _mm512_sub_pd(x1, _mm512_loadu_pd(x0[i].c));
            const __m512d d2 = _mm512_mul_pd(d, d);
            // (each grain's (0 + d_x^2) + d_y^2, as one())
            const __m256d s2 = _mm256_add_pd
            (
                _mm256_add_pd(_mm256_setzero_pd(), low4(evenOf, d2)),
                low4(oddOf, d2)
            );
            const __m256d S0 = _mm256_loadu_pd(skin0 + i);
            mvQ = _mm256_max_pd
            (
                mvQ,
                _mm256_sub_pd(s2, _mm256_mul_pd(_mm256_mul_pd(quarter4, S0), S0))
            );
        };
        for (; i + 3 < n; i += 4)
        {
            if
            (
                hasFixed
             && (
                    invM[i] == 0 || invM[i + 1] == 0
                 || invM[i + 2] == 0 || invM[i + 3] == 0
                )
            )
            {
                twoOrOne(i);
                twoOrOne(i + 2);
                continue;
            }
            four(i);
        }
        {
            // (the four's sums and maxima into the two's)
            const __m256d nfh = _mm256_add_pd
            (
                _mm512_castpd512_pd256(nf8), _mm512_extractf64x4_pd(nf8, 1)
            );
            nf4 = _mm256_add_pd(nf4, nfh);
            nfw2 = _mm_add_pd
            (
                nfw2,
                _mm_add_pd
                (
                    _mm256_castpd256_pd128(nfwQ), _mm256_extractf128_pd(nfwQ, 1)
                )
            );
            mv2 = _mm_max_pd
            (
                mv2,
                _mm_max_pd
                (
                    _mm256_castpd256_pd128(mvQ), _mm256_extractf128_pd(mvQ, 1)
                )
            );
        }
#endif
        for (; i + 1 < n; i += 2) twoOrOne(i);
        for (; i < n; ++i) one(i);
        {
            const __m128d nfl = _mm_add_pd
            (
                _mm256_castpd256_pd128(nf4), _mm256_extractf128_pd(nf4, 1)
            );
            nf = _mm_add_pd(nf, nfl);
            nfw += lane0(nfw2) + lane1(nfw2);
            mv = std::max(mv, std::max(lane0(mv2), lane1(mv2)));
        }
#else
        for (int i = 0; i < n; ++i) one(i);
#endif
        notFinite += nfw + lane0(nf) + lane1(nf);
        moved = mv;
    }
}
#endif

#ifdef AEOLIAN_DEM_AVX512
namespace
{
    //- The 3D update, two grains at a time in an AVX-512 register (x, y
    //  and z of both in its lower six lanes, each grain's values broadcast
    //  to its three): each grain's operations those of the one-grain
    //  update one() in its order; a pair with a fixed grain, and the last
    //  grain of an odd count, through one()
    template<bool Drag, class One>
    inline void update3D
    (
        const int n, const double dt, const double invDt,
        const double* __restrict g, const double* __restrict invM,
        const int* __restrict spc, double* __restrict x,
        double* __restrict v, double* __restrict w, double* __restrict wdot,
        double* __restrict aPrev, double* __restrict acc,
        double* __restrict sacc, const double* __restrict x0,
        const double* __restrict skin0, const double* __restrict uf,
        const double* __restrict coef, double* __restrict dragImpulse,
        const double* sm, const double* si, double& notFinite,
        double& moved, const bool hasFixed, One& one
    )
    {
        const __mmask8 m6 = 0x3F;
        const __m512d zero = _mm512_setzero_pd();
        const __m512d dtv = _mm512_set1_pd(dt);
        const __m512d invDtv = _mm512_set1_pd(invDt);
        const __m512d gv = _mm512_set_pd(0, 0, g[2], g[1], g[0], g[2], g[1], g[0]);
        const __m512d dtg = _mm512_mul_pd(dtv, gv);
        const __m512d hg = _mm512_mul_pd(_mm512_set1_pd(0.5*dt*dt), gv);
        const __m512d onev = _mm512_set1_pd(1.0);
        const __m128d quarter = _mm_set1_pd(0.25);
        // (each grain's value to its three lanes)
        const __m512i dup3 = _mm512_set_epi64(1, 1, 1, 1, 1, 0, 0, 0);
        // (of the records {imp, mom} of the two grains, 12 doubles)
        const __m512i impOf = _mm512_set_epi64(0, 0, 8, 7, 6, 2, 1, 0);
        const __m512i momOf = _mm512_set_epi64(0, 0, 11, 10, 9, 5, 4, 3);
        // (of the records {timp, tdamp}, 8 doubles)
        const __m512i tOf = _mm512_set_epi64(0, 0, 6, 5, 4, 2, 1, 0);
        const __m512i tdOf = _mm512_set_epi64(7, 7, 7, 7, 7, 3, 3, 3);
        // (of the drag's coefficients {f, dt g1, dt^2 g2} of the two)
        const __m512i fOf = _mm512_set_epi64(3, 3, 3, 3, 3, 0, 0, 0);
        const __m512i g1Of = _mm512_set_epi64(4, 4, 4, 4, 4, 1, 1, 1);
        const __m512i g2Of = _mm512_set_epi64(5, 5, 5, 5, 5, 2, 2, 2);
        // (the x, the y and the z of the two grains, in the low two)
        const __m512i xOf = _mm512_set_epi64(0, 0, 0, 0, 0, 0, 3, 0);
        const __m512i yOf = _mm512_set_epi64(0, 0, 0, 0, 0, 0, 4, 1);
        const __m512i zOf = _mm512_set_epi64(0, 0, 0, 0, 0, 0, 5, 2);
        auto each = [&](const double a, const double b)
        {
            return _mm512_permutexvar_pd
            (
                dup3, _mm512_castpd128_pd512(_mm_set_pd(b, a))
            );
        };
        auto low2 = [](const __m512i idx, const __m512d a)
        {
            return _mm512_castpd512_pd128(_mm512_permutexvar_pd(idx, a));
        };
        __m512d nf = zero;
        __m128d mv = _mm_set1_pd(moved);
        int i = 0;
        for (; i + 1 < n; i += 2)
        {
            if (hasFixed && (invM[i] == 0 || invM[i + 1] == 0))
            {
                one(i);
                one(i + 1);
                continue;
            }
            const int sp0 = spc[i], sp1 = spc[i + 1];
            const int j = 3*i;
            const __m512d im = each(invM[i], invM[i + 1]);
            const __m512d v0 = _mm512_maskz_loadu_pd(m6, v + j);
            const __m512d R0 = _mm512_loadu_pd(acc + 6*i);
            const __m512d R1 = _mm512_maskz_loadu_pd(0x0F, acc + 6*i + 8);
            // v1 = v0 + dt g + im imp, x1 = x + dt v0 + dt^2/2 g + im mom
            __m512d v1 = _mm512_add_pd
            (
                _mm512_add_pd(v0, dtg),
                _mm512_mul_pd(im, _mm512_permutex2var_pd(R0, impOf, R1))
            );
            __m512d x1 = _mm512_add_pd
            (
                _mm512_add_pd
                (
                    _mm512_add_pd
                    (
                        _mm512_maskz_loadu_pd(m6, x + j),
                        _mm512_mul_pd(dtv, v0)
                    ),
                    hg
                ),
                _mm512_mul_pd(im, _mm512_permutex2var_pd(R0, momOf, R1))
            );
            _mm512_storeu_pd(acc + 6*i, zero);
            _mm512_mask_storeu_pd(acc + 6*i + 8, 0x0F, zero);
            if (Drag)
            {
                const __m512d ur =
                    _mm512_sub_pd(_mm512_maskz_loadu_pd(m6, uf + j), v0);
                const __m512d A = _mm512_mul_pd(invDtv, _mm512_sub_pd(v1, v0));
                const __m512d C = _mm512_maskz_loadu_pd(m6, coef + j);
                const __m512d f = _mm512_permutexvar_pd(fOf, C);
                const __m512d g1 = _mm512_permutexvar_pd(g1Of, C);
                const __m512d g2 = _mm512_permutexvar_pd(g2Of, C);
                const __m512d dvd = _mm512_sub_pd
                (
                    _mm512_mul_pd(f, ur), _mm512_mul_pd(g1, A)
                );
                v1 = _mm512_add_pd(v1, dvd);
                x1 = _mm512_add_pd
                (
                    x1,
                    _mm512_add_pd(_mm512_mul_pd(g1, ur), _mm512_mul_pd(g2, A))
                );
                _mm512_mask_storeu_pd
                (
                    dragImpulse + j, m6,
                    _mm512_add_pd
                    (
                        _mm512_maskz_loadu_pd(m6, dragImpulse + j),
                        _mm512_mul_pd(each(sm[sp0], sm[sp1]), dvd)
                    )
                );
            }
            // (implicit in the grain's own spin for its sticking dashpots)
            const __m512d S = each(si[sp0], si[sp1]);
            const __m512d TT = _mm512_loadu_pd(sacc + 4*i);
            const __m512d w0 = _mm512_maskz_loadu_pd(m6, w + j);
            const __m512d w1 = _mm512_add_pd
            (
                w0,
                _mm512_mul_pd
                (
                    _mm512_div_pd
                    (
                        S,
                        _mm512_add_pd
                        (
                            onev,
                            _mm512_mul_pd(S, _mm512_permutexvar_pd(tdOf, TT))
                        )
                    ),
                    _mm512_permutexvar_pd(tOf, TT)
                )
            );
            _mm512_mask_storeu_pd(w + j, m6, w1);
            _mm512_mask_storeu_pd
            (
                wdot + j, m6, _mm512_mul_pd(invDtv, _mm512_sub_pd(w1, w0))
            );
            _mm512_storeu_pd(sacc + 4*i, zero);
            _mm512_mask_storeu_pd
            (
                aPrev + j, m6, _mm512_mul_pd(invDtv, _mm512_sub_pd(v1, v0))
            );
            _mm512_mask_storeu_pd(v + j, m6, v1);
            _mm512_mask_storeu_pd(x + j, m6, x1);

            // (u - u: 0 for a finite u, NaN otherwise; the six lanes)
            nf = _mm512_mask_add_pd
            (
                nf, m6, nf,
                _mm512_add_pd
                (
                    _mm512_add_pd(_mm512_sub_pd(x1, x1), _mm512_sub_pd(v1, v1)),
                    _mm512_sub_pd(w1, w1)
                )
            );
            const __m512d d =
                _mm512_sub_pd(x1, _mm512_maskz_loadu_pd(m6, x0 + j));
            const __m512d d2 = _mm512_mul_pd(d, d);
            // (each grain's ((0 + d_x^2) + d_y^2) + d_z^2, as magSqr)
            const __m128d s2 = _mm_add_pd
            (
                _mm_add_pd
                (
                    _mm_add_pd(_mm_setzero_pd(), low2(xOf, d2)),
                    low2(yOf, d2)
                ),
                low2(zOf, d2)
            );
            const __m128d S0 = _mm_loadu_pd(skin0 + i);
            mv = _mm_max_pd
            (
                mv, _mm_sub_pd(s2, _mm_mul_pd(_mm_mul_pd(quarter, S0), S0))
            );
        }
        for (; i < n; ++i) one(i);
        notFinite += _mm512_reduce_add_pd(nf);
        moved = std::max
        (
            moved,
            std::max(_mm_cvtsd_f64(mv), _mm_cvtsd_f64(_mm_unpackhi_pd(mv, mv)))
        );
    }
}
#endif


namespace
{
    //- Whether the drag cache of a grain, last evaluated at slip speed u0
    //  (< 0: not since the last gas state), holds at squared slip ur2:
    //  within the relative band tol around u0, or with both below the slip
    //  floor (squared: the test need not wait for a square root)
    inline bool dragCacheHolds
    (
        const double u0, const double ur2, const double tol,
        const double floor
    )
    {
        const double lo = std::max(u0*(1 - tol), 0.0);
        const double hi = u0*(1 + tol);
        return u0 >= 0
            && (
                   (ur2 >= lo*lo && ur2 <= hi*hi)
                || (ur2 <= floor*floor && u0 <= floor)
               );
    }
}


template<int D>
template<bool Drag>
bool Engine<D>::integrateLocals(const double* sm, const double* si)
{
    const double dt = set_.dt;
    const Vec<D> g = set_.g;
    const double invDt = 1.0/dt;
    const int n = nLocal_;

    // (local pointers: stores through one array do not force reloads of
    // the others)
    const double* __restrict invM = invM_.data();
    const int* __restrict spc = spc_.data();
    Vec<D>* __restrict x = x_.data();
    Vec<D>* __restrict v = v_.data();
    Spin* __restrict w = w_.data();
    Vec<D>* __restrict aPrev = aPrev_.data();
    Spin* __restrict wdot = wdotPrev_.data();
    Accum<D>* __restrict acc = acc_.data();
    SpinAccum<Spin>* __restrict sacc = sacc_.data();
    const Vec<D>* __restrict x0 = x0_.data();
    const double* __restrict skin0 = skin0_.data();
    const double* __restrict r = r_.data();
    const Vec<D>* __restrict uf = uf_.data();
    const double* __restrict alpha = alpha_.data();
    double* __restrict dragUr = dragUr_.data();
    double* __restrict dragBeta = dragBeta_.data();
    double* __restrict dragSlope = dragSlope_.data();
    Vec<D>* __restrict dragImpulse = dragImpulse_.data();
    const double dragTol = set_.dragTolerance;
    const double slipFloor = set_.dragSlipFloor;

    // Drag, first pass: the coefficients of each grain's exact drag step
    // (a short loop of independent iterations; the update below is long,
    // and a grain's drag chain through the square root would otherwise
    // wait within it)
    if (Drag)
    {
        dragCoef_.resize(n);
        DragCoef* __restrict coef = dragCoef_.data();
        // One grain
        auto coefOne = [&](const int i) __attribute__((always_inline))
        {
            // Exact step of dv/dt = A + lambda (uf - v), with A the mean
            // acceleration of all other forces over the step and lambda =
            // beta/m from the slip at the start of the step: stable and
            // exact in the limit of grains relaxing far faster than dt
            const Vec<D> ur = uf[i] - v[i];
            // The drag law is re-evaluated only when the slip speed has
            // moved by more than dragTolerance (relative) from its last
            // evaluation; in between beta follows the law's tangent there,
            // an error of second order in the slip change (max 1e-5
            // relative at 0.02 over Re 1e-4..1e4 and alpha 0.3..1, against
            // 2e-2 for a frozen beta). Below dragSlipFloor (Stokes regime,
            // set by the coupling) beta is constant.
            // (the test on the squared slip: the branch does not wait for
            // the square root)
            const double ur2 = magSqr(ur);
            const double mur = std::sqrt(ur2);
            if (!dragCacheHolds(dragUr[i], ur2, dragTol, slipFloor))
            {
                dragBeta[i] =
                    drag_->betaAndSlope(2*r[i], alpha[i], mur, dragSlope[i]);
                dragUr[i] = mur;
            }
            const double beta =
                dragBeta[i] + dragSlope[i]*(mur - dragUr[i]);
            const double lx = beta*invM[i]*dt;
            double f, g1, g2;
            if (lx < 1e-3)
            {
                // (series; multiplications, no division in the chain)
                const double third = 1.0/3.0, sixth = 1.0/6.0;
                g1 = 0.5*lx*(1 - lx*third);
                f = lx*(1 - g1);
                g2 = -sixth*lx*(1 - 0.25*lx);
            }
            else
            {
                f = 1 - std::exp(-lx);
                g1 = 1 - f/lx;
                g2 = g1/lx - 0.5;
            }
            coef[i] = DragCoef{f, dt*g1, dt*dt*g2};
        };
        int i = 0;
#ifdef AEOLIAN_DEM_AVX2
        if (set_.vectorisePairs)
        {
            // Four grains at a time, each lane's operations those of
            // coefOne() in its order; a group with a grain whose drag law
            // is re-evaluated, or whose step takes the exponential, through
            // coefOne()
            const double third = 1.0/3.0, sixth = 1.0/6.0;
            const __m256d zero4 = _mm256_setzero_pd();
            const __m256d one4 = _mm256_set1_pd(1.0);
            const __m256d lo4 = _mm256_set1_pd(1 - dragTol);
            const __m256d hi4 = _mm256_set1_pd(1 + dragTol);
            const __m256d floor4 = _mm256_set1_pd(slipFloor);
            const __m256d floor24 = _mm256_set1_pd(slipFloor*slipFloor);
            const __m256d series4 = _mm256_set1_pd(1e-3);
            const __m256d dt4 = _mm256_set1_pd(dt);
            const __m256d dtdt4 = _mm256_set1_pd(dt*dt);
            const __m256d half4 = _mm256_set1_pd(0.5);
            const __m256d quarter4 = _mm256_set1_pd(0.25);
            const __m256d third4 = _mm256_set1_pd(third);
            const __m256d negSixth4 = _mm256_set1_pd(-sixth);
            const bool lanesDrag = drag_->hasBetaAndSlope4();
            std::vector<int>& deferred = dragScratch_.groups;
            std::vector<int>& staleI = dragScratch_.grains;
            std::vector<double>& staleU = dragScratch_.slips;
            deferred.clear();
            staleI.clear();
            staleU.clear();
            const double* __restrict ufd = reinterpret_cast<const double*>(uf);
            const double* __restrict vd = reinterpret_cast<const double*>(v);
            // Four grains from i (defer: a group with a stale cache waits)
            auto quad = [&](const int i, const bool defer)
            {
                // (the slips of the four, component by component, in order;
                // magSqr: ((0 + u_x^2) + u_y^2) + u_z^2)
                __m256d ur2;
                if (D == 2)
                {
                    const __m256d A = _mm256_sub_pd
                    (
                        _mm256_loadu_pd(ufd + 2*i), _mm256_loadu_pd(vd + 2*i)
                    );
                    const __m256d B = _mm256_sub_pd
                    (
                        _mm256_loadu_pd(ufd + 2*i + 4),
                        _mm256_loadu_pd(vd + 2*i + 4)
                    );
                    const __m256d ux =
                        _mm256_permute4x64_pd(_mm256_unpacklo_pd(A, B), 0xD8);
                    const __m256d uy =
                        _mm256_permute4x64_pd(_mm256_unpackhi_pd(A, B), 0xD8);
                    ur2 = _mm256_add_pd
                    (
                        _mm256_add_pd(zero4, _mm256_mul_pd(ux, ux)),
                        _mm256_mul_pd(uy, uy)
                    );
                }
                else
                {
                    // (x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3: two blends
                    // and a permutation per component)
                    const double* __restrict uq = ufd + 3*i;
                    const double* __restrict vq = vd + 3*i;
                    const __m256d A = _mm256_sub_pd
                    (
                        _mm256_loadu_pd(uq), _mm256_loadu_pd(vq)
                    );
                    const __m256d B = _mm256_sub_pd
                    (
                        _mm256_loadu_pd(uq + 4), _mm256_loadu_pd(vq + 4)
                    );
                    const __m256d C = _mm256_sub_pd
                    (
                        _mm256_loadu_pd(uq + 8), _mm256_loadu_pd(vq + 8)
                    );
                    const __m256d ux = _mm256_permute4x64_pd
                    (
                        _mm256_blend_pd(_mm256_blend_pd(A, B, 0x4), C, 0x2),
                        0x6C
                    );
                    const __m256d uy = _mm256_permute4x64_pd
                    (
                        _mm256_blend_pd(_mm256_blend_pd(A, B, 0x9), C, 0x4),
                        0xB1
                    );
                    const __m256d uz = _mm256_permute4x64_pd
                    (
                        _mm256_blend_pd(_mm256_blend_pd(A, B, 0x2), C, 0x9),
                        0xC6
                    );
                    ur2 = _mm256_add_pd
                    (
                        _mm256_add_pd
                        (
                            _mm256_add_pd(zero4, _mm256_mul_pd(ux, ux)),
                            _mm256_mul_pd(uy, uy)
                        ),
                        _mm256_mul_pd(uz, uz)
                    );
                }
                const __m256d mur = _mm256_sqrt_pd(ur2);
                // (dragCacheHolds, lane by lane)
                const __m256d u0 = _mm256_loadu_pd(dragUr + i);
                const __m256d lo =
                    _mm256_max_pd(_mm256_mul_pd(u0, lo4), zero4);
                const __m256d hi = _mm256_mul_pd(u0, hi4);
                const __m256d inBand = _mm256_and_pd
                (
                    _mm256_cmp_pd(ur2, _mm256_mul_pd(lo, lo), _CMP_GE_OQ),
                    _mm256_cmp_pd(ur2, _mm256_mul_pd(hi, hi), _CMP_LE_OQ)
                );
                const __m256d belowFloor = _mm256_and_pd
                (
                    _mm256_cmp_pd(ur2, floor24, _CMP_LE_OQ),
                    _mm256_cmp_pd(u0, floor4, _CMP_LE_OQ)
                );
                const __m256d holds = _mm256_and_pd
                (
                    _mm256_cmp_pd(u0, zero4, _CMP_GE_OQ),
                    _mm256_or_pd(inBand, belowFloor)
                );
                const __m256d beta = _mm256_add_pd
                (
                    _mm256_loadu_pd(dragBeta + i),
                    _mm256_mul_pd
                    (
                        _mm256_loadu_pd(dragSlope + i), _mm256_sub_pd(mur, u0)
                    )
                );
                const __m256d lx = _mm256_mul_pd
                (
                    _mm256_mul_pd(beta, _mm256_loadu_pd(invM + i)), dt4
                );
                const __m256d series = _mm256_cmp_pd(lx, series4, _CMP_LT_OQ);
                if (_mm256_movemask_pd(_mm256_and_pd(holds, series)) != 0xF)
                {
                    // (the drag law for the lanes whose cache does not
                    // hold: their groups wait for the end of the pass,
                    // where those lanes are evaluated four at a time)
                    const int stale = 0xF & ~_mm256_movemask_pd(holds);
                    if (stale && defer)
                    {
                        double uu[4];
                        _mm256_storeu_pd(uu, mur);
                        for (int k = 0; k < 4; ++k)
                        {
                            if (!((stale >> k) & 1)) continue;
                            staleI.push_back(i + k);
                            staleU.push_back(uu[k]);
                        }
                        deferred.push_back(i);
                        return;
                    }
                    for (int k = 0; k < 4; ++k) coefOne(i + k);
                    return;
                }
                // (the series: multiplications, no division)
                const __m256d g1 = _mm256_mul_pd
                (
                    _mm256_mul_pd(half4, lx),
                    _mm256_sub_pd(one4, _mm256_mul_pd(lx, third4))
                );
                const __m256d f = _mm256_mul_pd(lx, _mm256_sub_pd(one4, g1));
                const __m256d g2 = _mm256_mul_pd
                (
                    _mm256_mul_pd(negSixth4, lx),
                    _mm256_sub_pd(one4, _mm256_mul_pd(quarter4, lx))
                );
                double F[4], G1[4], G2[4];
                _mm256_storeu_pd(F, f);
                _mm256_storeu_pd(G1, _mm256_mul_pd(dt4, g1));
                _mm256_storeu_pd(G2, _mm256_mul_pd(dtdt4, g2));
                for (int k = 0; k < 4; ++k)
                {
                    coef[i + k] = DragCoef{F[k], G1[k], G2[k]};
                }
            };
            for (; i + 3 < n; i += 4) quad(i, lanesDrag);
            // The deferred groups' stale lanes, four at a time (the last
            // chunk padded with its last grain), then the groups' steps
            const std::size_t ns = staleI.size();
            for (std::size_t q = 0; q < ns; q += 4)
            {
                int id[4];
                double dd[4], aa[4], uu[4], bb[4], ss[4];
                for (int k = 0; k < 4; ++k)
                {
                    const std::size_t j = std::min(q + k, ns - 1);
                    id[k] = staleI[j];
                    uu[k] = staleU[j];
                    dd[k] = 2*r[id[k]];
                    aa[k] = alpha[id[k]];
                }
                drag_->betaAndSlope4(dd, aa, uu, bb, ss);
                for (int k = 0; k < 4 && q + k < ns; ++k)
                {
                    dragBeta[id[k]] = bb[k];
                    dragSlope[id[k]] = ss[k];
                    dragUr[id[k]] = uu[k];
                }
            }
            // (their caches now hold: the four lanes' series, or
            // coefOne() where a lane's step takes the exponential)
            for (const int g : deferred) quad(g, false);
        }
#endif
        for (; i < n; ++i) coefOne(i);
    }
    const DragCoef* __restrict coef = dragCoef_.data();

    // One pass over the locals: the update, the accumulators zeroed for
    // the next step, the finiteness check and the skin test of the next
    // step's neighbour list (no separate sweeps)
    double notFinite = 0;
    double moved = -1;
#ifdef AEOLIAN_DEM_SSE2
    if (D == 2 && set_.vectorisePairs)
    {
        // (the casts are the identity in 2D, the only case that gets here)
        updateSSE2<Drag>
        (
            n, dt, invDt, g[0], g[1], invM, spc,
            reinterpret_cast<Vec<2>*>(x), reinterpret_cast<Vec<2>*>(v),
            reinterpret_cast<double*>(w), reinterpret_cast<double*>(wdot),
            reinterpret_cast<Vec<2>*>(aPrev),
            reinterpret_cast<Accum<2>*>(acc),
            reinterpret_cast<SpinAccum<double>*>(sacc),
            reinterpret_cast<const Vec<2>*>(x0), skin0,
            reinterpret_cast<const Vec<2>*>(uf),
            reinterpret_cast<const double*>(coef),
            reinterpret_cast<Vec<2>*>(dragImpulse), sm, si, notFinite, moved,
            hasFixed_
        );
        moved_ = moved > 0;
        accumulatorsZero_ = true;
        return notFinite == 0;
    }
#endif
    // One grain
    auto one = [&](const int i) __attribute__((always_inline))
    {
        const double im = invM[i];
        if (hasFixed_ && im == 0)
        {
            fixedGrain(i);
            return;
        }
        const int sp = spc[i];
        const Vec<D> v0 = v[i];
        Vec<D> v1 = v0 + dt*g + im*acc[i].imp;
        Vec<D> x1 = x[i] + dt*v0 + (0.5*dt*dt)*g + im*acc[i].mom;
        acc[i] = Accum<D>::zero();

        if (Drag)
        {
            // (the drag step with the coefficients of the first pass)
            const Vec<D> ur = uf[i] - v0;
            const Vec<D> A = invDt*(v1 - v0);
            const DragCoef& k = coef[i];
            const Vec<D> dvd = k.f*ur - k.dtg1*A;
            v1 += dvd;
            x1 += k.dtg1*ur + k.dt2g2*A;
            dragImpulse[i] += sm[sp]*dvd;
        }

        // (implicit in the grain's own spin for its sticking dashpots; the
        // exact tangential contact leaves tdamp zero)
        const Spin w0 = w[i];
        w[i] += (si[sp]/(1 + si[sp]*sacc[i].tdamp))*sacc[i].timp;
        wdot[i] = invDt*(w[i] - w0);
        sacc[i] = SpinAccum<Spin>::zero();
        aPrev[i] = invDt*(v1 - v0);
        v[i] = v1;
        x[i] = x1;

        // (u - u is 0 for a finite u and NaN for an infinite or NaN one:
        // a sum without compares, branches or overflow)
        Vec<D> xv = x1 - x1;
        xv += v1 - v1;
        notFinite += sumOf(w[i] - w[i]);
        for (int k = 0; k < D; ++k) notFinite += xv[k];
        const double s0 = skin0[i];
        moved = std::max(moved, magSqr(x1 - x0[i]) - 0.25*s0*s0);
    };
#ifdef AEOLIAN_DEM_AVX512
    if (D == 3 && set_.vectorisePairs)
    {
        // (the casts are the identity in 3D, the only case that gets here)
        update3D<Drag>
        (
            n, dt, invDt, g.c, invM, spc,
            reinterpret_cast<double*>(x), reinterpret_cast<double*>(v),
            reinterpret_cast<double*>(w), reinterpret_cast<double*>(wdot),
            reinterpret_cast<double*>(aPrev),
            reinterpret_cast<double*>(acc), reinterpret_cast<double*>(sacc),
            reinterpret_cast<const double*>(x0), skin0,
            reinterpret_cast<const double*>(uf),
            reinterpret_cast<const double*>(coef),
            reinterpret_cast<double*>(dragImpulse), sm, si, notFinite, moved,
            hasFixed_, one
        );
    }
    else
#endif
    for (int i = 0; i < n; ++i) one(i);
    moved_ = moved > 0;
    accumulatorsZero_ = true;
    return notFinite == 0;
}


template<int D>
double Engine<D>::dragBeta(int i, double magUr) const
{
    if (!drag_) return 0;
    // (the test of the steps, on the squared slip as they make it)
    const double u0 = dragUr_[i];
    if
    (
        dragCacheHolds
        (
            u0, magUr*magUr, set_.dragTolerance, set_.dragSlipFloor
        )
    )
    {
        return dragBeta_[i] + dragSlope_[i]*(magUr - u0);
    }
    return drag_->beta(2*r_[i], alpha_[i], magUr);
}


template<int D>
bool Engine<D>::integrate()
{
    // Mass and inverse moment of inertia (I = m d^2/10) per species: no
    // division per particle
    const int ns = int(species_.size());
    double spMass[8], spInvI[8];
    std::vector<double> spMassV, spInvIV;
    double* sm = spMass;
    double* si = spInvI;
    if (ns > 8)
    {
        spMassV.resize(ns); spInvIV.resize(ns);
        sm = spMassV.data(); si = spInvIV.data();
    }
    for (int s = 0; s < ns; ++s)
    {
        const double m = species_[s].mass(), d = species_[s].d;
        sm[s] = m;
        si[s] = 1.0/(0.1*m*d*d);
    }

    // (the lists' moving frame: the displacement test of the step's end
    // against the build's positions carried with it)
    double frameShift = 0;
    if (!x0Build_.empty())
    {
        ++frameSteps_;
        const Vec<D> shift = (double(frameSteps_)*set_.dt)*frameV_;
        for (int i = 0; i < nLocal_; ++i) x0_[i] = x0Build_[i] + shift;
        frameShift = mag(shift);
    }

    const bool finite =
        drag_ ? integrateLocals<true>(sm, si) : integrateLocals<false>(sm, si);

    // (the fixed grains against the moving frame: their displacement in it
    // is the frame's shift, the same for all; infinite skin without them)
    if (frameShift > 0.5*fixedSkinMin_) moved_ = true;

    // Specular reflection at the reflecting planes (no grain within reach
    // of one: no scan)
    if (reflectorsClear_ && !moved_) return finite;
    for (std::size_t r = 0; r < reflectors_.size(); ++r)
    {
        const Reflector<D>& rf = reflectors_[r];
        for (int i = 0; i < nLocal_; ++i)
        {
            const double h = dot(x_[i] - rf.p, rf.n);
            if (h < 0)
            {
                x_[i] -= (2*h)*rf.n;
                const double vn = dot(v_[i], rf.n);
                if (vn < 0)
                {
                    v_[i] -= (2*vn)*rf.n;
                    reflectorImpulse_[r] -= (2*vn/invM_[i])*rf.n;
                }
                const double an = dot(aPrev_[i], rf.n);
                aPrev_[i] -= (2*an)*rf.n;
                ++stats_.nReflections;
                moved_ = moved_
                 || magSqr(x_[i] - x0_[i]) > 0.25*skin0_[i]*skin0_[i];
            }
        }
    }

    return finite;
}


template<int D>
void Engine<D>::step(bool sample)
{
    if (!lawsValid_) buildLaws();

    // (the exact tangential contact: the locals' contacts of the last
    // step, sent with the ghosts)
    if (exactTangential_ && (pairMat_.mu > 0 || wallMat_.mu > 0))
    {
        countContacts();
    }

    // One exchange with the neighbours: the rebuild decision and, without
    // a build, the remote ghosts' refresh
    bool rebuild = needBuild_ || moved_;
    if (exchange_) rebuild = exchange_->forwardOr(*this, rebuild);
    if (rebuild) build();
    else refreshPeriodicGhosts();

    // One extra slot: the sink of forces on other processors' ghosts
    // (integrate() leaves the locals' slots zero)
    if (!accumulatorsZero_ || int(acc_.size()) != nLocal_ + 1)
    {
        acc_.assign(nLocal_ + 1, Accum<D>::zero());
        sacc_.assign(nLocal_ + 1, SpinAccum<Spin>::zero());
    }
    else
    {
        acc_[nLocal_] = Accum<D>::zero();
        sacc_[nLocal_] = SpinAccum<Spin>::zero();
    }
    accumulatorsZero_ = false;

    const bool friction = pairMat_.mu > 0 || wallMat_.mu > 0;
    const bool s = sample && sampler_;
    const bool mono = species_.size() == 1;
    if (pairMat_.law == ContactLaw::hertzMindlin)
    {
        computeContactsOf<HertzMindlin>(friction, s, mono);
    }
    else
    {
        computeContactsOf<NormalOscillator>(friction, s, mono);
    }

    checkOverlap();

    if (!integrate()) checkFinite();
    ++stats_.nSteps;

    if (guard_) guard_->afterStep();
}

template<int D>
template<class Law>
void Engine<D>::computeContactsOf(bool friction, bool s, bool mono)
{
    if (friction)
    {
        if (s) mono ? computeContacts<Law, true, true, true>()
                    : computeContacts<Law, true, true, false>();
        else mono ? computeContacts<Law, true, false, true>()
                  : computeContacts<Law, true, false, false>();
    }
    else
    {
        if (s) mono ? computeContacts<Law, false, true, true>()
                    : computeContacts<Law, false, true, false>();
        else mono ? computeContacts<Law, false, false, true>()
                  : computeContacts<Law, false, false, false>();
    }
}

// * * * * * * * * * * * * * * Instantiations  * * * * * * * * * * * * * * * //

// (each file instantiates the members it defines)
template class Engine<2>;
template class Engine<3>;

} // End namespace dem
} // End namespace aeolian

// ************************************************************************* //
