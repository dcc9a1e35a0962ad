//! The verdict logic: trends over the stiffness grids (figs 12-15) and down the one-factor tables
//! (Tables 3-4), grid means and ranges, and the noise floor below which a trend cannot be judged.
//!
//! A failed case is a non-finite cell (NaN) in a grid or a `None` (or NaN) row in a table. It is
//! never part of a mean, a range or a trend: each statistic counts what it left out and every
//! verdict built on it says how many cases it skipped.

use windtrain_report::{Agreement, Verdict};

/// Below this SL difference a trend is numerical noise (the RK4 and the window maximum resolve SL
/// to well under 1e-6 on these runs).
pub(crate) const SL_NOISE: f64 = 1e-6;

/// Fraction of grid lines that must change the claimed way for "reproduced" (else "partly").
const GRID_AGREE: f64 = 0.75;

/// Fraction of table steps that must go the claimed way for "reproduced" (else "partly"): all.
const TABLE_MONOTONE: f64 = 0.99;

/// Reproduced when a yes-or-no claim holds, else not reproduced.
pub(crate) fn holds(claim_holds: bool) -> Agreement {
    if claim_holds {
        Agreement::Reproduced
    } else {
        Agreement::NotReproduced
    }
}

/// A direction through a `[y][x]` grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Axis {
    /// Along each row, from the first to the last column (the grid's x parameter).
    X,
    /// Along each column, from the first to the last row (the grid's y parameter, K_p).
    Y,
}

/// The direction in which a claim says a value moves as its parameter grows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Trend {
    /// The value grows with the parameter.
    Rises,
    /// The value shrinks as the parameter grows.
    Falls,
}

impl Trend {
    /// The trend of a change `d` (`None` within the noise floor).
    fn of(d: f64) -> Option<Trend> {
        if d.abs() < SL_NOISE || !d.is_finite() {
            None
        } else if d > 0.0 {
            Some(Trend::Rises)
        } else {
            Some(Trend::Falls)
        }
    }

    fn word(self) -> &'static str {
        match self {
            Trend::Rises => "rises",
            Trend::Falls => "falls",
        }
    }
}

/// A value counts as computed when it is finite; NaN (or infinite) marks a failed case.
fn computed(v: f64) -> bool {
    v.is_finite()
}

/// The number of failed (non-finite) cells of a grid.
pub(crate) fn failed_cells(z: &[Vec<f64>]) -> usize {
    z.iter().flatten().filter(|v| !computed(**v)).count()
}

/// `" N failed case(s) left out."`, or nothing when `n` is 0.
pub(crate) fn skipped_note(n: usize) -> String {
    if n == 0 {
        String::new()
    } else {
        format!(" {n} failed case(s) left out.")
    }
}

/// The change of a `[y][x]` grid along one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GridTrend {
    /// Mean over the lines used of (last computed cell - first computed cell); 0 with no line.
    pub mean: f64,
    /// Fraction of the lines used that change beyond [`SL_NOISE`] in the direction of `mean`.
    pub agree: f64,
    /// Lines with at least two computed cells (the ones used).
    pub lines: usize,
    /// Lines left out because fewer than two of their cells were computed.
    pub lines_skipped: usize,
    /// Failed cells in the whole grid.
    pub failed_cells: usize,
}

