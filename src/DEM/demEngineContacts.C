/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    Engine<D>: the pair and wall contacts of a step: the exact normal
    oscillator, the tangential spring with Coulomb friction, the
    several-pairs-at-a-time paths in vector lanes (bitwise the one-pair
    path), the samplers' view of each contact.

\*---------------------------------------------------------------------------*/

#include "demEngineImpl.H"

namespace aeolian
{
namespace dem
{
// * * * * * * * * * * * * * * * * Contacts  * * * * * * * * * * * * * * * * //

namespace
{
    //- The tangential coefficients of a contact's step: the law's
    //  constants (linear spring-dashpot) or those of the step's overlap
    //  (Hertz-Mindlin)
    struct TangentCoeffs
    {
        double kt, etat, invKt;
    };

    inline TangentCoeffs tangentCoeffs
    (
        const NormalOscillator::Result&, const Material& m, double invKt
    )
    {
        return TangentCoeffs{m.kt, m.etat, invKt};
    }

    inline TangentCoeffs tangentCoeffs
    (
        const HertzMindlin::Result& r, const Material&, double
    )
    {
        return TangentCoeffs{r.kt, r.etat, r.kt > 0 ? 1.0/r.kt : 0.0};
    }

    //- The 2D tangential spring-dashpot (a scalar tangent) of a contact
    //  over its time in contact tIn, for one lane type (the one text of
    //  the one-pair and the two-pair paths): the spring takes the slip vt,
    //  the force (on the first body) is capped by Coulomb's mu |f_n| and,
    //  when sliding, the spring is scaled back to the cap (not reset).
    //  Without a branch: whether a contact slides is data-dependent and
    //  unpredictable. negKt = -k_t, negInvKt = -1/k_t; slide: the lanes
    //  that slide
    template<class L, class M>
    inline L tangential2D
    (
        const L negKt, const L etat, const L mu, const L negInvKt, L& dT,
        const L vt, const L tIn, const L fnAbs, M& slide
    )
    {
        dT = dT + vt*tIn;
        const L ft = negKt*dT - etat*vt;
        const L cap = mu*fnAbs;
        slide = absL(ft) > cap;
        const L fc = select(slide, copysignL(cap, ft), ft);
        const L dTs = negInvKt*(fc + etat*vt);
        dT = select(slide, dTs, dT);
        return fc;
    }
}

namespace
{
    //- A 3D vector of a lane type
    template<class L>
    struct V3L
    {
        L x, y, z;
    };

    template<class L>
    inline V3L<L> operator+(const V3L<L>& a, const V3L<L>& b)
    {
        return V3L<L>{a.x + b.x, a.y + b.y, a.z + b.z};
    }
    template<class L>
    inline V3L<L> operator-(const V3L<L>& a, const V3L<L>& b)
    {
        return V3L<L>{a.x - b.x, a.y - b.y, a.z - b.z};
    }
    template<class L>
    inline V3L<L> operator*(const L s, const V3L<L>& a)
    {
        return V3L<L>{a.x*s, a.y*s, a.z*s};
    }
    //- (as dot() of Vec: the sum from 0, component by component)
    template<class L>
    inline L dotL(const V3L<L>& a, const V3L<L>& b)
    {
        return L(0.0) + a.x*b.x + a.y*b.y + a.z*b.z;
    }
    template<class L>
    inline V3L<L> crossL(const V3L<L>& a, const V3L<L>& b)
    {
        return V3L<L>
        {
            a.y*b.z - a.z*b.y, a.z*b.x - a.x*b.z, a.x*b.y - a.y*b.x
        };
    }
    template<class L, class M>
    inline V3L<L> selectV(const M m, const V3L<L>& a, const V3L<L>& b)
    {
        return V3L<L>{select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
    }

    inline V3L<double> toL(const Vec<3>& a)
    {
        return V3L<double>{a.c[0], a.c[1], a.c[2]};
    }
    inline Vec<3> fromL(const V3L<double>& a)
    {
        Vec<3> r; r.c[0] = a.x; r.c[1] = a.y; r.c[2] = a.z;
        return r;
    }

    //- A stored 3D tangent t turned onto the tangent plane normal to n,
    //  its magnitude kept (without a division by zero in any lane)
    template<class L, class M>
    inline V3L<L> keptOnPlane(const V3L<L>& t, const V3L<L>& n)
    {
        const L m0sq = dotL(t, t);
        const V3L<L> p = t - dotL(t, n)*n;
        const L m1sq = dotL(p, p);
        const M turned = m1sq > L(0.0);
        return select(turned, sqrtL(m0sq/select(turned, m1sq, L(1.0))), L(1.0))*p;
    }

    //- The slip of a's contact point relative to b's on the tangent plane
    //  normal to n, from the relative velocity dv and wab = l_a w_a +
    //  l_b w_b
    template<class L>
    inline V3L<L> planeSlip
    (
        const V3L<L>& dv, const V3L<L>& n, const V3L<L>& wab
    )
    {
        const V3L<L> vc = dv + crossL(wab, n);
        return vc - dotL(vc, n)*n;
    }

    //- The 3D tangential spring-dashpot of a contact over its time in
    //  contact tIn, for one lane type (the one text of the one-pair and
    //  the two-pair paths): the stored displacement dT turned onto the
    //  current tangent plane (its magnitude kept), the slip of the contact
    //  point from the relative velocity dv and wab = l_a w_a + l_b w_b,
    //  the spring updated with the slip, the force (on the first body)
    //  capped at mu |f_n| and, when sliding, the spring scaled back to the
    //  cap. Without a square root of a negative number or a division by
    //  zero in any lane. negKt = -k_t, negInvKt = -1/k_t
    template<class L, class M>
    inline V3L<L> tangential3D
    (
        const L negKt, const L etat, const L mu, const L negInvKt,
        V3L<L>& dT, const V3L<L>& n, const V3L<L>& dv, const V3L<L>& wab,
        const L tIn, const L fnAbs, M& slide
    )
    {
        dT = keptOnPlane<L, M>(dT, n);
        const V3L<L> vt = planeSlip(dv, n, wab);

        dT = dT + tIn*vt;
        V3L<L> ft = negKt*dT - etat*vt;
        const L cap = mu*fnAbs;
        const L f2 = dotL(ft, ft);
        slide = f2 > cap*cap;
        ft = select(slide, cap/sqrtL(select(slide, f2, L(1.0))), L(1.0))*ft;
        dT = selectV(slide, negInvKt*(ft + etat*vt), dT);
        return ft;
    }

    //- The tangential force of one contact over its step: in 2D the
    //  scalar tangent (tangential2D), in 3D tangential3D; b's spin and
    //  lever arm zero for a wall
    inline double contactTangent
    (
        const TangentCoeffs& tc, const double mu, double& dT,
        const Vec<2>& n, const Vec<2>& dv, const double wa, const double la,
        const double wb, const double lb, const double tIn,
        const double fnAbs, bool& slide
    )
    {
        // (the stored displacement is a component along the current
        // tangent: it follows the rotation of the normal by construction)
        const double vt = Kinematics<2>::slip(dv, n, wa, la, wb, lb);
        return tangential2D<double, bool>
        (
            -tc.kt, tc.etat, mu, -tc.invKt, dT, vt, tIn, fnAbs, slide
        );
    }

    inline Vec<3> contactTangent
    (
        const TangentCoeffs& tc, const double mu, Vec<3>& dT,
        const Vec<3>& n, const Vec<3>& dv, const Vec<3>& wa, const double la,
        const Vec<3>& wb, const double lb, const double tIn,
        const double fnAbs, bool& slide
    )
    {
        V3L<double> d = toL(dT);
        const V3L<double> ft = tangential3D<double, bool>
        (
            -tc.kt, tc.etat, mu, -tc.invKt, d, toL(n), toL(dv),
            la*toL(wa) + lb*toL(wb), tIn, fnAbs, slide
        );
        dT = fromL(d);
        return fromL(ft);
    }
}


namespace
{
    //- The slip velocity of a's contact point relative to b's with the
    //  lever arms la, lb, as a tangent (2D: along z x n; 3D: in the
    //  tangent plane)
    inline double tangentSlip
    (
        const Vec<2>& dv, const Vec<2>& n, const double wa, const double la,
        const double wb, const double lb
    )
    {
        return Kinematics<2>::slip(dv, n, wa, la, wb, lb);
    }

    inline Vec<3> tangentSlip
    (
        const Vec<3>& dv, const Vec<3>& n, const Vec<3>& wa, const double la,
        const Vec<3>& wb, const double lb
    )
    {
        return fromL(planeSlip(toL(dv), toL(n), la*toL(wa) + lb*toL(wb)));
    }

    //- The slip's rate from the turning of the line of centres (n' =
    //  -dv_t/dist): dv_n dv_t/dist and, in 3D, the levers' turning
    //  -(l_a w_a + l_b w_b) x dv_t/dist, on the tangent plane
    inline double turningSlip
    (
        const Vec<2>& dvt, const double dvn, const Vec<2>& n, double,
        double, double, double, const double dist
    )
    {
        return dvn*dot(dvt, Kinematics<2>::tangentDir(n))/dist;
    }

    inline Vec<3> turningSlip
    (
        const Vec<3>& dvt, const double dvn, const Vec<3>& n,
        const Vec<3>& wa, const double la, const Vec<3>& wb, const double lb,
        const double dist
    )
    {
        const Vec<3> r =
            (dvn/dist)*dvt - (1.0/dist)*Kinematics<3>::cross(la*wa + lb*wb, dvt);
        return r - dot(r, n)*n;
    }

    //- A tangent of the plane normal to n turned to the plane normal to
    //  m by the least rotation (2D: the scalar along z x n is that along
    //  z x m)
    inline double turnedTo(const double t, const Vec<2>&, const Vec<2>&)
    {
        return t;
    }

    inline Vec<3> turnedTo(const Vec<3>& t, const Vec<3>& n, const Vec<3>& m)
    {
        return t - (dot(t, m)/(1 + dot(n, m)))*(n + m);
    }

    //- A stored tangent on the current tangent plane: 2D as it is; 3D its
    //  in-plane part, with its magnitude kept (keep) or not
    inline double onPlane(const double t, const Vec<2>&, bool)
    {
        return t;
    }

    inline Vec<3> onPlane(const Vec<3>& t, const Vec<3>& n, bool keep)
    {
        if (keep) return fromL(keptOnPlane<double, bool>(toL(t), toL(n)));
        return t - dot(t, n)*n;
    }

    //- The exact tangential step of the linear law (TangentialOscillator);
    //  none for a law without a closed form (never called: the engine
    //  steps those explicitly)
    template<class T>
    inline void exactTangent
    (
        const TangentialOscillator& to, const NormalOscillator& no,
        const NormalOscillator::Result& r, const double Fen,
        const double mu, T& s, const T& u0, const T& Fe, T& J, T& P
    )
    {
        to.step(no, r, Fen, mu, s, u0, Fe, J, P);
    }

