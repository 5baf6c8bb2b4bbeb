//! Rendering of `rotordrive kinematics`: one operating point, the
//! mechanical points, the variator power over the range, the kinematic matrix.

use serde_json::{json, Value};

use super::number::{sig, table};
use crate::transmission::{OperatingPoint, Transmission};

const RPM: f64 = 30.0 / std::f64::consts::PI;

/// Everything the command reports.
pub struct KinematicsReport<'a> {
    /// The transmission.
    pub transmission: &'a Transmission,
    /// The requested operating point.
    pub point: &'a OperatingPoint,
    /// The sweep over the design range.
    pub sweep: &'a [OperatingPoint],
}

impl KinematicsReport<'_> {
    fn mechanical_points(&self) -> Vec<Option<f64>> {
        self.transmission.mechanical_points()
    }

    /// Largest |speed| of each shaft over the sweep.
    fn max_speeds(&self) -> Vec<f64> {
        let n = self.transmission.network.shafts.len();
        (0..n)
            .map(|j| {
                self.sweep
                    .iter()
                    .map(|p| p.shafts[j].speed.abs())
                    .fold(0.0, f64::max)
            })
            .collect()
    }

    /// JSON.
    pub fn to_json(&self) -> Value {
        let t = self.transmission;
        let p = self.point;
        let shafts: Vec<Value> = p
            .shafts
            .iter()
            .zip(self.max_speeds())
            .map(|(s, mx)| {
                json!({
                    "name": s.name, "speed_rad_s": s.speed, "speed_rpm": s.speed * RPM,
                    "external_torque_n_m": s.torque, "external_power_w": s.power,
                    "limit_rpm": s.limit.map(|l| l * RPM),
                    "max_speed_over_range_rpm": mx * RPM,
                    "within_limit_over_range": s.limit.map_or(true, |l| mx <= l * (1.0 + 1e-12)),
                })
            })
            .collect();
        let members: Vec<Value> = p
            .members
            .iter()
            .map(|m| {
                json!({"element": m.element, "member": m.role, "shaft": m.shaft,
                       "speed_rpm": m.speed * RPM, "torque_n_m": m.torque, "power_w": m.power})
            })
            .collect();
        let machines: Vec<Value> = p
            .machines
            .iter()
            .map(|m| {
                json!({"name": m.name, "speed_rpm": m.speed * RPM, "torque_n_m": m.torque,
                       "mechanical_power_w": m.mechanical_power, "electric_power_w": m.electric_power})
            })
            .collect();
        let sweep: Vec<Value> = self
            .sweep
            .iter()
            .map(|q| {
                json!({"output_speed": q.output_ratio, "variator_fraction": q.variator_fraction,
                       "variator_power_w": q.variator_power, "circulating_power_w": q.circulating_power,
                       "input_power_w": q.input_power, "within_limits": q.violations.is_empty()})
            })
            .collect();
        let n = &t.kinematic;
        let matrix: Vec<Value> = t
            .network
            .shafts
            .iter()
            .zip(n)
            .map(|(s, r)| json!({"shaft": s, "per_input_speed": r[0], "per_output_speed": r[1]}))
            .collect();
        let max_var = self
            .sweep
            .iter()
            .map(|q| q.variator_fraction.abs())
            .fold(0.0, f64::max);
        json!({
            "transmission": t.name,
            "output_speed": p.output_ratio,
            "input": t.network.shafts[t.input],
            "output": t.network.shafts[t.output],
            "shafts": shafts,
            "members": members,
            "machines": machines,
            "power": {
                "input_w": p.input_power, "output_w": p.output_power,
                "variator_path_w": p.variator_power,
                "mechanical_path_w": p.input_power - p.variator_fraction * p.input_power,
                "variator_fraction": p.variator_fraction,
                "circulating_w": p.circulating_power,
                "efficiency": p.output_power / p.input_power,
            },
            "mechanical_points": self.mechanical_points(),
            "max_variator_fraction_over_range": max_var,
            "range": sweep,
            "kinematic_matrix": matrix,
            "checks": {"willis_residual": p.constraint_defect, "element_power_residual": p.element_power_defect},
        })
    }

    /// Text tables.
    pub fn to_table(&self) -> String {
        let t = self.transmission;
        let p = self.point;
        let mut out = format!(
            "{}: output speed {} of nominal ({:.1} rpm), input `{}` at {:.1} rpm\n\n",
            t.name,
            p.output_ratio,
            p.output_ratio * t.nominal_output_speed * RPM,
            t.network.shafts[t.input],
            t.input_speed * RPM
        );
        let rows: Vec<Vec<String>> = p
            .shafts
            .iter()
            .zip(self.max_speeds())
            .map(|(s, mx)| {
                vec![
                    s.name.clone(),
                    format!("{:.1}", s.speed * RPM),
                    format!("{:.1}", mx * RPM),
                    s.limit.map_or("-".into(), |l| format!("{:.0}", l * RPM)),
                    sig(s.torque, 5),
                    sig(s.power / 1e3, 5),
                ]
            })
            .collect();
        out.push_str(&table(
            &[
                "shaft",
                "speed [rpm]",
                "max over range [rpm]",
                "limit [rpm]",
                "external torque [N m]",
                "external power [kW]",
            ],
            &rows,
            &[false, true, true, true, true, true],
        ));
        out.push('\n');
        let rows: Vec<Vec<String>> = p
            .members
            .iter()
            .map(|m| {
                vec![
                    m.element.clone(),
                    m.role.to_string(),
                    m.shaft.clone(),
                    format!("{:.1}", m.speed * RPM),
                    sig(m.torque, 5),
                    sig(m.power / 1e3, 5),
                ]
            })
            .collect();
        out.push_str(&table(
            &[
                "element",
                "member",
                "shaft",
                "speed [rpm]",
                "torque in [N m]",
                "power in [kW]",
            ],
            &rows,
            &[false, false, false, true, true, true],
        ));
        out.push('\n');
        let rows: Vec<Vec<String>> = p
            .machines
            .iter()
            .map(|m| {
                vec![
                    m.name.clone(),
                    format!("{:.0}", m.speed * RPM),
                    sig(m.torque, 5),
                    sig(m.mechanical_power / 1e3, 5),
                    sig(m.electric_power / 1e3, 5),
                ]
            })
            .collect();
        out.push_str(&table(
            &[
                "machine",
                "speed [rpm]",
                "torque [N m]",
                "mechanical [kW]",
                "electric [kW]",
            ],
            &rows,
            &[false, true, true, true, true],
        ));
        out.push_str(&format!(
            "\npower: input {:.1} kW, output {:.1} kW, variator path {:.1} kW ({:+.2} % of input), circulating {:.1} kW\n",
            p.input_power / 1e3,
            p.output_power / 1e3,
            p.variator_power / 1e3,
            100.0 * p.variator_fraction,
            p.circulating_power / 1e3
        ));
        let mp: Vec<String> = self
            .mechanical_points()
            .iter()
            .zip(&t.machines)
            .map(|(m, mc)| match m {
                Some(x) => format!("{} at rest at {:.4}", mc.name, x),
                None => format!("{}: none", mc.name),
            })
            .collect();
        out.push_str(&format!(
            "mechanical points (output speed, ratio of nominal): {}\n\n",
            mp.join(", ")
        ));
        let rows: Vec<Vec<String>> = self
            .sweep
            .iter()
            .map(|q| {
                vec![
                    format!("{:.3}", q.output_ratio),
                    format!("{:+.2}", 100.0 * q.variator_fraction),
                    format!("{:.1}", q.variator_power / 1e3),
                    format!("{:.1}", q.circulating_power / 1e3),
                    if q.violations.is_empty() {
                        "ok".into()
                    } else {
                        q.violations.join("; ")
                    },
                ]
            })
            .collect();
        out.push_str("variator power over the design range\n");
        out.push_str(&table(
            &[
                "output speed",
                "variator [% of input]",
                "variator [kW]",
                "circulating [kW]",
                "limits",
            ],
            &rows,
            &[true, true, true, true, false],
        ));
        out
    }
}
