//! Unit strings, converted to SI once, at the file boundary.
//!
//! A quantity in a model file is either a bare number (SI) or a string
//! `"<number> <unit>"`, e.g. `"257.8 rpm"`, `"2.0e5 N m/rad"`, `"79.3 GPa"`.
//! Units are matched after normalising spacing: `*`, `·` and runs of
//! blanks are read as one multiplication, `²`/`^2`/`2` after a length are
//! powers. Each [`Quantity`] accepts its own list; anything else is an
//! error that lists what would have been accepted.

use std::f64::consts::PI;

/// The physical kind of a model-file value; decides which units it accepts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Rotational speed, rad/s.
    AngularSpeed,
    /// Polar mass moment of inertia, kg m^2.
    Inertia,
    /// Torsional stiffness, N m/rad.
    TorsionalStiffness,
    /// Torsional damping, N m s/rad.
    TorsionalDamping,
    /// Length, m.
    Length,
    /// Shear or Young's modulus, Pa.
    Modulus,
    /// Mass density, kg/m^3.
    Density,
    /// Polar (or torsion) second moment of area, m^4.
    AreaMoment,
    /// Mass, kg.
    Mass,
    /// Angle, rad.
    Angle,
    /// Specific gear-mesh stiffness per unit face width, N/m^2 (= N/(m um) x 1e6).
    MeshStiffnessPerWidth,
    /// Frequency, Hz.
    Frequency,
    /// Mass per unit length (blade sections), kg/m.
    MassPerLength,
    /// Bending or torsional rigidity EI, GJ, N m^2.
    Rigidity,
    /// Mass moment of inertia per unit length (blade sections), kg m^2/m = kg m.
    InertiaPerLength,
    /// A plain number (ratios, counts).
    Dimensionless,
    /// Translational (radial bearing) stiffness, N/m.
    LinearStiffness,
    /// Linear gear-mesh stiffness along the line of action of one mesh, N/m.
    MeshStiffness,
    /// Absolute temperature, K.
    Temperature,
    /// Absolute pressure, Pa.
    Pressure,
    /// Mass flow rate, kg/s.
    MassFlow,
    /// Power, W.
    Power,
    /// Volume, m^3.
    Volume,
    /// Energy per unit mass (heating value), J/kg.
    SpecificEnergy,
    /// Time, s.
    Time,
    /// Torque, N m.
    Torque,
    /// Area, m^2 (airframe flat-plate drag area).
    Area,
    /// First mass moment, kg m (a blade's static moment about its flap hinge).
    FirstMassMoment,
    /// Velocity, m/s (speed of sound).
    Velocity,
    /// Energy, J (a battery's usable capacity).
    Energy,
}

