//! `[[aero_torque]]` of a scenario file: the trimmed rotor's aerodynamic shaft torque
//! Q(Omega, psi) (issue 5, `aero::TorqueLoad`) as a load that follows the simulated
//! rotor speed and azimuth.
//!
//! The aerodynamic description is the `[rotor.aero]` block of a model file: the
//! scenario's own model by default, or the file named by `aero`. The table of Q is
//! trimmed once, before the run, at `speed_step` intervals over `speed_range`
//! (ratios of that file's reference speed), holding the thrust and flight speed
//! of (`mu`, `blade_loading`) at 100 %. `ramp` brings the torque in linearly from
//! `start` (so that lag hinges settle), `duration` ends it.

use std::ops::Range;
use std::path::Path;
use std::sync::Arc;

use toml::de::{DeTable, DeValue};

use crate::aero::condition::{SEA_LEVEL_DENSITY, SEA_LEVEL_SPEED_OF_SOUND};
use crate::aero::{ReferenceState, Settings as AeroSettings, TorqueLoad};
use crate::input::aero::load_aero_text;
use crate::input::fields::{number_of, Fields};
use crate::input::LoadError;
use crate::units::Quantity;

use super::Reader;
use crate::simulate::scenario::{BladeLoad, TorqueLaw, TorqueSource};

/// Keys of `[[aero_torque]]`.
const KEYS: &[&str] = &[
    "rotor",
    "aero",
    "node",
    "mu",
    "blade_loading",
    "density",
    "speed_of_sound",
    "speed_range",
    "speed_step",
    "start",
    "duration",
    "ramp",
];

/// Default table range, ratios of the reference speed.
const DEFAULT_RANGE: [f64; 2] = [0.7, 1.15];
/// Default table spacing (the torque is linear in Omega between trims).
const DEFAULT_STEP: f64 = 0.01;

/// Most speeds the torque table is trimmed at: 1000, 22 times the default
/// table (0.7..1.15 in steps of 0.01); a range of 1e9 would have asked for
/// 1e11 and exhausted the memory.
const MAX_TABLE_SPEEDS: usize = 1000;

/// Where a `[[aero_torque]]` acts.
pub(super) enum AeroTarget {
    /// On a node, as a `[[torque]]`.
    Node(TorqueSource),
    /// Spread over the elastic blades of a model rotor, as a `[[blade_load]]`.
    Blades(BladeLoad),
}

