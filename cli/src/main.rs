//! `bearing`: simulate the inner-race defect model, repeat the paper's parameter studies
//! (Figs. 9–11) and compare with CWRU measurements (Figs. 7–8).

mod conclusions;
mod csvplot;
mod cwru;
mod error;
mod files;
mod identify;
mod mat;
mod matching;
mod options;
mod plot;
mod psd;
mod run;
#[cfg(test)]
mod scratch;
mod simulate;
mod sweep;

use std::path::PathBuf;
use std::process::ExitCode;

use bearing::signal::Band;
use clap::{Parser, Subcommand, ValueEnum};

use crate::error::CliError;
use crate::options::{BearingOptions, ModelSetup};
use crate::run::{on_threads, RunSpec};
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

impl RecordOptions {
    /// The run of `setup` these options sample, validated.
    fn spec(&self, setup: ModelSetup) -> Result<RunSpec, CliError> {
        let spec = RunSpec {
            params: setup.params,
            inputs: setup.inputs,
            settings: setup.settings,
            settle: self.settle,
            duration: self.duration,
            sample_rate: self.sample_rate,
        };
        spec.validate()?;
        Ok(spec)
    }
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
        /// The file's sample rate [Hz] (default: from the name, `48k` = 48000, else 12000).
        #[arg(long)]
        sample_rate: Option<f64>,
        /// Records sampled at an integer multiple of this rate are decimated to it before the
        /// analysis [Hz]; 0 = analyse at the file's rate.
        #[arg(long, default_value_t = 12_000.0)]
        analysis_rate: f64,
        /// Band-pass LOW:HIGH [Hz] of both signals before enveloping (e.g. around the sensor
        /// resonance).
        #[arg(long, value_parser = parse_band)]
        band: Option<Band>,
        /// Fault of the simulated case, as a CWRU fault code (IR007, OR021@6, B014, normal)
        /// instead of the one in the file name.
        #[arg(long, value_parser = matching::FaultCode::parse)]
        fault: Option<matching::FaultCode>,
        /// Defect width of the simulated case [mm] instead of the fault code's size.
        #[arg(long)]
        defect_width_mm: Option<f64>,
        /// Outer-race position of the simulated case: 3, 6 (in the load zone) or 12 o'clock.
        #[arg(long, value_parser = parse_position)]
        position: Option<matching::ClockPosition>,
        /// Motor load [hp] instead of the file name's `_<n>hp` (sets the radial load by the
        /// load rule, and the speed when the record stores none).
        #[arg(long)]
        load_hp: Option<f64>,
        /// Radial load of the simulated case [N] instead of the load rule's.
        #[arg(long)]
        load_x: Option<f64>,
        /// Shaft speed [rpm] instead of the file's X…RPM.
        #[arg(long)]
        rpm: Option<f64>,
        /// Length of the simulated record [s] (after 0.2 s of settling).
        #[arg(long, default_value_t = 1.0)]
        simulated_duration: f64,
    },
    /// Simulate the matching case of a CWRU fault code without a record (the identified
    /// defaults): DIR/report.json, DIR/signal.csv (sensor acceleration, g), DIR/envelope.csv.
    Case {
        /// CWRU fault code: IR007, OR021@6, B014, normal.
        #[arg(value_parser = matching::FaultCode::parse)]
        fault: matching::FaultCode,
        /// Output directory.
        #[arg(long, default_value = "out/case")]
        out: PathBuf,
        /// Defect width [mm] instead of the fault code's size.
        #[arg(long)]
        defect_width_mm: Option<f64>,
        /// Motor load [hp] (radial load by the load rule).
        #[arg(long, default_value_t = 0.0)]
        load_hp: f64,
        /// Radial load [N] instead of the load rule's.
        #[arg(long)]
        load_x: Option<f64>,
        /// Shaft speed [rpm] (default: CWRU's nominal speed of the motor load).
        #[arg(long)]
        rpm: Option<f64>,
        /// Rotating (unbalance) load at 1797 rpm [N] instead of the identified default (sets the
        /// eccentricity; the load grows with the speed squared).
        #[arg(long)]
        rotating_load: Option<f64>,
        /// Slip [-] instead of the identified default.
        #[arg(long)]
        slip: Option<f64>,
        /// Seed of the slip and noise sequences.
        #[arg(long)]
        seed: Option<u64>,
        /// Sensor noise [m/s² RMS] instead of the identified default.
        #[arg(long)]
        sensor_noise: Option<f64>,
        /// Length of the simulated record [s] (after 0.2 s of settling).
        #[arg(long, default_value_t = 1.0)]
        duration: f64,
        /// Sample rate [Hz].
        #[arg(long, default_value_t = 12_000.0)]
        sample_rate: f64,
    },
    /// Identify the matching cases' housing, sensor, load, slip and noise defaults from the CWRU
    /// records in DIR (drive-end channels): prints the fit, writes DIR_OUT/identify.json and
    /// DIR_OUT/psd.png.
    Identify {
        /// Directory of CWRU MAT-files (named <no>_<code>_<load>hp_<rate>.mat).
        data: PathBuf,
        /// Output directory.
        #[arg(long, default_value = "out/identify")]
        out: PathBuf,
        /// Simulated length of each grid run [s] (after 0.2 s of settling).
        #[arg(long, default_value_t = 0.5)]
        duration: f64,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
    },
}

