//! `bearing sweep`: the paper's parameter studies (MODEL.md section 10, Figs. 9–11), run in
//! parallel, resumable, plotted as eight panels each.

use std::collections::{BTreeMap, HashSet};
use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use bearing::model::{rpm_to_rad_per_s, Inputs};
use bearing::signal::Statistics;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::CliError;
use crate::files::{write_json, write_text};
use crate::plot::{ColorScale, Panel, Series};
use crate::run::{on_threads, RunSpec};

/// One of the paper's three studies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Figure {
    /// Width × speed at 300 N (curves per speed).
    Fig9,
    /// Speed × width at 300 N (curves per width).
    Fig10,
    /// Width × load at 8000 rpm (curves per load).
    Fig11,
}

/// A grid point: defect width \[mm\], shaft speed \[rpm\], radial load F_x \[N\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridPoint {
    /// Defect width W \[mm\].
    pub width_mm: f64,
    /// Shaft speed \[rpm\].
    pub speed_rpm: f64,
    /// Radial load F_x \[N\].
    pub load_n: f64,
}

impl GridPoint {
    /// Key that identifies the point in a CSV regardless of float formatting.
    pub fn key(&self) -> (i64, i64, i64) {
        (
            (self.width_mm * 1e4).round() as i64,
            (self.speed_rpm * 1e2).round() as i64,
            (self.load_n * 1e2).round() as i64,
        )
    }
}

/// A finished run: its grid point and the statistics of its x-acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepRow {
    /// Where it was run.
    pub point: GridPoint,
    /// Statistics of ẍ (dimensional ones in m/s²).
    pub statistics: Statistics,
}

/// Header of figN.csv.
pub fn csv_header() -> String {
    let mut names = vec!["width_mm", "speed_rpm", "load_n"];
    names.extend(Statistics::NAMES);
    names.join(",")
}

impl SweepRow {
    /// One CSV line (no newline).
    pub fn to_csv(self) -> String {
        let p = self.point;
        let mut cells = vec![
            format!("{}", p.width_mm),
            format!("{}", p.speed_rpm),
            format!("{}", p.load_n),
        ];
        cells.extend(self.statistics.values().iter().map(|v| format!("{v:e}")));
        cells.join(",")
    }

    /// Parses a line written by [`SweepRow::to_csv`]; None if it is incomplete or malformed.
    pub fn from_csv(line: &str) -> Option<SweepRow> {
        let values: Vec<f64> = line
            .split(',')
            .map(|c| c.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .ok()?;
        if values.len() != 11 || values.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let mut stats = [0.0; 8];
        stats.copy_from_slice(&values[3..]);
        Some(SweepRow {
            point: GridPoint {
                width_mm: values[0],
                speed_rpm: values[1],
                load_n: values[2],
            },
            statistics: Statistics::from_values(stats),
        })
    }
}

/// `count` values start, start + step, ... computed from the index (no accumulated rounding).
fn steps(start: f64, step: f64, count: usize) -> Vec<f64> {
    (0..count)
        .map(|i| {
            let v = start + step * i as f64;
            (v * 1e6).round() / 1e6
        })
        .collect()
}

impl Figure {
    /// File stem: "fig9", "fig10", "fig11".
    pub fn stem(self) -> &'static str {
        match self {
            Figure::Fig9 => "fig9",
            Figure::Fig10 => "fig10",
            Figure::Fig11 => "fig11",
        }
    }

    /// The grid of MODEL.md section 10, each axis thinned to every `thin`-th value (1 = all;
    /// the last value is always kept so the range stays the same).
    pub fn grid(self, thin: usize) -> Vec<GridPoint> {
        let thin_axis = |v: Vec<f64>| -> Vec<f64> {
            let last = v.len() - 1;
            v.into_iter()
                .enumerate()
                .filter(|(i, _)| i % thin.max(1) == 0 || *i == last)
                .map(|(_, x)| x)
                .collect()
        };
        let mut points = Vec::new();
        match self {
            Figure::Fig9 => {
                for speed in thin_axis(steps(500.0, 1000.0, 16)) {
                    for width in thin_axis(steps(0.0, 0.1, 21)) {
                        points.push((width, speed, 300.0));
                    }
                }
            }
            Figure::Fig10 => {
                for width in thin_axis(steps(0.0, 0.2, 11)) {
                    for speed in thin_axis(steps(500.0, 500.0, 31)) {
                        points.push((width, speed, 300.0));
                    }
                }
            }
            Figure::Fig11 => {
                for load in thin_axis(steps(200.0, 100.0, 14)) {
                    for width in thin_axis(steps(0.0, 0.1, 21)) {
                        points.push((width, 8000.0, load));
                    }
                }
            }
        }
        points
            .into_iter()
            .map(|(width_mm, speed_rpm, load_n)| GridPoint {
                width_mm,
                speed_rpm,
                load_n,
            })
            .collect()
    }