    template<class T>
    inline void exactTangent
    (
        const TangentialOscillator&, const HertzMindlin&,
        const HertzMindlin::Result&, const double, const double, T&,
        const T&, const T&, T& J, T& P
    )
    {
        J = tangentZero<T>();
        P = tangentZero<T>();
    }

    //- Rolling friction of a contact over its time in it: the angular
    //  impulse on the first body, a constant torque muR R_eff |f_n| against
    //  the relative rolling spin wr (its part about the contact's tangent
    //  axes; in 2D the spin itself), capped by what stops wr with the
    //  pair's effective moment of inertia Ieff (the torque never reverses
    //  the rolling within a step). J: the normal impulse of the step
    inline double rollingImpulse
    (
        const double wr, const Vec<2>&, const double capJ, const double Ieff
    )
    {
        const double m = std::min(capJ, std::abs(wr)*Ieff);
        return wr > 0 ? -m : (wr < 0 ? m : 0.0);
    }

    inline Vec<3> rollingImpulse
    (
        const Vec<3>& w, const Vec<3>& n, const double capJ, const double Ieff
    )
    {
        const Vec<3> wt = w - dot(w, n)*n;
        const double mw = std::sqrt(magSqr(wt));
        if (!(mw > 0)) return Vec<3>::zero();
        const double m = std::min(capJ, mw*Ieff);
        return (-m/mw)*wt;
    }
}

#ifdef AEOLIAN_DEM_SSE2
namespace
{
    //- Loads and stores of W pairs' values in a lane type: Lane2 (SSE2),
    //  Lane4 (AVX2) and Lane8 (AVX-512)
    template<class L> struct Pack;

    template<>
    struct Pack<Lane2>
    {
        typedef Mask2 M;
        static const int W = 2;

        //- p[i[k]] - p[j[k]] of the pairs, as their x and y components
        static inline void difference
        (
            const Vec<2>* __restrict p, const int* i, const int* j,
            Lane2& X, Lane2& Y
        )
        {
            const __m128d e0 =
                _mm_sub_pd(_mm_loadu_pd(p[i[0]].c), _mm_loadu_pd(p[j[0]].c));
            const __m128d e1 =
                _mm_sub_pd(_mm_loadu_pd(p[i[1]].c), _mm_loadu_pd(p[j[1]].c));
            X = Lane2(_mm_unpacklo_pd(e0, e1));
            Y = Lane2(_mm_unpackhi_pd(e0, e1));
        }
        static inline Lane2 load(const double* p)
        {
            return Lane2(_mm_loadu_pd(p));
        }
        static inline void store(double* p, const Lane2 a)
        {
            _mm_storeu_pd(p, a.v);
        }
        //- s[i[k]] of the pairs
        static inline Lane2 gather(const double* s, const int* i)
        {
            return Lane2(_mm_set_pd(s[i[1]], s[i[0]]));
        }
        //- The mask of the lanes whose bits are set in b
        static inline M mask(const int b)
        {
            return M{_mm_castsi128_pd(_mm_set_epi64x(-((b >> 1) & 1), -(b & 1)))};
        }
        //- The largest lane
        static inline double max(const Lane2 a)
        {
            return lane0(_mm_max_sd(a.v, _mm_unpackhi_pd(a.v, a.v)));
        }
        //- Each pair's (X, Y) as one register
        static inline void interleave(const Lane2 X, const Lane2 Y, __m128d* xy)
        {
            xy[0] = _mm_unpacklo_pd(X.v, Y.v);
            xy[1] = _mm_unpackhi_pd(X.v, Y.v);
        }
    };

#ifdef AEOLIAN_DEM_AVX2
    template<>
    struct Pack<Lane4>
    {
        typedef Mask4 M;
        static const int W = 4;

        static inline void difference
        (
            const Vec<2>* __restrict p, const int* i, const int* j,
            Lane4& X, Lane4& Y
        )
        {
            // (pairs 0, 1 and 2, 3 as two SSE2 halves)
            Lane2 X0, Y0, X1, Y1;
            Pack<Lane2>::difference(p, i, j, X0, Y0);
            Pack<Lane2>::difference(p, i + 2, j + 2, X1, Y1);
            X = Lane4(_mm256_set_m128d(X1.v, X0.v));
            Y = Lane4(_mm256_set_m128d(Y1.v, Y0.v));
        }
        static inline Lane4 load(const double* p)
        {
            return Lane4(_mm256_loadu_pd(p));
        }
        static inline void store(double* p, const Lane4 a)
        {
            _mm256_storeu_pd(p, a.v);
        }
        static inline Lane4 gather(const double* s, const int* i)
        {
            return Lane4(_mm256_set_pd(s[i[3]], s[i[2]], s[i[1]], s[i[0]]));
        }
        static inline M mask(const int b)
        {
            const __m256i bit = _mm256_set_epi64x(8, 4, 2, 1);
            return M
            {
                _mm256_castsi256_pd
                (
                    _mm256_cmpeq_epi64
                    (
                        _mm256_and_si256(_mm256_set1_epi64x(b), bit), bit
                    )
                )
            };
        }
        static inline double max(const Lane4 a)
        {
            const __m128d m = _mm_max_pd
            (
                _mm256_castpd256_pd128(a.v), _mm256_extractf128_pd(a.v, 1)
            );
            return lane0(_mm_max_sd(m, _mm_unpackhi_pd(m, m)));
        }
        static inline void interleave(const Lane4 X, const Lane4 Y, __m128d* xy)
        {
            // (x0 y0 x2 y2) and (x1 y1 x3 y3)
            const __m256d lo = _mm256_unpacklo_pd(X.v, Y.v);
            const __m256d hi = _mm256_unpackhi_pd(X.v, Y.v);
            xy[0] = _mm256_castpd256_pd128(lo);
            xy[1] = _mm256_castpd256_pd128(hi);
            xy[2] = _mm256_extractf128_pd(lo, 1);
            xy[3] = _mm256_extractf128_pd(hi, 1);
        }
    };
#endif

#ifdef AEOLIAN_DEM_AVX512
    template<>
    struct Pack<Lane8>
    {
        typedef Mask8 M;
        static const int W = 8;

        static inline __m512d join(const Lane4 lo, const Lane4 hi)
        {
            return _mm512_insertf64x4(_mm512_castpd256_pd512(lo.v), hi.v, 1);
        }
        static inline void difference
        (
            const Vec<2>* __restrict p, const int* i, const int* j,
            Lane8& X, Lane8& Y
        )
        {
            // (pairs 0-3 and 4-7 as two AVX2 halves)
            Lane4 X0, Y0, X1, Y1;
            Pack<Lane4>::difference(p, i, j, X0, Y0);
            Pack<Lane4>::difference(p, i + 4, j + 4, X1, Y1);
            X = Lane8(join(X0, X1));
            Y = Lane8(join(Y0, Y1));
        }
        static inline Lane8 load(const double* p)
        {
            return Lane8(_mm512_loadu_pd(p));
        }
        static inline void store(double* p, const Lane8 a)
        {
            _mm512_storeu_pd(p, a.v);
        }
        static inline Lane8 gather(const double* s, const int* i)
        {
            return Lane8
            (
                _mm512_set_pd
                (
                    s[i[7]], s[i[6]], s[i[5]], s[i[4]],
                    s[i[3]], s[i[2]], s[i[1]], s[i[0]]
                )
            );
        }
        static inline M mask(const int b)
        {
            return M{__mmask8(b)};
        }
        static inline double max(const Lane8 a)
        {
            const __m256d m = _mm256_max_pd
            (
                _mm512_castpd512_pd256(a.v), _mm512_extractf64x4_pd(a.v, 1)
            );
            return Pack<Lane4>::max(Lane4(m));
        }
        static inline void interleave(const Lane8 X, const Lane8 Y, __m128d* xy)
        {
            // (x0 y0 x2 y2 x4 y4 x6 y6) and (x1 y1 x3 y3 x5 y5 x7 y7)
            const __m512d lo = _mm512_unpacklo_pd(X.v, Y.v);
            const __m512d hi = _mm512_unpackhi_pd(X.v, Y.v);
            xy[0] = _mm512_extractf64x2_pd(lo, 0);
            xy[1] = _mm512_extractf64x2_pd(hi, 0);
            xy[2] = _mm512_extractf64x2_pd(lo, 1);
            xy[3] = _mm512_extractf64x2_pd(hi, 1);
            xy[4] = _mm512_extractf64x2_pd(lo, 2);
            xy[5] = _mm512_extractf64x2_pd(hi, 2);
            xy[6] = _mm512_extractf64x2_pd(lo, 3);
            xy[7] = _mm512_extractf64x2_pd(hi, 3);
        }
    };
#endif

    //- Two registers of a lane type side by side (Twin): the loads and
    //  stores of each half as its lane type's
    template<class L, int HW>
    struct Pack<Twin<L, HW>>
    {
        typedef Pack<L> H;
        typedef Twin<L, HW> T;
        typedef TwinMask<typename H::M, HW> M;
        static const int W = 2*HW;

        static inline void difference
        (
            const Vec<2>* __restrict p, const int* i, const int* j,
            T& X, T& Y
        )
        {
            H::difference(p, i, j, X.a, Y.a);
            H::difference(p, i + HW, j + HW, X.b, Y.b);
        }
        static inline T load(const double* p)
        {
            return T(H::load(p), H::load(p + HW));
        }
        static inline void store(double* p, const T& a)
        {
            H::store(p, a.a); H::store(p + HW, a.b);
        }
        static inline T gather(const double* s, const int* i)
        {
            return T(H::gather(s, i), H::gather(s, i + HW));
        }
        static inline M mask(const int b)
        {
            return M{H::mask(b & ((1 << HW) - 1)), H::mask(b >> HW)};
        }
        static inline double max(const T& a)
        {
            return std::max(H::max(a.a), H::max(a.b));
        }
        static inline void interleave(const T& X, const T& Y, __m128d* xy)
        {
            H::interleave(X.a, Y.a, xy);
            H::interleave(X.b, Y.b, xy + HW);
        }
    };

    //- Rolling friction on the lanes (muR > 0): the cap's factor
    //  muR r_a r_b/(r_a + r_b) and the pair's moment of inertia I_a I_b/
    //  (I_a + I_b), of the lanes' species, as pair() makes them
    struct RollingLanes
    {
        bool on;
        double capFactor, Ieff;

        RollingLanes(const double muR, const double r, const double invM)
        :
            on(muR > 0), capFactor(muR*(r*r/(r + r))), Ieff(0)
        {
            const double I = 0.4*r*r/invM;
            Ieff = I*I/(I + I);
        }
    };

    //- The bits of the W pairs from po whose flag is set (a pair with a
    //  grain of another species than the lanes': pairOther_)
    inline int otherBits(const unsigned char* __restrict po, const int W)
    {
        int bits = 0;
        for (int k = 0; k < W; ++k) bits |= int(po[k] != 0) << k;
        return bits;
    }