impl Quantity {
    /// SI unit written after a value of this kind in messages.
    pub fn si_unit(self) -> &'static str {
        match self {
            Quantity::AngularSpeed => "rad/s",
            Quantity::Inertia => "kg m^2",
            Quantity::TorsionalStiffness => "N m/rad",
            Quantity::TorsionalDamping => "N m s/rad",
            Quantity::Length => "m",
            Quantity::Modulus => "Pa",
            Quantity::Density => "kg/m^3",
            Quantity::AreaMoment => "m^4",
            Quantity::Mass => "kg",
            Quantity::Angle => "rad",
            Quantity::MeshStiffnessPerWidth => "N/m^2",
            Quantity::Frequency => "Hz",
            Quantity::MassPerLength => "kg/m",
            Quantity::Rigidity => "N m^2",
            Quantity::InertiaPerLength => "kg m",
            Quantity::Dimensionless => "",
            Quantity::LinearStiffness | Quantity::MeshStiffness => "N/m",
            Quantity::Temperature => "K",
            Quantity::Pressure => "Pa",
            Quantity::MassFlow => "kg/s",
            Quantity::Power => "W",
            Quantity::Volume => "m^3",
            Quantity::SpecificEnergy => "J/kg",
            Quantity::Time => "s",
            Quantity::Torque => "N m",
            Quantity::Area => "m^2",
            Quantity::FirstMassMoment => "kg m",
            Quantity::Velocity => "m/s",
            Quantity::Energy => "J",
        }
    }

    /// Accepted unit spellings (normalised form) and their factor to SI.
    fn table(self) -> &'static [(&'static str, f64)] {
        const LBF_FT: f64 = 4.448_221_615_260_5 * 0.3048;
        match self {
            Quantity::AngularSpeed => &[
                ("rad/s", 1.0),
                ("rpm", 2.0 * PI / 60.0),
                ("r/min", 2.0 * PI / 60.0),
                ("rev/min", 2.0 * PI / 60.0),
                ("hz", 2.0 * PI),
                ("rev/s", 2.0 * PI),
                ("deg/s", PI / 180.0),
            ],
            Quantity::Inertia => &[
                ("kg m^2", 1.0),
                ("g cm^2", 1.0e-7),
                ("kg cm^2", 1.0e-4),
                ("kg mm^2", 1.0e-6),
                ("t m^2", 1.0e3),
                ("slug ft^2", 14.593_902_937 * 0.3048 * 0.3048),
                ("lb ft^2", 0.453_592_37 * 0.3048 * 0.3048),
                ("lb in^2", 0.453_592_37 * 0.0254 * 0.0254),
            ],
            Quantity::TorsionalStiffness => &[
                ("n m/rad", 1.0),
                ("knm/rad", 1.0e3),
                ("kn m/rad", 1.0e3),
                ("mn m/rad", 1.0e6),
                ("n m/deg", 180.0 / PI),
                ("ft lbf/rad", LBF_FT),
                ("lbf ft/rad", LBF_FT),
            ],
            Quantity::TorsionalDamping => &[("n m s/rad", 1.0), ("kn m s/rad", 1.0e3)],
            Quantity::Length => &[
                ("m", 1.0),
                ("mm", 1.0e-3),
                ("cm", 1.0e-2),
                ("km", 1.0e3),
                ("in", 0.0254),
                ("ft", 0.3048),
            ],
            Quantity::Modulus => &[
                ("pa", 1.0),
                ("kpa", 1.0e3),
                ("mpa", 1.0e6),
                ("gpa", 1.0e9),
                ("n/m^2", 1.0),
                ("n/mm^2", 1.0e6),
                ("psi", 6_894.757_293_168),
                ("ksi", 6_894_757.293_168),
            ],
            Quantity::Density => &[
                ("kg/m^3", 1.0),
                ("g/cm^3", 1.0e3),
                ("kg/dm^3", 1.0e3),
                ("t/m^3", 1.0e3),
            ],
            Quantity::AreaMoment => &[
                ("m^4", 1.0),
                ("mm^4", 1.0e-12),
                ("cm^4", 1.0e-8),
                ("in^4", 0.0254 * 0.0254 * 0.0254 * 0.0254),
            ],
            Quantity::Mass => &[
                ("kg", 1.0),
                ("g", 1.0e-3),
                ("t", 1.0e3),
                ("lb", 0.453_592_37),
            ],
            Quantity::Angle => &[("rad", 1.0), ("deg", PI / 180.0)],
            Quantity::MeshStiffnessPerWidth => &[
                ("n/m^2", 1.0),
                ("n/(mm um)", 1.0e9),
                ("n/mm/um", 1.0e9),
                ("gpa", 1.0e9),
            ],
            Quantity::Frequency => &[
                ("hz", 1.0),
                ("rad/s", 1.0 / (2.0 * PI)),
                ("rpm", 1.0 / 60.0),
            ],
            Quantity::MassPerLength => &[
                ("kg/m", 1.0),
                ("g/m", 1.0e-3),
                ("g/mm", 1.0),
                ("lb/ft", 0.453_592_37 / 0.3048),
                ("lb/in", 0.453_592_37 / 0.0254),
                ("slug/ft", 14.593_902_937 / 0.3048),
            ],
            Quantity::Rigidity => &[
                ("n m^2", 1.0),
                ("kn m^2", 1.0e3),
                ("mn m^2", 1.0e6),
                ("n mm^2", 1.0e-6),
                ("lbf in^2", 4.448_221_615_260_5 * 0.0254 * 0.0254),
                ("lb in^2", 4.448_221_615_260_5 * 0.0254 * 0.0254),
                ("lbf ft^2", 4.448_221_615_260_5 * 0.3048 * 0.3048),
            ],
            Quantity::InertiaPerLength => &[
                ("kg m", 1.0),
                ("kg m^2/m", 1.0),
                ("slug ft^2/ft", 14.593_902_937 * 0.3048),
                ("lb in^2/in", 0.453_592_37 * 0.0254),
            ],
            Quantity::Dimensionless => &[("", 1.0), ("%", 0.01)],
            Quantity::LinearStiffness | Quantity::MeshStiffness => &[
                ("n/m", 1.0),
                ("kn/m", 1.0e3),
                ("mn/m", 1.0e6),
                ("n/mm", 1.0e3),
                ("kn/mm", 1.0e6),
                ("mn/mm", 1.0e9),
                ("n/um", 1.0e6),
                ("lbf/in", 4.448_221_615_260_5 / 0.0254),
            ],
            // Absolute temperatures only: an offset scale (degC) is refused, not guessed.
            Quantity::Temperature => &[("k", 1.0), ("degr", 5.0 / 9.0), ("r", 5.0 / 9.0)],
            Quantity::Pressure => &[
                ("pa", 1.0),
                ("kpa", 1.0e3),
                ("mpa", 1.0e6),
                ("bar", 1.0e5),
                ("atm", 101_325.0),
                ("psi", 6_894.757_293_168),
            ],
            Quantity::MassFlow => &[
                ("kg/s", 1.0),
                ("kg/h", 1.0 / 3600.0),
                ("lb/s", 0.453_592_37),
                ("lbm/s", 0.453_592_37),
                ("lb/h", 0.453_592_37 / 3600.0),
                ("lbm/h", 0.453_592_37 / 3600.0),
            ],
            Quantity::Power => &[
                ("w", 1.0),
                ("kw", 1.0e3),
                ("mw", 1.0e6),
                ("hp", 745.699_871_582_270_2),
                ("shp", 745.699_871_582_270_2),
            ],
            Quantity::Volume => &[
                ("m^3", 1.0),
                ("l", 1.0e-3),
                ("dm^3", 1.0e-3),
                ("cm^3", 1.0e-6),
                ("in^3", 0.0254 * 0.0254 * 0.0254),
                ("ft^3", 0.3048 * 0.3048 * 0.3048),
            ],
            Quantity::SpecificEnergy => &[
                ("j/kg", 1.0),
                ("kj/kg", 1.0e3),
                ("mj/kg", 1.0e6),
                ("btu/lb", 2_326.0),
            ],
            Quantity::Time => &[
                ("s", 1.0),
                ("ms", 1.0e-3),
                ("us", 1.0e-6),
                ("min", 60.0),
                ("h", 3600.0),
            ],
            Quantity::Torque => &[
                ("n m", 1.0),
                ("kn m", 1.0e3),
                ("knm", 1.0e3),
                ("ft lbf", LBF_FT),
                ("lbf ft", LBF_FT),
                ("in lbf", 4.448_221_615_260_5 * 0.0254),
                ("lbf in", 4.448_221_615_260_5 * 0.0254),
            ],
            Quantity::Area => &[
                ("m^2", 1.0),
                ("cm^2", 1.0e-4),
                ("ft^2", 0.3048 * 0.3048),
                ("in^2", 0.0254 * 0.0254),
            ],
            Quantity::FirstMassMoment => &[
                ("kg m", 1.0),
                ("slug ft", 14.593_902_937 * 0.3048),
                ("lb ft", 0.453_592_37 * 0.3048),
            ],
            Quantity::Velocity => &[
                ("m/s", 1.0),
                ("km/h", 1.0 / 3.6),
                ("ft/s", 0.3048),
                ("kt", 1852.0 / 3600.0),
            ],
            Quantity::Energy => &[
                ("j", 1.0),
                ("kj", 1.0e3),
                ("mj", 1.0e6),
                ("wh", 3600.0),
                ("kwh", 3.6e6),
                ("mwh", 3.6e9),
            ],
        }
    }

    /// Human-readable list of the accepted units, for error messages.
    pub fn accepted(self) -> String {
        let names: Vec<&str> = self
            .table()
            .iter()
            .map(|(u, _)| *u)
            .filter(|u| !u.is_empty())
            .collect();
        names.join(", ")
    }
}

