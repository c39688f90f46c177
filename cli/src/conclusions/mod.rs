//! The paper's five conclusions (MODEL.md section 10), checked against a sweep's numbers.
//!
//! Each conclusion is split into claims that can be counted on the curves of a figure (for
//! example "the kurtosis at 1500 rpm peaks at an interior width"). A claim holds when at least
//! 75 % of its curves satisfy it, fails below 25 %, and partly holds in between; a conclusion
//! agrees when all its claims hold, disagrees when all fail, and partly agrees otherwise.

use std::collections::BTreeMap;
use std::fmt::Write;

use crate::sweep::{Figure, SweepRow};

/// Indices of the dimensional statistics in [`bearing::signal::Statistics::NAMES`].
const DIMENSIONAL: [usize; 4] = [0, 1, 2, 3];
/// Indices of the dimensionless statistics.
const DIMENSIONLESS: [usize; 4] = [4, 5, 6, 7];
/// Upper end of the "incipient" defect widths \[mm\]: the first quarter of the 0–2 mm range.
pub const INCIPIENT_WIDTH_MM: f64 = 0.5;
/// A claim over curves holds when at least this fraction of them satisfies it.
pub const HOLDS_FRACTION: f64 = 0.75;
/// ... and fails below this fraction.
pub const FAILS_FRACTION: f64 = 0.25;
/// "Little difference between speeds": largest / smallest value across speeds at most this.
pub const LITTLE_DIFFERENCE_RATIO: f64 = 2.0;
/// "Flat": (max − min) / mean over the curve at most this.
pub const FLAT_RELATIVE_RANGE: f64 = 0.2;
/// Spearman rank correlation that counts as a consistent rise (or, negated, fall).
pub const MONOTONE_RANK_CORRELATION: f64 = 0.8;

/// How well the model's numbers support a statement.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// All claims hold.
    Agrees,
    /// Some hold, or hold on part of the curves.
    PartlyAgrees,
    /// No claim holds on enough curves.
    Disagrees,
}

impl Verdict {
    fn text(self) -> &'static str {
        match self {
            Verdict::Agrees => "agrees",
            Verdict::PartlyAgrees => "partly agrees",
            Verdict::Disagrees => "disagrees",
        }
    }
}

/// One countable claim and its tally.
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    /// What is tested, in words, with the thresholds.
    pub description: String,
    /// Curves that satisfy it.
    pub satisfied: usize,
    /// Curves tested.
    pub tested: usize,
    /// What was counted: "curves" (one per curve and statistic) or "widths".
    pub counted: &'static str,
    /// The deciding numbers, one line per statistic.
    pub details: Vec<String>,
}

impl Claim {
    /// Fraction of the tested curves that satisfy the claim (0 when none was tested).
    pub fn fraction(&self) -> f64 {
        if self.tested == 0 {
            0.0
        } else {
            self.satisfied as f64 / self.tested as f64
        }
    }

    fn verdict(&self) -> Verdict {
        let f = self.fraction();
        if f >= HOLDS_FRACTION {
            Verdict::Agrees
        } else if f < FAILS_FRACTION {
            Verdict::Disagrees
        } else {
            Verdict::PartlyAgrees
        }
    }
}

/// A conclusion of the paper and what the data say.
#[derive(Clone, Debug, PartialEq)]
pub struct Conclusion {
    /// 1..=5.
    pub number: usize,
    /// The paper's statement.
    pub statement: &'static str,
    /// The figure whose data decide it.
    pub figure: Figure,
    /// The claims it is split into.
    pub claims: Vec<Claim>,
}

impl Conclusion {
    /// Agrees if every claim holds, disagrees if every claim fails, partly otherwise.
    pub fn verdict(&self) -> Verdict {
        let verdicts: Vec<Verdict> = self.claims.iter().map(Claim::verdict).collect();
        if verdicts.is_empty() {
            Verdict::Disagrees
        } else if verdicts.iter().all(|v| *v == Verdict::Agrees) {
            Verdict::Agrees
        } else if verdicts.iter().all(|v| *v == Verdict::Disagrees) {
            Verdict::Disagrees
        } else {
            Verdict::PartlyAgrees
        }
    }
}

