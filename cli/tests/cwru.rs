//! `bearing cwru` and `bearing case`: the matching case of a CWRU record (fault code, load rule,
//! speed), the report, the criteria of MODEL.md 13.7 on the shared records, and the trends the
//! physics predicts on simulated signals.

mod common;

use std::path::Path;
use std::process::Output;

use common::*;

/// The envelope spectrum a run wrote: (frequency Hz, amplitude g) rows.
fn envelope(path: &Path) -> Vec<(f64, f64)> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("frequency_hz,envelope_amplitude_g"));
    lines
        .map(|l| {
            let (f, a) = l.split_once(',').unwrap();
            (f.parse().unwrap(), a.parse().unwrap())
        })
        .collect()
}

/// The strongest bin within `tolerance` Hz of `frequency`: (frequency, amplitude).
fn line_near(spectrum: &[(f64, f64)], frequency: f64, tolerance: f64) -> (f64, f64) {
    spectrum
        .iter()
        .copied()
        .filter(|(f, _)| (f - frequency).abs() <= tolerance)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap()
}

/// Median amplitude within ±10 % of `frequency`: the local floor.
fn floor_near(spectrum: &[(f64, f64)], frequency: f64) -> f64 {
    let mut v: Vec<f64> = spectrum
        .iter()
        .filter(|(f, _)| (f - frequency).abs() <= 0.1 * frequency)
        .map(|p| p.1)
        .collect();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn db(ratio: f64) -> f64 {
    20.0 * ratio.log10()
}

/// `bearing case CODE` with extra options; returns its report and envelope spectrum.
fn case(name: &str, code: &str, extra: &[&str]) -> (serde_json::Value, Vec<(f64, f64)>) {
    let dir = scratch(name);
    let mut args = vec!["case", code, "--out", s(&dir)];
    args.extend_from_slice(extra);
    ok(&args);
    (
        read_json(&dir.join("report.json")),
        envelope(&dir.join("envelope.csv")),
    )
}

/// `bearing cwru RECORD` with `extra` options, writing to `out`, simulating `seconds`; returns
/// its report and the process output.
fn cwru(record: &Path, out: &Path, seconds: &str, extra: &[&str]) -> (serde_json::Value, Output) {
    let mut args = vec![
        "cwru",
        s(record),
        "--out",
        s(out),
        "--simulated-duration",
        seconds,
    ];
    args.extend_from_slice(extra);
    let output = ok(&args);
    (read_json(&out.join("report.json")), output)
}

#[test]
fn cwru_inner_race_file_105_gives_161_7_hz_and_inner_race() {
    let dir = scratch("cwru105");
    let (report, _) = cwru(&data("105_IR007_0hp_DE12k.mat"), &dir, "0.25", &[]);
    assert_eq!(report["rpm"].as_f64(), Some(1797.0));
    assert_eq!(report["sample_rate"].as_f64(), Some(12_000.0));
    assert_eq!(report["fault_code"], "IR007");
    // CWRU's geometry (d = 7.94 mm, d_m = 39.04 mm): the data README's 162.19 Hz
    assert!((report["bpfi_hz"].as_f64().unwrap() - 162.19).abs() < 0.01);
    assert_eq!(report["fault_frequency"]["name"], "BPFI");
    let peak = report["envelope_peak_hz"].as_f64().unwrap();
    assert!((peak - 161.7).abs() <= 0.5, "envelope peak {peak} Hz");
    assert_eq!(report["diagnosis"], "inner race");
    assert_eq!(report["measured"]["diagnosis"], "inner race");
    for side in ["measured", "simulated"] {
        for key in STATISTICS {
            assert!(
                report[side]["statistics"][key].as_f64().is_some(),
                "{side}.statistics.{key} missing"
            );
        }
        assert!(report[side]["envelope_peak_hz"].as_f64().is_some());
        assert!(report[side]["diagnosis"].is_string());
    }
    for criterion in ["envelope_line", "rms", "kurtosis"] {
        let c = &report["criteria"][criterion];
        assert!(c["measured"].as_f64().is_some() && c["simulated"].as_f64().is_some());
        assert!(c["met"].is_boolean(), "criteria.{criterion}: {c}");
    }
    let case = &report["simulated"]["case"];
    assert_eq!(case["fault"]["location"], "inner_race");
    assert_eq!(case["rpm_source"], "record");
    assert!((case["defect_width_mm"].as_f64().unwrap() - 0.1778).abs() < 1e-12);
    // ../shared/data/cwru/README.md, drive-end channel of file 105, whole record
    let expected = [
        ("rms", 0.2915),
        ("abs_mean", 0.2089),
        ("sqrt_amplitude", 0.1668),
        ("peak", 1.739),
        ("kurtosis_factor", 5.40),
        ("impulse_factor", 8.33),
        ("crest_factor", 5.97),
        ("shape_factor", 1.396),
    ];
    for (key, value) in expected {
        let measured = report["measured"]["statistics"][key].as_f64().unwrap();
        assert_eq!(sig3(measured), sig3(value), "{key}: {measured} vs {value}");
    }
    assert_png(&dir.join("cwru.png"));
    for name in ["envelope_measured.csv", "envelope_simulated.csv"] {
        assert!(envelope(&dir.join(name)).len() > 100, "{name}");
    }

    // the rule is not fitted to the drive-end channel: the fan-end accelerometer agrees
    let fan_end = dir.join("fe");
    let record = data("105_IR007_0hp_DE12k.mat");
    let (report, _) = cwru(&record, &fan_end, "0.1", &["--channel", "FE"]);
    assert_eq!(report["variable"], "X105_FE_time");
    assert_eq!(report["diagnosis"], "inner race");
}

#[test]
fn cwru_healthy_file_97_is_read_at_48_khz_from_its_name_and_gives_none() {
    let dir = scratch("cwru97");
    let (report, _) = cwru(&data("097_normal_0hp_48k.mat"), &dir, "0.25", &[]);
    assert_eq!(report["diagnosis"], "none");
    assert_eq!(report["fault_code"], "normal");
    assert!(report["fault_frequency"].is_null());
    assert!(report["criteria"]["envelope_line"]["met"].is_null());
    assert_eq!(report["rpm"].as_f64(), Some(1796.0));
    assert_eq!(report["sample_rate"].as_f64(), Some(48_000.0));
    assert_eq!(report["decimation_factor"].as_u64(), Some(4));
    assert_eq!(report["analysis_sample_rate"].as_f64(), Some(12_000.0));
    assert_eq!(report["simulated"]["defect_width_mm"].as_f64(), Some(0.0));
}

/// The criteria of MODEL.md 13.7 on the shared faulty records where docs/CWRU.md claims them
/// met, with the identified defaults and 1 s of simulation: all three for 105 (inner race) and
/// 118 (ball); the line and the kurtosis for 130 (outer race), whose RMS the model does not
/// reach (docs/CWRU.md says why).
#[test]
fn the_matching_cases_meet_the_criteria_on_the_shared_records() {
    for (file, code, fault_frequency, claimed) in [
        (
            "105_IR007_0hp_DE12k.mat",
            "IR007",
            "BPFI",
            &["envelope_line", "rms", "kurtosis"][..],
        ),
        (
            "130_OR007@6_0hp_DE12k.mat",
            "OR007@6",
            "BPFO",
            &["envelope_line", "kurtosis"][..],
        ),
        (
            "118_B007_0hp_DE12k.mat",
            "B007",
            "2xBSF",
            &["envelope_line", "rms", "kurtosis"][..],
        ),
    ] {
        let dir = scratch(&format!("criteria-{code}"));
        let (report, _) = cwru(&data(file), &dir, "1", &[]);
        assert_eq!(report["fault_code"], code);
        assert_eq!(report["fault_frequency"]["name"], fault_frequency);
        let c = &report["criteria"];
        for criterion in claimed {
            assert_eq!(
                c[criterion]["met"], true,
                "{file}: criterion {criterion} not met: {}",
                c[criterion]
            );
        }
        assert_eq!(c["all_met"], claimed.len() == 3, "{file}");
        assert!(std::fs::read_to_string(dir.join("table.md"))
            .unwrap()
            .contains("| RMS (g) |"));
    }
}

#[test]
fn fault_codes_loads_and_speeds_come_from_the_name_with_clear_errors() {
    let dir = scratch("cwru-names");
    let signal: Vec<f64> = (0..24_000)
        .map(|k| (k as f64 * 0.3).sin() + 0.1 * (k as f64 * 1.7).cos())
        .collect();

    let unnamed = dir.join("203_mystery_0hp_DE12k.mat");
    write_mat(
        &unnamed,
        &[("X203_DE_time", &signal), ("X203RPM", &[1797.0])],
    );
    let err = fails_with_2(&["cwru", s(&unnamed), "--out", s(&dir)]);
    assert!(
        err.contains("203_mystery") && err.contains("fault code") && err.contains("--fault"),
        "{err}"
    );
    for (option, value, says) in [
        ("--fault", "OR007@9", "@9"),
        ("--fault", "OR007", "@3, @6 or @12"),
        ("--fault", "IR010", "007, 014, 021, 028"),
        ("--position", "5", "3, 6 or 12"),
    ] {
        let err = fails_with_2(&["cwru", s(&unnamed), option, value, "--out", s(&dir)]);
        assert!(
            err.contains(value) && err.contains(says),
            "{option} {value}: {err}"
        );
    }
    let err = fails_with_2(&[
        "cwru",
        s(&unnamed),
        "--fault",
        "IR007",
        "--position",
        "3",
        "--out",
        s(&dir),
    ]);
    assert!(err.contains("outer-race"), "{err}");

    // a record without RPM (CWRU's 028 ones) takes the nominal speed of its motor load
    let no_rpm = dir.join("204_IR028_2hp_DE12k.mat");
    write_mat(&no_rpm, &[("X204_DE_time", &signal)]);
    let (report, out) = cwru(&no_rpm, &dir.join("no-rpm"), "0.05", &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("warning") && stderr.contains("1750"),
        "{stderr}"
    );
    assert_eq!(report["rpm"].as_f64(), Some(1750.0));
    assert_eq!(
        report["simulated"]["case"]["rpm_source"],
        "nominal for 2 hp"
    );
    assert_eq!(report["simulated"]["case"]["load_hp"].as_f64(), Some(2.0));
    assert!((report["simulated"]["defect_width_mm"].as_f64().unwrap() - 0.7112).abs() < 1e-12);
    assert!(report["warnings"].as_array().unwrap().len() == 1);
    // the load rule: more load at 2 hp than at 0 hp
    let zero_hp = report["simulated"]["case"]["defaults"]["load"]["static_load"]
        .as_f64()
        .unwrap();
    assert!(report["simulated"]["load_n"].as_f64().unwrap() > zero_hp);

    // every part of the case can be overridden
    let overrides = [
        "--fault",
        "OR014@3",
        "--position",
        "12",
        "--defect-width-mm",
        "0.3",
        "--load-hp",
        "0",
        "--load-x",
        "250",
        "--rpm",
        "1600",
    ];
    let (report, _) = cwru(&no_rpm, &dir.join("overridden"), "0.05", &overrides);
    assert_eq!(report["fault_code"], "OR014@12");
    assert_eq!(report["rpm"].as_f64(), Some(1600.0));
    assert_eq!(report["simulated"]["load_n"].as_f64(), Some(250.0));
    assert_eq!(report["simulated"]["defect_width_mm"].as_f64(), Some(0.3));
    assert_eq!(report["simulated"]["case"]["rpm_source"], "option");
    assert!(report["warnings"].as_array().unwrap().is_empty());
}

#[test]
fn cwru_rejects_bad_files_with_exit_code_2_naming_the_problem() {
    let dir = scratch("cwru-errors");
    let text = dir.join("notes.mat");
    std::fs::write(&text, "not a MAT-file at all").unwrap();
    let err = fails_with_2(&["cwru", s(&text), "--out", s(&dir)]);
    assert!(
        err.contains("notes.mat") && err.contains("MAT-file"),
        "{err}"
    );

    let err = fails_with_2(&["cwru", s(&dir.join("absent.mat")), "--out", s(&dir)]);
    assert!(err.contains("absent.mat"), "{err}");

    let signal: Vec<f64> = (0..4000).map(|k| (k as f64 * 0.3).sin()).collect();
    let no_de = dir.join("200_IR007_0hp_fan_only.mat");
    write_mat(&no_de, &[("X200_FE_time", &signal), ("X200RPM", &[1750.0])]);
    let err = fails_with_2(&["cwru", s(&no_de), "--out", s(&dir)]);
    assert!(
        err.contains("200_IR007_0hp_fan_only.mat") && err.contains("_DE_time"),
        "{err}"
    );
    let err = fails_with_2(&["cwru", s(&no_de), "--channel", "BA", "--out", s(&dir)]);
    assert!(err.contains("_BA_time"), "{err}");

    let mut broken = signal.clone();
    broken[1234] = f64::NAN;
    let nan = dir.join("201_IR007_0hp_nan.mat");
    write_mat(&nan, &[("X201_DE_time", &broken), ("X201RPM", &[1750.0])]);
    let err = fails_with_2(&["cwru", s(&nan), "--out", s(&dir)]);
    assert!(
        err.contains("201_IR007_0hp_nan.mat") && err.contains("non-finite") && err.contains("1234"),
        "{err}"
    );
}

// ---- the trends the physics predicts (MODEL.md 13), on simulated signals -------------------

/// Height of the larger of the two lines at `centre` ± `offset` over the line at `centre` \[dB\].
fn sideband_db(spectrum: &[(f64, f64)], centre: f64, offset: f64, tolerance: f64) -> f64 {
    let line = line_near(spectrum, centre, tolerance).1;
    let side = line_near(spectrum, centre - offset, tolerance)
        .1
        .max(line_near(spectrum, centre + offset, tolerance).1);
    db(side / line)
}

/// Under a load fixed in space (no unbalance) every ball meets an outer-race defect in the load
/// zone alike, while an inner-race defect turns through the load zone once per revolution.
#[test]
fn an_outer_race_line_is_bpfo_without_shaft_sidebands_an_inner_race_line_carries_them() {
    let still = ["--duration", "1", "--rotating-load", "0"];
    let (outer, outer_env) = case("trend-or", "OR007@6", &still);
    let (inner, inner_env) = case("trend-ir", "IR007", &still);
    let fr = outer["shaft_hz"].as_f64().unwrap();
    let bpfo = outer["bpfo_hz"].as_f64().unwrap();
    let bpfi = inner["bpfi_hz"].as_f64().unwrap();
    let tolerance = 1.5; // Hz: 1 s gives 1 Hz bins
    let (line, amplitude) = line_near(&outer_env, bpfo, 0.02 * bpfo);
    assert!(
        (line - bpfo).abs() <= 0.02 * bpfo,
        "outer race line {line} Hz, BPFO {bpfo}"
    );
    assert!(db(amplitude / floor_near(&outer_env, bpfo)) > 14.0);
    let outer_sidebands = sideband_db(&outer_env, line, fr, tolerance);
    let inner_line = line_near(&inner_env, bpfi, 0.02 * bpfi).0;
    let inner_sidebands = sideband_db(&inner_env, inner_line, fr, tolerance);
    assert!(
        outer_sidebands < -12.0,
        "outer race: BPFO ± f_r at {outer_sidebands:.1} dB of the line"
    );
    assert!(
        inner_sidebands > -12.0,
        "inner race: BPFI ± f_r at {inner_sidebands:.1} dB of the line"
    );
    assert!(inner_sidebands > outer_sidebands + 6.0);
}

#[test]
fn a_ball_line_is_twice_bsf_with_cage_sidebands() {
    let (ball, env) = case("trend-ball", "B007", &["--duration", "2"]);
    let bsf2 = 2.0 * ball["bsf_hz"].as_f64().unwrap();
    let ftf = ball["ftf_hz"].as_f64().unwrap();
    let (line, amplitude) = line_near(&env, bsf2, 0.02 * bsf2);
    assert!(
        (line - bsf2).abs() <= 0.02 * bsf2,
        "ball line {line} Hz, 2xBSF {bsf2}"
    );
    assert!(db(amplitude / floor_near(&env, bsf2)) > 14.0);
    // the defective ball travels with the cage through the load zone: AM at FTF
    let sidebands = sideband_db(&env, line, ftf, 1.0);
    assert!(
        sidebands > -12.0,
        "2xBSF ± FTF at {sidebands:.1} dB of the line"
    );
}

#[test]
fn a_larger_defect_gives_a_larger_sensor_rms() {
    let rms = |code: &str| {
        case(&format!("trend-size-{code}"), code, &["--duration", "0.5"]).0["simulated"]
            ["statistics"]["rms"]
            .as_f64()
            .unwrap()
    };
    for (small, large) in [("IR007", "IR021"), ("OR007@6", "OR021@6"), ("B007", "B021")] {
        let (a, b) = (rms(small), rms(large));
        assert!(b > a, "{large}: RMS {b} g, {small}: {a} g");
    }
}

#[test]
fn slip_smears_the_fault_harmonics_but_keeps_the_line_at_bpfo() {
    // 2 s: 0.5 Hz bins; no noise, so that only slip changes the lines
    let run = |slip: &str| {
        case(
            &format!("trend-slip-{slip}"),
            "OR007@6",
            &["--duration", "2", "--slip", slip, "--sensor-noise", "0"],
        )
    };
    let (report, sharp) = run("0");
    let (_, smeared) = run("0.02");
    let (_, more) = run("0.04");
    let bpfo = report["bpfo_hz"].as_f64().unwrap();
    // the share of the envelope power within ±1 Hz of the harmonics 1..=4 of the line, of the
    // power within ±FTF around them: 1 for a periodic signal, less when the passes wander
    let ftf = report["ftf_hz"].as_f64().unwrap();
    let concentration = |spectrum: &[(f64, f64)]| {
        let line = line_near(spectrum, bpfo, 0.02 * bpfo).0;
        let power = |centre: f64, half: f64| -> f64 {
            spectrum
                .iter()
                .filter(|(f, _)| (f - centre).abs() <= half)
                .map(|p| p.1 * p.1)
                .sum()
        };
        let (near, around): (f64, f64) = (1..=4)
            .map(|k| {
                let c = k as f64 * line;
                (power(c, 1.0), power(c, ftf))
            })
            .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
        (line, near / around)
    };
    let (line0, c0) = concentration(&sharp);
    let (line1, c1) = concentration(&smeared);
    let (line2, c2) = concentration(&more);
    for line in [line0, line1, line2] {
        assert!(
            (line - bpfo).abs() <= 0.02 * bpfo,
            "line {line} Hz, BPFO {bpfo} Hz"
        );
    }
    // a pass-time jitter of σ = slip × pass period keeps exp(−(2πkσ)²) of harmonic k in its
    // line: 0.98..0.78 for k = 1..4 at slip 0.02
    assert!(
        c0 > 0.98,
        "slip 0 keeps {c0:.3} of the harmonic power in the lines"
    );
    assert!(
        c1 < c0 - 0.02 && c2 < c1 - 0.02,
        "share of the harmonic power in the lines: slip 0 {c0:.3}, 0.02 {c1:.3}, 0.04 {c2:.3}"
    );
}
