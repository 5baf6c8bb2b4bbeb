//! `rotordrive spectrum` and `rotordrive filter` in the contract of the time-domain issue,
//! on signals of known content.

use std::f64::consts::PI;

use serde_json::Value;

mod common;
use common::rotordrive;

fn temp(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("rotordrive-signal-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).to_string_lossy().into_owned()
}

/// 1000 samples at 1 kHz: 3 sin(2 pi 50 t) + 1.5 cos(2 pi 120 t) + 0.5 (bin-centred tones),
/// written to `name`. Tests run in parallel: each passes its own name, so none reads a
/// file another is rewriting.
fn write_signal(name: &str) -> String {
    let mut s = String::from("time,x\n");
    for i in 0..1000 {
        let t = i as f64 / 1000.0;
        let x = 3.0 * (2.0 * PI * 50.0 * t).sin() + 1.5 * (2.0 * PI * 120.0 * t).cos() + 0.5;
        s.push_str(&format!("{t},{x}\n"));
    }
    let p = temp(name);
    std::fs::write(&p, s).unwrap();
    p
}

#[test]
fn spectrum_json_reads_amplitudes_resolution_and_orders() {
    let file = write_signal("spectrum_signal.csv");
    for window in ["hann", "none"] {
        let (code, out, err) = rotordrive(&[
            "spectrum",
            &file,
            "--column",
            "x",
            "--window",
            window,
            "--format",
            "json",
            "--rotor-speed",
            "10 Hz",
        ]);
        assert_eq!(code, 0, "{err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        // Resolution 1 / (N dt) = 1 Hz; N/2 + 1 = 501 bins (numpy.fft.rfftfreq).
        assert!((v["resolution_hz"].as_f64().unwrap() - 1.0).abs() < 1e-9);
        assert_eq!(v["frequencies_hz"].as_array().unwrap().len(), 501);
        let amps = v["amplitudes"].as_array().unwrap();
        // Bin-centred sines read their amplitude with either window (coherent gain
        // corrected), DC its value: rounding-level agreement (1e-9).
        assert!((amps[50].as_f64().unwrap() - 3.0).abs() < 1e-9, "{window}");
        assert!((amps[120].as_f64().unwrap() - 1.5).abs() < 1e-9);
        assert!((amps[0].as_f64().unwrap() - 0.5).abs() < 1e-9);
        let peaks = v["peaks"].as_array().unwrap();
        assert!((peaks[0]["frequency_hz"].as_f64().unwrap() - 50.0).abs() < 1e-6);
        assert!((peaks[0]["amplitude"].as_f64().unwrap() - 3.0).abs() < 1e-6);
        assert!((peaks[1]["frequency_hz"].as_f64().unwrap() - 120.0).abs() < 1e-6);
        // 50 Hz at a 10 Hz rotor is 5/rev, 120 Hz is 12/rev.
        assert_eq!(peaks[0]["nearest_order"].as_u64(), Some(5));
        assert_eq!(peaks[1]["nearest_order"].as_u64(), Some(12));
    }
    // A time range: 0.5 .. 0.999 s inclusive is 500 samples -> 2 Hz resolution.
    let (code, out, _) = rotordrive(&[
        "spectrum", &file, "--column", "x", "--from", "0.5", "--to", "0.999", "--format", "json",
    ]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert!((v["resolution_hz"].as_f64().unwrap() - 2.0).abs() < 1e-9);
    // Table format names the peaks.
    let (code, out, _) = rotordrive(&["spectrum", &file, "--column", "x"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("frequency [Hz]") && out.contains("50"),
        "{out}"
    );
}

/// |H(f)|^2 of a digital Butterworth low-pass of order n (bilinear transform, prewarped):
/// 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^(2n)).
fn butter_power(f: f64, fc: f64, fs: f64, n: i32) -> f64 {
    let v = (PI * f / fs).tan() / (PI * fc / fs).tan();
    1.0 / (1.0 + v.powi(2 * n))
}

#[test]
fn zero_phase_lowpass_scales_each_tone_by_the_squared_magnitude_without_delay() {
    // 20 Hz passes, 300 Hz is stopped; zero phase: the filtered signal is
    // |H(20)|^2 sin(20 Hz) + |H(300)|^2 sin(300 Hz) away from the ends (the odd-extension
    // transients of a 4th-order filter at 100 Hz die within ~50 samples; compared on the
    // middle 1000 of 2000 samples to 1e-4).
    let mut s = String::from("time,x\n");
    let fs = 1000.0;
    for i in 0..2000 {
        let t = i as f64 / fs;
        let x = (2.0 * PI * 20.0 * t).sin() + (2.0 * PI * 300.0 * t).sin();
        s.push_str(&format!("{t},{x}\n"));
    }
    let input = temp("two_tones.csv");
    std::fs::write(&input, s).unwrap();
    let out = temp("filtered.csv");
    let (code, _, err) = rotordrive(&[
        "filter",
        &input,
        "--column",
        "x",
        "--lowpass",
        "100",
        "--order",
        "4",
        "--zero-phase",
        "--output",
        &out,
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("time,x,x.filtered"));
    let g20 = butter_power(20.0, 100.0, fs, 4);
    let g300 = butter_power(300.0, 100.0, fs, 4);
    for (i, line) in lines.enumerate() {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        if (500..1500).contains(&i) {
            let t = f[0];
            let expect = g20 * (2.0 * PI * 20.0 * t).sin() + g300 * (2.0 * PI * 300.0 * t).sin();
            assert!(
                (f[2] - expect).abs() < 1e-4,
                "sample {i}: {} vs {expect}",
                f[2]
            );
        }
    }
}

#[test]
fn bad_signal_inputs_exit_with_code_2_and_name_the_fix() {
    let file = write_signal("bad_input_signal.csv");
    let (code, _, err) = rotordrive(&["spectrum", &file, "--column", "xx"]);
    assert_eq!(code, 2);
    assert!(err.contains("did you mean `x`"), "{err}");
    let out = temp("never.csv");
    let (code, _, err) = rotordrive(&[
        "filter",
        &file,
        "--column",
        "x",
        "--lowpass",
        "600",
        "--output",
        &out,
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(!std::path::Path::new(&out).exists());
    let (code, _, _) = rotordrive(&["spectrum", "/nonexistent.csv", "--column", "x"]);
    assert_eq!(code, 2);
}

/// Alternating samples of +-1e308 are finite, but their transform is not: the
/// spectrum once came out as JSON nulls and an empty peak table with exit code 0.
#[test]
fn a_spectrum_that_overflows_is_refused_and_names_the_fix() {
    let mut s = String::from("time,x\n");
    for i in 0..64 {
        let x = if i % 2 == 0 { 1e308 } else { -1e308 };
        s.push_str(&format!("{},{x:e}\n", i as f64 * 1e-3));
    }
    let file = temp("overflow.csv");
    std::fs::write(&file, s).unwrap();
    let out = temp("overflow.json");
    let (code, stdout, err) = rotordrive(&[
        "spectrum", &file, "--column", "x", "--format", "json", "--output", &out,
    ]);
    assert_eq!(code, 2, "{stdout}");
    assert!(
        err.contains("overflows") && err.contains("1e308") && err.contains("scale the column"),
        "{err}"
    );
    assert!(!std::path::Path::new(&out).exists());
}

/// A low-pass at 1e-6 Hz on a 1 kHz signal (pole radius 1 - 1e-8) rounds its
/// poles onto z = 1: the design once returned NaN coefficients and the message
/// spoke of an unusable "second-order section 0". It must say what to move.
#[test]
fn a_band_edge_within_rounding_of_zero_or_nyquist_names_the_fix() {
    let file = write_signal("band_edge_signal.csv");
    let out = temp("edge_too_close.csv");
    for band in [["--lowpass", "1e-6"], ["--highpass", "499.9999999"]] {
        let (code, _, err) = rotordrive(&[
            "filter", &file, "--column", "x", band[0], band[1], "--output", &out,
        ]);
        assert_eq!(code, 2, "{band:?}: {err}");
        assert!(
            err.contains("sampling rate 1000 Hz") && err.contains("move the edge away"),
            "{band:?}: {err}"
        );
        assert!(!std::path::Path::new(&out).exists());
    }
}

/// `filter` and `spectrum` told to write onto the CSV they read would replace the
/// data with their own few columns: refused, and the input is left as it was.
#[test]
fn an_output_onto_the_input_file_is_refused() {
    let file = temp("own.csv");
    std::fs::copy(write_signal("own_signal_source.csv"), &file).unwrap();
    let before = std::fs::read(&file).unwrap();
    let filter = [
        "filter",
        &file,
        "--column",
        "x",
        "--lowpass",
        "100",
        "--output",
        &file,
    ];
    let spectrum = ["spectrum", &file, "--column", "x", "--output", &file];
    for args in [&filter[..], &spectrum[..]] {
        let (code, _, err) = rotordrive(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.contains("is the input file") && err.contains("another file name"),
            "{err}"
        );
        assert_eq!(std::fs::read(&file).unwrap(), before, "{args:?}");
    }
}

/// A header-only CSV was told "at least 1 are needed", although a spectrum needs
/// a time step, i.e. two samples. The message names the file and the true
/// minimum; two samples are accepted (bin spacing 1 / (2 dt) = 0.5 Hz at dt = 1 s).
#[test]
fn too_few_samples_name_the_file_and_the_two_needed() {
    for (name, rows, len) in [("header_only.csv", "", 0), ("one_row.csv", "0,1\n", 1)] {
        let p = temp(name);
        std::fs::write(&p, format!("time,x\n{rows}")).unwrap();
        for command in ["spectrum", "filter"] {
            let mut args = vec![command, p.as_str(), "--column", "x"];
            let out = temp("too_few_out.csv");
            if command == "filter" {
                args.extend(["--lowpass", "0.1", "-o", out.as_str()]);
            }
            let (code, stdout, err) = rotordrive(&args);
            assert_eq!(code, 2, "{command} {name}: {stdout}");
            assert!(
                err.contains(&format!(
                    "{p}: the signal has {len} samples; at least 2 are needed"
                )),
                "{command} {name}: {err}"
            );
        }
    }
    let p = temp("two_rows.csv");
    std::fs::write(&p, "time,x\n0,1\n1,3\n").unwrap();
    let (code, out, err) = rotordrive(&["spectrum", &p, "--column", "x", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["resolution_hz"].as_f64(), Some(0.5), "{v}");
}
