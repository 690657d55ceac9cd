/*---------------------------------------------------------------------------*\
    aeolianDPMFoam: CFD-DEM of wind-blown sand
    Copyright (C) 2026 aeolianDPMFoam developers
    License: GPL-3.0-or-later (see LICENSE). This file is part of
    aeolianDPMFoam; it does not depend on OpenFOAM.

Description
    Engine<D>: run-time guards (overlaps, non-finite states) and their
    reports.

\*---------------------------------------------------------------------------*/

#include "demEngineImpl.H"

namespace aeolian
{
namespace dem
{
// * * * * * * * * * * * * * * * Run-time guards * * * * * * * * * * * * * * //

template<int D>
void Engine<D>::guardError(const std::string& msg) const
{
    if (guard_) guard_->error(msg);
    throw std::runtime_error(msg);
}


template<int D>
std::string Engine<D>::describeMaxOverlap() const
{
    auto put = [](std::ostringstream& os, const Vec<D>& x)
    {
        os << '(';
        for (int k = 0; k < D; ++k) os << (k ? " " : "") << x[k];
        os << ')';
    };
    double best = -1;
    std::ostringstream os;
    for (std::size_t c = 0; c < pa_.size(); ++c)
    {
        const int a = pa_[c], b = pb_[c];
        const double rs = r_[a] + r_[b];
        const double ratio = (rs - mag(x_[b] - x_[a]))/rs;
        if (ratio > best)
        {
            best = ratio;
            os.str("");
            os  << "particles " << gid_[a] << " at ";
            put(os, x_[a]);
            os  << " and " << gid_[b] << " at ";
            put(os, x_[b]);
            os  << " overlap by " << ratio << " of their mean diameter";
        }
    }
    for (std::size_t c = 0; c < wp_.size(); ++c)
    {
        const int i = wp_[c];
        const Wall<D>& wl = walls_[ww_[c]];
        const double ratio = 0.5*(r_[i] - dot(x_[i] - wl.p, wl.n))/r_[i];
        if (ratio > best)
        {
            best = ratio;
            os.str("");
            os  << "particle " << gid_[i] << " at ";
            put(os, x_[i]);
            os  << " overlaps wall '" << wl.name << "' by " << ratio
                << " of its diameter";
        }
    }
    return best < 0 ? std::string("no contact found") : os.str();
}


template<int D>
void Engine<D>::checkOverlap()
{
    const double r = stats_.maxOverlapRatio;
    if (!(r > set_.overlapWarn)) return;
    ++stats_.nOverlapWarnings;
    std::ostringstream os;
    if (r > set_.overlapAbort)
    {
        os  << "maximum overlap/d " << r << " exceeds overlapAbort = "
            << set_.overlapAbort << " at DEM step " << stats_.nSteps << ": "
            << describeMaxOverlap() << ". Likely causes: contacts too soft"
            << " for the impact speeds (raise the stiffness and lower the"
            << " DEM time step), grains overlapping in the initial state, or"
            << " a run that has become unstable.";
        guardError(os.str());
    }
    if (guard_ && r > std::max(set_.overlapWarn, 1.2*overlapReported_))
    {
        overlapReported_ = r;
        os  << "maximum overlap/d " << r << " exceeds overlapWarn = "
            << set_.overlapWarn << " at DEM step " << stats_.nSteps << ": "
            << describeMaxOverlap() << " (reported again only if it grows"
            << " by 20 %; the run stops above overlapAbort = "
            << set_.overlapAbort << ").";
        guard_->warning(os.str());
    }
}


template<int D>
void Engine<D>::checkFinite() const
{
    // (called when the update's sum of u - u was not zero: some position,
    // velocity or spin is infinite or NaN)
    for (int i = 0; i < nLocal_; ++i)
    {
        bool ok = std::isfinite(Kinematics<D>::magT(w_[i]));
        for (int k = 0; k < D; ++k)
        {
            ok = ok && std::isfinite(x_[i][k]) && std::isfinite(v_[i][k]);
        }
        if (!ok)
        {
            std::ostringstream os;
            os  << "particle " << gid_[i] << " has a non-finite state at DEM"
                << " step " << stats_.nSteps << ": position (";
            for (int k = 0; k < D; ++k) os << (k ? " " : "") << x_[i][k];
            os  << "), velocity (";
            for (int k = 0; k < D; ++k) os << (k ? " " : "") << v_[i][k];
            os  << "). Likely causes: a non-finite gas velocity or fluid"
                << " fraction handed to the particle, or an unstable"
                << " contact (check the stiffness and the DEM time step).";
            guardError(os.str());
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
