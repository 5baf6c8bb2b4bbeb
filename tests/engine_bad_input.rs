//! Bad engine input never gives numbers: malformed or non-monotonic maps, an
//! unreachable design point, a point off the map and fuel below flame-out
//! each give an error that names the place and the fix.

use std::path::Path;

use rotordrive::engine::data::parse_engine;
use rotordrive::engine::steady::operating_point;
use rotordrive::engine::{Engine, EngineError};

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/engines");

fn t700_text() -> String {
    std::fs::read_to_string(Path::new(DIR).join("t700.toml")).unwrap()
}

fn engine_from(text: &str) -> Result<Engine, EngineError> {
    Engine::new(parse_engine("bad.toml", text, Path::new(DIR))?)
}

fn temp_file(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("rotordrive-engine-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn a_folded_speed_line_names_the_map_file_and_line() {
    let map = std::fs::read_to_string(Path::new(DIR).join("t700_compressor.csv")).unwrap();
    // Swap two pressure ratios on the 1.0 speed line (beta 0.5 and 0.666667).
    let bad = map.replace(
        "1.000,0.500000,30.0000,5.2000",
        "1.000,0.500000,30.0000,5.5000",
    );
    assert_ne!(bad, map);
    let path = temp_file("folded.csv", &bad);
    let e = engine_from(&t700_text().replace("\"t700_compressor.csv\"", &format!("{path:?}")))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("folded.csv:") && e.contains("not monotonic"),
        "{e}"
    );
}

#[test]
fn crossing_speed_lines_are_refused() {
    let map = std::fs::read_to_string(Path::new(DIR).join("t700_compressor.csv")).unwrap();
    let bad = map.replace(
        "0.500,0.000000,9.0323,1.2274",
        "0.500,0.000000,9.0323,1.0500",
    );
    let path = temp_file("crossing.csv", &bad);
    let e = engine_from(&t700_text().replace("\"t700_compressor.csv\"", &format!("{path:?}")))
        .unwrap_err()
        .to_string();
    assert!(e.contains("crossing.csv:") && e.contains("cross"), "{e}");
}

#[test]
fn a_design_the_maps_cannot_reach_is_an_error() {
    // 650 K at the turbine inlet cannot drive a 17.5 compressor and a power turbine.
    let e = engine_from(&t700_text().replace("\"1479 K\"", "\"650 K\"")).unwrap_err();
    assert!(matches!(e, EngineError::DesignUnreachable(_)), "{e}");
    let e = engine_from(&t700_text().replace(
        "map_design_speed = 1.0                # pyCycle AXI5",
        "map_design_speed = 1.5 #",
    ))
    .unwrap_err();
    assert!(e.to_string().contains("outside the map"), "{e}");
}

#[test]
fn file_errors_point_at_line_and_key() {
    let e = engine_from(&t700_text().replace("volume = \"0.006 m^3\"", "volume = \"6 furlongs\""))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bad.toml:") && e.contains("volume") && e.contains("m^3"),
        "{e}"
    );
    let e = engine_from(&t700_text().replace("efficiency = 0.87", "efficiency = 1.7"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("outside 0 < x <= 1"), "{e}");
    let e = engine_from(&t700_text().replace("integral_gain", "integral_gian"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("did you mean `integral_gain`"), "{e}");
    let e =
        engine_from(&t700_text().replace("[[0.6, 0.35], [0.8, 0.4], [1.05, 0.5]]", "[[0.6, 3.5]]"))
            .unwrap_err()
            .to_string();
    assert!(e.contains("deceleration limit"), "{e}");
}

#[test]
fn off_map_and_flame_out_are_errors_not_numbers() {
    let e = engine_from(&t700_text()).unwrap();
    let np = e.design.power_turbine_speed;
    let far = operating_point(&e, 0.5, np).unwrap_err();
    assert!(
        matches!(
            far,
            EngineError::OffMap { .. } | EngineError::NoSteadyState(_)
        ),
        "{far}"
    );
    let lean = operating_point(&e, 0.004, np).unwrap_err();
    assert!(
        matches!(
            lean,
            EngineError::FlameOut { .. }
                | EngineError::OffMap { .. }
                | EngineError::NoSteadyState(_)
        ),
        "{lean}"
    );
    assert!(matches!(
        operating_point(&e, f64::NAN, np),
        Err(EngineError::InvalidArgument(_))
    ));
}
