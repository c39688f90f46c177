//! The claims of each of the paper's five conclusions, counted on the curves of its figure.

use std::collections::BTreeMap;

use bearing::signal::Statistics;

use super::{
    spearman, Claim, Conclusion, DIMENSIONAL, DIMENSIONLESS, FLAT_RELATIVE_RANGE,
    INCIPIENT_WIDTH_MM, LITTLE_DIFFERENCE_RATIO, MONOTONE_RANK_CORRELATION,
};
use crate::sweep::{curves, Figure, SweepRow};

type Curve = Vec<(f64, Statistics)>;
/// A test of one statistic on one curve: None if the curve is too short, else (satisfied, note).
type CurveTest = dyn Fn(&Curve, usize) -> Option<(bool, String)>;

/// Three significant digits.
fn g3(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || !a.is_finite() {
        format!("{v}")
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.2e}")
    } else {
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    }
}

fn xs(curve: &[(f64, Statistics)]) -> Vec<f64> {
    curve.iter().map(|p| p.0).collect()
}

/// The values of statistic `stat` along a curve; None for fewer than `min_points` points (too
/// short for the test at hand).
fn ys(curve: &[(f64, Statistics)], stat: usize, min_points: usize) -> Option<Vec<f64>> {
    (curve.len() >= min_points).then(|| curve.iter().map(|p| p.1.values()[stat]).collect())
}

/// The values of statistic `stat` along a curve and their Spearman correlation with the curve's
/// x; None for fewer than two points.
fn trend(curve: &[(f64, Statistics)], stat: usize) -> Option<(f64, Vec<f64>)> {
    let y = ys(curve, stat, 2)?;
    Some((spearman(&xs(curve), &y), y))
}

/// Index and value of the (first) largest of `values`.
fn arg_max(values: &[f64]) -> (usize, f64) {
    values
        .iter()
        .copied()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |best, (i, v)| {
            if v > best.1 {
                (i, v)
            } else {
                best
            }
        })
}

/// Smallest and largest of `values`.
fn min_max(values: &[f64]) -> (f64, f64) {
    values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        })
}

fn name(stat: usize) -> &'static str {
    Statistics::NAMES[stat]
}

/// The curves a claim is counted on, each keyed by its parameter (a speed or a width), and how
/// a note names a curve.
struct Curves {
    /// Rounded parameter -> (parameter, points sorted by x).
    by_parameter: BTreeMap<i64, (f64, Curve)>,
    /// A curve's name from its parameter, e.g. "1500 rpm".
    label: fn(f64) -> String,
}

impl Curves {
    /// Fig. 9's curves: one per speed, over W.
    fn per_speed(fig9: &[SweepRow]) -> Curves {
        Curves {
            by_parameter: curves(Figure::Fig9, fig9),
            label: rpm_label,
        }
    }

    /// One curve per width W, over speed (Fig. 10's grouping, of any figure's rows).
    fn per_width(rows: &[SweepRow]) -> Curves {
        Curves {
            by_parameter: curves(Figure::Fig10, rows),
            label: width_label,
        }
    }

    /// Only the curves whose parameter satisfies `keep`.
    fn only(self, keep: impl Fn(f64) -> bool) -> Curves {
        Curves {
            by_parameter: self
                .by_parameter
                .into_iter()
                .filter(|(_, (parameter, _))| keep(*parameter))
                .collect(),
            ..self
        }
    }
}

/// Tallies `test` over every (curve, statistic) pair; `test` returns (satisfied, note).
fn tally(description: String, curves: &Curves, stats: &[usize], test: &CurveTest) -> Claim {
    let mut claim = Claim {
        description,
        satisfied: 0,
        tested: 0,
        counted: "curves",
        details: Vec::new(),
    };
    for &s in stats {
        let mut ok = 0;
        let mut n = 0;
        let mut notes = Vec::new();
        for (parameter, curve) in curves.by_parameter.values() {
            if let Some((satisfied, note)) = test(curve, s) {
                n += 1;
                ok += usize::from(satisfied);
                if notes.len() < 4 {
                    notes.push(format!("{}: {note}", (curves.label)(*parameter)));
                }
            }
        }
        claim.satisfied += ok;
        claim.tested += n;
        claim.details.push(format!(
            "{}: {ok}/{n} curves ({}{})",
            name(s),
            notes.join("; "),
            if n > notes.len() { "; ..." } else { "" }
        ));
    }
    claim
}

fn rpm_label(k: f64) -> String {
    format!("{k} rpm")
}

fn width_label(k: f64) -> String {
    format!("W = {k} mm")
}