    //- The same of the W pairs listed at id
    inline int otherBits
    (
        const unsigned char* __restrict po, const int* id, const int W
    )
    {
        int bits = 0;
        for (int k = 0; k < W; ++k) bits |= int(po[id[k]] != 0) << k;
        return bits;
    }

    //- A law on the lanes of a lane type: its normal step and its
    //  tangential coefficients. normal(): the impulse J and position moment
    //  P of the lanes in contact over the whole step (bits whole), the
    //  lanes with no impulse (bits none: apart, or a free flight that does
    //  not reach contact within the step); a lane in neither has an onset
    //  or a release within the step (pair() does it)
    template<class Law, class L> struct PairLanes;

    template<class L>
    struct PairLanes<NormalOscillator, L>
    {
        NormalOscillator::Whole<L> k;
        L negKt, etat, negInvKt;
        int all;

        PairLanes(const NormalOscillator& o, const Material& m, double invKt)
        :
            k(o), negKt(-m.kt), etat(m.etat), negInvKt(-invKt),
            all((1 << Pack<L>::W) - 1)
        {}

        inline void normal
        (
            const L delta, const L ddelta, const L Fe,
            const int apart, int& whole, int& none, L& J, L& P,
            L& nKt, L& eta, L& nInvKt
        ) const
        {
            L d1, v1;
            NormalOscillator::propagate(k, delta, ddelta, Fe, d1, v1);
            whole = ((delta > L(0.0)) && (d1 > L(0.0))).bits() & ~apart;
            none = apart;
            if ((whole | apart) != all)
            {
                // (only when a lane is neither: the free flight's division)
                const L d1Free =
                    NormalOscillator::freeFlight(k, delta, ddelta, Fe);
                none |= ((delta <= L(0.0)) && (d1Free <= L(0.0))).bits();
            }
            NormalOscillator::impulse(k, delta, ddelta, Fe, d1, v1, J, P);
            nKt = negKt;
            eta = etat;
            nInvKt = negInvKt;
        }
    };

    template<class L>
    struct PairLanes<HertzMindlin, L>
    {
        HertzMindlin::Whole<L> k;

        PairLanes(const HertzMindlin& h, const Material&, double)
        :
            k(h)
        {}

        inline void normal
        (
            const L delta, const L ddelta, const L,
            const int apart, int& whole, int& none, L& J, L& P,
            L& nKt, L& eta, L& nInvKt
        ) const
        {
            typename Pack<L>::M force, active;
            L kt;
            HertzMindlin::stepLanes
            (
                k, delta, ddelta, force, active, J, P, kt, eta
            );
            // (an onset, delta <= 0 at the start: pair(), whose lever
            // arms take the overlap's positive part)
            whole = (force && active && (delta > L(0.0))).bits() & ~apart;
            none = apart | (!force).bits();
            nKt = -kt;
            // (as tangentCoeffs: -(1/k_t); a lane without force, k_t = 0,
            // divides by 1: no division by zero)
            nInvKt = -(L(1.0)/select(force, kt, L(1.0)));
        }
    };


    //- The lanes' quick rejection takes relativeTravel()'s test only for
    //  the pairs further apart than farGap (the centres' distance over the
    //  sum of the radii) that grainTravel()'s bound does not reject: those
    //  of fast grains. A pair nearer than that which it does not reject
    //  (a near contact of slow grains) goes on to the law, which finds
    //  whether it touches within the step
    const double farGap = 1.01;

    //- Each grain's bound of its own travel within the step dt, (|v|_1
    //  + dt/2 |ap|_1) dt, widened by 1e-12 of itself (more than the
    //  round-off of the sums): the lanes' first, cheap test bounds a
    //  pair's closing by the sum of its grains' travels, which bounds the
    //  relative travel of relativeTravel() from above. A pair it rejects
    //  pair() rejects, and the law finds that each pair that pair() rejects
    //  and the lanes do not has no impulse: the results are the same
    template<int D>
    inline void grainTravel
    (
        const std::size_t n, const Vec<D>* __restrict v,
        const Vec<D>* __restrict ap, const double dt, double* __restrict t
    )
    {
        const double halfDt = 0.5*dt, dtWide = dt*(1 + 1e-12);
        for (std::size_t i = 0; i < n; ++i)
        {
            double vs = 0, as = 0;
            for (int k = 0; k < D; ++k)
            {
                vs += std::abs(v[i][k]);
                as += std::abs(ap[i][k]);
            }
            t[i] = (vs + halfDt*as)*dtWide;
        }
    }

    //- The grains a and b of the W pairs listed at id
    template<int W>
    inline void pairGrains
    (
        const int* __restrict pa, const int* __restrict pb, const int* id,
        int* a, int* b
    )
    {
        for (int k = 0; k < W; ++k)
        {
            a[k] = pa[id[k]];
            b[k] = pb[id[k]];
        }
    }

    //- The pairs c, ..., c + W - 1 not in apart appended to work in
    //  order (nw of them)
    template<class L>
    inline void listKept
    (
        const int apart, const std::size_t c, int* __restrict work,
        std::size_t& nw
    )
    {
        for (int k = 0; k < Pack<L>::W; ++k)
        {
            work[nw] = int(c) + k;
            nw += !((apart >> k) & 1);
        }
    }

#ifdef AEOLIAN_DEM_AVX512
    template<>
    inline void listKept<Lane8>
    (
        const int apart, const std::size_t c, int* __restrict work,
        std::size_t& nw
    )
    {
        const __mmask8 keep = __mmask8(~apart & 0xFF);
        const __m256i idx = _mm256_add_epi32
        (
            _mm256_set1_epi32(int(c)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)
        );
        _mm256_mask_compressstoreu_epi32(work + nw, keep, idx);
        nw += __builtin_popcount(unsigned(keep));
    }
#endif

    //- The quick rejection of pair() on the lanes, 2D, one species: W
    //  pairs at a time, without branches, the rejected pairs' force and
    //  (Friction) spring zeroed as pair() zeroes them, and (Exact: the
    //  exact tangential contact) their last tangential force and impulse
    //  direction, the others listed in order in work (nw of them; most
    //  listed pairs are apart: the skin). Returns the number of pairs done
    //  (a multiple of W); pair() takes the rest. nRejected counts the
    //  rejected pairs (Exact only)
    template<class L, bool Mixed, bool Friction, bool Exact>
    inline std::size_t rejectLanes2D
    (
        const std::size_t np,
        const int* __restrict pa, const int* __restrict pb,
        const unsigned char* __restrict po,
        const Vec<2>* __restrict x, const Vec<2>* __restrict v,
        const Vec<2>* __restrict ap, double* __restrict pFn,
        double* __restrict pDt, double* __restrict pGt,
        Vec<2>* __restrict pNp, const double dt0, const double r0,
        const double invMsum0, int* __restrict work, std::size_t& nw,
        long& nRejected
    )
    {
        typedef Pack<L> P;
        typedef typename P::M M;
        const int W = P::W;
        const L rs(2*r0);
        const L dt(dt0);
        const L halfDt(0.5*dt0);
        const L invMsum(invMsum0);
        std::size_t c = 0;
        nw = 0;
        const int all = (1 << W) - 1;
        for (; c + W <= np; c += W)
        {
            // (a group whose pairs all had a normal force at the last step,
            // the first of the lists after a build and in a packing most of
            // them: kept without the test. A pair kept that the test would
            // reject has no impulse in the law, as for any pair the test
            // lets through: the results are the same)
            const L pf = P::load(pFn + c);
            if (!Exact && (absL(pf) > L(0.0)).bits() == all)
            {
                listKept<L>(0, c, work, nw);
                continue;
            }
            // apart by more than the pair can close within the step
            // (relativeTravel(), in its order; in 2D each grain's vectors
            // are one load: no cheaper first test pays, apart3D)
            L DX, DY, DVX, DVY, DAX, DAY;
            P::difference(x, pb + c, pa + c, DX, DY);
            P::difference(v, pa + c, pb + c, DVX, DVY);
            P::difference(ap, pa + c, pb + c, DAX, DAY);
            const L dist2 = (L(0.0) + DX*DX) + DY*DY;
            const L vs = (L(0.0) + absL(DVX)) + absL(DVY);
            const L as = ((L(0.0) + absL(DAX)) + absL(DAY)) + absL(pf*invMsum);
            const L rr = rs + (vs + halfDt*as)*dt;
            M am = dist2 > rr*rr;
            // (Mixed: a pair with a grain of another species, a fixed one,
            // is never rejected here: pair() does it all)
            const int apart =
                Mixed
              ? am.bits() & ~otherBits(po + c, W)
              : am.bits();
            if (Mixed) am = P::mask(apart);
            P::store(pFn + c, select(am, L(0.0), pf));
            if (Friction)
            {
                P::store(pDt + c, select(am, L(0.0), P::load(pDt + c)));
            }
            if (Exact)
            {
                nRejected += __builtin_popcount(unsigned(apart));
                P::store(pGt + c, select(am, L(0.0), P::load(pGt + c)));
            }
            if (Exact)
            {
                for (int k = 0; k < W; ++k)
                {
                    if ((apart >> k) & 1) pNp[c + k] = Vec<2>::zero();
                }
            }
            listKept<L>(apart, c, work, nw);
        }
        return c;
    }


