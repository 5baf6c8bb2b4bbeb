//! Every file in tests/bad_models/ must be refused with the messages its
//! `# expect:` comments list (file:line:col, element, what to change), from
//! the library and from the CLI (exit code 2, nothing on stdout, no output file).

use std::path::{Path, PathBuf};
use std::process::Command;

fn cases() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_models");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 15, "the bad-model collection shrank");
    files
}

fn expectations(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let e: Vec<String> = text
        .lines()
        .filter_map(|l| l.strip_prefix("# expect: "))
        .map(str::to_string)
        .collect();
    assert!(!e.is_empty(), "{} has no `# expect:` lines", path.display());
    e
}

#[test]
fn library_reports_every_expected_message() {
    for path in cases() {
        let err = rotordrive::input::load_file(&path).expect_err(&path.display().to_string());
        let text = err.to_string();
        for e in expectations(&path) {
            assert!(
                text.contains(&e),
                "{}: expected `{e}` in:\n{text}",
                path.display()
            );
        }
    }
}

#[test]
fn cli_exits_with_2_and_writes_nothing() {
    let exe = env!("CARGO_BIN_EXE_rotordrive");
    let out_dir = std::env::temp_dir().join(format!("rotordrive-bad-{}", std::process::id()));
    std::fs::create_dir_all(&out_dir).unwrap();
    for path in cases() {
        let out = out_dir.join("modes.json");
        let run = Command::new(exe)
            .args([
                "modes",
                path.to_str().unwrap(),
                "--format",
                "json",
                "--output",
            ])
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(run.status.code(), Some(2), "{}", path.display());
        assert!(
            run.stdout.is_empty(),
            "{}: stdout not empty",
            path.display()
        );
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!stderr.contains("panicked"), "{}: {stderr}", path.display());
        for e in expectations(&path) {
            assert!(
                stderr.contains(&e),
                "{}: expected `{e}` in:\n{stderr}",
                path.display()
            );
        }
        assert!(
            !out.exists(),
            "{}: an output file was written",
            path.display()
        );
    }
}

/// A planetary model's speeds come from the nodes' given speeds over the
/// reference speed: a reference of 1e-300 rad/s put the main gearbox at
/// 6e302 times it, and `check` printed inf and NaN with exit code 0. The
/// node is named with the fix.
#[test]
fn a_planetary_model_with_a_mistyped_reference_speed_is_refused() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/uh60a_compound_split.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("\nspeed = 27.0\n"));
    let text = text.replacen("\nspeed = 27.0\n", "\nspeed = 1e-300\n", 1);
    let label = path.to_string_lossy();
    let err = rotordrive::input::load_text(&label, text, &Default::default(), &mut |p| {
        std::fs::read_to_string(p)
    })
    .expect_err("1e-300 rad/s reference");
    let text = err.to_string();
    assert!(
        text.contains(
            "node `main_gearbox`: its speed ratio to the reference, 6.021e302, is beyond 1e12"
        ) && text.contains("the reference `speed`"),
        "{text}"
    );
}
