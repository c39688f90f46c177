//! Golden tests of the `bearing` command: output columns and keys, the CWRU results of issue 4,
//! error exit codes, and a resumable sweep whose conclusions follow its data.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

const STATISTICS: [&str; 8] = [
    "rms",
    "abs_mean",
    "sqrt_amplitude",
    "peak",
    "kurtosis_factor",
    "impulse_factor",
    "crest_factor",
    "shape_factor",
];

fn bearing(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bearing"))
        .args(args)
        .output()
        .expect("the bearing binary runs")
}

fn ok(args: &[&str]) -> Output {
    let out = bearing(args);
    assert!(
        out.status.success(),
        "bearing {args:?} failed: {}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn fails_with_2(args: &[&str]) -> String {
    let out = bearing(args);
    assert_eq!(out.status.code(), Some(2), "bearing {args:?}: {out:?}");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A fresh directory under the target dir, unique per test.
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A CWRU file from ../shared/data/cwru beside the repository (or $BEARING_CWRU_DIR).
fn data(file: &str) -> PathBuf {
    let dir = std::env::var_os("BEARING_CWRU_DIR").map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/cwru"),
        PathBuf::from,
    );
    let path = dir.join(file);
    assert!(
        path.exists(),
        "{} not found: the CWRU data lives in ../shared/data/cwru beside the repository, or set \
         BEARING_CWRU_DIR",
        path.display()
    );
    path
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn assert_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    assert!(
        bytes.len() > 10_000,
        "{} is suspiciously small",
        path.display()
    );
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Rounds to 3 significant digits.
fn sig3(v: f64) -> f64 {
    let scale = 10f64.powf(2.0 - v.abs().log10().floor());
    (v * scale).round() / scale
}

#[test]
fn simulate_writes_every_output_column_and_the_statistics_keys() {
    let dir = scratch("simulate");
    ok(&[
        "simulate",
        "--duration",
        "0.05",
        "--settle",
        "0.02",
        "--out",
        s(&dir),
    ]);
    let csv = std::fs::read_to_string(dir.join("signal.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time,x,y,vx,vy,ax,ay,contact_force_x,contact_force_y,contact_force,max_ball_load,\
         loaded_balls,defect_excitation,shaft_angle,cage_angle,bpfi,bpfo,ftf,bsf"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 600, "0.05 s at 12 kHz");
    assert!(
        (rows[0][0] - 0.02).abs() < 1e-12,
        "records start after settling"
    );
    assert!((rows[1][0] - rows[0][0] - 1.0 / 12_000.0).abs() < 1e-12);
    assert!(rows
        .iter()
        .all(|r| r.len() == 19 && r.iter().all(|v| v.is_finite())));
    assert!((rows[0][15] - 162.78).abs() < 0.01, "bpfi column");

    let stats = read_json(&dir.join("statistics.json"));
    for key in STATISTICS {
        let v = stats[key]
            .as_f64()
            .unwrap_or_else(|| panic!("{key} missing"));
        assert!(v.is_finite() && v > 0.0, "{key} = {v}");
    }
    for key in [
        "bpfi_hz",
        "bpfo_hz",
        "ftf_hz",
        "bsf_hz",
        "shaft_frequency_hz",
    ] {
        assert!(stats[key].as_f64().is_some(), "{key} missing");
    }
    assert!((stats["bpfi_hz"].as_f64().unwrap() - 162.78).abs() < 0.01);
    let crest = stats["crest_factor"].as_f64().unwrap();
    let ratio = stats["peak"].as_f64().unwrap() / stats["rms"].as_f64().unwrap();
    assert!((crest - ratio).abs() < 1e-9 * crest);
    assert_png(&dir.join("signal.png"));
    let spectrum = std::fs::read_to_string(dir.join("spectrum.csv")).unwrap();
    assert_eq!(
        spectrum.lines().next().unwrap(),
        "frequency_hz,amplitude,envelope_amplitude"
    );
    assert_eq!(
        spectrum.lines().count(),
        1 + 301,
        "N/2 + 1 bins for N = 600"
    );
}

#[test]
fn simulate_reads_a_parameter_file_and_options_override_it() {
    let dir = scratch("params");
    let params = dir.join("bearing.toml");
    std::fs::write(
        &params,
        "speed_rpm = 3000\ndefect_width_mm = 0.5\nball_count = 12\nsolver = \"newmark\"\nnewmark_step = 5e-6\n",
    )
    .unwrap();
    let out = dir.join("run");
    ok(&[
        "simulate",
        "--params",
        s(&params),
        "--ball-count",
        "8",
        "--duration",
        "0.02",
        "--settle",
        "0.01",
        "--out",
        s(&out),
    ]);
    let stats = read_json(&out.join("statistics.json"));
    let run = &stats["run"];
    assert_eq!(run["speed_rpm"].as_f64().unwrap().round(), 3000.0);
    assert_eq!(run["params"]["ball_count"], 8, "the command line wins");
    assert_eq!(run["solver"], "newmark");
    // BPFI = Z f_r (1 + γ)/2 with Z = 8 at 50 Hz
    let gamma = 8.0 / 38.5;
    assert!((stats["bpfi_hz"].as_f64().unwrap() - 8.0 * 50.0 * (1.0 + gamma) / 2.0).abs() < 1e-6);

    std::fs::write(&params, "speed = 3000\n").unwrap();
    let err = fails_with_2(&["simulate", "--params", s(&params), "--out", s(&out)]);
    assert!(
        err.contains("bearing.toml") && err.contains("speed"),
        "{err}"
    );
    let err = fails_with_2(&["simulate", "--defect-width-mm", "9", "--out", s(&out)]);
    assert!(err.contains("defect_width"), "{err}");
    let err = fails_with_2(&["simulate", "--duration", "0", "--out", s(&out)]);
    assert!(err.contains("--duration"), "{err}");
}

#[test]
fn plot_draws_an_fmpy_result_file() {
    let dir = scratch("plot");
    let csv = dir.join("result.csv");
    let mut text = String::from("\"time\",\"x\",\"y\",\"vx\",\"vy\",\"ax\",\"ay\"\n");
    for k in 0..1200 {
        let t = k as f64 / 12_000.0;
        let w = 2.0 * std::f64::consts::PI * 30.0 * t;
        text.push_str(&format!(
            "{t},{},{},0,0,{},0\n",
            2.9e-5 + 1e-7 * w.cos(),
            1e-7 * w.sin(),
            (w * 40.0).sin()
        ));
    }
    std::fs::write(&csv, text).unwrap();
    let png = dir.join("result.png");
    ok(&["plot", s(&csv), "--out", s(&png)]);
    assert_png(&png);

    std::fs::write(&csv, "\"time\",\"x\"\n0,1\n1,2\n").unwrap();
    let err = fails_with_2(&["plot", s(&csv), "--out", s(&png)]);
    assert!(err.contains("result.csv") && err.contains("ax"), "{err}");
}

#[test]
fn cwru_inner_race_file_105_gives_161_7_hz_and_inner_race() {
    let dir = scratch("cwru105");
    ok(&[
        "cwru",
        s(&data("105_IR007_0hp_DE12k.mat")),
        "--out",
        s(&dir),
        "--simulated-duration",
        "0.25",
    ]);
    let report = read_json(&dir.join("report.json"));
    assert_eq!(report["rpm"].as_f64(), Some(1797.0));
    assert_eq!(report["sample_rate"].as_f64(), Some(12_000.0));
    assert!((report["bpfi_hz"].as_f64().unwrap() - 162.78).abs() < 0.01);
    let peak = report["envelope_peak_hz"].as_f64().unwrap();
    assert!((peak - 161.7).abs() <= 0.5, "envelope peak {peak} Hz");
    assert_eq!(report["diagnosis"], "inner race");
    for side in ["measured", "simulated"] {
        for key in STATISTICS {
            assert!(
                report[side]["statistics"][key].as_f64().is_some(),
                "{side}.statistics.{key} missing"
            );
        }
    }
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
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        assert_eq!(
            text.lines().next(),
            Some("frequency_hz,envelope_amplitude_g")
        );
    }

    // the rule is not fitted to the drive-end channel: the fan-end accelerometer agrees
    let fan_end = dir.join("fe");
    ok(&[
        "cwru",
        s(&data("105_IR007_0hp_DE12k.mat")),
        "--channel",
        "FE",
        "--out",
        s(&fan_end),
        "--simulated-duration",
        "0.1",
    ]);
    let report = read_json(&fan_end.join("report.json"));
    assert_eq!(report["variable"], "X105_FE_time");
    assert_eq!(report["diagnosis"], "inner race");
}

#[test]
fn cwru_healthy_file_97_at_48_khz_gives_none() {
    let dir = scratch("cwru97");
    ok(&[
        "cwru",
        s(&data("097_normal_0hp_48k.mat")),
        "--sample-rate",
        "48000",
        "--out",
        s(&dir),
        "--simulated-duration",
        "0.25",
    ]);
    let report = read_json(&dir.join("report.json"));
    assert_eq!(report["diagnosis"], "none");
    assert_eq!(report["rpm"].as_f64(), Some(1796.0));
    assert_eq!(report["sample_rate"].as_f64(), Some(48_000.0));
    assert_eq!(report["decimation_factor"].as_u64(), Some(4));
    assert_eq!(report["analysis_sample_rate"].as_f64(), Some(12_000.0));
}

/// A MATLAB 5 MAT-file with one double column per (name, values), uncompressed.
fn write_mat(path: &Path, arrays: &[(&str, &[f64])]) {
    fn tag(out: &mut Vec<u8>, data_type: u32, bytes: u32) {
        out.extend(data_type.to_le_bytes());
        out.extend(bytes.to_le_bytes());
    }
    fn pad(out: &mut Vec<u8>) {
        while out.len() % 8 != 0 {
            out.push(0);
        }
    }
    let mut file = vec![b' '; 116];
    file[..24].copy_from_slice(b"MATLAB 5.0 MAT-file test");
    file.extend([0u8; 8]);
    file.extend(0x0100u16.to_le_bytes());
    file.extend(b"IM");
    for (name, values) in arrays {
        let mut body = Vec::new();
        tag(&mut body, 6, 8); // miUINT32 array flags
        body.extend(6u32.to_le_bytes()); // mxDOUBLE_CLASS
        body.extend(0u32.to_le_bytes());
        tag(&mut body, 5, 8); // miINT32 dimensions
        body.extend((values.len() as i32).to_le_bytes());
        body.extend(1i32.to_le_bytes());
        tag(&mut body, 1, name.len() as u32); // miINT8 name
        body.extend(name.as_bytes());
        pad(&mut body);
        tag(&mut body, 9, (values.len() * 8) as u32); // miDOUBLE
        for v in *values {
            body.extend(v.to_le_bytes());
        }
        pad(&mut body);
        tag(&mut file, 14, body.len() as u32); // miMATRIX
        file.extend(body);
    }
    std::fs::write(path, file).unwrap();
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
    let no_de = dir.join("200_fan_only.mat");
    write_mat(&no_de, &[("X200_FE_time", &signal), ("X200RPM", &[1750.0])]);
    let err = fails_with_2(&["cwru", s(&no_de), "--out", s(&dir)]);
    assert!(
        err.contains("200_fan_only.mat") && err.contains("_DE_time"),
        "{err}"
    );
    let err = fails_with_2(&["cwru", s(&no_de), "--channel", "BA", "--out", s(&dir)]);
    assert!(err.contains("_BA_time"), "{err}");

    let mut broken = signal.clone();
    broken[1234] = f64::NAN;
    let nan = dir.join("201_nan.mat");
    write_mat(&nan, &[("X201_DE_time", &broken), ("X201RPM", &[1750.0])]);
    let err = fails_with_2(&["cwru", s(&nan), "--out", s(&dir)]);
    assert!(
        err.contains("201_nan.mat") && err.contains("non-finite") && err.contains("1234"),
        "{err}"
    );

    let no_rpm = dir.join("202_no_rpm.mat");
    write_mat(&no_rpm, &[("X202_DE_time", &signal)]);
    let err = fails_with_2(&["cwru", s(&no_rpm), "--out", s(&dir)]);
    assert!(err.contains("RPM") && err.contains("--rpm"), "{err}");
}

fn csv_rows(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(str::to_string)
        .collect()
}

#[test]
fn sweep_writes_figures_resumes_and_draws_conclusions_from_its_data() {
    let dir = scratch("sweep");
    let args = [
        "sweep",
        "--figure",
        "all",
        "--thin",
        "8",
        "--duration",
        "0.05",
        "--settle",
        "0.02",
        "--out",
    ];
    let run = |extra: &[&str]| {
        let mut a: Vec<&str> = args.to_vec();
        a.push(s(&dir));
        a.extend(extra);
        String::from_utf8_lossy(&ok(&a).stdout).into_owned()
    };
    let first = run(&[]);
    assert!(first.contains("39 runs"), "{first}");
    let header = "width_mm,speed_rpm,load_n,peak,abs_mean,rms,sqrt_amplitude,kurtosis_factor,\
                  impulse_factor,crest_factor,shape_factor";
    for (stem, rows) in [("fig9", 12), ("fig10", 15), ("fig11", 12)] {
        let csv = dir.join(format!("{stem}.csv"));
        let text = std::fs::read_to_string(&csv).unwrap();
        assert_eq!(text.lines().next().unwrap(), header);
        assert_eq!(csv_rows(&csv).len(), rows, "{stem}");
        assert_png(&dir.join(format!("{stem}.png")));
    }
    let md = std::fs::read_to_string(dir.join("conclusions.md")).unwrap();
    for n in 1..=5 {
        assert!(
            md.contains(&format!("\n## {n}. ")),
            "conclusion {n} missing:\n{md}"
        );
    }
    assert_eq!(md.matches("Verdict: **").count(), 5);

    // interrupt: lose three rows and leave a torn line; mark a kept row so recomputing shows
    let fig10 = dir.join("fig10.csv");
    let mut rows = csv_rows(&fig10);
    rows.truncate(rows.len() - 3);
    let mut cells: Vec<String> = rows[0].split(',').map(str::to_string).collect();
    cells[3] = "123456".into();
    rows[0] = cells.join(",");
    std::fs::write(
        &fig10,
        format!("{header}\n{}\n2,15500,300,1.0,2.", rows.join("\n")),
    )
    .unwrap();
    let second = run(&[]);
    assert!(
        second.contains("3 runs") && second.contains("36 already done"),
        "{second}"
    );
    let rows = csv_rows(&fig10);
    assert_eq!(rows.len(), 15);
    let peak = |r: &String| r.split(',').nth(3).unwrap().parse::<f64>().unwrap();
    assert!(
        rows.iter().any(|r| peak(r) == 123_456.0),
        "finished rows kept"
    );

    // the conclusions follow the data: make every dimensionless value fall with load
    let fig11 = dir.join("fig11.csv");
    let rewritten: Vec<String> = csv_rows(&fig11)
        .iter()
        .map(|r| {
            let mut c: Vec<String> = r.split(',').map(str::to_string).collect();
            let load: f64 = c[2].parse().unwrap();
            for cell in c.iter_mut().skip(7) {
                *cell = format!("{}", 10.0 - load / 1000.0);
            }
            c.join(",")
        })
        .collect();
    std::fs::write(&fig11, format!("{header}\n{}\n", rewritten.join("\n"))).unwrap();
    let third = run(&[]);
    assert!(third.contains("0 runs"), "{third}");
    let md = std::fs::read_to_string(dir.join("conclusions.md")).unwrap();
    let c5 = md.split("\n## 5. ").nth(1).unwrap();
    assert!(c5.contains("Verdict: **agrees**"), "{c5}");

    // other settings in the same directory are refused rather than mixed
    let mut a: Vec<&str> = args.to_vec();
    a[6] = "0.06"; // --duration
    a.push(s(&dir));
    let err = fails_with_2(&a);
    assert!(err.contains("--restart"), "{err}");
    let err = fails_with_2(&["sweep", "--speed-rpm", "3000", "--out", s(&dir)]);
    assert!(err.contains("speed_rpm") && err.contains("grid"), "{err}");
}