    //- W pairs at a time, 2D, one species, in a lane type L of W lanes
    //  (Lane2: SSE2, Lane4: AVX2, Lane8: AVX-512): the operations of
    //  pair() in the same order on every lane (bitwise the same results:
    //  the law's normal step and the tangential spring are one text for
    //  all). Returns the
    //  number of pairs done (a multiple of W). A lane may be apart, in
    //  contact over the whole step, or with no impulse in the step; a lane
    //  in any other case (onset or release within the step) goes through
    //  pair(), in its turn among the group's lanes (the accumulations keep
    //  the order of the pairs).
    template
    <
        class L, class Law, bool Friction, bool Sample, bool Mixed,
        class F, class G
    >
    inline std::size_t pairsLanes2D
    (
        const std::size_t np, F& pair, G& sample,
        const int* __restrict pa, const int* __restrict pb,
        const unsigned char* __restrict po,
        const int* __restrict pta, const int* __restrict ptb,
        const Vec<2>* __restrict x, const Vec<2>* __restrict v,
        const Vec<2>* __restrict ap, const double* __restrict w,
        double* __restrict pFn,
        double* __restrict pDt, Accum<2>* __restrict acc,
        SpinAccum<double>* __restrict sacc,
        const PairLanes<Law, L>& law, const double dt0, const double meff0,
        const double r0,
        const double invMsum0, const double invDsum0, const Material& pm,
        const RollingLanes& roll,
        double& maxRatio, long& nContacts, long& nVectorised,
        int* __restrict work
    )
    {
        typedef Pack<L> P;
        typedef typename P::M M;
        const int W = P::W;
        const int all = (1 << W) - 1;
        const L half(0.5);
        const L rs(2*r0);
        const L r0v(r0);
        const L dt(dt0);
        const L invDt(1.0/dt0);
        const L halfDt(0.5*dt0);
        const L meff(meff0);
        const L invMsum(invMsum0);
        const L invDsum(invDsum0);
        const L mu(pm.mu);

        // Pass 1: the quick rejection of every pair, W at a time; the
        // others listed, in order, for pass 2
        std::size_t nw = 0;
        long nRejected = 0;
        const std::size_t cEnd = rejectLanes2D<L, Mixed, Friction, false>
        (
            np, pa, pb, po, x, v, ap, pFn, pDt, nullptr, nullptr, dt0,
            r0, invMsum0, work, nw, nRejected
        );

        // Pass 2: the pairs not rejected, W at a time (the accumulations
        // keep the order of pair())
        std::size_t q = 0;
        for (; q + W <= nw; q += W)
        {
            const int* id = work + q;
            int ia[W], ib[W];
            pairGrains<W>(pa, pb, id, ia, ib);
            L DX, DY, DVX, DVY, DAX, DAY;
            P::difference(x, ib, ia, DX, DY);
            P::difference(v, ia, ib, DVX, DVY);
            P::difference(ap, ia, ib, DAX, DAY);
            const L pf = P::gather(pFn, id);
            const int apart = 0;

            const L dist2 = (L(0.0) + DX*DX) + DY*DY;
            const L aFn = pf*invMsum;
            const L dist = sqrtL(dist2);
            const L inv = L(1.0)/dist;
            const L NX = inv*DX;
            const L NY = inv*DY;
            const L delta = rs - dist;
            const L ddelta = (L(0.0) + DVX*NX) + DVY*NY;
            const L ao = ((L(0.0) + DAX*NX) + DAY*NY) + aFn;
            const L Fe = meff*ao;

            // The law's step
            int whole, none;
            L J, Pm, negKt, etat, negInvKt;
            law.normal
            (
                delta, ddelta, Fe, apart, whole, none, J, Pm, negKt, etat,
                negInvKt
            );
            if (Mixed)
            {
                // (a pair with a grain of another species: pair(), below)
                const int other = otherBits(po, id, W);
                whole &= ~other;
                none &= ~other;
            }
            if (none == all)
            {
                for (int k = 0; k < W; ++k)
                {
                    pFn[id[k]] = 0;
                    if (Friction) pDt[id[k]] = 0;
                }
                continue;
            }

            const L fn = J*invDt;
            const L ratio = delta*invDsum;

            const L negJ = -J;
            const L negP = -Pm;
            L IX = negJ*NX, IY = negJ*NY;
            L MX = negP*NX, MY = negP*NY;
            L T(0.0), dT(0.0), TD(0.0), FtX(0.0), FtY(0.0), JR(0.0);
            const L dT0 = Friction ? P::gather(pDt, id) : L(0.0);
            if (Friction)
            {
                // lever arms (delta > 0 in the lanes kept); t = z x n =
                // (-ny, nx)
                const L l = r0v - half*delta;
                const L TX = -NY;
                const L vt =
                    (((L(0.0) + DVX*TX) + DVY*NX) + P::gather(w, ia)*l)
                  + P::gather(w, ib)*l;
                const L fnAbs = absL(fn);
                dT = dT0;
                M slide;
                const L fc = tangential2D<L, M>
                (
                    negKt, etat, mu, negInvKt, dT, vt, dt, fnAbs, slide
                );

                FtX = dt*(fc*TX);
                FtY = dt*(fc*NX);
                IX = IX + FtX; IY = IY + FtY;
                MX = MX + halfDt*FtX;
                MY = MY + halfDt*FtY;
                T = dt*(l*fc);
                // the spin's own damping of the sticking lanes (see pair())
                TD = select(slide, L(0.0), ((dt*etat)*l)*l);
                if (roll.on)
                {
                    // rolling friction: the relative spin's impulse, at
                    // most the cap (rollingImpulse())
                    const L wr = P::gather(w, ia) - P::gather(w, ib);
                    const L capJ = L(roll.capFactor)*absL(J);
                    const L mw = absL(wr)*L(roll.Ieff);
                    const L m = select(capJ > mw, mw, capJ);
                    JR = select(wr > L(0.0), -m, select(L(0.0) > wr, m, L(0.0)));
                }
            }

            // The forces and springs of the group: the new ones of the
            // lanes in contact over the step, zero without impulse, and as
            // they were in the lanes with an onset or a release (pair()
            // reads them below)
            const M wm = P::mask(whole), nm = P::mask(none);
            {
                double fnS[W], dTS[W];
                P::store(fnS, select(wm, fn, select(nm, L(0.0), pf)));
                if (Friction)
                {
                    P::store(dTS, select(wm, dT, select(nm, L(0.0), dT0)));
                }
                for (int k = 0; k < W; ++k)
                {
                    pFn[id[k]] = fnS[k];
                    if (Friction) pDt[id[k]] = dTS[k];
                }
            }
            // (the largest overlap: a maximum, in any order)
            maxRatio = std::max(maxRatio, P::max(select(wm, ratio, L(0.0))));
            const int nWhole = __builtin_popcount(unsigned(whole));
            nContacts += nWhole;
            nVectorised += nWhole;

            // The accumulations, lane by lane in the order of the pairs:
            // each grain's records {imp, mom} and {timp, tdamp} with one
            // vector operation each (component by component, as pair())
            double fnL[W], jrL[W];
            __m128d IL[W], ML[W], TL[W];
            if (Friction)
            {
                P::interleave(T, TD, TL);
                if (roll.on) P::store(jrL, JR);
            }
            P::interleave(IX, IY, IL);
            P::interleave(MX, MY, ML);
            __m128d NL[W], FL[W];
            if (Sample)
            {
                P::store(fnL, fn);
                P::interleave(NX, NY, NL);
                P::interleave(FtX, FtY, FL);
            }
            const int onset = all & ~(whole | none);
            for (int k = 0; k < W; ++k)
            {
                const std::size_t ck = id[k];
                if (!(whole & (1 << k)))
                {
                    // an onset or a release within the step
                    if (onset & (1 << k)) pair(ck);
                    continue;
                }
                const int ta = pta[ck], tb = ptb[ck];
                if (Friction)
                {
                    double* sa = &sacc[ta].timp;
                    double* sb = &sacc[tb].timp;
                    _mm_store_pd(sa, _mm_add_pd(_mm_load_pd(sa), TL[k]));
                    _mm_store_pd(sb, _mm_add_pd(_mm_load_pd(sb), TL[k]));
                    if (roll.on)
                    {
                        sacc[ta].timp += jrL[k];
                        sacc[tb].timp -= jrL[k];
                    }
                }
#ifdef AEOLIAN_DEM_AVX2
                const __m256d IM = _mm256_insertf128_pd
                (
                    _mm256_castpd128_pd256(IL[k]), ML[k], 1
                );
                double* aa = acc[ta].imp.c;
                double* ab = acc[tb].imp.c;
                _mm256_store_pd(aa, _mm256_add_pd(_mm256_load_pd(aa), IM));
                _mm256_store_pd(ab, _mm256_sub_pd(_mm256_load_pd(ab), IM));
#else
                _mm_store_pd
                (
                    acc[ta].imp.c, _mm_add_pd(_mm_load_pd(acc[ta].imp.c), IL[k])
                );
                _mm_store_pd
                (
                    acc[ta].mom.c, _mm_add_pd(_mm_load_pd(acc[ta].mom.c), ML[k])
                );
                _mm_store_pd
                (
                    acc[tb].imp.c, _mm_sub_pd(_mm_load_pd(acc[tb].imp.c), IL[k])
                );
                _mm_store_pd
                (
                    acc[tb].mom.c, _mm_sub_pd(_mm_load_pd(acc[tb].mom.c), ML[k])
                );
#endif
                if (Sample)
                {
                    double nk[2], Fk[2];
                    _mm_storeu_pd(nk, NL[k]);
                    _mm_storeu_pd(Fk, FL[k]);
                    sample(ck, fnL[k], nk, Fk);
                }
            }
        }
        // (the last fewer than W: one by one, in order)
        for (; q < nw; ++q) pair(work[q]);
        return cEnd;
    }

    //- The x, y and z components of p[i[k]] (3D) as lanes
    template<class L> struct Gather3;

    template<>
    struct Gather3<Lane2>
    {
        static inline V3L<Lane2> get(const Vec<3>* __restrict p, const int* i)
        {
            const Vec<3>& a0 = p[i[0]];
            const Vec<3>& a1 = p[i[1]];
            return V3L<Lane2>
            {
                Lane2(_mm_set_pd(a1.c[0], a0.c[0])),
                Lane2(_mm_set_pd(a1.c[1], a0.c[1])),
                Lane2(_mm_set_pd(a1.c[2], a0.c[2]))
            };
        }
    };

#ifdef AEOLIAN_DEM_AVX2
    template<>
    struct Gather3<Lane4>
    {
        static inline V3L<Lane4> get(const Vec<3>* __restrict p, const int* i)
        {
            const Vec<3>& a0 = p[i[0]];
            const Vec<3>& a1 = p[i[1]];
            const Vec<3>& a2 = p[i[2]];
            const Vec<3>& a3 = p[i[3]];
            return V3L<Lane4>
            {
                Lane4(_mm256_set_pd(a3.c[0], a2.c[0], a1.c[0], a0.c[0])),
                Lane4(_mm256_set_pd(a3.c[1], a2.c[1], a1.c[1], a0.c[1])),
                Lane4(_mm256_set_pd(a3.c[2], a2.c[2], a1.c[2], a0.c[2]))
            };
        }
    };
#endif

#ifdef AEOLIAN_DEM_AVX512
    template<>
    struct Gather3<Lane8>
    {
        //- Four grains' (x, y, z) loaded whole (under a mask of three
        //  lanes) and turned into the x, y and z of the four
        static inline V3L<Lane4> four(const Vec<3>* __restrict p, const int* i)
        {
            const __m256d a0 = _mm256_maskz_loadu_pd(0x7, p[i[0]].c);
            const __m256d a1 = _mm256_maskz_loadu_pd(0x7, p[i[1]].c);
            const __m256d a2 = _mm256_maskz_loadu_pd(0x7, p[i[2]].c);
            const __m256d a3 = _mm256_maskz_loadu_pd(0x7, p[i[3]].c);
            // (x0 x1 z0 z1), (y0 y1 0 0), (x2 x3 z2 z3), (y2 y3 0 0)
            const __m256d t0 = _mm256_unpacklo_pd(a0, a1);
            const __m256d t1 = _mm256_unpackhi_pd(a0, a1);
            const __m256d t2 = _mm256_unpacklo_pd(a2, a3);
            const __m256d t3 = _mm256_unpackhi_pd(a2, a3);
            return V3L<Lane4>
            {
                Lane4(_mm256_permute2f128_pd(t0, t2, 0x20)),
                Lane4(_mm256_permute2f128_pd(t1, t3, 0x20)),
                Lane4(_mm256_permute2f128_pd(t0, t2, 0x31))
            };
        }
        static inline V3L<Lane8> get(const Vec<3>* __restrict p, const int* i)
        {
            const V3L<Lane4> a = four(p, i);
            const V3L<Lane4> b = four(p, i + 4);
            return V3L<Lane8>
            {
                Lane8(Pack<Lane8>::join(a.x, b.x)),
                Lane8(Pack<Lane8>::join(a.y, b.y)),
                Lane8(Pack<Lane8>::join(a.z, b.z))
            };
        }
    };
#endif

