/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    Engine<D>: construction and set-up (species, walls, reflecting
    planes, the contact laws' oscillators, the time-step check).
    The engine is split by job: demEngineStore.C (the particle store and
    the contact histories), demEngineNeighbours.C (periodic images and
    the neighbour list), demEngineContacts.C (pair and wall contacts),
    demEngineIntegrate.C (the step: update, drag, reflection),
    demEngineGuards.C (run-time guards).

\*---------------------------------------------------------------------------*/

#include "demEngineImpl.H"

namespace aeolian
{
namespace dem
{
// * * * * * * * * * * * * * * * * Constructor  * * * * * * * * * * * * * * //

template<int D>
Engine<D>::Engine
(
    const Settings<D>& s,
    const Material& pair,
    const Material& wall
)
:
    set_(s),
    pairMat_(pair),
    wallMat_(wall)
{
    if (!(s.dt > 0))
    {
        throw std::invalid_argument("DEM time step must be positive");
    }
    if (!(s.skin > 0))
    {
        throw std::invalid_argument("neighbour-list skin must be positive");
    }
    if (pair.law != wall.law)
    {
        throw std::invalid_argument
        (
            "the wall contact law must be the pair contact law"
        );
    }
    if (pair.law == ContactLaw::hertzMindlin)
    {
        for (const Material* m : {&pair, &wall})
        {
            if
            (
                !(m->youngsModulus > 0) || !(m->poissonsRatio > -1)
             || !(m->poissonsRatio < 0.5) || !(m->restitution > 0)
             || !(m->restitution <= 1) || !(m->impactVelocity > 0)
            )
            {
                throw std::invalid_argument
                (
                    "Hertz-Mindlin needs a positive Young's modulus, a"
                    " Poisson's ratio in (-1, 0.5), a restitution in (0, 1]"
                    " and a positive impact velocity"
                );
            }
        }
    }
    for (int k = 0; k < D; ++k)
    {
        if (s.periodic[k] && !(s.hi[k] > s.lo[k]))
        {
            throw std::invalid_argument
            (
                "periodic direction with an empty box (hi <= lo)"
            );
        }
    }
}


// * * * * * * * * * * * * * * * * Set-up  * * * * * * * * * * * * * * * * //

template<int D>
int Engine<D>::addSpecies(double d, double rho, bool fixed)
{
    if (!(d > 0) || !(rho > 0))
    {
        throw std::invalid_argument
        (
            "particle diameter and density must be positive"
        );
    }
    species_.push_back(Species{d, rho, fixed});
    speciesMass_.push_back(species_.back().mass());
    if (fixed) hasFixed_ = true;
    lawsValid_ = false;
    rMax_ = std::max(rMax_, 0.5*d);
    return int(species_.size()) - 1;
}


template<int D>
void Engine<D>::addWall(const Vec<D>& p, const Vec<D>& n, const std::string& nm)
{
    const double m = mag(n);
    if (!(m > 0)) throw std::invalid_argument("wall normal is zero");
    walls_.push_back(Wall<D>{p, (1.0/m)*n, nm});
    needBuild_ = true;
}


template<int D>
void Engine<D>::addReflector
(
    const Vec<D>& p, const Vec<D>& n, const std::string& nm
)
{
    const double m = mag(n);
    if (!(m > 0)) throw std::invalid_argument("reflector normal is zero");
    reflectors_.push_back(Reflector<D>{p, (1.0/m)*n, nm});
    reflectorImpulse_.push_back(Vec<D>::zero());
    reflectorsClear_ = false;
}


template<int D>
void Engine<D>::buildLaws()
{
    const int ns = int(species_.size());
    pairOsc_.assign(ns*ns, NormalOscillator());
    pairInvDsum_.assign(ns*ns, 0.0);
    wallOsc_.assign(ns, NormalOscillator());
    const bool hertz = pairMat_.law == ContactLaw::hertzMindlin;
    pairHertz_.assign(hertz ? ns*ns : 0, HertzMindlin());
    wallHertz_.assign(hertz ? ns : 0, HertzMindlin());
    exactTangential_ =
        set_.exactTangential && !hertz && pairMat_.kt > 0 && wallMat_.kt > 0;
    pairTanShared_.assign
    (
        exactTangential_ ? ns*ns*nShare2 : 0, TangentialOscillator()
    );
    wallTanShared_.assign
    (
        exactTangential_ ? ns*nShare : 0, TangentialOscillator()
    );
    // (the inverse of a class's mass and moment of inertia: 0 if fixed)
    const auto invMI = [&](int s, double& im, double& iI)
    {
        const Species& sp = species_[s];
        im = sp.fixed ? 0 : 1.0/sp.mass();
        iI = sp.fixed ? 0 : 1.0/sp.inertia();
    };
    pairMtOwn_.assign(exactTangential_ ? ns*ns : 0, 0.0);
    for (int i = 0; i < ns; ++i)
    {
        const double mi = species_[i].mass();
        for (int j = 0; j < ns; ++j)
        {
            const double mj = species_[j].mass();
            pairInvDsum_[i*ns + j] = 2.0/(species_[i].d + species_[j].d);
            // (a fixed class: the pair's effective mass is the other's; two
            // fixed classes never meet, the list leaves their pairs out)
            const bool fi = species_[i].fixed, fj = species_[j].fixed;
            const double meff =
                fi ? (fj ? 0.5*mi : mj) : (fj ? mi : mi*mj/(mi + mj));
            if (hertz)
            {
                pairHertz_[i*ns + j] = pairHertz(species_[i], species_[j]);
                continue;
            }
            pairOsc_[i*ns + j] = NormalOscillator
            (
                pairMat_.kn, pairMat_.etan, meff, set_.dt,
                pairMat_.clampNormal
            );
            if (exactTangential_ && pairMat_.kt > 0 && !(fi && fj))
            {
                // 1/m_t = 1/m_a + 1/m_b + r_a^2/I_a + r_b^2/I_b
                double ima, iIa, imb, iIb;
                invMI(i, ima, iIa);
                invMI(j, imb, iIb);
                const double ra = 0.5*species_[i].d, rb = 0.5*species_[j].d;
                pairMtOwn_[i*ns + j] = 1.0/(ima + imb + ra*ra*iIa + rb*rb*iIb);
                for (int na = 1; na <= nShare; ++na)
                {
                    for (int nb = 1; nb <= nShare; ++nb)
                    {
                        pairTanShared_
                        [
                            (i*ns + j)*nShare2 + (na - 1)*nShare + nb - 1
                        ] = TangentialOscillator
                        (
                            pairMat_.kt, pairMat_.etat,
                            1.0
                           /(
                                na*(ima + ra*ra*iIa) + nb*(imb + rb*rb*iIb)
                            ),
                            set_.dt
                        );
                    }
                }
            }
        }
        if (hertz)
        {
            wallHertz_[i] = wallHertz(species_[i]);
            continue;
        }
        wallOsc_[i] = NormalOscillator
        (
            wallMat_.kn, wallMat_.etan, mi, set_.dt, wallMat_.clampNormal
        );
        if (exactTangential_ && wallMat_.kt > 0 && !species_[i].fixed)
        {
            const double r = 0.5*species_[i].d;
            for (int na = 1; na <= nShare; ++na)
            {
                wallTanShared_[i*nShare + na - 1] = TangentialOscillator
                (
                    wallMat_.kt, wallMat_.etat,
                    1.0/(na*(1.0/mi + r*r/species_[i].inertia())), set_.dt
                );
            }
        }
    }
    lawsValid_ = true;
}


template<int D>
HertzMindlin Engine<D>::pairHertz(const Species& a, const Species& b) const
{
    const Material& m = pairMat_;
    const double Y = m.youngsModulus, nu = m.poissonsRatio;
    const double ra = 0.5*a.d, rb = 0.5*b.d;
    const double ma = a.mass(), mb = b.mass();
    // (a fixed partner: the other's mass)
    const double meff =
        a.fixed ? (b.fixed ? 0.5*ma : mb) : (b.fixed ? ma : ma*mb/(ma + mb));
    return HertzMindlin
    (
        HertzMindlin::effectiveYoung(Y, nu, Y, nu),
        HertzMindlin::effectiveShear(Y, nu, Y, nu),
        ra*rb/(ra + rb), meff, m.restitution, set_.dt, m.clampNormal
    );
}


template<int D>
HertzMindlin Engine<D>::wallHertz(const Species& a) const
{
    // The grains' material (the pair law) against the wall's
    const double Y = pairMat_.youngsModulus, nu = pairMat_.poissonsRatio;
    const double Yw = wallMat_.youngsModulus, nw = wallMat_.poissonsRatio;
    return HertzMindlin
    (
        HertzMindlin::effectiveYoung(Y, nu, Yw, nw),
        HertzMindlin::effectiveShear(Y, nu, Yw, nw),
        0.5*a.d, a.mass(), wallMat_.restitution, set_.dt,
        wallMat_.clampNormal
    );
}


template<int D>
void Engine<D>::checkTimeStep() const
{
    if (pairMat_.law == ContactLaw::hertzMindlin)
    {
        checkTimeStepHertz();
        return;
    }

    const double dt = set_.dt;
    const int ns = int(species_.size());
    const double pi = 3.14159265358979323846;

    // Check one contact type: normal resolution, tangential stability
    bool warnedPair = false, warnedWall = false;
    auto check = [&](const Material& m, double meff, double la2I,
        const char* what, bool& warned)
    {
        // Relaxation or contact time of the normal spring-dashpot: an
        // over-damped contact never releases; use its fastest time scale
        const double gam = 0.5*m.etan/meff;
        const double w0 = std::sqrt(m.kn/meff);
        double tc;
        if (w0 > gam) tc = pi/std::sqrt(w0*w0 - gam*gam);
        else tc = pi/(gam + std::sqrt(gam*gam - w0*w0));
        const double steps = tc/dt;

        // Tangential spring-dashpot with the rotational inertia:
        // 1/mt = 1/meff + sum l^2/I
        const double mt = 1.0/(1.0/meff + la2I);
        const double wt = std::sqrt(m.kt/mt);
        const double dampT = m.etat*dt/mt;

        std::ostringstream os;
        if (steps < set_.minStepsPerContact)
        {
            os  << "DEM time step " << dt << " s resolves a " << what
                << " contact (k = " << m.kn << " N/m, eta = " << m.etan
                << " N s/m, effective mass " << meff << " kg, "
                << (w0 > gam ? "contact duration " : "over-damped: fastest"
                    " relaxation time ")
                << tc << " s) in " << steps
                << " steps, fewer than minStepsPerContact = "
                << set_.minStepsPerContact << ". Reduce the DEM time step"
                << " to at most " << tc/set_.minStepsPerContact
                << " s (or raise the number of DEM sub-steps per gas step),"
                << " or lower the stiffness.";
            throw std::invalid_argument(os.str());
        }
        if (m.mu > 0 && (wt*dt > 1.2 || dampT > 1.5))
        {
            os  << "DEM time step " << dt << " s is too large for the "
                << what << " tangential spring-dashpot (kt = " << m.kt
                << " N/m, eta_t = " << m.etat << " N s/m, tangential mass "
                << mt << " kg: w_t dt = " << wt*dt << " (limit 1.2), "
                << "eta_t dt/m_t = " << dampT << " (limit 1.5)). Reduce the"
                << " DEM time step to at most "
                << std::min(1.2/wt, 1.5*mt/std::max(m.etat, 1e-300))
                << " s, or lower kt or eta_t.";
            throw std::invalid_argument(os.str());
        }

        // Within the one-contact limits a packing, where a grain's several
        // contacts are coupled through its spin, is stable only up to
        // about w_t dt 1.05 and eta_t dt/m_t 1.1 (with the spin's own
        // dashpots implicit; measured on a 600-grain bed, testDEM
        // tangentialDampingPacking); beyond, a bed never comes to rest (an
        // agitation bounded only by the Coulomb cap) and the run goes on:
        // a warning, once per contact type
        if (m.mu > 0 && guard_ && !warned && (wt*dt > 1.05 || dampT > 1.1))
        {
            warned = true;
            os  << "the " << what << " tangential spring-dashpot (kt = "
                << m.kt << " N/m, eta_t = " << m.etat << " N s/m, tangential"
                << " mass " << mt << " kg, the spins included) is stiff for"
                << " the DEM step " << dt << " s: w_t dt = " << wt*dt
                << ", eta_t dt/m_t = " << dampT << ". Stable for one contact"
                << " (the limits 1.2 and 1.5), but in a packing, where a"
                << " grain has several contacts, only up to about 1.05 and"
                << " 1.1: a bed then never comes to rest (an agitation"
                << " bounded by the Coulomb cap; contacts open and close"
                << " every few steps). For a bed at rest lower the DEM step"
                << " to " << std::min(1.05/wt, 1.1*mt/std::max(m.etat, 1e-300))
                << " s or less (more DEM sub-steps per gas step), or kt and"
                << " eta_t.";
            guard_->warning(os.str());
        }
    };

    for (int i = 0; i < ns; ++i)
    {
        const Species& si = species_[i];
        const double ri = 0.5*si.d;
        for (int j = i; j < ns; ++j)
        {
            const Species& sj = species_[j];
            const double rj = 0.5*sj.d;
            if (si.fixed && sj.fixed) continue;
            if (si.fixed || sj.fixed)
            {
                // (a moving grain against a fixed one: as against a body
                // of infinite mass)
                const Species& s = si.fixed ? sj : si;
                const double rs = 0.5*s.d;
                check(pairMat_, s.mass(), rs*rs/s.inertia(),
                    "particle-fixed particle", warnedPair);
                continue;
            }
            const double meff = si.mass()*sj.mass()/(si.mass() + sj.mass());
            check(pairMat_, meff, ri*ri/si.inertia() + rj*rj/sj.inertia(),
                "particle-particle", warnedPair);
        }
        if (!walls_.empty() && !si.fixed)
        {
            check
            (
                wallMat_, si.mass(), ri*ri/si.inertia(), "particle-wall",
                warnedWall
            );
        }
    }
}

template<int D>
void Engine<D>::checkTimeStepHertz() const
{
    const double dt = set_.dt;
    const int ns = int(species_.size());
    bool warnedPair = false, warnedWall = false;

    // One contact type: the undamped head-on impact at the impact velocity
    // (the shortest contact the run expects: its duration goes as
    // v^-1/5) resolved in minStepsPerContact steps; the tangential spring
    // at that impact's largest overlap within the explicit update's limits
    auto check = [&](const HertzMindlin& law, const Material& m, double la2I,
        const char* what, bool& warned)
    {
        const double v = m.impactVelocity;
        const double tc = law.contactTime(v);
        const double steps = tc/dt;
        const double dmax = law.maxOverlap(v);
        const double meff = law.meff();
        const double mt = 1.0/(1.0/meff + la2I);
        const double wt = std::sqrt(law.tangentialStiffness(dmax)/mt);
        const double dampT = law.tangentialDamping(dmax)*dt/mt;

        std::ostringstream os;
        if (steps < set_.minStepsPerContact)
        {
            os  << "DEM time step " << dt << " s resolves a " << what
                << " Hertz contact (Young's modulus " << m.youngsModulus
                << " Pa, Poisson's ratio " << m.poissonsRatio
                << ", effective mass " << meff << " kg) at the impact"
                << " velocity " << v << " m/s (contact duration " << tc
                << " s) in " << steps << " steps, fewer than"
                << " minStepsPerContact = " << set_.minStepsPerContact
                << ". Reduce the DEM time step to at most "
                << tc/set_.minStepsPerContact << " s (or raise the number"
                << " of DEM sub-steps per gas step), or lower the Young's"
                << " modulus.";
            throw std::invalid_argument(os.str());
        }
        if (m.mu > 0 && (wt*dt > 1.2 || dampT > 1.5))
        {
            os  << "DEM time step " << dt << " s is too large for the "
                << what << " Mindlin tangential spring at the impact"
                << " velocity " << v << " m/s (largest overlap " << dmax
                << " m: k_t = " << law.tangentialStiffness(dmax)
                << " N/m, tangential mass " << mt << " kg: w_t dt = "
                << wt*dt << " (limit 1.2), eta_t dt/m_t = " << dampT
                << " (limit 1.5)). Reduce the DEM time step to at most "
                << std::min(1.2/wt, 1.5*dt/std::max(dampT, 1e-300)) << " s.";
            throw std::invalid_argument(os.str());
        }
        if (m.mu > 0 && guard_ && !warned && (wt*dt > 1.05 || dampT > 1.1))
        {
            warned = true;
            os  << "the " << what << " Mindlin tangential spring is stiff"
                << " for the DEM step " << dt << " s at the impact velocity "
                << v << " m/s: w_t dt = " << wt*dt << ", eta_t dt/m_t = "
                << dampT << ". Stable for one contact (the limits 1.2 and"
                << " 1.5), but in a packing only up to about 1.05 and 1.1."
                << " For a bed at rest lower the DEM step to "
                << std::min(1.05/wt, 1.1*dt/std::max(dampT, 1e-300))
                << " s or less.";
            guard_->warning(os.str());
        }
    };

    for (int i = 0; i < ns; ++i)
    {
        const Species& si = species_[i];
        for (int j = i; j < ns; ++j)
        {
            const Species& sj = species_[j];
            if (si.fixed && sj.fixed) continue;
            double la2I = 0;
            if (!si.fixed) la2I += 0.25*si.d*si.d/si.inertia();
            if (!sj.fixed) la2I += 0.25*sj.d*sj.d/sj.inertia();
            check(pairHertz(si, sj), pairMat_, la2I,
                si.fixed || sj.fixed
              ? "particle-fixed particle" : "particle-particle",
                warnedPair);
        }
        if (!walls_.empty() && !si.fixed)
        {
            check(wallHertz(si), wallMat_, 0.25*si.d*si.d/si.inertia(),
                "particle-wall", warnedWall);
        }
    }
}

// * * * * * * * * * * * * * * Instantiations  * * * * * * * * * * * * * * * //

// (each file instantiates the members it defines)
template class Engine<2>;
template class Engine<3>;

} // End namespace dem
} // End namespace aeolian

// ************************************************************************* //