/// The change of `z` (`[y][x]`) along `axis`: for each line (a row for [`Axis::X`], a column for
/// [`Axis::Y`]) the last computed cell minus the first computed cell, then their mean and the
/// fraction of lines that agree with it. Failed (NaN) cells are skipped.
pub(crate) fn grid_trend(z: &[Vec<f64>], axis: Axis) -> GridTrend {
    let lines: Vec<Vec<f64>> = match axis {
        Axis::X => z.to_vec(),
        Axis::Y => {
            let nx = z.iter().map(Vec::len).max().unwrap_or(0);
            (0..nx)
                .map(|ix| z.iter().filter_map(|row| row.get(ix).copied()).collect())
                .collect()
        }
    };
    let mut deltas = Vec::new();
    let mut lines_skipped = 0;
    for line in &lines {
        let mut cells = line.iter().copied().filter(|v| computed(*v));
        match (cells.next(), cells.next_back()) {
            (Some(first), Some(last)) => deltas.push(last - first),
            _ => lines_skipped += 1,
        }
    }
    let failed = failed_cells(z);
    if deltas.is_empty() {
        return GridTrend {
            mean: 0.0,
            agree: 0.0,
            lines: 0,
            lines_skipped,
            failed_cells: failed,
        };
    }
    let mean = deltas.iter().sum::<f64>() / deltas.len() as f64;
    let way = Trend::of(mean);
    let agree = deltas
        .iter()
        .filter(|d| way.is_some() && Trend::of(**d) == way)
        .count() as f64
        / deltas.len() as f64;
    GridTrend {
        mean,
        agree,
        lines: deltas.len(),
        lines_skipped,
        failed_cells: failed,
    }
}

/// The verdict on "along `axis`, `z` moves the `claimed` way": reproduced when the mean change
/// goes that way and at least 75 % of the grid lines do, partly when only the mean does, not
/// reproduced when the mean goes the other way, and undecided within the noise floor or when no
/// line has two computed cells. `what` names the parameter of `axis` (e.g. `K_r`).
pub(crate) fn trend_verdict(
    claim: &str,
    z: &[Vec<f64>],
    axis: Axis,
    claimed: Trend,
    what: &str,
) -> Verdict {
    let t = grid_trend(z, axis);
    let skipped = skipped_note(t.failed_cells);
    if t.lines == 0 {
        return Verdict {
            claim: claim.into(),
            agreement: Agreement::Undecided,
            evidence: format!("no grid line along {what} has two computed cases.{skipped}"),
        };
    }
    let way = Trend::of(t.mean);
    let agreement = match way {
        None => Agreement::Undecided,
        Some(w) if w == claimed && t.agree >= GRID_AGREE => Agreement::Reproduced,
        Some(w) if w == claimed => Agreement::Partly,
        Some(_) => Agreement::NotReproduced,
    };
    let lines_note = if t.lines_skipped > 0 {
        format!(
            " {} grid line(s) with fewer than two computed cases skipped.",
            t.lines_skipped
        )
    } else {
        String::new()
    };
    Verdict {
        claim: claim.into(),
        agreement,
        evidence: format!(
            "from the lowest to the highest {what}, SL changes by {:+.3e} on average ({}) and \
             {:.0} % of the grid lines change that way.{skipped}{lines_note}",
            t.mean,
            way.map_or("below the 1e-6 noise level", Trend::word),
            t.agree * 100.0
        ),
    }
}

/// Statistics of the computed cells of a grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CellStats {
    /// Mean of the computed cells (NaN when none).
    pub mean: f64,
    /// Max - min of the computed cells (0 when none).
    pub range: f64,
    /// Computed cells.
    pub cells: usize,
    /// Failed cells left out.
    pub failed: usize,
}

/// Mean and range of the computed cells of `z`; failed (NaN) cells are left out and counted.
pub(crate) fn cell_stats(z: &[Vec<f64>]) -> CellStats {
    let v: Vec<f64> = z
        .iter()
        .flatten()
        .copied()
        .filter(|v| computed(*v))
        .collect();
    let failed = failed_cells(z);
    if v.is_empty() {
        return CellStats {
            mean: f64::NAN,
            range: 0.0,
            cells: 0,
            failed,
        };
    }
    let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = v.iter().copied().fold(f64::INFINITY, f64::min);
    CellStats {
        mean: v.iter().sum::<f64>() / v.len() as f64,
        range: max - min,
        cells: v.len(),
        failed,
    }
}