    template<class L, int HW>
    struct Gather3<Twin<L, HW>>
    {
        typedef Twin<L, HW> T;
        static inline V3L<T> get(const Vec<3>* __restrict p, const int* i)
        {
            const V3L<L> a = Gather3<L>::get(p, i);
            const V3L<L> b = Gather3<L>::get(p, i + HW);
            return V3L<T>{T(a.x, b.x), T(a.y, b.y), T(a.z, b.z)};
        }
    };

    template<class L>
    inline V3L<L> gather3(const Vec<3>* __restrict p, const int* i)
    {
        return Gather3<L>::get(p, i);
    }

    //- A 3D vector of lanes as one 3D vector per lane
    template<class L>
    inline void lanes3(const V3L<L>& a, Vec<3>* r)
    {
        const int W = Pack<L>::W;
        double X[W], Y[W], Z[W];
        Pack<L>::store(X, a.x); Pack<L>::store(Y, a.y); Pack<L>::store(Z, a.z);
        for (int k = 0; k < W; ++k)
        {
            r[k].c[0] = X[k]; r[k].c[1] = Y[k]; r[k].c[2] = Z[k];
        }
    }

    //- Lane k of a as the jth entry of record r[k]
    template<class L, int S>
    inline void toRecords(const L& a, double (*r)[S], const int j)
    {
        const int W = Pack<L>::W;
        double X[W];
        Pack<L>::store(X, a);
        for (int k = 0; k < W; ++k) r[k][j] = X[k];
    }

    //- A grain's record {timp, tdamp} (3D) plus the lane's record
    inline void addRecord(double* __restrict t, const double (&a)[4])
    {
#ifdef AEOLIAN_DEM_AVX2
        _mm256_storeu_pd(t, _mm256_add_pd(_mm256_loadu_pd(t), _mm256_loadu_pd(a)));
#else
        for (int j = 0; j < 4; ++j) t[j] += a[j];
#endif
    }

    //- A grain's record {imp, mom} (3D) plus (Add) or minus the lane's
    //  record
    template<bool Add>
    inline void addRecord(double* __restrict t, const double (&a)[6])
    {
#ifdef AEOLIAN_DEM_AVX2
        const __m256d t0 = _mm256_loadu_pd(t), a0 = _mm256_loadu_pd(a);
        const __m128d t1 = _mm_loadu_pd(t + 4), a1 = _mm_loadu_pd(a + 4);
        _mm256_storeu_pd(t, Add ? _mm256_add_pd(t0, a0) : _mm256_sub_pd(t0, a0));
        _mm_storeu_pd(t + 4, Add ? _mm_add_pd(t1, a1) : _mm_sub_pd(t1, a1));
#else
        for (int j = 0; j < 6; ++j) t[j] = Add ? t[j] + a[j] : t[j] - a[j];
#endif
    }

    //- |a| lane by lane, and a's sum from 0 (as relativeTravel())
    template<class L>
    inline L sumAbs(const V3L<L>& a)
    {
        return L(0.0) + absL(a.x) + absL(a.y) + absL(a.z);
    }

    //- The quick rejection in 3D on the lanes of the W pairs (a[k],
    //  b[k]): the bits of the lanes apart by more than their grains can
    //  close within the step (grainTravel(): tr), or, for the lanes apart
    //  at the start that this does not reject, by more than they can
    //  close (relativeTravel(), in its order); without tr (most grains
    //  fast, where the first test rejects few pairs) the second test
    //  alone. pf, the pairs' forces of the last step, at f, bound their
    //  acceleration with invMsum; hdt = dt^2/2
    template<class L>
    inline __attribute__((always_inline)) int apart3D
    (
        const Vec<3>* __restrict x, const Vec<3>* __restrict v,
        const Vec<3>* __restrict ap, const double* __restrict tr,
        const double* f, const int* a, const int* b, const L invMsum,
        const L rs, const L rsFar, const L dt, const L halfDt, const L hdt
    )
    {
        const V3L<L> D = gather3<L>(x, b) - gather3<L>(x, a);
        const L aFn = absL(Pack<L>::load(f)*invMsum);
        const L dist2 = dotL(D, D);
        if (tr)
        {
            const L rr =
                rs
              + ((Pack<L>::gather(tr, a) + Pack<L>::gather(tr, b)) + aFn*hdt);
            const typename Pack<L>::M am = dist2 > rr*rr;
            if (!((dist2 > rsFar*rsFar) && !am).bits()) return am.bits();
        }
        const L vs = sumAbs(gather3<L>(v, a) - gather3<L>(v, b));
        const L as = sumAbs(gather3<L>(ap, a) - gather3<L>(ap, b)) + aFn;
        const L rt = rs + (vs + halfDt*as)*dt;
        return (dist2 > rt*rt).bits();
    }

    //- The rejected pairs' vectors in z zeroed, 3D (nz arrays: the
    //  springs, and for the exact contact also its last tangential force
    //  and impulse direction), of the group of W pairs from c (bits apart)
    template<class L>
    inline void zeroRejected3D
    (
        const int apart, const std::size_t c, Vec<3>* const* z, const int nz
    )
    {
        for (int k = 0; k < Pack<L>::W; ++k)
        {
            if (!((apart >> k) & 1)) continue;
            for (int j = 0; j < nz; ++j) z[j][c + k] = Vec<3>::zero();
        }
    }

#ifdef AEOLIAN_DEM_AVX512
    //- (the group's 24 doubles of each array by three masked stores, each
    //  bit of apart spread over three)
    template<>
    inline void zeroRejected3D<Lane8>
    (
        const int apart, const std::size_t c, Vec<3>* const* z, const int nz
    )
    {
        if (!apart) return;
        unsigned m = unsigned(apart);
        m = (m | (m << 8)) & 0x00F00Fu;
        m = (m | (m << 4)) & 0x0C30C3u;
        m = ((m | (m << 2)) & 0x249249u)*7u;
        const __m512d zero = _mm512_setzero_pd();
        for (int j = 0; j < nz; ++j)
        {
            double* d = z[j][c].c;
            _mm512_mask_storeu_pd(d, __mmask8(m), zero);
            _mm512_mask_storeu_pd(d + 8, __mmask8(m >> 8), zero);
            _mm512_mask_storeu_pd(d + 16, __mmask8(m >> 16), zero);
        }
    }
#endif

    //- The quick rejection of pair() on the lanes alone, 3D, one species:
    //  W pairs at a time, the rejected pairs' force and spring (and, for
    //  the exact tangential contact, Exact, its last tangential force and
    //  impulse direction) zeroed as pair() zeroes them, the others listed
    //  in order in work (nw of them). Returns the number of pairs done (a
    //  multiple of W); pair() takes the rest
    template<class L, bool Mixed, bool Friction, bool Exact>
    inline std::size_t rejectLanes3D
    (
        const std::size_t np,
        const int* __restrict pa, const int* __restrict pb,
        const unsigned char* __restrict po,
        const Vec<3>* __restrict x, const Vec<3>* __restrict v,
        const Vec<3>* __restrict ap, const double* __restrict tr,
        double* __restrict pFn,
        Vec<3>* __restrict pDt, Vec<3>* __restrict pGt,
        Vec<3>* __restrict pNp, const double dt0, const double r0,
        const double invMsum0, int* __restrict work, std::size_t& nw,
        long& nRejected
    )
    {
        typedef Pack<L> P;
        const int W = P::W;
        const L dt(dt0), halfDt(0.5*dt0), hdt(0.5*dt0*dt0);
        const L invMsum(invMsum0), rs(2*r0), rsFar(farGap*2*r0);
        Vec<3>* const z[3] = {pDt, pGt, pNp};
        const int nz = Exact ? 3 : Friction ? 1 : 0;
        const int all = (1 << W) - 1;
        std::size_t c = 0;
        nw = 0;
        for (; c + W <= np; c += W)
        {
            // (a group whose pairs all had a normal force at the last step
            // kept without the test, as in 2D: the same results)
            if (!Exact && (absL(P::load(pFn + c)) > L(0.0)).bits() == all)
            {
                listKept<L>(0, c, work, nw);
                continue;
            }
            // (Mixed: a pair with a grain of another species, a fixed one,
            // is never rejected here: pair() does it all)
            const int other =
                Mixed ? otherBits(po + c, W) : 0;
            const int apart = apart3D
            (
                x, v, ap, tr, pFn + c, pa + c, pb + c, invMsum, rs, rsFar,
                dt, halfDt, hdt
            ) & ~other;
            if (Exact) nRejected += __builtin_popcount(unsigned(apart));
            P::store
            (
                pFn + c, select(P::mask(apart), L(0.0), P::load(pFn + c))
            );
            zeroRejected3D<L>(apart, c, z, nz);
            listKept<L>(apart, c, work, nw);
        }
        return c;
    }


