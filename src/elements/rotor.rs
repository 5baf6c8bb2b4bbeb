//! A rotor's blade turned into the beams the solvers read: the lag and flap
//! bending blades of [`super::rotating_beam`], the rigid inboard part of an
//! articulated blade, and the torsion beam with its propeller moment.
//!
//! An articulated blade is elastic outboard of its hinge; between `root` and
//! the hinge it turns rigidly with the hub, so that part adds
//! int m r^2 dr to the hub (per blade). Torsion starts where lag bending does.

use thiserror::Error;

use super::rotating_beam::coupled::{
    rotor_frame_tensor, BladeTorsion, CoupledBlade, CoupledBladeError, TorsionSection,
};
use super::rotating_beam::{Blade, BladeError, Root, Station};
use crate::model::blade::{BladeSection, Hinge};

/// Sections from radius `start` to the tip (interpolated at `start`).
fn sections_from(s: &[BladeSection], start: f64) -> Vec<BladeSection> {
    let mut out = vec![section_at(s, start)];
    out.extend(s.iter().filter(|x| x.radius > start).copied());
    out
}

/// Linear interpolation of every property of the section table at `r`
/// (clamped to the table's ends).
pub fn section_at(s: &[BladeSection], r: f64) -> BladeSection {
    let k = s
        .windows(2)
        .position(|w| r <= w[1].radius)
        .unwrap_or(s.len() - 2);
    let (a, b) = (s[k], s[k + 1]);
    let t = ((r - a.radius) / (b.radius - a.radius)).clamp(0.0, 1.0);
    let mix = |x: f64, y: f64| x + t * (y - x);
    let opt = |x: Option<f64>, y: Option<f64>| Some(mix(x?, y?));
    BladeSection {
        radius: r,
        mass: mix(a.mass, b.mass),
        ei_lag: mix(a.ei_lag, b.ei_lag),
        ei_flap: mix(a.ei_flap, b.ei_flap),
        gj: opt(a.gj, b.gj),
        polar_inertia: opt(a.polar_inertia, b.polar_inertia),
        propeller_inertia: opt(a.propeller_inertia, b.propeller_inertia),
        twist: mix(a.twist, b.twist),
        mass_offset: mix(a.mass_offset, b.mass_offset),
    }
}

/// Where and how a blade is attached: the parts of a rotor description
/// that decide its beams.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attachment {
    /// Radius where the blade leaves the hub, m.
    pub root: f64,
    /// Lag hinge (`None`: hingeless in lag).
    pub lag_hinge: Option<Hinge>,
    /// Flap hinge (`None`: hingeless in flap).
    pub flap_hinge: Option<Hinge>,
    /// Pitch-link torsional spring, N m/rad (`None`: clamped in torsion).
    pub pitch_link_stiffness: Option<f64>,
    /// Collective pitch, rad.
    pub pitch: f64,
    /// Precone, rad (positive up; 0 for none): see `coupled::precone`.
    pub precone: f64,
}

/// The beams of one blade, built once when the model is validated.
#[derive(Clone, Debug, PartialEq)]
pub struct RotorBeams {
    /// In-plane bending, clamped at the root or hinged at the lag hinge.
    pub lag: Blade,
    /// Out-of-plane bending.
    pub flap: Blade,
    /// Lag and flap as one coupled bending problem, when the structural
    /// pitch turns the principal axes of sections with EI_lag != EI_flap out
    /// of the rotor plane (`lag` and `flap` then describe the same blade
    /// with the pitch left out); it carries the torsion too when a mass-axis
    /// offset couples torsion with bending (`torsion` is then that torsion
    /// as a separate beam, for the uses that take it alone).
    pub coupled: Option<CoupledBlade>,
    /// Torsion, when the sections carry GJ and polar inertia.
    pub torsion: Option<TorsionBeam>,
    /// Inertia about the rotor axis of the rigid part inboard of the lag
    /// hinge, kg m^2 per blade (0 for a hingeless blade).
    pub inboard_inertia: f64,
}