/// Why a unit string could not be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum UnitError {
    /// The text does not start with a number.
    #[error("`{text}` does not start with a number")]
    NotANumber {
        /// The offending text.
        text: String,
    },
    /// The unit is not one this quantity accepts.
    #[error("unit `{unit}` is not a unit of {quantity}; use one of: {accepted}")]
    UnknownUnit {
        /// The unit as written.
        unit: String,
        /// Kind of quantity expected, in words.
        quantity: &'static str,
        /// Accepted spellings.
        accepted: String,
    },
}

/// Words for a quantity kind, used in messages.
pub fn describe(quantity: Quantity) -> &'static str {
    match quantity {
        Quantity::AngularSpeed => "rotational speed",
        Quantity::Inertia => "inertia",
        Quantity::TorsionalStiffness => "torsional stiffness",
        Quantity::TorsionalDamping => "torsional damping",
        Quantity::Length => "length",
        Quantity::Modulus => "modulus",
        Quantity::Density => "density",
        Quantity::AreaMoment => "second moment of area",
        Quantity::Mass => "mass",
        Quantity::Angle => "angle",
        Quantity::MeshStiffnessPerWidth => "specific mesh stiffness",
        Quantity::Frequency => "frequency",
        Quantity::MassPerLength => "mass per length",
        Quantity::Rigidity => "bending or torsional rigidity",
        Quantity::InertiaPerLength => "inertia per length",
        Quantity::Dimensionless => "plain number",
        Quantity::LinearStiffness => "radial stiffness",
        Quantity::MeshStiffness => "mesh stiffness",
        Quantity::Temperature => "absolute temperature",
        Quantity::Pressure => "absolute pressure",
        Quantity::MassFlow => "mass flow",
        Quantity::Power => "power",
        Quantity::Volume => "volume",
        Quantity::SpecificEnergy => "specific energy",
        Quantity::Time => "time",
        Quantity::Torque => "torque",
        Quantity::Area => "area",
        Quantity::FirstMassMoment => "first mass moment",
        Quantity::Velocity => "velocity",
        Quantity::Energy => "energy",
    }
}