/// Spearman rank correlation of two equally long series (ties get average ranks); 0 if either
/// series is constant or shorter than 2.
pub fn spearman(x: &[f64], y: &[f64]) -> f64 {
    fn ranks(v: &[f64]) -> Vec<f64> {
        let mut order: Vec<usize> = (0..v.len()).collect();
        order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
        let mut r = vec![0.0; v.len()];
        let mut i = 0;
        while i < order.len() {
            let mut j = i;
            while j + 1 < order.len() && v[order[j + 1]] == v[order[i]] {
                j += 1;
            }
            let average = (i + j) as f64 / 2.0;
            for &k in &order[i..=j] {
                r[k] = average;
            }
            i = j + 1;
        }
        r
    }
    if x.len() != y.len() || x.len() < 2 {
        return 0.0;
    }
    let (rx, ry) = (ranks(x), ranks(y));
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (mx, my) = (mean(&rx), mean(&ry));
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx == 0.0 || syy == 0.0 {
        0.0
    } else {
        sxy / (sxx * syy).sqrt()
    }
}

mod claims;

use claims::{conclusion_1, conclusion_2, conclusion_3, conclusion_4, conclusion_5};

/// Evaluates the five conclusions on the rows of the three figures.
pub fn evaluate(rows: &BTreeMap<Figure, Vec<SweepRow>>) -> Vec<Conclusion> {
    let empty = Vec::new();
    let fig = |f: Figure| rows.get(&f).unwrap_or(&empty);
    vec![
        conclusion_1(fig(Figure::Fig9)),
        conclusion_2(fig(Figure::Fig9)),
        conclusion_3(fig(Figure::Fig10)),
        conclusion_4(fig(Figure::Fig10)),
        conclusion_5(fig(Figure::Fig11)),
    ]
}