/// A blade whose beams cannot be built.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum RotorBeamsError {
    /// Invalid stations or hinge data.
    #[error(transparent)]
    Blade(#[from] BladeError),
    /// A pitched blade whose lag and flap beams cannot be coupled.
    #[error(transparent)]
    Coupled(#[from] CoupledBladeError),
    /// Precone on a blade whose lag and flap (or torsion) are coupled by
    /// pitch, twist or a mass-axis offset: the analyses take precone on
    /// blades whose lag and flap are coupled only by the Coriolis terms.
    #[error("precone together with pitch or twist (on sections with EI_lag != EI_flap) or a mass-axis offset is not taken: the modes of such a blade have lag and flap neither in phase nor in quadrature, which the analyses do not represent; give the precone, or the pitch, twist and offset, not both (the library's `coupled::precone` solves the frequencies of both together)")]
    PreconeWithCoupling,
    /// Precone on a blade with torsion data.
    #[error("precone on a blade with torsion data (gj, polar_inertia) is not taken: the coned blade's torsion-bending terms are not derived; give the precone or the torsion data, not both")]
    PreconeWithTorsion,
}

impl RotorBeams {
    /// Beams of a blade with `sections` (root to tip) attached as `at`.
    pub fn new(sections: &[BladeSection], at: Attachment) -> Result<Self, RotorBeamsError> {
        let lag_start = at.lag_hinge.map_or(at.root, |h| h.radius.max(at.root));
        let flap_start = at.flap_hinge.map_or(at.root, |h| h.radius.max(at.root));
        let bending = |start: f64, hinge: Option<Hinge>, ei: fn(&BladeSection) -> f64| {
            let stations: Vec<Station> = sections_from(sections, start)
                .iter()
                .map(|s| Station {
                    radius: s.radius,
                    mass: s.mass,
                    stiffness: ei(s),
                })
                .collect();
            let root = hinge.map_or(Root::Clamped, |h| Root::Hinged { spring: h.spring });
            Blade::new(&stations, root)
        };
        let lag = bending(lag_start, at.lag_hinge, |s| s.ei_lag)?;
        let flap = bending(flap_start, at.flap_hinge, |s| s.ei_flap)?;
        let mut coupled = coupled_blade(sections, at, &lag, &flap)?;
        let torsion = torsion_beam(sections, lag_start, at);
        if at.precone != 0.0 {
            if coupled.is_some() {
                return Err(RotorBeamsError::PreconeWithCoupling);
            }
            if torsion.is_some() {
                return Err(RotorBeamsError::PreconeWithTorsion);
            }
            coupled = Some(unpitched(&lag, &flap)?.with_precone(at.precone)?);
        }
        Ok(RotorBeams {
            lag,
            flap,
            coupled,
            torsion,
            inboard_inertia: inboard_inertia(sections, lag_start),
        })
    }

    /// The blade as one coupled lag-flap blade with its axis turned out of
    /// the rotor plane by `precone` (rad; `coupled::precone`): the coupled
    /// blade where pitch or an offset couples it, else lag and flap on the
    /// same stations without pitch. Fails where the two beams do not share
    /// their stations (different hinge offsets) or torsion is coupled.
    pub fn coned(&self, precone: f64) -> Result<CoupledBlade, CoupledBladeError> {
        let blade = match &self.coupled {
            Some(b) => b.clone(),
            None => unpitched(&self.lag, &self.flap)?,
        };
        blade.with_precone(precone)
    }

    /// The precone of the blade, rad (0 for none).
    pub fn precone(&self) -> f64 {
        self.coupled.as_ref().map_or(0.0, CoupledBlade::precone)
    }
}

/// Lag and flap on the same stations as one coupled blade without pitch.
fn unpitched(lag: &Blade, flap: &Blade) -> Result<CoupledBlade, CoupledBladeError> {
    let pitch = vec![[0.0; 2]; lag.intervals().len()];
    CoupledBlade::new(lag.clone(), flap.clone(), pitch)
}

/// The coupled bending blade, if the structural pitch (collective plus twist)
/// couples lag and flap anywhere on the elastic span.
fn coupled_blade(
    sections: &[BladeSection],
    at: Attachment,
    lag: &Blade,
    flap: &Blade,
) -> Result<Option<CoupledBlade>, CoupledBladeError> {
    let start = lag.root_radius().min(flap.root_radius());
    let stations = sections_from(sections, start);
    let couples = stations
        .iter()
        .any(|s| rotor_frame_tensor(s.ei_lag, s.ei_flap, at.pitch + s.twist)[0][1] != 0.0);
    let offset = stations.iter().any(|s| s.mass_offset != 0.0);
    if !couples && !offset {
        return Ok(None);
    }
    // One (start, end) pair per interval of non-zero length, as `Blade::new` keeps them.
    let intervals = || stations.windows(2).filter(|w| w[1].radius > w[0].radius);
    let pitch = intervals()
        .map(|w| [at.pitch + w[0].twist, at.pitch + w[1].twist])
        .collect();
    let blade = CoupledBlade::new(lag.clone(), flap.clone(), pitch)?;
    if !offset {
        return Ok(Some(blade));
    }
    // The input layer requires torsion data wherever an offset is given.
    let section = |s: &BladeSection| -> Option<TorsionSection> {
        let polar = s.polar_inertia?;
        Some(TorsionSection {
            rigidity: s.gj?,
            polar,
            propeller: s.propeller_inertia.unwrap_or(polar),
            mass_offset: s.mass_offset,
        })
    };
    let sections = intervals()
        .map(|w| Some([section(&w[0])?, section(&w[1])?]))
        .collect::<Option<Vec<_>>>()
        .ok_or(CoupledBladeError::BadTorsion {
            index: 0,
            intervals: lag.intervals().len(),
        })?;
    blade
        .with_torsion(BladeTorsion {
            sections,
            root_spring: at.pitch_link_stiffness,
        })
        .map(Some)
}

/// Inertia about the rotor axis of the blade inboard of `end`, kg m^2:
/// exact for linear mass (Simpson on a cubic integrand).
fn inboard_inertia(sections: &[BladeSection], end: f64) -> f64 {
    let mut points: Vec<BladeSection> = sections
        .iter()
        .filter(|s| s.radius < end)
        .copied()
        .collect();
    if points.is_empty() {
        return 0.0;
    }
    points.push(section_at(sections, end));
    points
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let mid = 0.5 * (a.radius + b.radius);
            let mm = 0.5 * (a.mass + b.mass);
            let f = |m: f64, r: f64| m * r * r;
            (b.radius - a.radius) / 6.0
                * (f(a.mass, a.radius) + 4.0 * f(mm, mid) + f(b.mass, b.radius))
        })
        .sum()
}

