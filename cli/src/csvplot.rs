//! `bearing plot CSV --out PNG`: displacement and x-acceleration of a result file, such as the
//! one `fmpy simulate --output-file` writes (header `"time","x",...`, comma separated).

use std::path::Path;

use crate::error::CliError;
use crate::plot::{draw_figure, min_max_decimated, Panel, Series};

/// A numeric table with named columns.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Column names, quotes removed.
    pub names: Vec<String>,
    /// Rows of values, one per line.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Index of the column named `name`.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The values of column `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.column_index(name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

fn unquote(s: &str) -> String {
    s.trim()
        .trim_matches('"')
        .trim_matches('\'')
        .trim()
        .to_string()
}

/// Parses a CSV of numbers with one header line (`true`/`false` read as 1/0).
pub fn read_table(path: &Path) -> Result<Table, CliError> {
    let bad = |problem: String| CliError::Input {
        path: path.to_path_buf(),
        problem,
    };
    let text = std::fs::read_to_string(path).map_err(|e| bad(format!("cannot be read: {e}")))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = lines
        .next()
        .ok_or_else(|| bad("is empty; expected a CSV header line".into()))?;
    let names: Vec<String> = header.split(',').map(unquote).collect();
    let mut rows = Vec::new();
    for (number, line) in lines.enumerate() {
        let row: Vec<f64> = line
            .split(',')
            .map(|cell| {
                let cell = unquote(cell);
                match cell.as_str() {
                    "true" | "True" => Ok(1.0),
                    "false" | "False" => Ok(0.0),
                    _ => cell.parse::<f64>().map_err(|_| cell),
                }
            })
            .collect::<Result<_, _>>()
            .map_err(|cell| {
                bad(format!(
                    "line {}: `{cell}` is not a number",
                    number + 2 // 1-based, after the header
                ))
            })?;
        if row.len() != names.len() {
            return Err(bad(format!(
                "line {} has {} values but the header names {} columns",
                number + 2,
                row.len(),
                names.len()
            )));
        }
        rows.push(row);
    }
    Ok(Table { names, rows })
}

/// Draws x and y displacement \[µm\] and the x-acceleration \[m/s²\] against time.
pub fn plot_csv(csv: &Path, png: &Path) -> Result<(), CliError> {
    let table = read_table(csv)?;
    let missing: Vec<&str> = ["time", "x", "y", "ax"]
        .into_iter()
        .filter(|c| table.column_index(c).is_none())
        .collect();
    if !missing.is_empty() {
        return Err(CliError::Input {
            path: csv.to_path_buf(),
            problem: format!(
                "lacks the column(s) {}; columns found: {}",
                missing.join(", "),
                table.names.join(", ")
            ),
        });
    }
    if table.rows.len() < 2 {
        return Err(CliError::Input {
            path: csv.to_path_buf(),
            problem: format!("has {} data rows, at least 2 needed", table.rows.len()),
        });
    }
    let time = table.column("time").expect("checked above");
    let series = |name: &str, scale: f64, color: usize| {
        let values = table.column(name).expect("checked above");
        let points: Vec<(f64, f64)> = time
            .iter()
            .zip(&values)
            .map(|(&t, &v)| (t, v * scale))
            .collect();
        Series {
            label: name.to_string(),
            points: min_max_decimated(&points, 4000),
            color,
        }
    };
    let panels = [
        Panel::new(
            "(a) inner ring displacement",
            "time (s)",
            "displacement (µm)",
            vec![series("x", 1e6, 0), series("y", 1e6, 1)],
        ),
        Panel::new(
            "(b) x-acceleration",
            "time (s)",
            "ax (m/s²)",
            vec![series("ax", 1.0, 3)],
        ),
    ];
    let title = format!("{}", csv.file_name().unwrap_or_default().to_string_lossy());
    draw_figure(png, (1400, 900), &title, 2, 1, &panels)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scratch::scratch_file;

    #[test]
    fn reads_fmpy_style_quoted_headers() {
        let (scratch, path) = scratch_file(
            "r.csv",
            "\"time\",\"x\",\"y\",\"ax\",\"loaded_balls\"\n0,1e-5,0,2.5,4\n8.3e-5,1.1e-5,-1e-7,-3,5\n",
        );
        let dir = scratch.path();
        let table = read_table(&path).unwrap();
        assert_eq!(table.names, ["time", "x", "y", "ax", "loaded_balls"]);
        assert_eq!(table.column("ax").unwrap(), [2.5, -3.0]);
        plot_csv(&path, &dir.join("r.png")).unwrap();
        assert!(dir.join("r.png").exists());

        std::fs::write(&path, "time,x\n0,1\n1,2\n").unwrap();
        let err = plot_csv(&path, &dir.join("r.png")).unwrap_err();
        assert!(err.to_string().contains("y, ax"), "{err}");
        assert_eq!(err.exit_code(), 2);
        std::fs::write(&path, "time,x\n0,abc\n").unwrap();
        let err = read_table(&path).unwrap_err();
        assert!(err.to_string().contains("line 2"), "{err}");
    }
}