fn parse_position(s: &str) -> Result<matching::ClockPosition, String> {
    s.trim()
        .trim_start_matches('@')
        .parse::<u32>()
        .ok()
        .and_then(matching::ClockPosition::from_hour)
        .ok_or_else(|| format!("`{s}`: the outer-race position is 3, 6 or 12 (o'clock)"))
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
            let spec = record.spec(bearing.resolved()?.to_model()?)?;
            let report = simulate::simulate(&spec, &out)?;
            say!(
                "wrote {0}/signal.csv, {0}/statistics.json, {0}/signal.png\n\
                 kurtosis {1:.3}, crest factor {2:.3}, RMS {3:.4} m/s², BPFI {4:.2} Hz",
                out.display(),
                report.statistics.kurtosis_factor,
                report.statistics.crest_factor,
                report.statistics.rms,
                report.pass_frequencies.bpfi_hz,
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
            let spec = record.spec(resolved.to_model()?)?;
            let figures = match figure {
                FigureChoice::Nine => vec![Figure::Fig9],
                FigureChoice::Ten => vec![Figure::Fig10],
                FigureChoice::Eleven => vec![Figure::Fig11],
                FigureChoice::All => vec![Figure::Fig9, Figure::Fig10, Figure::Fig11],
            };
            let job = SweepJob {
                figures: figures.clone(),
                out: out.clone(),
                record: spec,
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
                files::write_text(&out.join("conclusions.md"), &md)?;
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
            band,
            fault,
            defect_width_mm,
            position,
            load_hp,
            load_x,
            rpm,
            simulated_duration,
        } => {
            let job = cwru::CwruJob {
                file,
                out: out.clone(),
                channel,
                sample_rate,
                analysis_rate,
                band,
                choice: matching::CaseChoice {
                    fault,
                    defect_width_mm,
                    position,
                    load_hp,
                    load_n: load_x,
                    rpm,
                },
                defaults: matching::MatchingDefaults::default(),
                simulated_duration,
            };
            let report = cwru::cwru(&job)?;
            let c = &report.criteria;
            let verdict = |met: Option<bool>| match met {
                Some(true) => "met",
                Some(false) => "not met",
                None => "n/a",
            };
            say!(
                "{}: {} at {} rpm; envelope peak measured {:.2} Hz, simulated {:.2} Hz ({}); \
                 diagnosis measured {}, simulated {}\n\
                 RMS measured {:.4} g, simulated {:.4} g ({}); kurtosis measured {:.2}, \
                 simulated {:.2} ({})\nwrote {}/report.json, {}/cwru.png",
                job.file.display(),
                report.fault_code,
                report.rpm,
                report.measured.envelope_peak_hz,
                report.simulated.signal.envelope_peak_hz,
                verdict(c.envelope_line.met),
                report.measured.diagnosis.name(),
                report.simulated.signal.diagnosis.name(),
                c.rms.measured,
                c.rms.simulated,
                verdict(c.rms.met),
                c.kurtosis.measured,
                c.kurtosis.simulated,
                verdict(c.kurtosis.met),
                out.display(),
                out.display()
            );
        }
        Command::Case {
            fault,
            out,
            defect_width_mm,
            load_hp,
            load_x,
            rpm,
            rotating_load,
            slip,
            seed,
            sensor_noise,
            duration,
            sample_rate,
        } => {
            let hp_rpm = matching::LoadRule::nominal_rpm(load_hp.round().max(0.0) as u32);
            let rpm = rpm.or(hp_rpm);
            let mut defaults = matching::MatchingDefaults::default();
            if let Some(load) = rotating_load {
                if !(load.is_finite() && load >= 0.0) {
                    return Err(CliError::Usage(format!(
                        "--rotating-load {load}: must be >= 0 N"
                    )));
                }
                defaults.eccentricity = matching::eccentricity_for(load);
            }
            defaults.slip = slip.unwrap_or(defaults.slip);
            defaults.seed = seed.unwrap_or(defaults.seed);
            defaults.sensor_noise = sensor_noise.unwrap_or(defaults.sensor_noise);
            let choice = matching::CaseChoice {
                fault: Some(fault),
                defect_width_mm,
                position: None,
                load_hp: Some(load_hp),
                load_n: load_x,
                rpm,
            };
            let report = cwru::simulate_case(&choice, &defaults, duration, sample_rate, &out)?;
            say!(
                "{}: RMS {:.4} g, kurtosis {:.2}, envelope peak {:.2} Hz, diagnosis {}\nwrote \
                 {5}/report.json, {5}/signal.csv, {5}/envelope.csv",
                report.fault_code,
                report.simulated.statistics.rms,
                report.simulated.statistics.kurtosis_factor,
                report.simulated.envelope_peak_hz,
                report.simulated.diagnosis.name(),
                out.display(),
            );
        }
        Command::Identify {
            data,
            out,
            duration,
            threads,
        } => {
            if !(duration.is_finite() && duration > 0.0) {
                return Err(CliError::Usage(format!(
                    "--duration {duration}: must be > 0 s"
                )));
            }
            let grid = identify::Grid::default();
            let id = on_threads(threads, || identify::identify(&data, &out, &grid, duration))??;
            say!("{}", identify::render(&id, 12));
            say!("wrote {0}/identify.json, {0}/psd.png", out.display());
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