/// Conclusion 1 (Fig. 9): dimensional statistics rise with W in the incipient stage, with little
/// difference between speeds.
pub(super) fn conclusion_1(fig9: &[SweepRow]) -> Conclusion {
    let by_speed = Curves::per_speed(fig9);
    let rise = tally(
        format!(
            "each dimensional statistic rises over W = 0..{INCIPIENT_WIDTH_MM} mm at every \
             speed (value at {INCIPIENT_WIDTH_MM} mm above W = 0 and Spearman ρ(W, value) >= \
             {MONOTONE_RANK_CORRELATION})"
        ),
        &by_speed,
        &DIMENSIONAL,
        &|curve, s| {
            let part: Curve = curve
                .iter()
                .filter(|p| p.0 <= INCIPIENT_WIDTH_MM + 1e-9)
                .cloned()
                .collect();
            let (rho, y) = trend(&part, s)?;
            let growth = y[y.len() - 1] / y[0];
            Some((
                rho >= MONOTONE_RANK_CORRELATION && growth > 1.0,
                format!("×{growth:.3}, ρ = {rho:.2}"),
            ))
        },
    );
    // little difference between speeds: spread across the speed curves at each incipient W > 0
    let mut by_width: BTreeMap<i64, (f64, Vec<Statistics>)> = BTreeMap::new();
    for row in fig9 {
        let w = row.point.width_mm;
        if w > 0.0 && w <= INCIPIENT_WIDTH_MM + 1e-9 {
            by_width
                .entry((w * 1e4).round() as i64)
                .or_insert((w, Vec::new()))
                .1
                .push(row.statistics);
        }
    }
    let mut spread = Claim {
        description: format!(
            "at each incipient width 0 < W <= {INCIPIENT_WIDTH_MM} mm, each dimensional \
             statistic differs little between speeds (largest / smallest across speeds <= \
             {LITTLE_DIFFERENCE_RATIO})"
        ),
        satisfied: 0,
        tested: 0,
        counted: "widths",
        details: Vec::new(),
    };
    for s in DIMENSIONAL {
        let mut notes = Vec::new();
        let mut ok = 0;
        for (w, stats) in by_width.values() {
            let values: Vec<f64> = stats.iter().map(|st| st.values()[s]).collect();
            if values.len() < 2 {
                continue;
            }
            let (lo, hi) = min_max(&values);
            let ratio = hi / lo;
            spread.tested += 1;
            if ratio <= LITTLE_DIFFERENCE_RATIO {
                ok += 1;
            }
            notes.push(format!("W = {w} mm: ×{}", g3(ratio)));
        }
        spread.satisfied += ok;
        spread.details.push(format!(
            "{}: {ok}/{} widths ({})",
            name(s),
            notes.len(),
            notes.join("; ")
        ));
    }
    Conclusion {
        number: 1,
        statement: "The dimensional parameters rise with the defect width in the incipient \
                    stage, with little difference between speeds.",
        figure: Figure::Fig9,
        claims: vec![rise, spread],
    }
}

/// Conclusion 2 (Fig. 9): dimensionless statistics first rise then fall as W grows, and are
/// larger at low speed.
pub(super) fn conclusion_2(fig9: &[SweepRow]) -> Conclusion {
    let by_speed = Curves::per_speed(fig9);
    let rise_fall = tally(
        "each dimensionless statistic first rises then falls as W grows (its maximum over W \
         is at an interior width, above the W = 0 value and at least 10 % above the W = 2 mm \
         value)"
            .into(),
        &by_speed,
        &DIMENSIONLESS,
        &|curve, s| {
            let y = ys(curve, s, 3)?;
            let (i_max, max) = arg_max(&y);
            let last = y[y.len() - 1];
            let ok = i_max > 0 && i_max + 1 < y.len() && max > y[0] && max >= 1.1 * last;
            Some((
                ok,
                format!(
                    "max {} at W = {} mm, W = 0: {}, W = max: {}",
                    g3(max),
                    curve[i_max].0,
                    g3(y[0]),
                    g3(last)
                ),
            ))
        },
    );
    // larger at low speed: rank correlation with speed at each width W > 0 (Fig. 10's grouping,
    // one curve per width over speed, applied to Fig. 9's rows)
    let by_width = Curves::per_width(fig9).only(|w| w > 0.0);
    let low_speed = tally(
        format!(
            "at each W > 0, each dimensionless statistic is larger at low speed (Spearman \
             ρ(speed, value) <= -{MONOTONE_RANK_CORRELATION})"
        ),
        &by_width,
        &DIMENSIONLESS,
        &|curve, s| {
            let (rho, _) = trend(curve, s)?;
            Some((rho <= -MONOTONE_RANK_CORRELATION, format!("ρ = {rho:.2}")))
        },
    );
    Conclusion {
        number: 2,
        statement: "The dimensionless parameters first rise then fall as the defect width \
                    grows, and are larger at low speed.",
        figure: Figure::Fig9,
        claims: vec![rise_fall, low_speed],
    }
}

