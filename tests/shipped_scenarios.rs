//! Every scenario shipped in models/scenarios loads and prepares (model, reduced blades,
//! engines, controller design), and every shipped `[controller]` damps its targeted mode
//! at each scheduled speed: the design's closed-loop damping ratio above the open loop's.

use rotordrive::simulate::{load_scenario, prepare};

/// (open-loop zeta, closed-loop zeta) of each design line `prepare` reports.
fn design_zetas(lines: &[String]) -> Vec<(f64, f64)> {
    lines
        .iter()
        .map(|l| {
            let number_after = |key: &str, from: usize| -> f64 {
                let i = l[from..].find(key).map(|i| from + i + key.len()).unwrap();
                let end = l[i..].find([';', ' ']).map_or(l.len(), |e| i + e);
                l[i..end].parse().unwrap()
            };
            let open = number_after("open-loop zeta ", 0);
            let closed_at = l.find("closed loop").unwrap();
            (open, number_after("zeta ", closed_at))
        })
        .collect()
}

#[test]
fn every_shipped_scenario_prepares_and_its_controller_damps() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/models/scenarios");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        // Hidden files are scratch copies (bench/closed_loop_study.py writes its variants
        // here while it runs), not shipped.
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| !n.to_string_lossy().starts_with('.'))
        })
        .collect();
    files.sort();
    assert!(files.len() >= 15, "{files:?}");
    let mut controllers = 0;
    for path in &files {
        let (model, scenario) =
            load_scenario(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let prepared =
            prepare(&model, &scenario).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let zetas = design_zetas(prepared.controller_summary());
        for (open, closed) in &zetas {
            assert!(
                closed > &(open + 0.05),
                "{}: closed-loop zeta {closed} against open {open}",
                path.display()
            );
        }
        controllers += usize::from(!zetas.is_empty());
    }
    assert_eq!(controllers, 3, "the shipped closed-loop scenarios");
}