/// Normalise a unit: lower case, `*`/`·`/`.` between letters become a blank,
/// `²`/`³`/`⁴` become `^2`.., a digit right after a letter becomes a power,
/// blanks around `/` are dropped, runs of blanks collapse.
fn normalise(unit: &str) -> String {
    let mut s = String::with_capacity(unit.len() + 4);
    let mut prev: Option<char> = None;
    for c in unit.trim().chars() {
        let c = match c {
            '*' | '·' | '⋅' => ' ',
            '²' => '2',
            '³' => '3',
            '⁴' => '4',
            'µ' | 'μ' => 'u',
            _ => c,
        };
        if c.is_ascii_digit() && prev.is_some_and(|p| p.is_ascii_alphabetic()) {
            s.push('^');
        }
        s.push(c.to_ascii_lowercase());
        prev = Some(c);
    }
    let s = s.replace(" /", "/").replace("/ ", "/");
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Split `"<number> <unit>"` into its number and unit text.
fn split_number(text: &str) -> Option<(f64, &str)> {
    let t = text.trim();
    let end = t
        .char_indices()
        .find(|&(i, c)| {
            !(c.is_ascii_digit()
                || c == '.'
                || c == '_'
                || c == '+'
                || c == '-'
                || ((c == 'e' || c == 'E')
                    && t[i + 1..]
                        .chars()
                        .next()
                        .is_some_and(|n| n.is_ascii_digit() || n == '-' || n == '+')))
        })
        .map_or(t.len(), |(i, _)| i);
    let number: String = t[..end].chars().filter(|&c| c != '_').collect();
    number.parse::<f64>().ok().map(|v| (v, &t[end..]))
}

/// Convert a value written as text (e.g. `"257.8 rpm"`) to SI.
pub fn parse_quantity(text: &str, quantity: Quantity) -> Result<f64, UnitError> {
    let (value, unit) = split_number(text).ok_or_else(|| UnitError::NotANumber {
        text: text.to_string(),
    })?;
    let key = normalise(unit);
    let key_spaced = key.replace("nm", "n m");
    quantity
        .table()
        .iter()
        .find(|(u, _)| {
            let u_norm = normalise(u);
            u_norm == key || u_norm == key_spaced
        })
        .map(|(_, f)| value * f)
        .ok_or_else(|| UnitError::UnknownUnit {
            unit: unit.trim().to_string(),
            quantity: describe(quantity),
            accepted: quantity.accepted(),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_from_the_issue_contract() {
        // 257.8 rpm = 257.8 * 2 pi / 60 rad/s (definition of the minute and the revolution).
        let rpm = parse_quantity("257.8 rpm", Quantity::AngularSpeed).unwrap();
        assert!((rpm - 257.8 * 2.0 * PI / 60.0).abs() < 1e-12);
        assert_eq!(
            parse_quantity("27 rad/s", Quantity::AngularSpeed).unwrap(),
            27.0
        );
        let hz = parse_quantity("4.3 Hz", Quantity::AngularSpeed).unwrap();
        assert!((hz - 4.3 * 2.0 * PI).abs() < 1e-12);
    }

    #[test]
    fn spellings_of_one_unit_agree() {
        for s in [
            "2e5 N m/rad",
            "2e5 Nm/rad",
            "2e5 N*m/rad",
            "2e5 N·m / rad",
            "200 kN m/rad",
        ] {
            let v = parse_quantity(s, Quantity::TorsionalStiffness).unwrap();
            assert!((v - 2.0e5).abs() < 1e-6, "{s} -> {v}");
        }
        for s in ["500 kg m^2", "500 kg m2", "500 kg·m²", "500 kg*m^2"] {
            assert_eq!(parse_quantity(s, Quantity::Inertia).unwrap(), 500.0, "{s}");
        }
        assert!((parse_quantity("79.3 GPa", Quantity::Modulus).unwrap() - 79.3e9).abs() < 1.0);
        assert!((parse_quantity("12.5 ft", Quantity::Length).unwrap() - 3.81).abs() < 1e-12);
        // Mesh stiffness: 1.5 MN/mm = 1.5e6 N / 1e-3 m; N/um = 1e6 N/m (definitions).
        for s in [
            "1.5e9 N/m",
            "1.5 MN/mm",
            "1500 N/um",
            "1.5e6 kN/m",
            "1500 kN/mm",
        ] {
            let v = parse_quantity(s, Quantity::MeshStiffness).unwrap();
            assert!((v - 1.5e9).abs() < 1e-3, "{s} -> {v}");
        }
    }

    #[test]
    fn energies() {
        // 1 Wh = 3600 J (a watt for an hour, by definition); 5 kWh = 1.8e7 J.
        assert_eq!(parse_quantity("5 kWh", Quantity::Energy).unwrap(), 1.8e7);
        assert_eq!(parse_quantity("250 Wh", Quantity::Energy).unwrap(), 9.0e5);
        assert_eq!(parse_quantity("18 MJ", Quantity::Energy).unwrap(), 1.8e7);
        assert!(parse_quantity("5 kW", Quantity::Energy).is_err());
    }

    #[test]
    fn times_and_torques() {
        // 1 ms = 1e-3 s; 1 ft lbf = 0.3048 m x 4.4482216152605 N (exact definitions).
        assert_eq!(parse_quantity("2.5 ms", Quantity::Time).unwrap(), 2.5e-3);
        let t = parse_quantity("10 ft lbf", Quantity::Torque).unwrap();
        assert!((t - 13.558_179_483_314_004).abs() < 1e-12);
        assert_eq!(parse_quantity("3 kN m", Quantity::Torque).unwrap(), 3.0e3);
    }

    #[test]
    fn wrong_kind_of_unit_is_refused_with_the_accepted_list() {
        let e = parse_quantity("3 m", Quantity::Inertia).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("kg m^2"), "{msg}");
        assert!(matches!(
            parse_quantity("fast", Quantity::AngularSpeed),
            Err(UnitError::NotANumber { .. })
        ));
    }
}