/// The change down a table column (one value per row, `None` or NaN where a row failed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ColumnTrend {
    /// Last computed value - first computed value (0 with fewer than two).
    pub total: f64,
    /// Fraction of the steps between consecutive computed rows that go the way of `total`.
    pub monotone: f64,
    /// Computed rows.
    pub rows: usize,
    /// Failed rows left out.
    pub failed: usize,
}

/// The change down `values`, skipping failed rows.
pub(crate) fn column_trend(values: &[Option<f64>]) -> ColumnTrend {
    let v: Vec<f64> = values
        .iter()
        .flatten()
        .copied()
        .filter(|v| computed(*v))
        .collect();
    let failed = values.len() - v.len();
    if v.len() < 2 {
        return ColumnTrend {
            total: 0.0,
            monotone: 0.0,
            rows: v.len(),
            failed,
        };
    }
    let steps: Vec<f64> = v.windows(2).map(|w| w[1] - w[0]).collect();
    let total = v[v.len() - 1] - v[0];
    let same = steps
        .iter()
        .filter(|d| d.signum() == total.signum())
        .count() as f64
        / steps.len() as f64;
    ColumnTrend {
        total,
        monotone: same,
        rows: v.len(),
        failed,
    }
}

/// The verdict on "down the table, `values` moves the `claimed` way": reproduced when the first
/// to last change goes that way and every step does, partly when only the total does, undecided
/// within the noise floor or with fewer than two computed rows. `name` names the column.
pub(crate) fn table_verdict(
    claim: &str,
    values: &[Option<f64>],
    claimed: Trend,
    name: &str,
) -> Verdict {
    let t = column_trend(values);
    let skipped = skipped_note(t.failed);
    if t.rows < 2 {
        return Verdict {
            claim: claim.into(),
            agreement: Agreement::Undecided,
            evidence: format!("fewer than two rows of {name} were computed.{skipped}"),
        };
    }
    let agreement = match Trend::of(t.total) {
        None => Agreement::Undecided,
        Some(w) if w == claimed && t.monotone >= TABLE_MONOTONE => Agreement::Reproduced,
        Some(w) if w == claimed => Agreement::Partly,
        Some(_) => Agreement::NotReproduced,
    };
    Verdict {
        claim: claim.into(),
        agreement,
        evidence: format!(
            "{name} changes by {:+.3e} from the first to the last row; {:.0} % of the steps go \
             that way.{skipped}",
            t.total,
            t.monotone * 100.0
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NAN: f64 = f64::NAN;

    /// 4 x 3 grid `[y][x]` with z = 1 + a x + b y, x and y = 0, 1, ...: a change per column of
    /// `a`, per row of `b`, so each row changes by 3a from first to last column, each column by
    /// 2b from first to last row.
    fn plane(a: f64, b: f64) -> Vec<Vec<f64>> {
        (0..3)
            .map(|iy| {
                (0..4)
                    .map(|ix| 1.0 + a * ix as f64 + b * iy as f64)
                    .collect()
            })
            .collect()
    }

    #[test]
    fn a_clearly_rising_grid_rises_along_its_axis_only() {
        let z = plane(1e-3, 0.0);
        let x = grid_trend(&z, Axis::X);
        // Each row: 3 steps of 1e-3 (exact to rounding of sums near 1).
        assert!((x.mean - 3e-3).abs() < 1e-12, "{x:?}");
        assert_eq!(
            (x.agree, x.lines, x.lines_skipped, x.failed_cells),
            (1.0, 3, 0, 0)
        );
        let y = grid_trend(&z, Axis::Y);
        assert_eq!((y.mean, y.agree, y.lines), (0.0, 0.0, 4));
        let v = trend_verdict("c", &z, Axis::X, Trend::Rises, "K_s");
        assert_eq!(v.agreement, Agreement::Reproduced);
        assert!(
            v.evidence.contains("(rises)") && v.evidence.contains("100 %"),
            "{}",
            v.evidence
        );
        assert!(!v.evidence.contains("left out"), "{}", v.evidence);
        let v = trend_verdict("c", &z, Axis::X, Trend::Falls, "K_s");
        assert_eq!(v.agreement, Agreement::NotReproduced);
    }

    #[test]
    fn a_clearly_falling_grid_falls_along_y() {
        let z = plane(0.0, -2e-3);
        let y = grid_trend(&z, Axis::Y);
        assert!((y.mean + 4e-3).abs() < 1e-12, "{y:?}");
        assert_eq!(y.agree, 1.0);
        let v = trend_verdict("c", &z, Axis::Y, Trend::Falls, "K_p");
        assert_eq!(v.agreement, Agreement::Reproduced);
        assert!(v.evidence.contains("(falls)"), "{}", v.evidence);
        assert_eq!(
            trend_verdict("c", &z, Axis::Y, Trend::Rises, "K_p").agreement,
            Agreement::NotReproduced
        );
    }

    #[test]
    fn a_grid_flat_within_the_noise_floor_cannot_be_judged() {
        // 3 x 1e-7 = 3e-7 per row: below the 1e-6 floor, whichever way the claim goes.
        let z = plane(1e-7, -1e-7);
        for claimed in [Trend::Rises, Trend::Falls] {
            for axis in [Axis::X, Axis::Y] {
                let v = trend_verdict("c", &z, axis, claimed, "K");
                assert_eq!(v.agreement, Agreement::Undecided, "{axis:?} {claimed:?}");
                assert!(v.evidence.contains("below the 1e-6 noise level"));
            }
        }
        // Lines that change by less than the floor do not count as agreeing with a real mean.
        let mut z = plane(1e-3, 0.0);
        z[0] = vec![1.0, 1.0, 1.0, 1.0 + 1e-7];
        let t = grid_trend(&z, Axis::X);
        assert!((t.agree - 2.0 / 3.0).abs() < 1e-12, "{t:?}");
    }

    #[test]
    fn a_mixed_sign_grid_is_partly_reproduced() {
        // Two rows rise by 3e-3, one falls by 3e-3: the mean rises (+1e-3), 2 of 3 lines agree,
        // under the 75 % needed for "reproduced".
        let mut z = plane(1e-3, 0.0);
        z[2] = vec![1.0, 0.999, 0.998, 0.997];
        let t = grid_trend(&z, Axis::X);
        assert!((t.mean - 1e-3).abs() < 1e-12, "{t:?}");
        assert!((t.agree - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(
            trend_verdict("c", &z, Axis::X, Trend::Rises, "K").agreement,
            Agreement::Partly
        );
        assert_eq!(
            trend_verdict("c", &z, Axis::X, Trend::Falls, "K").agreement,
            Agreement::NotReproduced
        );
    }

    #[test]
    fn failed_cells_are_skipped_counted_and_reported() {
        // The failed corner cells would read as SL = 0 (a fall of 1) if they counted.
        let mut z = plane(1e-3, 0.0);
        z[0][3] = NAN;
        z[2][0] = NAN;
        let t = grid_trend(&z, Axis::X);
        // Row 0 uses columns 0..2 (2e-3), row 1 all (3e-3), row 2 columns 1..3 (2e-3).
        assert!((t.mean - 7e-3 / 3.0).abs() < 1e-12, "{t:?}");
        assert_eq!(
            (t.agree, t.lines, t.lines_skipped, t.failed_cells),
            (1.0, 3, 0, 2)
        );
        let v = trend_verdict("c", &z, Axis::X, Trend::Rises, "K_s");
        assert_eq!(v.agreement, Agreement::Reproduced);
        assert!(
            v.evidence.contains("2 failed case(s) left out"),
            "{}",
            v.evidence
        );
        // A line with a single computed cell cannot give a change: skipped and said so.
        z[1] = vec![NAN, NAN, 1.0, NAN];
        let t = grid_trend(&z, Axis::X);
        assert_eq!((t.lines, t.lines_skipped, t.failed_cells), (2, 1, 5));
        let v = trend_verdict("c", &z, Axis::X, Trend::Rises, "K_s");
        assert!(
            v.evidence.contains("5 failed case(s) left out"),
            "{}",
            v.evidence
        );
        assert!(
            v.evidence
                .contains("1 grid line(s) with fewer than two computed cases")
        );
        // Along y: columns 0 and 3 keep one computed cell each, columns 1 and 2 do not change.
        let t = grid_trend(&z, Axis::Y);
        assert_eq!((t.mean, t.lines, t.lines_skipped), (0.0, 2, 2));
    }

    #[test]
    fn an_all_failed_grid_cannot_be_judged() {
        let z = vec![vec![NAN; 3]; 2];
        let v = trend_verdict("c", &z, Axis::Y, Trend::Rises, "K_p");
        assert_eq!(v.agreement, Agreement::Undecided);
        assert!(
            v.evidence.contains("6 failed case(s) left out"),
            "{}",
            v.evidence
        );
        let s = cell_stats(&z);
        assert!(s.mean.is_nan());
        assert_eq!((s.range, s.cells, s.failed), (0.0, 0, 6));
        assert_eq!(grid_trend(&[], Axis::X).lines, 0);
    }

    #[test]
    fn grid_means_and_ranges_never_include_a_failed_cell() {
        let z = vec![vec![1.0, 1.2, NAN], vec![NAN, 1.1, 1.3]];
        let s = cell_stats(&z);
        assert!((s.mean - 1.15).abs() < 1e-12, "{s:?}");
        assert!((s.range - 0.3).abs() < 1e-12);
        assert_eq!((s.cells, s.failed), (4, 2));
        // Infinite values are failures too, not a range of infinity.
        let s = cell_stats(&[vec![1.0, f64::INFINITY, 2.0]]);
        assert_eq!((s.mean, s.range, s.failed), (1.5, 1.0, 1));
    }

    #[test]
    fn table_columns_skip_failed_rows() {
        let rising = [Some(1.0), Some(1.1), Some(1.2), Some(1.3)];
        let v = table_verdict("c", &rising, Trend::Rises, "SL");
        assert_eq!(v.agreement, Agreement::Reproduced);
        assert!(!v.evidence.contains("left out"));
        assert_eq!(
            table_verdict("c", &rising, Trend::Falls, "SL").agreement,
            Agreement::NotReproduced
        );
        // One step back: the total still rises, not every step does.
        let bumpy = [Some(1.0), Some(1.2), Some(1.1), Some(1.3)];
        let v = table_verdict("c", &bumpy, Trend::Rises, "SL");
        assert_eq!(v.agreement, Agreement::Partly);
        assert!(v.evidence.contains("67 %"), "{}", v.evidence);
        // Failed rows (None or NaN) are skipped: the rest still rises monotonically.
        let holes = [Some(1.0), None, Some(f64::NAN), Some(1.3)];
        let t = column_trend(&holes);
        assert!((t.total - 0.3).abs() < 1e-12);
        assert_eq!((t.monotone, t.rows, t.failed), (1.0, 2, 2));
        let v = table_verdict("c", &holes, Trend::Rises, "SL");
        assert_eq!(v.agreement, Agreement::Reproduced);
        assert!(
            v.evidence.contains("2 failed case(s) left out"),
            "{}",
            v.evidence
        );
        // Flat within the floor, or a single computed row: cannot be judged.
        let flat = [Some(1.0), Some(1.0 + 4e-7)];
        assert_eq!(
            table_verdict("c", &flat, Trend::Rises, "SL").agreement,
            Agreement::Undecided
        );
        let v = table_verdict("c", &[None, Some(1.0)], Trend::Rises, "SL");
        assert_eq!(v.agreement, Agreement::Undecided);
        assert!(
            v.evidence.contains("1 failed case(s) left out"),
            "{}",
            v.evidence
        );
    }
}