    //- W pairs at a time, 3D, one species, in a lane type L of W lanes:
    //  the operations of pair() in the same order on every lane (the law's
    //  normal step and tangential3D are one text for all), as pairsLanes2D
    //  in 2D: pass 1 the quick rejection of every pair, pass 2 the pairs
    //  not rejected, W at a time (in a settling heap about half the listed
    //  pairs touch, in saltation a tenth)
    template
    <
        class L, class Law, bool Friction, bool Sample, bool Mixed,
        class F, class G
    >
    inline std::size_t pairsLanes3D
    (
        const std::size_t np, F& pair, G& sample,
        const int* __restrict pa, const int* __restrict pb,
        const unsigned char* __restrict po,
        const int* __restrict pta, const int* __restrict ptb,
        const Vec<3>* __restrict x, const Vec<3>* __restrict v,
        const Vec<3>* __restrict ap, const double* __restrict tr,
        const Vec<3>* __restrict w,
        double* __restrict pFn, Vec<3>* __restrict pDt,
        Accum<3>* __restrict acc, SpinAccum<Vec<3>>* __restrict sacc,
        const PairLanes<Law, L>& law, const double dt0, const double meff0,
        const double r0, const double invMsum0, const double invDsum0,
        const Material& pm, const RollingLanes& roll, double& maxRatio,
        long& nContacts, long& nVectorised, int* __restrict work
    )
    {
        typedef Pack<L> P;
        typedef typename P::M Mk;
        const int W = P::W;
        const int all = (1 << W) - 1;
        const L half(0.5), dt(dt0), invDt(1.0/dt0), halfDt(0.5*dt0);
        const L meff(meff0), invMsum(invMsum0), rs(2*r0), r0v(r0);
        const L mu(pm.mu), invDsum(invDsum0);
        const Vec<3> zero3 = Vec<3>::zero();

        // Pass 1: the quick rejection of every pair, W at a time; the
        // others listed, in order, for pass 2
        std::size_t nw = 0;
        long nRejected = 0;
        const std::size_t cEnd = rejectLanes3D<L, Mixed, Friction, false>
        (
            np, pa, pb, po, x, v, ap, tr, pFn, pDt, nullptr, nullptr,
            dt0, r0, invMsum0, work, nw, nRejected
        );

        // Pass 2: the pairs not rejected, W at a time (the accumulations
        // keep the order of pair())
        std::size_t q = 0;
        for (; q + W <= nw; q += W)
        {
            const int* id = work + q;
            int ia[W], ib[W];
            pairGrains<W>(pa, pb, id, ia, ib);
            const V3L<L> D = gather3<L>(x, ib) - gather3<L>(x, ia);
            const V3L<L> DV = gather3<L>(v, ia) - gather3<L>(v, ib);
            const V3L<L> DA = gather3<L>(ap, ia) - gather3<L>(ap, ib);
            const L pf = P::gather(pFn, id);
            const L dist2 = dotL(D, D);
            const int apart = 0;

            const L aFn = pf*invMsum;
            const L dist = sqrtL(dist2);
            const L inv = L(1.0)/dist;
            const V3L<L> N = inv*D;
            const L delta = rs - dist;
            const L ddelta = dotL(DV, N);
            const L ao = dotL(DA, N) + aFn;
            const L Fe = meff*ao;

            int whole, none;
            L J, Pm, negKt, etat, negInvKt;
            law.normal
            (
                delta, ddelta, Fe, apart, whole, none, J, Pm, negKt, etat,
                negInvKt
            );
            if (Mixed)
            {
                // (a pair with a grain of another species: pair(), below)
                const int other = otherBits(po, id, W);
                whole &= ~other;
                none &= ~other;
            }
            if (none == all)
            {
                for (int k = 0; k < W; ++k)
                {
                    pFn[id[k]] = 0;
                    if (Friction) pDt[id[k]] = zero3;
                }
                continue;
            }

            const L fn = J*invDt;
            const L ratio = delta*invDsum;
            V3L<L> I = (-J)*N, M = (-Pm)*N;
            V3L<L> T{L(0.0), L(0.0), L(0.0)}, Ft = T, dT = T, JR = T;
            L TD(0.0);
            if (Friction)
            {
                // lever arms (delta > 0 in the lanes kept)
                const L l = r0v - half*delta;
                dT = gather3<L>(pDt, id);
                const V3L<L> wa = gather3<L>(w, ia), wb = gather3<L>(w, ib);
                const V3L<L> wab = l*wa + l*wb;
                Mk slide;
                const V3L<L> ft = tangential3D<L, Mk>
                (
                    negKt, etat, mu, negInvKt, dT, N, DV, wab, dt, absL(fn),
                    slide
                );
                Ft = dt*ft;
                I = I + Ft;
                M = M + halfDt*Ft;
                T = dt*crossL(l*N, ft);
                TD = select(slide, L(0.0), dt*etat*l*l);
                if (roll.on)
                {
                    // rolling friction: the impulse against the relative
                    // spin's part in the tangent plane, at most the cap
                    // (rollingImpulse())
                    const V3L<L> wr = wa - wb;
                    const V3L<L> wt = wr - dotL(wr, N)*N;
                    const L mw = sqrtL(dotL(wt, wt));
                    const L capJ = L(roll.capFactor)*absL(J);
                    const L mI = mw*L(roll.Ieff);
                    const L m = select(capJ > mI, mI, capJ);
                    const Mk spun = mw > L(0.0);
                    const L q = (-m)/select(spun, mw, L(1.0));
                    JR = V3L<L>
                    {
                        select(spun, q*wt.x, L(0.0)),
                        select(spun, q*wt.y, L(0.0)),
                        select(spun, q*wt.z, L(0.0))
                    };
                }
            }

            // The forces of the group: the new ones of the lanes in
            // contact over the step, zero without impulse, and as they
            // were in the lanes with an onset or a release (pair() reads
            // them below)
            const Mk wm = P::mask(whole), nm = P::mask(none);
            {
                double fnS[W];
                P::store(fnS, select(wm, fn, select(nm, L(0.0), pf)));
                for (int k = 0; k < W; ++k) pFn[id[k]] = fnS[k];
            }
            maxRatio = std::max(maxRatio, P::max(select(wm, ratio, L(0.0))));
            const int nWhole = __builtin_popcount(unsigned(whole));
            nContacts += nWhole;
            nVectorised += nWhole;

            // The lanes in the order of the pairs; the impulses, moments,
            // torques and damping as the grains' records {imp, mom} and
            // {timp, tdamp} (IM, TT: one vector operation per record)
            Vec<3> dTL[W], JRL[W];
            double IM[W][6], TT[W][4];
            toRecords(I.x, IM, 0); toRecords(I.y, IM, 1);
            toRecords(I.z, IM, 2); toRecords(M.x, IM, 3);
            toRecords(M.y, IM, 4); toRecords(M.z, IM, 5);
            if (Friction)
            {
                lanes3(dT, dTL);
                toRecords(T.x, TT, 0); toRecords(T.y, TT, 1);
                toRecords(T.z, TT, 2); toRecords(TD, TT, 3);
                if (roll.on) lanes3(JR, JRL);
            }
            Vec<3> NL[W], FL[W];
            double fnL[W];
            if (Sample)
            {
                lanes3(N, NL); lanes3(Ft, FL);
                P::store(fnL, fn);
            }
            for (int k = 0; k < W; ++k)
            {
                const std::size_t ck = id[k];
                if (none & (1 << k))
                {
                    if (Friction) pDt[ck] = zero3;
                    continue;
                }
                if (!(whole & (1 << k)))
                {
                    // an onset or a release within the step
                    pair(ck);
                    continue;
                }
                const int ta = pta[ck], tb = ptb[ck];
                // (component by component, as pair())
                if (Friction)
                {
                    pDt[ck] = dTL[k];
                    addRecord(sacc[ta].timp.c, TT[k]);
                    addRecord(sacc[tb].timp.c, TT[k]);
                    if (roll.on)
                    {
                        sacc[ta].timp += JRL[k];
                        sacc[tb].timp -= JRL[k];
                    }
                }
                addRecord<true>(acc[ta].imp.c, IM[k]);
                addRecord<false>(acc[tb].imp.c, IM[k]);
                if (Sample)
                {
                    sample(ck, fnL[k], NL[k].c, FL[k].c);
                }
            }
        }
        // (the last fewer than W: one by one, in order)
        for (; q < nw; ++q) pair(work[q]);
        return cEnd;
    }

    //- The lane types of the pair passes: eight pairs with AVX-512 (one
    //  register); in 2D eight with AVX2 (two registers of four side by
    //  side: two independent chains of operations) and four with SSE2; in
    //  3D four and two (the 3D vectors leave no registers for a second
    //  chain)
#if defined(AEOLIAN_DEM_AVX512)
    typedef Lane8 PairLane2D;
    typedef Lane8 PairLane3D;
#elif defined(AEOLIAN_DEM_AVX2)
    typedef Twin<Lane4, 4> PairLane2D;
    typedef Lane4 PairLane3D;
#else
    typedef Twin<Lane2, 2> PairLane2D;
    typedef Lane2 PairLane3D;
#endif

    //- The exact tangential contact's quick rejection on the lanes of the
    //  dimension (rejectLanes2D, rejectLanes3D; tr, the grains' travel
    //  bounds, for 3D: nullptr in 2D)
    template<bool Mixed>
    inline std::size_t rejectLanesExact
    (
        const std::size_t np, const int* pa, const int* pb,
        const unsigned char* po, const Vec<2>* x, const Vec<2>* v,
        const Vec<2>* ap, const double* tr, double* pFn,
        double* pDt, double* pGt, Vec<2>* pNp,
        const double dt, const double r0, const double invMsum, int* work,
        std::size_t& nw, long& nRejected
    )
    {
        return rejectLanes2D<PairLane2D, Mixed, true, true>
        (
            np, pa, pb, po, x, v, ap, pFn, pDt, pGt, pNp, dt, r0,
            invMsum, work, nw, nRejected
        );
    }