/// One blade in torsion: stations with GJ, polar inertia and the
/// propeller-moment coefficient, the root restraint and the pitch angle.
#[derive(Clone, Debug, PartialEq)]
pub struct TorsionBeam {
    /// Radii, m (increasing; from the torsion root to the tip).
    pub radius: Vec<f64>,
    /// GJ at each station, N m^2.
    pub rigidity: Vec<f64>,
    /// Polar mass moment per length, kg m.
    pub inertia: Vec<f64>,
    /// Flapwise minus lagwise section inertia per length, kg m.
    pub propeller: Vec<f64>,
    /// Pitch-link spring at the root, N m/rad (`None`: clamped).
    pub root_spring: Option<f64>,
    /// Structural pitch at each station, rad: the collective pitch plus the
    /// built-in twist.
    pub pitch: Vec<f64>,
}

impl TorsionBeam {
    /// The torsion analogue of the bending rotation parameter,
    /// Omega L sqrt(I_p,max / GJ_min) at rotor speed `omega_rot` (rad/s):
    /// the torsion wave number at the rotor frequency times the length,
    /// which sets how finely the torsion must be meshed (about 0.5 on the
    /// Bo105 and UH-60A blades).
    pub fn rotation_parameter(&self, omega_rot: f64) -> f64 {
        let inertia = self.inertia.iter().copied().fold(0.0, f64::max);
        let rigidity = self.rigidity.iter().copied().fold(f64::INFINITY, f64::min);
        let length = self.radius.last().unwrap_or(&0.0) - self.radius.first().unwrap_or(&0.0);
        omega_rot.abs() * length * (inertia / rigidity).sqrt()
    }
}