    /// What the curves differ in (the colour bar's label, with unit), and what the x axis is.
    fn axes(self) -> (&'static str, &'static str) {
        match self {
            Figure::Fig9 => ("speed (rpm)", "defect width W (mm)"),
            Figure::Fig10 => ("width W (mm)", "shaft speed (rpm)"),
            Figure::Fig11 => ("load F_x (N)", "defect width W (mm)"),
        }
    }

    fn curve_key(self, p: &GridPoint) -> f64 {
        match self {
            Figure::Fig9 => p.speed_rpm,
            Figure::Fig10 => p.width_mm,
            Figure::Fig11 => p.load_n,
        }
    }

    fn x_of(self, p: &GridPoint) -> f64 {
        match self {
            Figure::Fig10 => p.speed_rpm,
            Figure::Fig9 | Figure::Fig11 => p.width_mm,
        }
    }

    fn title(self) -> &'static str {
        match self {
            Figure::Fig9 => "Fig. 9: statistics of x-acceleration vs defect width, one curve per speed (300 N)",
            Figure::Fig10 => "Fig. 10: statistics of x-acceleration vs shaft speed, one curve per defect width (300 N)",
            Figure::Fig11 => "Fig. 11: statistics of x-acceleration vs defect width, one curve per load (8000 rpm)",
        }
    }
}

/// Curves of a figure: curve key -> points (x, statistics) sorted by x.
pub fn curves(figure: Figure, rows: &[SweepRow]) -> BTreeMap<i64, (f64, Vec<(f64, Statistics)>)> {
    let mut out: BTreeMap<i64, (f64, Vec<(f64, Statistics)>)> = BTreeMap::new();
    for row in rows {
        let key = figure.curve_key(&row.point);
        out.entry((key * 1e4).round() as i64)
            .or_insert_with(|| (key, Vec::new()))
            .1
            .push((figure.x_of(&row.point), row.statistics));
    }
    for (_, points) in out.values_mut() {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out
}

/// Titles of the eight panels (a)–(h), with units.
pub const PANEL_TITLES: [&str; 8] = [
    "(a) peak X_max (m/s²)",
    "(b) absolute mean X_a (m/s²)",
    "(c) RMS X_rms (m/s²)",
    "(d) square-root amplitude X_r (m/s²)",
    "(e) kurtosis factor K_v",
    "(f) impulse factor I_f",
    "(g) crest factor C_f",
    "(h) shape factor S_f",
];

/// Draws figN.png: eight panels, dimensional ones on the top row, one curve per speed/width/load,
/// coloured in order of that parameter (viridis) with a colour bar of its values.
pub fn plot_figure(figure: Figure, rows: &[SweepRow], path: &Path) -> Result<(), CliError> {
    let curves = curves(figure, rows);
    let (curve_label, x_label) = figure.axes();
    let panels: Vec<Panel> = (0..8)
        .map(|s| {
            // the colour bar names the curves
            let series = curves
                .values()
                .enumerate()
                .map(|(c, (_, points))| {
                    let points = points.iter().map(|(x, st)| (*x, st.values()[s])).collect();
                    Series::unlabelled(points, c)
                })
                .collect();
            Panel::new(PANEL_TITLES[s], x_label, Statistics::NAMES[s], series)
        })
        .collect();
    let scale = ColorScale {
        label: curve_label.into(),
        values: curves.values().map(|(key, _)| *key).collect(),
    };
    scale.draw_figure(path, (2200, 1100), figure.title(), (2, 4), &panels)
}

/// What a sweep's rows depend on besides the grid point; stored as DIR/sweep.json so that a
/// resumed sweep never mixes rows made with different settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepSettings {
    /// Fixed parameters, inputs (speed, width and load are replaced per point) and solver.
    pub setup: SetupRecord,
    /// Settling time before the record \[s\].
    pub settle: f64,
    /// Record length \[s\].
    pub duration: f64,
    /// Sample rate \[Hz\].
    pub sample_rate: f64,
    /// Grid thinning (1 = the paper's grid).
    pub thin: usize,
}

/// [`ModelSetup`](crate::options::ModelSetup) as plain data.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetupRecord {
    /// Bearing parameters.
    pub params: bearing::model::BearingParams,
    /// F_y \[N\] (F_x, speed and width come from the grid).
    pub load_y: f64,
    /// Solver settings.
    pub settings: bearing::model::SimulationSettings,
}

