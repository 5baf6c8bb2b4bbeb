//! The blades of one rotor as a branch of the TMM tree at its hub: the lag
//! blade of [`BladeBranch`], or the coupled lag-flap blade of
//! [`CoupledBranch`] when the structural pitch couples them. Both give the
//! per-blade hub dynamic stiffness with its Wittrick-Williams count and the
//! dynamic mass the mode normalisation needs.

use crate::assembly::reduced::HubLink;
use crate::elements::rotating_beam::branch::HubContribution;
use crate::elements::rotating_beam::coupled::{branch::frequency_scale, CoupledBranch};
use crate::elements::rotating_beam::{Bending, BladeBranch};

/// One rotor's blade branch.
pub(crate) enum HubBranch<'a> {
    /// Lag alone (flap does not load the hub).
    Lag(BladeBranch<'a>),
    /// Lag and flap coupled by the pitch.
    Coupled(CoupledBranch<'a>),
}

impl<'a> HubBranch<'a> {
    /// The branch of `hub`'s blades, meshed for their characteristic frequency.
    pub(crate) fn new(hub: &'a HubLink) -> Self {
        match &hub.coupled {
            Some(c) => HubBranch::Coupled(CoupledBranch::new(c, hub.speed, frequency_scale(c))),
            None => HubBranch::Lag(BladeBranch::new(
                &hub.blade,
                Bending::Lag,
                hub.speed,
                hub.blade.frequency_scale(),
            )),
        }
    }

    /// Per-blade hub dynamic stiffness and held-hub count at `omega` (rad/s).
    pub(crate) fn hub_contribution(&mut self, omega: f64) -> HubContribution {
        match self {
            HubBranch::Lag(b) => b.hub_contribution(omega),
            HubBranch::Coupled(b) => b.hub_contribution(omega),
        }
    }

    /// Per-blade dynamic mass -dD/d(omega^2) at `omega`, kg m^2.
    pub(crate) fn hub_dynamic_mass(&mut self, omega: f64) -> f64 {
        match self {
            HubBranch::Lag(b) => b.hub_dynamic_mass(omega),
            HubBranch::Coupled(b) => b.hub_dynamic_mass(omega),
        }
    }
}

/// The characteristic frequency of `hub`'s blades (rad/s): the scale of
/// "small" in the tree's root searches.
pub(crate) fn hub_frequency_scale(hub: &HubLink) -> f64 {
    match &hub.coupled {
        Some(c) => frequency_scale(c),
        None => hub.blade.frequency_scale(),
    }
}