impl Reader<'_, '_> {
    /// Read one `[[aero_torque]]`, trimming its torque table.
    pub(super) fn aero_torque(
        &mut self,
        t: &DeTable<'_>,
        span: Range<usize>,
        base: &Path,
        model_path: &Path,
        read_file: &mut dyn FnMut(&Path) -> std::io::Result<String>,
    ) -> Option<AeroTarget> {
        let mut f = Fields::new(t, span.clone(), "[[aero_torque]]");
        let rotor_name = f.string(&mut self.sink, "rotor");
        if rotor_name.is_none() && !f.has("rotor") {
            f.missing(
                &mut self.sink,
                "rotor",
                "add rotor = \"<name of a [[rotor]] with a [rotor.aero] block>\"",
            );
        }
        if let Some((name, _)) = &rotor_name {
            f.set_element(format!("[[aero_torque]] of rotor `{name}`"));
        }
        let element = f.element().to_string();
        let aero_file = f.string(&mut self.sink, "aero");
        let node = if f.has("node") {
            self.node(&mut f, "node").map(Some)
        } else {
            Some(None)
        };
        let mu = f.non_negative(&mut self.sink, "mu", Quantity::Dimensionless);
        let loading = f.positive(&mut self.sink, "blade_loading", Quantity::Dimensionless);
        for (key, help) in [
            ("mu", "add mu = <advance ratio at 100 % speed>, e.g. 0.1"),
            (
                "blade_loading",
                "add blade_loading = <C_T/sigma at 100 % speed>, e.g. 0.08",
            ),
        ] {
            if !f.has(key) {
                f.missing(&mut self.sink, key, help);
            }
        }
        let density = f
            .positive(&mut self.sink, "density", Quantity::Density)
            .map_or(SEA_LEVEL_DENSITY, |x| x.0);
        let speed_of_sound = f
            .positive(&mut self.sink, "speed_of_sound", Quantity::Velocity)
            .map_or(SEA_LEVEL_SPEED_OF_SOUND, |x| x.0);
        let range = self.speed_range(&mut f, &element);
        let step_read = f.positive(&mut self.sink, "speed_step", Quantity::Dimensionless);
        let step = step_read.as_ref().map_or(DEFAULT_STEP, |x| x.0);
        let (start, duration) = self.window(&mut f);
        let ramp = f
            .non_negative(&mut self.sink, "ramp", Quantity::Time)
            .map_or(0.0, |x| x.0);
        f.finish(&mut self.sink, KEYS);
        let (name, name_span) = rotor_name?;
        let (mu, loading, range, node) = (mu?.0, loading?.0, range?, node?);
        let count = ((range[1] - range[0]) / step).round().max(1.0);
        if count > MAX_TABLE_SPEEDS as f64 {
            self.error(
                step_read.map_or(span.clone(), |x| x.1),
                &element,
                format!(
                    "`speed_range` {}..{} in steps of {step} makes {count:.0} trimmed speeds, more than the {MAX_TABLE_SPEEDS} the torque table takes",
                    range[0], range[1]
                ),
                "narrow speed_range to the speeds the run reaches, or give a larger speed_step"
                    .into(),
            );
            return None;
        }
        let count = count as usize;

        let path = match &aero_file {
            Some((file, _)) => base.join(file),
            None => model_path.to_path_buf(),
        };
        let at = aero_file
            .as_ref()
            .map_or(name_span.clone(), |a| a.1.clone());
        let text = match read_file(&path) {
            Ok(text) => text,
            Err(e) => {
                self.error(
                    at,
                    &element,
                    format!("cannot read `{}`: {e}", path.display()),
                    "give aero = \"<model file with [rotor.aero]>\" relative to this scenario"
                        .into(),
                );
                return None;
            }
        };
        let aero = match load_aero_text(&path.to_string_lossy(), text, read_file) {
            Ok(a) => a,
            Err(LoadError::Invalid { diagnostics }) => {
                self.sink.diags.extend(diagnostics);
                return None;
            }
            Err(LoadError::Io { path, source }) => {
                self.error(
                    at,
                    &element,
                    format!("cannot read `{path}`: {source}"),
                    "check the file's path".into(),
                );
                return None;
            }
        };
        let Some(rotor) = aero.rotors.iter().find(|r| r.name == name) else {
            let known: Vec<&str> = aero.rotors.iter().map(|r| r.name.as_str()).collect();
            if known.is_empty() {
                self.error(
                    at,
                    &element,
                    format!("`{}` has no [[rotor]] with a [rotor.aero] block", path.display()),
                    "add [rotor.aero] to the rotor (FORMAT.md), or name a file that has one with aero = \"...\"".into(),
                );
            } else {
                self.unknown(name_span, &element, "aerodynamic rotor", &name, &known);
            }
            return None;
        };
        let state = ReferenceState {
            omega_ref: aero.reference_speed,
            mu_ref: mu,
            blade_loading_ref: loading,
            density,
            speed_of_sound,
        };
        let speeds: Vec<f64> = (0..=count)
            .map(|k| range[0] + (range[1] - range[0]) * k as f64 / count as f64)
            .collect();
        let load = match TorqueLoad::new(&rotor.aero, &state, &speeds, &AeroSettings::default()) {
            Ok(load) => Arc::new(load),
            Err(e) => {
                self.error(
                    span.clone(),
                    &element,
                    format!("the torque table cannot be trimmed over speed ratios {}..{}: {e}", range[0], range[1]),
                    "narrow speed_range to the speeds the run reaches, or lower blade_loading or mu".into(),
                );
                return None;
            }
        };
        let structural = self.model.rotors.iter().position(|r| r.name == name);
        let origin = self.origin(&span);
        let source = |node, scale| TorqueSource {
            node,
            law: TorqueLaw::Aero {
                load: load.clone(),
                scale,
                ramp,
            },
            start,
            duration,
            origin: origin.clone(),
        };
        match (node, structural) {
            (Some(node), _) => Some(AeroTarget::Node(source(node, -1.0))),
            (None, Some(r)) => {
                let rotor = &self.model.rotors[r];
                Some(AeroTarget::Blades(BladeLoad {
                    rotor: r,
                    source: source(rotor.hub, -1.0 / rotor.blades as f64),
                }))
            }
            (None, None) => {
                self.error(
                    span,
                    &element,
                    format!(
                        "model `{}` has no [[rotor]] `{name}` with elastic blades to carry this torque",
                        self.model.name
                    ),
                    "add node = \"<node the rotor's torque acts on>\" (e.g. the rigid blades' node)".into(),
                );
                None
            }
        }
    }

    /// `speed_range = [low, high]`: increasing positive speed ratios.
    fn speed_range(&mut self, f: &mut Fields<'_, '_>, element: &str) -> Option<[f64; 2]> {
        let Some(v) = f.raw("speed_range") else {
            return Some(DEFAULT_RANGE);
        };
        let pair = match v.get_ref() {
            DeValue::Array(items) if items.len() == 2 => {
                match (number_of(items[0].get_ref()), number_of(items[1].get_ref())) {
                    (Some(a), Some(b)) => Some([a, b]),
                    _ => None,
                }
            }
            _ => None,
        };
        match pair {
            Some([a, b]) if a > 0.0 && b > a && b.is_finite() => Some([a, b]),
            _ => {
                self.error(
                    v.span(),
                    element,
                    "`speed_range` must be two increasing positive speed ratios".into(),
                    "write speed_range = [0.75, 1.05] (ratios of the reference speed)".into(),
                );
                None
            }
        }
    }
}
