//! `bearing`: simulate the inner-race defect model, repeat the paper's parameter studies
//! (Figs. 9–11) and compare with CWRU measurements (Figs. 7–8).

mod conclusions;
mod csvplot;
mod cwru;
mod error;
mod mat;
mod options;
mod plot;
mod run;
mod simulate;
mod sweep;

use std::path::PathBuf;
use std::process::ExitCode;

use bearing::signal::Band;
use clap::{Parser, Subcommand, ValueEnum};

use crate::error::CliError;
use crate::options::BearingOptions;
use crate::run::RunSpec;
use crate::sweep::{Figure, SweepJob};

/// Prints a line to stdout, ignoring a closed pipe (`bearing ... | head` must not panic).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

#[derive(Parser, Debug)]
#[command(name = "bearing", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Record options shared by `simulate` and `sweep`.
#[derive(clap::Args, Debug, Clone, Copy)]
struct RecordOptions {
    /// Length of the recorded signal [s].
    #[arg(long, default_value_t = 1.0)]
    duration: f64,
    /// Time simulated and discarded before recording [s].
    #[arg(long, default_value_t = 0.2)]
    settle: f64,
    /// Sample rate of the record [Hz].
    #[arg(long, default_value_t = 12_000.0)]
    sample_rate: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum FigureChoice {
    #[value(name = "9")]
    Nine,
    #[value(name = "10")]
    Ten,
    #[value(name = "11")]
    Eleven,
    All,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// One run: DIR/signal.csv (time and every output), DIR/statistics.json, DIR/signal.png.
    Simulate {
        #[command(flatten)]
        bearing: BearingOptions,
        #[command(flatten)]
        record: RecordOptions,
        /// Output directory.
        #[arg(long, default_value = "out/simulate")]
        out: PathBuf,
    },
    /// Plot a result CSV (time, x, y, ax columns; e.g. from fmpy) as a PNG.
    Plot {
        /// The CSV file.
        csv: PathBuf,
        /// The PNG to write.
        #[arg(long, default_value = "plot.png")]
        out: PathBuf,
    },
    /// The paper's parameter studies: DIR/figN.csv, DIR/figN.png (and DIR/conclusions.md for
    /// `all`). Rerunning continues an interrupted sweep.
    Sweep {
        /// Which figure's grid (MODEL.md section 10).
        #[arg(long, value_enum, default_value = "all")]
        figure: FigureChoice,
        /// Output directory.
        #[arg(long, default_value = "out/sweep")]
        out: PathBuf,
        #[command(flatten)]
        record: RecordOptions,
        /// Keep every N-th value of each grid axis (1 = the paper's grid; for quick looks).
        #[arg(long, default_value_t = 1)]
        thin: usize,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Discard finished rows in DIR and start again.
        #[arg(long)]
        restart: bool,
        /// Fixed bearing parameters (speed, defect width and load come from the grid).
        #[command(flatten)]
        bearing: BearingOptions,
    },
    /// Analyse a CWRU MAT-file: statistics, envelope spectrum, fault lines and diagnosis, beside
    /// a simulation of the matching case: DIR/report.json, DIR/cwru.png.
    Cwru {
        /// The CWRU MAT-file.
        file: PathBuf,
        /// Output directory.
        #[arg(long, default_value = "out/cwru")]
        out: PathBuf,
        /// Accelerometer channel.
        #[arg(long, value_enum, default_value = "DE")]
        channel: mat::Channel,
        /// The file's sample rate [Hz] (48000 for CWRU's 48k sets).
        #[arg(long, default_value_t = 12_000.0)]
        sample_rate: f64,
        /// Records sampled at an integer multiple of this rate are decimated to it before the
        /// analysis [Hz]; 0 = analyse at the file's rate.
        #[arg(long, default_value_t = 12_000.0)]
        analysis_rate: f64,
        /// Shaft speed [rpm] instead of the file's X…RPM.
        #[arg(long)]
        rpm: Option<f64>,
        /// Band-pass LOW:HIGH [Hz] before enveloping (e.g. around a housing resonance).
        #[arg(long, value_parser = parse_band)]
        band: Option<Band>,
        /// Defect width of the simulated case [mm] (default: from the file name, e.g. IR007 =
        /// 0.1778 mm, when an inner-race fault is found; else healthy).
        #[arg(long)]
        defect_width_mm: Option<f64>,
        /// Radial load of the simulated case [N].
        #[arg(long, default_value_t = 300.0)]
        load_x: f64,
        /// Length of the simulated record [s] (after 0.2 s of settling).
        #[arg(long, default_value_t = 1.0)]
        simulated_duration: f64,
    },
}

fn parse_band(s: &str) -> Result<Band, String> {
    let (low, high) = s
        .split_once(':')
        .ok_or_else(|| format!("`{s}`: expected LOW:HIGH in Hz, e.g. 2000:5000"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<f64>()
            .map_err(|_| format!("`{v}` is not a number"))
    };
    let band = Band {
        low: parse(low)?,
        high: parse(high)?,
    };
    if !(band.low >= 0.0 && band.low < band.high) {
        return Err(format!("`{s}`: needs 0 <= LOW < HIGH"));
    }
    Ok(band)
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Simulate {
            bearing,
            record,
            out,
        } => {
            let setup = bearing.resolved()?.to_model()?;
            let spec = RunSpec {
                params: setup.params,
                inputs: setup.inputs,
                settings: setup.settings,
                settle: record.settle,
                duration: record.duration,
                sample_rate: record.sample_rate,
            };
            let report = simulate::simulate(&spec, &out)?;
            say!(
                "wrote {0}/signal.csv, {0}/statistics.json, {0}/signal.png\n\
                 kurtosis {1:.3}, crest factor {2:.3}, RMS {3:.4} m/s², BPFI {4:.2} Hz",
                out.display(),
                report["kurtosis_factor"].as_f64().unwrap_or(f64::NAN),
                report["crest_factor"].as_f64().unwrap_or(f64::NAN),
                report["rms"].as_f64().unwrap_or(f64::NAN),
                report["bpfi_hz"].as_f64().unwrap_or(f64::NAN),
            );
        }
        Command::Plot { csv, out } => {
            csvplot::plot_csv(&csv, &out)?;
            say!("wrote {}", out.display());
        }
        Command::Sweep {
            figure,
            out,
            record,
            thin,
            threads,
            restart,
            bearing,
        } => {
            if thin == 0 {
                return Err(CliError::Usage("--thin 0: must be >= 1".into()));
            }
            if threads == Some(0) {
                return Err(CliError::Usage("--threads 0: must be >= 1".into()));
            }
            let resolved = bearing.resolved()?;
            for (name, given) in [
                ("speed_rpm", resolved.speed_rpm.is_some()),
                ("defect_width_mm", resolved.defect_width_mm.is_some()),
                ("load_x", resolved.load_x.is_some()),
            ] {
                if given {
                    return Err(CliError::Usage(format!(
                        "sweep: `{name}` comes from the figure's grid (MODEL.md section 10); \
                         remove it from the options or the --params file"
                    )));
                }
            }
            let setup = resolved.to_model()?;
            RunSpec {
                params: setup.params,
                inputs: setup.inputs,
                settings: setup.settings,
                settle: record.settle,
                duration: record.duration,
                sample_rate: record.sample_rate,
            }
            .validate()?;
            let figures = match figure {
                FigureChoice::Nine => vec![Figure::Fig9],
                FigureChoice::Ten => vec![Figure::Fig10],
                FigureChoice::Eleven => vec![Figure::Fig11],
                FigureChoice::All => vec![Figure::Fig9, Figure::Fig10, Figure::Fig11],
            };
            let job = SweepJob {
                figures: figures.clone(),
                out: out.clone(),
                setup,
                settle: record.settle,
                duration: record.duration,
                sample_rate: record.sample_rate,
                thin,
                threads,
                restart,
                progress: true,
            };
            let outcome = sweep::run_sweep(&job)?;
            for (figure, rows) in &outcome.rows {
                let png = out.join(format!("{}.png", figure.stem()));
                sweep::plot_figure(*figure, rows, &png)?;
            }
            let total: usize = outcome.rows.values().map(Vec::len).sum();
            say!(
                "{} runs in {:.1} s ({} already done), {} rows in {}",
                outcome.computed,
                outcome.seconds,
                total - outcome.computed,
                total,
                out.display()
            );
            if figure == FigureChoice::All {
                let conclusions = conclusions::evaluate(&outcome.rows);
                let provenance = format!(
                    "{} rows; {} s records at {} Hz after {} s of settling{}",
                    total,
                    record.duration,
                    record.sample_rate,
                    record.settle,
                    if thin > 1 {
                        format!("; grid thinned to every {thin}th value")
                    } else {
                        String::new()
                    }
                );
                let md = conclusions::render_markdown(&conclusions, &provenance);
                let path = out.join("conclusions.md");
                std::fs::write(&path, md).map_err(|e| CliError::io(&path, e))?;
                for c in &conclusions {
                    say!("conclusion {}: {:?}", c.number, c.verdict());
                }
            }
        }
        Command::Cwru {
            file,
            out,
            channel,
            sample_rate,
            analysis_rate,
            rpm,
            band,
            defect_width_mm,
            load_x,
            simulated_duration,
        } => {
            let job = cwru::CwruJob {
                file,
                out: out.clone(),
                channel,
                sample_rate,
                analysis_rate,
                rpm,
                band,
                defect_width_mm,
                load_n: load_x,
                simulated_duration,
            };
            let report = cwru::cwru(&job)?;
            say!(
                "{}: {} rpm, envelope peak {:.2} Hz (BPFI {:.2} Hz), diagnosis: {}\nwrote {}/report.json, {}/cwru.png",
                job.file.display(),
                report["rpm"],
                report["envelope_peak_hz"].as_f64().unwrap_or(f64::NAN),
                report["bpfi_hz"].as_f64().unwrap_or(f64::NAN),
                report["diagnosis"].as_str().unwrap_or("?"),
                out.display(),
                out.display()
            );
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
