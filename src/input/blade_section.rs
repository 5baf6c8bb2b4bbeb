//! One blade section's keys and the section built from their values: shared by the
//! inline `sections = [...]` of a `[[rotor]]` and by section tables read from CSV.

use crate::model::BladeSection;
use crate::units::Quantity;

/// Keys of one section, with their quantity; `r`, `mass`, `ei_lag`, `ei_flap` are required.
pub(super) const SECTION_KEYS: &[(&str, Quantity)] = &[
    ("r", Quantity::Length),
    ("mass", Quantity::MassPerLength),
    ("ei_lag", Quantity::Rigidity),
    ("ei_flap", Quantity::Rigidity),
    ("gj", Quantity::Rigidity),
    ("polar_inertia", Quantity::InertiaPerLength),
    ("propeller_inertia", Quantity::InertiaPerLength),
    ("twist", Quantity::Angle),
    ("mass_offset", Quantity::Length),
];

/// Number of [`SECTION_KEYS`].
pub(super) const SECTION_KEY_COUNT: usize = 9;

/// A section from values in [`SECTION_KEYS`] order (the four required ones present).
pub(super) fn section_from(v: &[Option<f64>; SECTION_KEY_COUNT]) -> Option<BladeSection> {
    Some(BladeSection {
        radius: v[0]?,
        mass: v[1]?,
        ei_lag: v[2]?,
        ei_flap: v[3]?,
        gj: v[4],
        polar_inertia: v[5],
        propeller_inertia: v[6],
        twist: v[7].unwrap_or(0.0),
        mass_offset: v[8].unwrap_or(0.0),
    })
}