/// The torsion beam from `start` outwards, if the sections carry torsion data.
fn torsion_beam(sections: &[BladeSection], start: f64, at: Attachment) -> Option<TorsionBeam> {
    let list = sections_from(sections, start);
    let mut beam = TorsionBeam {
        radius: Vec::new(),
        rigidity: Vec::new(),
        inertia: Vec::new(),
        propeller: Vec::new(),
        root_spring: at.pitch_link_stiffness,
        pitch: Vec::new(),
    };
    for s in &list {
        beam.radius.push(s.radius);
        beam.rigidity.push(s.gj?);
        let ip = s.polar_inertia?;
        beam.inertia.push(ip);
        beam.propeller.push(s.propeller_inertia.unwrap_or(ip));
        beam.pitch.push(at.pitch + s.twist);
    }
    Some(beam)
}

/// Tridiagonal matrices of a torsion beam with `elements` linear elements:
/// (K diagonal, K off-diagonal, M diagonal, M off-diagonal) over the free
/// node rotations (the root node removed when clamped).
///
/// Energies per length: GJ theta'^2 / 2 + Omega^2 cos(2 pitch) c theta^2 / 2
/// (the linearised propeller moment of seed 001 eq. 7, c = J_flap - J_lag,
/// at the local structural pitch) and I_p theta_t^2 / 2. Properties are
/// linear along each element: the element integrals below are exact for
/// linear GJ, c and I_p and a constant pitch; a twist makes cos(2 pitch)
/// vary, which two-point Gauss integrates to O(h^4), below the O(h^2) of
/// the linear elements that the Richardson step removes.
pub fn torsion_matrices(
    beam: &TorsionBeam,
    omega_rot: f64,
    elements: usize,
) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let (r0, r1) = (beam.radius[0], beam.radius[beam.radius.len() - 1]);
    let n = elements.max(1);
    let nodes: Vec<f64> = (0..=n)
        .map(|i| r0 + (r1 - r0) * i as f64 / n as f64)
        .collect();
    let value = |table: &[f64], r: f64| -> f64 {
        let k = beam
            .radius
            .windows(2)
            .position(|w| r <= w[1])
            .unwrap_or(beam.radius.len() - 2);
        let (a, b) = (beam.radius[k], beam.radius[k + 1]);
        let t = if b > a {
            ((r - a) / (b - a)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        table[k] + t * (table[k + 1] - table[k])
    };
    let w2 = omega_rot * omega_rot;
    let mut kd = vec![0.0; n + 1];
    let mut ko = vec![0.0; n];
    let mut md = vec![0.0; n + 1];
    let mut mo = vec![0.0; n];
    for e in 0..n {
        let (a, b) = (nodes[e], nodes[e + 1]);
        let h = b - a;
        // Two-point Gauss is exact for the (linear x linear) products here
        // only when each element lies in one station interval; split the
        // element at interior stations for exactness.
        let mut cuts = vec![a];
        cuts.extend(beam.radius.iter().copied().filter(|&r| r > a && r < b));
        cuts.push(b);
        for w in cuts.windows(2) {
            let (p, q) = (w[0], w[1]);
            let g = 0.5 / 3f64.sqrt();
            for x in [0.5 - g, 0.5 + g] {
                let r = p + x * (q - p);
                let wgt = 0.5 * (q - p);
                let s = (r - a) / h;
                let (n0, n1) = (1.0 - s, s);
                let gj = value(&beam.rigidity, r);
                let ip = value(&beam.inertia, r);
                let c = w2 * (2.0 * value(&beam.pitch, r)).cos() * value(&beam.propeller, r);
                let kin = wgt * gj / (h * h);
                kd[e] += kin + wgt * c * n0 * n0;
                kd[e + 1] += kin + wgt * c * n1 * n1;
                ko[e] += -kin + wgt * c * n0 * n1;
                md[e] += wgt * ip * n0 * n0;
                md[e + 1] += wgt * ip * n1 * n1;
                mo[e] += wgt * ip * n0 * n1;
            }
        }
    }
    match beam.root_spring {
        Some(k) => kd[0] += k,
        None => {
            kd.remove(0);
            md.remove(0);
            ko.remove(0);
            mo.remove(0);
        }
    }
    (kd, ko, md, mo)
}