/// Conclusion 3 (Fig. 10, W = 0): dimensional statistics rise slowly with speed, dimensionless
/// ones stay flat.
pub(super) fn conclusion_3(fig10: &[SweepRow]) -> Conclusion {
    let healthy = Curves::per_width(fig10).only(|w| w == 0.0);
    let rise = tally(
        format!(
            "healthy bearing: each dimensional statistic rises with speed (Spearman ρ(speed, \
             value) >= {MONOTONE_RANK_CORRELATION}; the factor between the highest and lowest \
             speed is reported)"
        ),
        &healthy,
        &DIMENSIONAL,
        &|curve, s| {
            let (rho, y) = trend(curve, s)?;
            Some((
                rho >= MONOTONE_RANK_CORRELATION,
                format!(
                    "ρ = {rho:.2}, ×{} from lowest to highest speed",
                    g3(y[y.len() - 1] / y[0])
                ),
            ))
        },
    );
    let flat = tally(
        format!(
            "healthy bearing: each dimensionless statistic stays flat over speed ((max − min) / \
             mean <= {FLAT_RELATIVE_RANGE})"
        ),
        &healthy,
        &DIMENSIONLESS,
        &|curve, s| {
            let y = ys(curve, s, 2)?;
            let (lo, hi) = min_max(&y);
            let mean = y.iter().sum::<f64>() / y.len() as f64;
            let range = (hi - lo) / mean;
            Some((
                range <= FLAT_RELATIVE_RANGE,
                format!("{lo:.3}..{hi:.3}, relative range {range:.2}"),
            ))
        },
    );
    Conclusion {
        number: 3,
        statement: "For a healthy bearing the dimensional parameters rise slowly with speed \
                    and the dimensionless ones stay flat.",
        figure: Figure::Fig10,
        claims: vec![rise, flat],
    }
}

/// Conclusion 4 (Fig. 10, W > 0): dimensionless statistics drop quickly from their maximum as
/// speed rises.
pub(super) fn conclusion_4(fig10: &[SweepRow]) -> Conclusion {
    let defective = Curves::per_width(fig10).only(|w| w > 0.0);
    let drop = tally(
        "with a defect, each dimensionless statistic peaks at low speed (maximum in the lowest \
         fifth of the speed range) and drops quickly from it (down half-way from its maximum to \
         its minimum within a fifth of the speed range above the maximum)"
            .into(),
        &defective,
        &DIMENSIONLESS,
        &|curve, s| {
            let y = ys(curve, s, 3)?;
            let x = xs(curve);
            let (lo_x, hi_x) = (x[0], x[x.len() - 1]);
            let fifth = (hi_x - lo_x) / 5.0;
            let (i_max, max) = arg_max(&y);
            let (min, _) = min_max(&y);
            let half = 0.5 * (max + min);
            let half_at = (i_max..y.len()).find(|&i| y[i] <= half).map(|i| x[i]);
            let ok = x[i_max] <= lo_x + fifth + 1e-9
                && half_at.is_some_and(|h| h - x[i_max] <= fifth + 1e-9);
            Some((
                ok,
                format!(
                    "max {} at {} rpm, half-way ({}) at {}",
                    g3(max),
                    x[i_max],
                    g3(half),
                    half_at.map_or("never".into(), |h| format!("{h} rpm"))
                ),
            ))
        },
    );
    Conclusion {
        number: 4,
        statement: "With a defect, the dimensionless parameters drop quickly from their maximum \
                    as the speed rises.",
        figure: Figure::Fig10,
        claims: vec![drop],
    }
}

/// Conclusion 5 (Fig. 11): a larger load lowers the dimensionless statistics.
pub(super) fn conclusion_5(fig11: &[SweepRow]) -> Conclusion {
    // Fig. 11's rows as curves over load, one per width W > 0
    let mut by_width: BTreeMap<i64, (f64, Curve)> = BTreeMap::new();
    for row in fig11.iter().filter(|r| r.point.width_mm > 0.0) {
        let w = row.point.width_mm;
        by_width
            .entry((w * 1e4).round() as i64)
            .or_insert_with(|| (w, Vec::new()))
            .1
            .push((row.point.load_n, row.statistics));
    }
    for (_, curve) in by_width.values_mut() {
        curve.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    let lower = tally(
        format!(
            "with a defect, each dimensionless statistic falls as the load rises (Spearman \
             ρ(load, value) <= -{MONOTONE_RANK_CORRELATION})"
        ),
        &Curves {
            by_parameter: by_width,
            label: width_label,
        },
        &DIMENSIONLESS,
        &|curve, s| {
            let (rho, y) = trend(curve, s)?;
            Some((
                rho <= -MONOTONE_RANK_CORRELATION,
                format!("ρ = {rho:.2}, {} → {}", g3(y[0]), g3(y[y.len() - 1])),
            ))
        },
    );
    Conclusion {
        number: 5,
        statement: "A larger load lowers the dimensionless parameters.",
        figure: Figure::Fig11,
        claims: vec![lower],
    }
}