    template<bool Mixed>
    inline std::size_t rejectLanesExact
    (
        const std::size_t np, const int* pa, const int* pb,
        const unsigned char* po, const Vec<3>* x, const Vec<3>* v,
        const Vec<3>* ap, const double* tr, double* pFn,
        Vec<3>* pDt, Vec<3>* pGt, Vec<3>* pNp,
        const double dt, const double r0, const double invMsum, int* work,
        std::size_t& nw, long& nRejected
    )
    {
        return rejectLanes3D<PairLane3D, Mixed, true, true>
        (
            np, pa, pb, po, x, v, ap, tr, pFn, pDt, pGt, pNp, dt, r0,
            invMsum, work, nw, nRejected
        );
    }
}
#endif


template<int D>
const double* Engine<D>::travelBounds(const double dt)
{
#ifdef AEOLIAN_DEM_SSE2
    // (in 2D, or with a quarter of the grains or more fast, the first
    // test rejects too few pairs to pay: none)
    const std::size_t n = x_.size();
    if (D != 3 || 4*std::size_t(nFast_) >= n) return nullptr;
    pairTravel_.resize(n);
    grainTravel<D>(n, v_.data(), aPrev_.data(), dt, pairTravel_.data());
    return pairTravel_.data();
#else
    return nullptr;
#endif
}


template<int D>
template<class Law, bool Friction, bool Sample, bool Mono>
void Engine<D>::computeContacts()
{
    typedef Kinematics<D> K;
    const double dt = set_.dt;
    const double invDt = 1.0/dt;
    const int ns = int(species_.size());
    const Material& pm = pairMat_;
    const Material& wm = wallMat_;
    const double invKtPair = 1.0/pm.kt, invKtWall = 1.0/wm.kt;

    double maxRatio = 0;
    long nContacts = 0;

    // One species (the paper's case), or one that moves among fixed ones
    // (a rough bed's glued grains): its law's constants stay in registers
    // instead of being looked up per pair. sL: that species, the one of
    // the vector lanes (-1: none; the fixed ones' pairs go through pair(),
    // the moving ones' through the lanes); pair() uses the constants only
    // with Mono (sL = 0)
    const std::vector<Law>& pairLaw = pairLaws(static_cast<const Law*>(0));
    const std::vector<Law>& wallLaw = wallLaws(static_cast<const Law*>(0));
    int sL = Mono ? 0 : -1;
    if (!Mono)
    {
        for (int s = 0; s < ns; ++s)
        {
            if (species_[s].fixed) continue;
            sL = sL < 0 ? s : ns;
        }
        if (sL == ns) sL = -1;
    }
    const int s0 = sL < 0 ? 0 : sL;

    // Mixed (a moving species among fixed ones): each pair's flag of a
    // grain of another species, made once a list (the lanes leave those
    // pairs to pair())
#ifdef AEOLIAN_DEM_SSE2
    if (!Mono && sL >= 0 && set_.vectorisePairs)
    {
        const std::size_t np = pa_.size();
        if (!pairOtherValid_ || pairOtherSpecies_ != sL)
        {
            pairOther_.resize(np);
            for (std::size_t c = 0; c < np; ++c)
            {
                pairOther_[c] =
                    (spc_[pa_[c]] != sL) | (spc_[pb_[c]] != sL);
            }
            pairOtherValid_ = true;
            pairOtherSpecies_ = sL;
        }
    }
    const unsigned char* __restrict po = pairOther_.data();
#endif
    const Law osc0 = ns ? pairLaw[s0*ns + s0] : Law();
    const double r0 = ns ? 0.5*species_[s0].d : 0;
    const double invMsum0 = ns ? 2.0/species_[s0].mass() : 0;
    const double invDsum0 =
        pairInvDsum_.empty() ? 0 : pairInvDsum_[s0*ns + s0];
#ifdef AEOLIAN_DEM_SSE2
    const RollingLanes roll
    (
        Friction ? pm.muR : 0, r0, ns ? invMassOf(s0) : 1
    );
#endif

    // Pairs (local pointers: the accumulations do not force reloads)
    const int* __restrict pa = pa_.data();
    const int* __restrict pb = pb_.data();
    const int* __restrict pta = pta_.data();
    const int* __restrict ptb = ptb_.data();
    const int* __restrict spc = spc_.data();
    const Vec<D>* __restrict x = x_.data();
    const Vec<D>* __restrict v = v_.data();
    const Vec<D>* __restrict ap = aPrev_.data();
    const Spin* __restrict w = w_.data();
    const double* __restrict r = r_.data();
    const double* __restrict invM = invM_.data();
    double* __restrict pFn = pFn_.data();
    Tangent* __restrict pDt = pDt_.data();
    Tangent* __restrict pGt = pGt_.data();
    Vec<D>* __restrict pNp = pNp_.data();
    const Spin* __restrict wd = wdotPrev_.data();
    const bool exactT = exactTangential_;
    // The exact contact: each grain's contacts of the last step (the
    // contact oscillators of a grain share its inertia; see pair()), of
    // the locals and the ghosts (step(): countContacts, the exchange)
    const int* __restrict cnt = coord_.data();
    Accum<D>* __restrict acc = acc_.data();
    SpinAccum<Spin>* __restrict sacc = sacc_.data();
    const std::size_t np = pa_.size();

    // One pair, any case (the reference path)
    auto pair = [&](const std::size_t c) __attribute__((always_inline))
    {
        const int a = pa[c], b = pb[c];
        const Vec<D> dx = x[b] - x[a];
        const double dist2 = magSqr(dx);
        const double rs = Mono ? 2*r0 : r[a] + r[b];
        const Vec<D> dv = v[a] - v[b];
        const Vec<D> da = ap[a] - ap[b];
        const double invMab = Mono ? invMsum0 : invM[a] + invM[b];

        // Quick rejection without a square root: apart by more than the
        // pair can close within the step (a bound of the free flight's
        // approach below)
        const double rr = rs + relativeTravel(dv, da, pFn[c]*invMab, dt);
        if (dist2 > rr*rr)
        {
            pFn[c] = 0;
            if (Friction)
            {
                pDt[c] = Rot<D>::zero(); pGt[c] = Rot<D>::zero();
                pNp[c] = Vec<D>::zero();
            }
            return;
        }

        const double dist = std::sqrt(dist2);
        const Vec<D> n = (1.0/dist)*dx;
        const double delta = rs - dist;
        const double ddelta = dot(dv, n);
        const Law& osc = Mono ? osc0 : pairLaw[spc[a]*ns + spc[b]];
        const double meff = osc.meff();

        // Other forces on the pair, predicted from the previous step
        double ao = dot(da, n) + pFn[c]*invMab;

        // The exact contact: the other forces are the grains' last
        // accelerations less this contact's own last mean force and
        // torques, as vectors (along the line of centres they acted
        // along: the line turns from step to step), and the turning of
        // the line within the step (the overlap's centripetal
        // acceleration -|dv_t|^2/dist; the slip's in tangentSlip below)
        Vec<D> dvt = Vec<D>::zero(), dao = Vec<D>::zero();
        Spin wda = Rot<D>::zero(), wdb = Rot<D>::zero();
        if (Friction && exactT)
        {
            const double la = Mono ? r0 : r[a], lb = Mono ? r0 : r[b];
            const Vec<D> np = magSqr(pNp[c]) > 0 ? pNp[c] : n;
            const Vec<D> Fown = (-pFn[c])*np + K::vector(-pGt[c], np);
            dao = da - (invM[a] + invM[b])*Fown;
            wda = wd[a] - (2.5*invM[a]/(la*la))*K::torque(la, np, -pGt[c]);
            wdb = wd[b] - (2.5*invM[b]/(lb*lb))*K::torque(lb, np, -pGt[c]);
            dvt = dv - ddelta*n;
            ao = dot(dao, n) - magSqr(dvt)/dist;
        }

        const typename Law::Result res = osc.step(delta, ddelta, meff*ao);

        if (res.J == 0 && !res.active)
        {
            pFn[c] = 0;
            if (Friction)
            {
                pDt[c] = Rot<D>::zero(); pGt[c] = Rot<D>::zero();
                pNp[c] = Vec<D>::zero();
            }
            return;
        }

        const double fn = res.J*invDt;
        // Accumulation targets (a sink slot for other processors' ghosts)
        const int ta = pta[c], tb = ptb[c];
        maxRatio = std::max
        (
            maxRatio,
            delta*(Mono ? invDsum0 : pairInvDsum_[spc[a]*ns + spc[b]])
        );
        ++nContacts;

        // The direction the step's impulses act along: the exact contact
        // takes the line of centres of the middle of the step (predicted
        // from the velocities: it turns as the grains pass each other)
        Vec<D> nA = n;
        if (Friction && exactT)
        {
            const Vec<D> dxm = dx - (0.5*dt)*dv;
            nA = (1.0/std::sqrt(magSqr(dxm)))*dxm;
        }

        // Impulse and position moment on a (b gets the opposite)
        Vec<D> I = (-res.J)*nA, M = (-res.P)*nA;
        Vec<D> ftVec = Vec<D>::zero();
        if (Friction)
        {
            Tangent& dT = pDt[c];
            Vec<D> Ft;
            if (exactT)
            {
                // The exact step: the lever arms the radii, the other
                // forces and torques on the contact point predicted from
                // the last step (the accelerations of both grains, less
                // this contact's own mean force)
                const double la = Mono ? r0 : r[a], lb = Mono ? r0 : r[b];
                // (the grains' inertia shared among their contacts of the
                // last step: a grain of N contacts gives each 1/N of its
                // mass and moment of inertia; exact for a contact of its
                // own, and stable in a packing where the contacts'
                // oscillators, each with the others frozen over the
                // step, would excite each other)
                const int sab = spc[a]*ns + spc[b];
                const TangentialOscillator& to = pairTanShared_
                [
                    sab*nShare2 + shareIndex(cnt[a])*nShare + shareIndex(cnt[b])
                ];
                dT = onPlane(dT, n, true);
                const Tangent u0 = tangentSlip(dv, n, w[a], la, w[b], lb);
                const Tangent aT =
                    tangentSlip(dao, n, wda, la, wdb, lb)
                  + turningSlip(dvt, ddelta, n, w[a], la, w[b], lb, dist);
                const Tangent Fe =
                    to.mt()*aT
                  + (1 - to.mt()/pairMtOwn_[sab])*onPlane(pGt[c], n, false);
                Tangent Jt, Pt;
                exactTangent(to, osc, res, meff*ao, pm.mu, dT, u0, Fe, Jt, Pt);
                const Tangent JtA = turnedTo(Jt, n, nA);
                Ft = K::vector(-JtA, nA);
                I += Ft;
                M += K::vector(-turnedTo(Pt, n, nA), nA);
                sacc[ta].timp += K::torque(la, nA, -JtA);
                sacc[tb].timp += K::torque(lb, nA, -JtA);
                pGt[c] = res.active ? invDt*JtA : Rot<D>::zero();
                pNp[c] = res.active ? nA : Vec<D>::zero();
            }
            else
            {
            const double la = (Mono ? r0 : r[a]) - 0.5*std::max(delta, 0.0);
            const double lb = (Mono ? r0 : r[b]) - 0.5*std::max(delta, 0.0);
            const double tIn = res.tIn;
            bool slide;
            const TangentCoeffs tc = tangentCoeffs(res, pm, invKtPair);
            const Tangent ft = contactTangent
            (
                tc, pm.mu, dT, n, dv, w[a], la, w[b], lb, tIn,
                std::abs(tIn == dt ? fn : res.J/tIn), slide
            );
            Ft = tIn*K::vector(ft, n);
            I += Ft;
            M += (0.5*dt)*Ft;
            sacc[ta].timp += tIn*K::torque(la, n, ft);
            sacc[tb].timp += tIn*K::torque(lb, n, ft);
            // The spin's own damping: a sticking contact's dashpot acts on
            // the spin with the coefficient etat l^2; summed over a
            // grain's contacts it makes the spin update implicit in the
            // grain's own spin (integrateLocals), which the explicit
            // update is not stable without in a packing
            if (!slide)
            {
                sacc[ta].tdamp += tIn*tc.etat*la*la;
                sacc[tb].tdamp += tIn*tc.etat*lb*lb;
            }
            }
            if (pm.muR > 0)
            {
                // (I = m d^2/10 = 0.4 m r^2)
                const double ra = Mono ? r0 : r[a], rb = Mono ? r0 : r[b];
                // (a fixed partner: the other's inertia alone)
                double Ieff;
                if (invM[a] == 0) Ieff = 0.4*rb*rb/invM[b];
                else if (invM[b] == 0) Ieff = 0.4*ra*ra/invM[a];
                else
                {
                    const double Ia = 0.4*ra*ra/invM[a], Ib = 0.4*rb*rb/invM[b];
                    Ieff = Ia*Ib/(Ia + Ib);
                }
                const Spin Jr = rollingImpulse
                (
                    w[a] - w[b], n, pm.muR*(ra*rb/(ra + rb))*std::abs(res.J),
                    Ieff
                );
                sacc[ta].timp += Jr;
                sacc[tb].timp -= Jr;
            }
            ftVec = invDt*Ft;
            if (!res.active) dT = Rot<D>::zero();
        }
        acc[ta].imp += I; acc[ta].mom += M;
        acc[tb].imp -= I; acc[tb].mom -= M;
        pFn[c] = res.active ? fn : 0;

        if (Sample)
        {
            ContactSample<D> s;
            s.a = gid_[a]; s.b = gid_[b];
            s.xa = x[a]; s.xb = x[b];
            s.fn = -fn*nA; s.ft = ftVec;
            // (a partner is another processor's ghost: no local target)
            s.shared = target(a) < 0 || target(b) < 0;
            s.fixedA = invM_[a] == 0;
            s.fixedB = invM_[b] == 0;
            sampler_->contact(s);
        }
    };

    std::size_t c0 = 0;
#ifdef AEOLIAN_DEM_SSE2
    // A contact over the whole step of the vector passes, for the
    // sampler: pair c, its normal force fn (along -n on a), normal n and
    // tangential impulse Ft over the step (as pair() makes them)
    auto sampleLane = [&]
    (
        const std::size_t c, const double fn, const double* n,
        const double* Ft
    ) __attribute__((always_inline))
    {
        const int a = pa[c], b = pb[c];
        ContactSample<D> s;
        s.a = gid_[a]; s.b = gid_[b];
        s.xa = x[a]; s.xb = x[b];
        for (int k = 0; k < D; ++k)
        {
            s.fn[k] = n[k]*(-fn);
            s.ft[k] = Ft[k]*invDt;
        }
        // (a partner is another processor's ghost: no local target)
        s.shared = target(a) < 0 || target(b) < 0;
        s.fixedA = invM_[a] == 0;
        s.fixedB = invM_[b] == 0;
        sampler_->contact(s);
    };
    // Several pairs at a time (one species, or one moving species among
    // fixed ones, whose pairs go through pair(); an unclamped law, with or
    // without rolling friction): the same operations in the same order as pair(),
    // on every lane (the law's step and the tangential spring are one
    // text for all), so the results (and the samples) are bitwise those
    // of pair(); a pair that is not in the common case (in contact over
    // the whole step, or without impulse) goes through pair() (the lanes:
    // PairLane2D, PairLane3D)
    if
    (
        D == 2 && sL >= 0 && set_.vectorisePairs && !osc0.clamp()
     && !(Friction && exactT)
    )
    {
        pairWork_.resize(np);
        // (the casts are the identity in 2D, the only case that gets here)
        typedef PairLane2D PairLane;
        c0 = pairsLanes2D<PairLane, Law, Friction, Sample, !Mono>
        (
            np, pair, sampleLane, pa, pb, po, pta, ptb,
            reinterpret_cast<const Vec<2>*>(x),
            reinterpret_cast<const Vec<2>*>(v),
            reinterpret_cast<const Vec<2>*>(ap),
            reinterpret_cast<const double*>(w), pFn,
            reinterpret_cast<double*>(pDt),
            reinterpret_cast<Accum<2>*>(acc),
            reinterpret_cast<SpinAccum<double>*>(sacc),
            PairLanes<Law, PairLane>(osc0, pm, invKtPair), dt, osc0.meff(),
            r0, invMsum0, invDsum0, pm, roll, maxRatio, nContacts,
            stats_.nPairsVectorised, pairWork_.data()
        );
    }
    if (sL >= 0 && set_.vectorisePairs && Friction && exactT)
    {
        // The exact tangential contact: the lanes' quick rejection, then
        // pair() for the pairs not rejected, in order (bitwise pair()
        // for all: the rejection is its test, lane by lane)
        pairWork_.resize(np);
        std::size_t nw = 0;
        c0 = rejectLanesExact<!Mono>
        (
            np, pa, pb, po, x, v, ap, travelBounds(dt), pFn, pDt, pGt, pNp,
            dt, r0, invMsum0, pairWork_.data(), nw,
            stats_.nPairsRejectedVectorised
        );
        const int* __restrict work = pairWork_.data();
        for (std::size_t q = 0; q < nw; ++q) pair(work[q]);
    }
    if
    (
        D == 3 && sL >= 0 && set_.vectorisePairs && !osc0.clamp()
     && !(Friction && exactT)
    )
    {
        pairWork_.resize(np);
        const double* tr = travelBounds(dt);
        // (the casts are the identity in 3D, the only case that gets here)
        typedef PairLane3D PairLane;
        c0 = pairsLanes3D<PairLane, Law, Friction, Sample, !Mono>
        (
            np, pair, sampleLane, pa, pb, po, pta, ptb,
            reinterpret_cast<const Vec<3>*>(x),
            reinterpret_cast<const Vec<3>*>(v),
            reinterpret_cast<const Vec<3>*>(ap), tr,
            reinterpret_cast<const Vec<3>*>(w), pFn,
            reinterpret_cast<Vec<3>*>(pDt),
            reinterpret_cast<Accum<3>*>(acc),
            reinterpret_cast<SpinAccum<Vec<3>>*>(sacc),
            PairLanes<Law, PairLane>(osc0, pm, invKtPair), dt, osc0.meff(),
            r0, invMsum0, invDsum0, pm, roll, maxRatio, nContacts,
            stats_.nPairsVectorised, pairWork_.data()
        );
    }
#endif
    for (std::size_t c = c0; c < np; ++c) pair(c);

    // Walls
    const std::size_t nw = wp_.size();
    for (std::size_t c = 0; c < nw; ++c)
    {
        const int i = wp_[c];
        const Wall<D>& wl = walls_[ww_[c]];
        const double h = dot(x_[i] - wl.p, wl.n);
        const double delta = r_[i] - h;
        const double ddelta = -dot(v_[i], wl.n);
        if (delta < -stepTravel(i, dt))
        {
            wFn_[c] = 0;
            if (Friction) { wDt_[c] = Rot<D>::zero(); wGt_[c] = Rot<D>::zero(); }
            continue;
        }
        const Vec<D> n = -wl.n;
        const Law& osc = wallLaw[spc_[i]];
        const double ao = dot(aPrev_[i], n) + wFn_[c]*invM_[i];
        const typename Law::Result res =
            osc.step(delta, ddelta, osc.meff()*ao);
        if (res.J == 0 && !res.active)
        {
            wFn_[c] = 0;
            if (Friction) { wDt_[c] = Rot<D>::zero(); wGt_[c] = Rot<D>::zero(); }
            continue;
        }
        const double fn = res.J*invDt;
        maxRatio = std::max(maxRatio, 0.5*delta/r_[i]);
        ++nContacts;

        Vec<D> I = (-res.J)*n, M = (-res.P)*n;
        Vec<D> ftVec = Vec<D>::zero();
        if (Friction)
        {
            Tangent& dT = wDt_[c];
            Vec<D> Ft;
            if (exactT)
            {
                // (as a pair's, the wall at rest)
                const double l = r_[i];
                const TangentialOscillator& to =
                    wallTanShared_[spc_[i]*nShare + shareIndex(cnt[i])];
                dT = onPlane(dT, n, true);
                const Spin w0 = Rot<D>::zero();
                const Tangent u0 = tangentSlip(v_[i], n, w_[i], l, w0, 0);
                const Tangent aT =
                    tangentSlip(aPrev_[i], n, wdotPrev_[i], l, w0, 0);
                const Tangent Fe = to.mt()*aT + onPlane(wGt_[c], n, false);
                Tangent Jt, Pt;
                exactTangent
                (
                    to, osc, res, osc.meff()*ao, wm.mu, dT, u0, Fe, Jt, Pt
                );
                Ft = K::vector(-Jt, n);
                I += Ft;
                M += K::vector(-Pt, n);
                sacc_[i].timp += K::torque(l, n, -Jt);
                wGt_[c] = res.active ? invDt*Jt : Rot<D>::zero();
            }
            else
            {
            const double l = r_[i] - std::max(delta, 0.0);
            const double tIn = res.tIn;
            bool slide;
            const TangentCoeffs tc = tangentCoeffs(res, wm, invKtWall);
            const Tangent ft = contactTangent
            (
                tc, wm.mu, dT, n, v_[i], w_[i], l, Rot<D>::zero(), 0, tIn,
                std::abs(tIn == dt ? fn : res.J/tIn), slide
            );
            Ft = tIn*K::vector(ft, n);
            I += Ft;
            M += (0.5*dt)*Ft;
            sacc_[i].timp += tIn*K::torque(l, n, ft);
            if (!slide) sacc_[i].tdamp += tIn*tc.etat*l*l;
            }
            if (wm.muR > 0)
            {
                sacc_[i].timp += rollingImpulse
                (
                    w_[i], n, wm.muR*r_[i]*std::abs(res.J),
                    0.4*r_[i]*r_[i]/invM_[i]
                );
            }
            ftVec = invDt*Ft;
            if (!res.active) dT = Rot<D>::zero();
        }
        acc_[i].imp += I;
        acc_[i].mom += M;
        wFn_[c] = res.active ? fn : 0;

        if (Sample)
        {
            ContactSample<D> s;
            s.a = gid_[i]; s.b = -GlobalId(ww_[c]) - 1;
            s.xa = x_[i]; s.xb = x_[i] + h*n;
            s.fn = -fn*n; s.ft = ftVec;
            sampler_->contact(s);
        }
    }

    stats_.maxOverlapRatio = maxRatio;
    stats_.nContacts = nContacts;
}

// The contact passes step() selects (law, friction, sampling, one species)
#define aeolianDemInstantiateContactsLaw(D, Law)                             \
    template void Engine<D>::computeContacts<Law, true, true, true>();       \
    template void Engine<D>::computeContacts<Law, true, true, false>();      \
    template void Engine<D>::computeContacts<Law, true, false, true>();      \
    template void Engine<D>::computeContacts<Law, true, false, false>();     \
    template void Engine<D>::computeContacts<Law, false, true, true>();      \
    template void Engine<D>::computeContacts<Law, false, true, false>();     \
    template void Engine<D>::computeContacts<Law, false, false, true>();     \
    template void Engine<D>::computeContacts<Law, false, false, false>();
#define aeolianDemInstantiateContacts(D)                                     \
    aeolianDemInstantiateContactsLaw(D, NormalOscillator)                    \
    aeolianDemInstantiateContactsLaw(D, HertzMindlin)
aeolianDemInstantiateContacts(2)
aeolianDemInstantiateContacts(3)
#undef aeolianDemInstantiateContactsLaw
#undef aeolianDemInstantiateContacts

// * * * * * * * * * * * * * * Instantiations  * * * * * * * * * * * * * * * //

// (each file instantiates the members it defines)
template class Engine<2>;
template class Engine<3>;

} // End namespace dem
} // End namespace aeolian

// ************************************************************************* //