/// How to run a sweep.
#[derive(Clone, Debug)]
pub struct SweepJob {
    /// Figures to run.
    pub figures: Vec<Figure>,
    /// Output directory.
    pub out: PathBuf,
    /// The fixed model setup and the sampling of each record; the grid point replaces the
    /// speed, the defect width and F_x.
    pub record: RunSpec,
    /// Grid thinning.
    pub thin: usize,
    /// Worker threads (None: all cores).
    pub threads: Option<usize>,
    /// Discard finished rows and start again.
    pub restart: bool,
    /// Show a progress bar.
    pub progress: bool,
}

/// Reads the complete rows of a figN.csv and rewrites it without a torn last line.
fn load_rows(path: &Path) -> Result<Vec<SweepRow>, CliError> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(CliError::io(path, e)),
    };
    let mut lines: Vec<&str> = text.split('\n').collect();
    // a line not ended by '\n' was being written when the sweep stopped
    lines.pop();
    let mut rows = Vec::new();
    for line in lines.iter().skip(1) {
        if let Some(row) = SweepRow::from_csv(line) {
            rows.push(row);
        }
    }
    Ok(rows)
}

fn write_rows(path: &Path, rows: &[SweepRow]) -> Result<(), CliError> {
    let temporary = path.with_extension("csv.tmp");
    let mut text = csv_header();
    text.push('\n');
    for row in rows {
        text.push_str(&row.to_csv());
        text.push('\n');
    }
    write_text(&temporary, &text)?;
    std::fs::rename(&temporary, path).map_err(|e| CliError::io(path, e))
}

/// Outcome of a sweep: rows per figure (grid order) and how many runs were made now.
#[derive(Debug)]
pub struct SweepOutcome {
    /// Finished rows of each figure, in grid order.
    pub rows: BTreeMap<Figure, Vec<SweepRow>>,
    /// Runs made by this invocation (the rest were already in the files).
    pub computed: usize,
    /// Wall time of the runs \[s\].
    pub seconds: f64,
}

