//! Speeds, torques and power flow of a two-degree-of-freedom variable-ratio
//! transmission (compound split plus fixed stages) at an operating point.
//!
//! At output speed `rho` (ratio of nominal) with the input held at its speed,
//! every shaft speed is `w = N [w_in, rho w_out_nom]`. The external torques
//! (input `T_in`, output load `T_out = -P_out / w_out`, the two machine
//! torques on their shafts) satisfy the virtual-power equilibrium
//! `N^T T = 0` (two equations) and the DC-link balance
//! `sum_i P_e,i(T_i w_i) = P_battery` (one equation): three linear equations
//! for `T_in`, `T_A`, `T_B` once the motoring/generating sign of each
//! machine is known (found by iteration from the lossless solution).
//! Gear meshes are lossless; losses are the machines' efficiencies.

use super::error::TransmissionError;
use super::machine::Machine;
use super::network::{ConstraintSource, Network};
use crate::linalg::dense;
use crate::linalg::matrix::Matrix;
use crate::text::sig;

/// A variable-ratio transmission: network, input and output, machines,
/// load and limits.
#[derive(Clone, Debug)]
pub struct Transmission {
    /// Element name.
    pub name: String,
    /// The gear network.
    pub network: Network,
    /// Input shaft (held at constant speed).
    pub input: usize,
    /// Output shaft.
    pub output: usize,
    /// Input speed, rad/s.
    pub input_speed: f64,
    /// Output speed at 100 %, rad/s.
    pub nominal_output_speed: f64,
    /// Output power (full load, the same at every speed), W.
    pub output_power: f64,
    /// Design range of the output speed, ratios of nominal.
    pub speed_range: [f64; 2],
    /// Speed limit per shaft, rad/s (`None`: unlimited).
    pub shaft_limits: Vec<Option<f64>>,
    /// The two variator machines.
    pub machines: Vec<Machine>,
    /// Machine shafts (indices into the network's shafts).
    pub machine_shafts: Vec<usize>,
    /// Power the battery delivers to the DC link, W (0: none).
    pub battery_power: f64,
    /// Kinematic matrix `w = N [w_in, w_out]`.
    pub kinematic: Vec<Vec<f64>>,
}

/// Speed, external torque and power of one shaft.
#[derive(Clone, Debug, PartialEq)]
pub struct ShaftState {
    /// Shaft name.
    pub name: String,
    /// Speed, rad/s.
    pub speed: f64,
    /// External torque applied to the shaft (input, load, machine), N m.
    pub torque: f64,
    /// External power into the network, `torque x speed`, W.
    pub power: f64,
    /// Speed limit, rad/s.
    pub limit: Option<f64>,
}

/// Torque and power that one shaft gives to one element.
#[derive(Clone, Debug, PartialEq)]
pub struct MemberState {
    /// Element (planetary or coupling) name.
    pub element: String,
    /// `sun`, `carrier`, `ring`, `first`, `second`.
    pub role: &'static str,
    /// Shaft name.
    pub shaft: String,
    /// Speed, rad/s.
    pub speed: f64,
    /// Torque the shaft applies to the element, N m.
    pub torque: f64,
    /// Power into the element through this member, W.
    pub power: f64,
}

/// One machine at the operating point.
#[derive(Clone, Debug, PartialEq)]
pub struct MachineState {
    /// Machine name.
    pub name: String,
    /// Machine speed, rad/s.
    pub speed: f64,
    /// Machine torque, N m.
    pub torque: f64,
    /// Mechanical power delivered to the shaft, W (negative: generating).
    pub mechanical_power: f64,
    /// Electric power drawn from the DC link, W.
    pub electric_power: f64,
}

/// The whole operating point.
#[derive(Clone, Debug, PartialEq)]
pub struct OperatingPoint {
    /// Output speed, ratio of nominal.
    pub output_ratio: f64,
    /// Every network shaft.
    pub shafts: Vec<ShaftState>,
    /// Every element member.
    pub members: Vec<MemberState>,
    /// The machines.
    pub machines: Vec<MachineState>,
    /// Input power, W.
    pub input_power: f64,
    /// Output power, W.
    pub output_power: f64,
    /// Power through the variator path (the generating machine's mechanical
    /// power, magnitude), W.
    pub variator_power: f64,
    /// Variator power over input power, positive between the mechanical
    /// points (power split), negative outside (power recirculates through the
    /// variators).
    pub variator_fraction: f64,
    /// Largest power through one planetary member minus the input power, if
    /// positive: power circulating inside the gear loops, W.
    pub circulating_power: f64,
    /// Largest of `|sum of member powers|` per element over the input power
    /// (a lossless element must give 0).
    pub element_power_defect: f64,
    /// Largest Willis / coupling residual relative to the input speed.
    pub constraint_defect: f64,
    /// Every limit exceeded, as text.
    pub violations: Vec<String>,
}

