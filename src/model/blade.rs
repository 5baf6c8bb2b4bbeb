//! The blade data of a rotor as the model file gives it: spanwise sections and hinges
//! (SI). The beams built from them live in [`crate::elements::rotor`].

/// Spanwise blade properties at one radius, as given (SI), linear to the next station.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BladeSection {
    /// Radius from the rotor axis, m.
    pub radius: f64,
    /// Mass per length, kg/m.
    pub mass: f64,
    /// In-plane (lag) bending stiffness, N m^2.
    pub ei_lag: f64,
    /// Out-of-plane (flap) bending stiffness, N m^2.
    pub ei_flap: f64,
    /// Torsional rigidity GJ, N m^2 (`None`: torsion not modelled).
    pub gj: Option<f64>,
    /// Polar mass moment of inertia per length about the elastic axis, kg m.
    pub polar_inertia: Option<f64>,
    /// Flapwise minus lagwise section inertia, kg m: the propeller-moment
    /// coefficient (seed 001 eq. 7); defaults to `polar_inertia` (thin section).
    pub propeller_inertia: Option<f64>,
    /// Built-in twist at this radius, rad, positive nose up; the section's
    /// structural pitch is the rotor's collective pitch plus this.
    pub twist: f64,
    /// Chordwise offset of the mass axis from the elastic axis, m, positive
    /// towards the leading edge; couples torsion with bending (needs the
    /// torsion data `gj` and `polar_inertia`).
    pub mass_offset: f64,
}

/// A hinge of an articulated blade: its radius and restraint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hinge {
    /// Radius of the hinge from the rotor axis (the hinge offset), m.
    pub radius: f64,
    /// Rotational spring across the hinge, N m/rad.
    pub spring: f64,
    /// Viscous damper across the hinge, N m s/rad (time domain only).
    pub damper: f64,
}