/// Runs the missing grid points of every figure, appending each row as it finishes.
pub fn run_sweep(job: &SweepJob) -> Result<SweepOutcome, CliError> {
    std::fs::create_dir_all(&job.out).map_err(|e| CliError::io(&job.out, e))?;
    let settings = SweepSettings {
        setup: SetupRecord {
            params: job.record.params,
            load_y: job.record.inputs.load_y,
            settings: job.record.settings,
        },
        settle: job.record.settle,
        duration: job.record.duration,
        sample_rate: job.record.sample_rate,
        thin: job.thin,
    };
    let settings_path = job.out.join("sweep.json");
    if let Ok(text) = std::fs::read_to_string(&settings_path) {
        let previous: Option<SweepSettings> = serde_json::from_str(&text).ok();
        if previous.as_ref() != Some(&settings) && !job.restart {
            return Err(CliError::Usage(format!(
                "{} holds a sweep made with other settings ({}); rerun with --restart to \
                 discard it, or choose another --out",
                job.out.display(),
                settings_path.display()
            )));
        }
    }
    write_json(&settings_path, &settings)?;

    let mut pending: Vec<(Figure, GridPoint)> = Vec::new();
    let mut files = BTreeMap::new();
    let mut done_rows: BTreeMap<Figure, Vec<SweepRow>> = BTreeMap::new();
    for &figure in &job.figures {
        let path = job.out.join(format!("{}.csv", figure.stem()));
        let grid = figure.grid(job.thin);
        let grid_keys: HashSet<_> = grid.iter().map(GridPoint::key).collect();
        let existing = if job.restart {
            Vec::new()
        } else {
            load_rows(&path)?
        };
        let mut seen = HashSet::new();
        let kept: Vec<SweepRow> = existing
            .into_iter()
            .filter(|r| grid_keys.contains(&r.point.key()) && seen.insert(r.point.key()))
            .collect();
        write_rows(&path, &kept)?;
        pending.extend(
            grid.iter()
                .filter(|p| !seen.contains(&p.key()))
                .map(|p| (figure, *p)),
        );
        let file = OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(|e| CliError::io(&path, e))?;
        files.insert(figure, (path, Mutex::new(file)));
        done_rows.insert(figure, kept);
    }
    // longest runs (high speed, wide defect) first, so no core idles at the end
    pending.sort_by(|a, b| {
        let cost = |p: &GridPoint| p.speed_rpm * (1.0 + p.width_mm);
        cost(&b.1).total_cmp(&cost(&a.1))
    });

    let bar = if job.progress {
        ProgressBar::new(pending.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40.cyan/blue}] {pos}/{len} runs, {per_sec}, eta {eta}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    let started = std::time::Instant::now();
    let run_all = || -> Vec<Result<(Figure, SweepRow), CliError>> {
        pending
            .par_iter()
            // one run per task: coarser splits left a core idle at the end (19 s instead of 14 s)
            .with_max_len(1)
            .map(|&(figure, point)| {
                let spec = RunSpec {
                    inputs: Inputs {
                        load_x: point.load_n,
                        shaft_speed: rpm_to_rad_per_s(point.speed_rpm),
                        defect_width: point.width_mm * 1e-3,
                        ..job.record.inputs
                    },
                    ..job.record
                };
                let run = || -> Result<SweepRow, CliError> {
                    let ax = spec.x_acceleration()?;
                    Ok(SweepRow {
                        point,
                        statistics: Statistics::of(&ax)?,
                    })
                };
                let row = run().map_err(|e| {
                    CliError::Simulation(format!(
                        "{} at W = {} mm, {} rpm, {} N: {e}",
                        figure.stem(),
                        point.width_mm,
                        point.speed_rpm,
                        point.load_n
                    ))
                })?;
                let (path, file) = &files[&figure];
                let mut file = file.lock().unwrap_or_else(|poison| poison.into_inner());
                writeln!(file, "{}", row.to_csv()).map_err(|e| CliError::io(path, e))?;
                file.flush().map_err(|e| CliError::io(path, e))?;
                bar.inc(1);
                Ok((figure, row))
            })
            .collect()
    };
    let results = on_threads(job.threads, run_all)?;
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    let computed = results.len();
    let mut first_error = None;
    for result in results {
        match result {
            Ok((figure, row)) => done_rows.get_mut(&figure).expect("figure").push(row),
            Err(e) => {
                first_error.get_or_insert(e);
            }
        }
    }
    // rewrite each file in grid order (finished rows only)
    for (&figure, rows) in done_rows.iter_mut() {
        let order: BTreeMap<_, usize> = figure
            .grid(job.thin)
            .iter()
            .enumerate()
            .map(|(i, p)| (p.key(), i))
            .collect();
        rows.sort_by_key(|r| order[&r.point.key()]);
        write_rows(&files[&figure].0, rows)?;
    }
    if let Some(e) = first_error {
        return Err(e);
    }
    Ok(SweepOutcome {
        rows: done_rows,
        computed,
        seconds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids_match_model_md_section_10() {
        let point = |width_mm, speed_rpm, load_n| GridPoint {
            width_mm,
            speed_rpm,
            load_n,
        };
        // (figure, thinning, number of points, some of its points)
        let cases = [
            (
                Figure::Fig9,
                1,
                21 * 16,
                vec![point(2.0, 15_500.0, 300.0), point(0.3, 1500.0, 300.0)],
            ),
            (Figure::Fig10, 1, 31 * 11, vec![point(1.4, 7500.0, 300.0)]),
            (Figure::Fig11, 1, 14 * 21, vec![point(0.7, 8000.0, 1500.0)]),
            // thinning keeps both ends of every axis: speeds 500, 5500, 10500, 15500; widths 0,
            // 0.5, ..., 2
            (
                Figure::Fig9,
                5,
                4 * 5,
                vec![point(2.0, 15_500.0, 300.0), point(0.0, 500.0, 300.0)],
            ),
        ];
        for (figure, thin, count, points) in cases {
            let grid = figure.grid(thin);
            assert_eq!(grid.len(), count, "{figure:?} thinned to every {thin}th");
            for p in points {
                assert!(grid.contains(&p), "{figure:?}: {p:?}");
            }
        }
        // Fig. 9 holds the load, Fig. 11 the speed
        assert!(Figure::Fig9.grid(1).iter().all(|p| p.load_n == 300.0));
        assert!(Figure::Fig11.grid(1).iter().all(|p| p.speed_rpm == 8000.0));
    }

    #[test]
    fn rows_round_trip_through_csv_and_torn_lines_are_rejected() {
        let row = SweepRow {
            point: GridPoint {
                width_mm: 0.3,
                speed_rpm: 1500.0,
                load_n: 300.0,
            },
            statistics: Statistics::from_values([1.5, 0.2, 0.3, 0.1, 5.4, 8.3, 5.9, 1.39]),
        };
        let line = row.to_csv();
        assert_eq!(SweepRow::from_csv(&line), Some(row));
        assert_eq!(line.split(',').count(), csv_header().split(',').count());
        assert_eq!(SweepRow::from_csv(&line[..line.len() - 8]), None);
        assert_eq!(SweepRow::from_csv("0.3,1500,300,1,2"), None);
    }
}
