//! Rendering of an LQR design: the JSON contract of `rotordrive lqr` and a
//! readable table.

use serde_json::{json, Value};

use super::number::{sig, table};
use crate::control::LqrDesign;

/// `{"k": [[..]], "s": [[..]], "poles": [{"re", "im"}, ..], "residual": r}`,
/// plus `"pre_gain"` when one was computed (outputs `c` given).
pub fn lqr_to_json(design: &LqrDesign, pre_gain: Option<&[Vec<f64>]>) -> Value {
    let poles: Vec<Value> = design
        .poles
        .iter()
        .map(|p| json!({"re": p.re, "im": p.im}))
        .collect();
    let mut v = json!({
        "k": design.k,
        "s": design.s,
        "poles": poles,
        "residual": design.residual,
    });
    if let Some(n) = pre_gain {
        v["pre_gain"] = json!(n);
    }
    v
}

fn matrix_block(title: &str, m: &[Vec<f64>], row_names: &[String], col_names: &[String]) -> String {
    let mut header: Vec<&str> = vec![""];
    header.extend(col_names.iter().map(String::as_str));
    let rows: Vec<Vec<String>> = m
        .iter()
        .zip(row_names)
        .map(|(r, name)| {
            let mut cells = vec![name.clone()];
            cells.extend(r.iter().map(|x| sig(*x, 6)));
            cells
        })
        .collect();
    let align: Vec<bool> = (0..header.len()).map(|i| i > 0).collect();
    format!("{title}\n{}\n", table(&header, &rows, &align))
}

/// Gain, Riccati solution, closed-loop poles with damping ratios, residual.
pub fn lqr_to_table(
    design: &LqrDesign,
    states: &[String],
    inputs: &[String],
    pre_gain: Option<(&[Vec<f64>], &[String])>,
) -> String {
    let mut out = format!(
        "LQR design, u = -K x: {} states, {} inputs; relative CARE residual {:.2e} \
         (sign-function steps {}, Newton-Kleinman steps {})\n\n",
        states.len(),
        inputs.len(),
        design.residual,
        design.sign_iterations,
        design.refinement_steps
    );
    out.push_str(&matrix_block(
        "gain K [input x state]",
        &design.k,
        inputs,
        states,
    ));
    out.push_str(&matrix_block(
        "Riccati solution S",
        &design.s,
        states,
        states,
    ));
    if let Some((n, outputs)) = pre_gain {
        out.push_str(&matrix_block(
            "reference pre-gain N [input x output]",
            n,
            inputs,
            outputs,
        ));
    }
    let rows: Vec<Vec<String>> = design
        .poles
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let w = p.re.hypot(p.im);
            let zeta = if w > 0.0 { -p.re / w } else { 1.0 };
            vec![
                (i + 1).to_string(),
                sig(p.re, 8),
                sig(p.im, 8),
                sig(w / (2.0 * std::f64::consts::PI), 6),
                format!("{zeta:.4}"),
            ]
        })
        .collect();
    out.push_str("closed-loop poles (eigenvalues of A - B K)\n");
    out.push_str(&table(
        &[
            "pole",
            "re [1/s]",
            "im [rad/s]",
            "|s|/2pi [Hz]",
            "damping ratio",
        ],
        &rows,
        &[true; 5],
    ));
    out
}