impl Transmission {
    /// Assemble and check a transmission.
    ///
    /// # Errors
    /// Unknown shafts, a network without exactly two degrees of freedom with
    /// input and output independent, not exactly two machines, bad
    /// parameters.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: &str,
        network: Network,
        input: &str,
        output: &str,
        speeds: [f64; 2],
        output_power: f64,
        speed_range: [f64; 2],
        shaft_limits: &[(String, f64)],
        machines: Vec<Machine>,
    ) -> Result<Transmission, TransmissionError> {
        let find = |element: &str, s: &str| {
            network
                .shaft(s)
                .ok_or_else(|| TransmissionError::UnknownShaft {
                    element: element.to_string(),
                    shaft: s.to_string(),
                })
        };
        let i = find("[transmission] input", input)?;
        let o = find("[transmission] output", output)?;
        let param = |detail: String| TransmissionError::Parameter {
            element: "[transmission]".into(),
            detail,
        };
        if !(speeds[0] > 0.0 && speeds[1] > 0.0 && speeds.iter().all(|s| s.is_finite())) {
            return Err(param(
                "input_speed and nominal_output_speed must be positive".into(),
            ));
        }
        if !(output_power >= 0.0 && output_power.is_finite()) {
            return Err(param("output_power must be zero or positive".into()));
        }
        if !(speed_range[0] > 0.0 && speed_range[1] > speed_range[0]) {
            return Err(param(format!(
                "speed_range [{}, {}] must be increasing and positive, e.g. [0.7, 1.1]",
                speed_range[0], speed_range[1]
            )));
        }
        let kinematic = network.kinematic_matrix(&[i, o])?;
        if machines.len() != 2 {
            return Err(TransmissionError::Parameter {
                element: "[[machine]]".into(),
                detail: format!(
                    "a compound split needs exactly two variator machines, found {}",
                    machines.len()
                ),
            });
        }
        let mut machine_shafts = Vec::new();
        for m in &machines {
            m.validate()?;
            let s = find(&format!("machine `{}`", m.name), &m.shaft)?;
            if s == i || s == o || machine_shafts.contains(&s) {
                return Err(TransmissionError::Parameter {
                    element: format!("machine `{}`", m.name),
                    detail: "must sit on its own variator shaft, not on the input, the output or the other machine's shaft".into(),
                });
            }
            machine_shafts.push(s);
        }
        let mut limits = vec![None; network.shafts.len()];
        for (s, l) in shaft_limits {
            let j = find("shaft speed limit", s)?;
            limits[j] = Some(*l);
        }
        Ok(Transmission {
            name: name.to_string(),
            network,
            input: i,
            output: o,
            input_speed: speeds[0],
            nominal_output_speed: speeds[1],
            output_power,
            speed_range,
            shaft_limits: limits,
            machines,
            machine_shafts,
            battery_power: 0.0,
            kinematic,
        })
    }

    /// All shaft speeds at output ratio `rho`.
    pub fn speeds(&self, rho: f64) -> Vec<f64> {
        let q = [self.input_speed, rho * self.nominal_output_speed];
        self.kinematic
            .iter()
            .map(|r| r[0] * q[0] + r[1] * q[1])
            .collect()
    }

    /// Output ratios at which each machine's shaft stands still (mechanical
    /// points), in machine order; `None` if that shaft is tied to the input
    /// alone.
    pub fn mechanical_points(&self) -> Vec<Option<f64>> {
        self.machine_shafts
            .iter()
            .map(|&j| {
                let [a, b] = [self.kinematic[j][0], self.kinematic[j][1]];
                (b.abs() > 1e-14 * a.abs().max(1.0))
                    .then(|| -a * self.input_speed / (b * self.nominal_output_speed))
            })
            .collect()
    }

    /// External torques `[T_in, T_A, T_B]` for the given machine factors
    /// (`1/eta` motoring, `eta` generating).
    fn torques(&self, w: &[f64], t_out: f64, f: [f64; 2]) -> Result<[f64; 3], TransmissionError> {
        let (a, b) = (self.machine_shafts[0], self.machine_shafts[1]);
        let n = &self.kinematic;
        // rows: N^T T = 0 (two), DC link f_A T_A w_A + f_B T_B w_B = P_batt.
        let m = Matrix::from_fn(3, 3, |r, c| match (r, c) {
            (0 | 1, 0) => n[self.input][r],
            (0 | 1, 1) => n[a][r],
            (0 | 1, 2) => n[b][r],
            (2, 0) => 0.0,
            (2, 1) => f[0] * w[a],
            _ => f[1] * w[b],
        });
        let rhs = Matrix::from_fn(3, 1, |r, _| match r {
            0 | 1 => -n[self.output][r] * t_out,
            _ => self.battery_power,
        });
        let x = dense::solve(&m, &rhs).ok_or_else(|| TransmissionError::Singular {
            detail: "both variator shafts at rest, or a variator shaft locked to the input".into(),
        })?;
        Ok([x[(0, 0)], x[(1, 0)], x[(2, 0)]])
    }

    /// Evaluate the operating point at output ratio `rho`.
    ///
    /// # Errors
    /// [`TransmissionError::Unreachable`] for `rho <= 0`,
    /// [`TransmissionError::Singular`] if the torque balance is singular.
    pub fn operating_point(&self, rho: f64) -> Result<OperatingPoint, TransmissionError> {
        if !(rho > 0.0 && rho.is_finite()) {
            return Err(TransmissionError::Unreachable {
                ratio: rho,
                detail: "the output speed ratio must be a positive finite number".into(),
            });
        }
        let w = self.speeds(rho);
        let t_out = -self.output_power / w[self.output];
        // Lossless first, then the machine factors from the power signs.
        let mut f = [1.0, 1.0];
        let mut t = self.torques(&w, t_out, f)?;
        for _ in 0..4 {
            let next: [f64; 2] = std::array::from_fn(|k| {
                let p = t[k + 1] * w[self.machine_shafts[k]];
                let eta = self.machines[k].efficiency;
                if p >= 0.0 {
                    1.0 / eta
                } else {
                    eta
                }
            });
            if next == f {
                break;
            }
            f = next;
            t = self.torques(&w, t_out, f)?;
        }
        let mut ext = vec![0.0; w.len()];
        ext[self.input] = t[0];
        ext[self.output] = t_out;
        ext[self.machine_shafts[0]] += t[1];
        ext[self.machine_shafts[1]] += t[2];
        let shafts: Vec<ShaftState> = self
            .network
            .shafts
            .iter()
            .enumerate()
            .map(|(j, name)| ShaftState {
                name: name.clone(),
                speed: w[j],
                torque: ext[j],
                power: ext[j] * w[j],
                limit: self.shaft_limits[j],
            })
            .collect();
        let lambda = self.network.element_forces(&ext);
        let (_, sources) = self.network.constraints();
        let mut members = Vec::new();
        let mut element_defect: f64 = 0.0;
        let input_power = t[0] * w[self.input];
        for (row, src) in sources.iter().enumerate() {
            let (element, parts): (String, Vec<(&'static str, &str)>) = match src {
                ConstraintSource::Planetary(p) => {
                    let p = &self.network.planetaries[*p];
                    (
                        p.name.clone(),
                        vec![("sun", &p.sun), ("carrier", &p.carrier), ("ring", &p.ring)],
                    )
                }
                ConstraintSource::Coupling(c) => {
                    let c = &self.network.couplings[*c];
                    (
                        c.name.clone(),
                        vec![("first", &c.first), ("second", &c.second)],
                    )
                }
                ConstraintSource::Fixed(_) => continue,
            };
            let mut sum = 0.0;
            for (role, shaft) in parts {
                let j = self.network.shaft(shaft).unwrap_or(0);
                let torque = self.network.member_torque(row, j, &lambda);
                sum += torque * w[j];
                members.push(MemberState {
                    element: element.clone(),
                    role,
                    shaft: shaft.to_string(),
                    speed: w[j],
                    torque,
                    power: torque * w[j],
                });
            }
            element_defect =
                element_defect.max(sum.abs() / input_power.abs().max(f64::MIN_POSITIVE));
        }
        let (c, _) = self.network.constraints();
        let constraint_defect = c
            .iter()
            .map(|r| {
                let scale: f64 = r.iter().map(|x| x.abs()).sum::<f64>() * self.input_speed;
                r.iter().zip(&w).map(|(x, y)| x * y).sum::<f64>().abs() / scale
            })
            .fold(0.0, f64::max);
        let machines: Vec<MachineState> = self
            .machines
            .iter()
            .enumerate()
            .map(|(k, m)| {
                let j = self.machine_shafts[k];
                let p = t[k + 1] * w[j];
                MachineState {
                    name: m.name.clone(),
                    speed: m.gear_ratio * w[j],
                    torque: t[k + 1] / m.gear_ratio,
                    mechanical_power: p,
                    electric_power: m.electric_power(p),
                }
            })
            .collect();
        let variator_power = machines
            .iter()
            .map(|m| m.mechanical_power.abs())
            .fold(0.0, f64::max)
            .min(
                machines
                    .iter()
                    .filter(|m| m.mechanical_power < 0.0)
                    .map(|m| -m.mechanical_power)
                    .fold(f64::INFINITY, f64::min),
            );
        let variator_power = if variator_power.is_finite() {
            variator_power
        } else {
            0.0
        };
        let inside = match self.mechanical_points()[..] {
            [Some(a), Some(b)] => (rho - a) * (b - rho) >= 0.0,
            _ => true,
        };
        let fraction = variator_power / input_power * if inside { 1.0 } else { -1.0 };
        let max_member = members
            .iter()
            .filter(|m| m.role != "first" && m.role != "second")
            .map(|m| m.power.abs())
            .fold(0.0, f64::max);
        let mut violations = Vec::new();
        for s in &shafts {
            if let Some(l) = s.limit {
                if s.speed.abs() > l * (1.0 + 1e-12) {
                    violations.push(format!(
                        "shaft `{}` turns at {} rpm, above its limit {} rpm",
                        s.name,
                        sig(s.speed.abs() * 30.0 / std::f64::consts::PI, 5),
                        sig(l * 30.0 / std::f64::consts::PI, 5)
                    ));
                }
            }
        }
        for (m, st) in self.machines.iter().zip(&machines) {
            let rpm = 30.0 / std::f64::consts::PI;
            if st.speed.abs() > m.max_speed * (1.0 + 1e-12) {
                violations.push(format!(
                    "machine `{}` at {} rpm, above its max_speed {} rpm",
                    m.name,
                    sig(st.speed.abs() * rpm, 5),
                    sig(m.max_speed * rpm, 5)
                ));
            }
            if st.torque.abs() > m.max_torque * (1.0 + 1e-12) {
                violations.push(format!(
                    "machine `{}` needs {} N m, above its max_torque {} N m",
                    m.name,
                    sig(st.torque.abs(), 5),
                    sig(m.max_torque, 5)
                ));
            }
            if st.mechanical_power.abs() > m.max_power * (1.0 + 1e-12) {
                violations.push(format!(
                    "machine `{}` needs {} kW, above its max_power {} kW",
                    m.name,
                    sig(st.mechanical_power.abs() / 1e3, 5),
                    sig(m.max_power / 1e3, 5)
                ));
            }
        }
        Ok(OperatingPoint {
            output_ratio: rho,
            shafts,
            members,
            machines,
            input_power,
            output_power: self.output_power,
            variator_power,
            variator_fraction: fraction,
            circulating_power: (max_member - input_power).max(0.0),
            element_power_defect: element_defect,
            constraint_defect,
            violations,
        })
    }

    /// Operating points at `count` equally spaced ratios over the design range.
    ///
    /// # Errors
    /// As [`Transmission::operating_point`].
    pub fn sweep(&self, count: usize) -> Result<Vec<OperatingPoint>, TransmissionError> {
        let [lo, hi] = self.speed_range;
        let count = count.max(2);
        (0..count)
            .map(|i| self.operating_point(lo + (hi - lo) * i as f64 / (count - 1) as f64))
            .collect()
    }

    /// The operating point at `rho`, refused if any limit is exceeded.
    ///
    /// # Errors
    /// [`TransmissionError::Unreachable`] listing every exceeded limit.
    pub fn checked_point(&self, rho: f64) -> Result<OperatingPoint, TransmissionError> {
        let p = self.operating_point(rho)?;
        if p.violations.is_empty() {
            Ok(p)
        } else {
            Err(TransmissionError::Unreachable {
                ratio: rho,
                detail: format!(
                    "{} (design range {}-{})",
                    p.violations.join("; "),
                    self.speed_range[0],
                    self.speed_range[1]
                ),
            })
        }
    }
}