/// conclusions.md: each conclusion, its verdict and the deciding numbers.
pub fn render_markdown(conclusions: &[Conclusion], provenance: &str) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# The paper's conclusions against this model\n");
    let _ = writeln!(
        md,
        "Generated by `bearing sweep --figure all` from the rows of fig9.csv, fig10.csv and \
         fig11.csv ({provenance}). Statistics are those of the x-acceleration (MODEL.md section \
         8). Each conclusion is split into claims counted over the curves of its figure: a claim \
         holds when at least {:.0} % of the curves satisfy it and fails below {:.0} %; a \
         conclusion agrees when all its claims hold, disagrees when all fail, and partly agrees \
         otherwise. The model was not tuned to agree.\n",
        HOLDS_FRACTION * 100.0,
        FAILS_FRACTION * 100.0
    );
    let _ = writeln!(
        md,
        "| # | conclusion | figure | verdict |\n|---|---|---|---|"
    );
    for c in conclusions {
        let _ = writeln!(
            md,
            "| {} | {} | {} | **{}** |",
            c.number,
            c.statement,
            c.figure.stem(),
            c.verdict().text()
        );
    }
    for c in conclusions {
        let _ = writeln!(
            md,
            "\n## {}. {}\n\nVerdict: **{}** (data: {}.csv)\n",
            c.number,
            c.statement,
            c.verdict().text(),
            c.figure.stem()
        );
        for claim in &c.claims {
            let _ = writeln!(
                md,
                "- Claim: {}. Satisfied by {}/{} {} ({:.0} %): **{}**.",
                claim.description,
                claim.satisfied,
                claim.tested,
                claim.counted,
                claim.fraction() * 100.0,
                match claim.verdict() {
                    Verdict::Agrees => "holds",
                    Verdict::PartlyAgrees => "partly holds",
                    Verdict::Disagrees => "fails",
                }
            );
            for d in &claim.details {
                let _ = writeln!(md, "  - {d}");
            }
        }
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::GridPoint;
    use bearing::signal::Statistics;

    fn row(width_mm: f64, speed_rpm: f64, load_n: f64, dimensional: f64, factor: f64) -> SweepRow {
        SweepRow {
            point: GridPoint {
                width_mm,
                speed_rpm,
                load_n,
            },
            statistics: Statistics::from_values([
                dimensional,
                dimensional,
                dimensional,
                dimensional,
                factor,
                factor,
                factor,
                factor,
            ]),
        }
    }

    /// Synthetic sweeps that behave exactly as the paper says (or the opposite).
    fn paper_like(opposite: bool) -> BTreeMap<Figure, Vec<SweepRow>> {
        let mut rows = BTreeMap::new();
        let widths: Vec<f64> = (0..=20).map(|i| i as f64 * 0.1).collect();
        let speeds: Vec<f64> = (0..16).map(|i| 500.0 + 1000.0 * i as f64).collect();
        let hump = |w: f64| 3.0 + 4.0 * w * (-2.0 * w).exp() * 2.0; // max at 0.5 mm
        let mut fig9 = Vec::new();
        for &s in &speeds {
            for &w in &widths {
                let dimensional = if opposite {
                    (10.0 - w) * (1.0 + s / 100.0)
                } else {
                    (1.0 + w) * (1.0 + s / 1e6)
                };
                let factor = if opposite {
                    1.0 + w * 0.01 + s / 1e4
                } else {
                    hump(w) * (1.0 - s / 40_000.0)
                };
                fig9.push(row(w, s, 300.0, dimensional, factor));
            }
        }
        rows.insert(Figure::Fig9, fig9);
        let mut fig10 = Vec::new();
        for i in 0..=10 {
            let w = i as f64 * 0.2;
            for j in 0..31 {
                let s = 500.0 + 500.0 * j as f64;
                let (dimensional, factor) = if w == 0.0 {
                    if opposite {
                        (10.0 - s / 2000.0, 1.0 + s / 1000.0)
                    } else {
                        (1.0 + s / 10_000.0, 1.5)
                    }
                } else if opposite {
                    (1.0, 1.0 + s / 1000.0)
                } else {
                    (1.0, 3.0 + 10.0 * (-(s - 500.0) / 1000.0).exp())
                };
                fig10.push(row(w, s, 300.0, dimensional, factor));
            }
        }
        rows.insert(Figure::Fig10, fig10);
        let mut fig11 = Vec::new();
        for i in 0..14 {
            let load = 200.0 + 100.0 * i as f64;
            for &w in &widths {
                let factor = if opposite {
                    2.0 + load / 1000.0
                } else {
                    2.0 + 5.0 / load
                };
                fig11.push(row(w, 8000.0, load, 1.0, factor));
            }
        }
        rows.insert(Figure::Fig11, fig11);
        rows
    }

    #[test]
    fn spearman_of_monotone_and_reversed_series() {
        let x = [1.0, 2.0, 3.0, 4.0];
        assert!((spearman(&x, &[1.0, 4.0, 9.0, 16.0]) - 1.0).abs() < 1e-12);
        assert!((spearman(&x, &[5.0, 3.0, 2.0, 0.0]) + 1.0).abs() < 1e-12);
        assert_eq!(spearman(&x, &[1.0, 1.0, 1.0, 1.0]), 0.0);
    }

    #[test]
    fn paper_like_data_agree_with_all_five_and_opposite_data_disagree() {
        for (opposite, verdict, said, not_said) in [
            (false, Verdict::Agrees, "**agrees**", "**disagrees**"),
            (true, Verdict::Disagrees, "**disagrees**", "**agrees**"),
        ] {
            let conclusions = evaluate(&paper_like(opposite));
            for c in &conclusions {
                assert_eq!(c.verdict(), verdict, "{c:#?}");
            }
            // each conclusion's verdict, in the summary and in its section
            let md = render_markdown(&conclusions, "test");
            assert_eq!(md.matches(said).count(), 10, "{md}");
            assert!(!md.contains(not_said), "{md}");
        }
    }

    #[test]
    fn mixed_claims_give_partly() {
        let mut data = paper_like(false);
        // healthy curve: dimensional values fall with speed, factors stay flat
        for r in data.get_mut(&Figure::Fig10).unwrap() {
            if r.point.width_mm == 0.0 {
                r.statistics = Statistics::from_values(
                    [10.0 - r.point.speed_rpm / 2000.0; 4]
                        .into_iter()
                        .chain([1.5; 4])
                        .collect::<Vec<_>>()
                        .try_into()
                        .unwrap(),
                );
            }
        }
        let conclusions = evaluate(&data);
        assert_eq!(conclusions[2].verdict(), Verdict::PartlyAgrees);
        assert_eq!(conclusions[0].verdict(), Verdict::Agrees);
    }
}
