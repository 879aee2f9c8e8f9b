//! Control histories to fly: a procedure's curves (`simulate --procedure FILE.csv`: `t_s`, `phi_r_deg`,
//! `theta0_deg`) or a pilot's controls (`simulate --pilot FILE.csv`: `t_s` and the cockpit's channels). A
//! header names the columns (in any order), then a row per instant, every value linear between rows and held
//! past the last. Every value is checked: the message names the file, the line and the column.

use crate::control::Knots;
use crate::control::cockpit::{self, Cockpit, CockpitHistory};
use crate::control::free_form::MAX_KNOTS;
use crate::error::{Error, Result};
use crate::files::read_input;
use std::path::Path;

/// Largest procedure history read [bytes]: its most rows, some 40 bytes each.
pub const MAX_HISTORY_BYTES: u64 = 4 << 20;
/// Largest pilot history read [bytes]: its most rows, some 160 bytes each at full precision.
pub const MAX_PILOT_BYTES: u64 = 32 << 20;

/// A procedure history's columns, in the order [`History`] keeps them.
const COLUMNS: [&str; 3] = ["t_s", "phi_r_deg", "theta0_deg"];

/// The physical range of the two curves' values [deg], as the paper form's angles.
const ANGLE_RANGE_DEG: f64 = 45.0;

/// A control history: φ_R and θ₀ at each knot [deg].
#[derive(Debug, Clone)]
pub struct History {
    pub knots: Knots,
    pub phi_r_deg: Vec<f64>,
    pub theta0_deg: Vec<f64>,
}

pub fn load_history(path: &Path) -> Result<History> {
    let check = |_: usize, v: f64| {
        (v.abs() <= ANGLE_RANGE_DEG)
            .then_some(())
            .ok_or(format!("{v} deg is outside ±{ANGLE_RANGE_DEG} deg"))
    };
    let table = Table {
        what: "the control history",
        columns: &COLUMNS,
        max_bytes: MAX_HISTORY_BYTES,
        max_rows: MAX_KNOTS,
    };
    let mut columns = table.read(path, check)?.into_iter();
    let mut next = || columns.next().unwrap_or_default();
    let (t, phi_r_deg, theta0_deg) = (next(), next(), next());
    let knots = Knots::new(t).map_err(|e| Error::in_file(path, None, e))?;
    Ok(History {
        knots,
        phi_r_deg,
        theta0_deg,
    })
}

/// A pilot's controls: `t_s` and every channel of [`cockpit::CHANNELS`], each inside its range.
pub fn load_cockpit(path: &Path) -> Result<CockpitHistory> {
    let columns: Vec<&str> = std::iter::once("t_s").chain(cockpit::CHANNELS).collect();
    let check = |k: usize, v: f64| {
        let (lo, hi) = cockpit::RANGES[k - 1];
        (lo..=hi)
            .contains(&v)
            .then_some(())
            .ok_or(format!("{v} is outside {lo}..{hi}"))
    };
    let table = Table {
        what: "the pilot's controls",
        columns: &columns,
        max_bytes: MAX_PILOT_BYTES,
        max_rows: cockpit::MAX_ROWS,
    };
    let rows = table.read(path, check)?;
    let mut history = CockpitHistory::default();
    for (i, &t) in rows[0].iter().enumerate() {
        let row = Cockpit::from_channels(std::array::from_fn(|c| rows[c + 1][i]));
        history
            .push(t, row)
            .map_err(|e| Error::in_file(path, None, e))?;
    }
    if history.is_empty() {
        return Err(Error::in_file(path, None, "no rows"));
    }
    Ok(history)
}

/// A CSV table of numbers whose first column is the time `t_s`.
struct Table<'a> {
    what: &'a str,
    columns: &'a [&'a str],
    max_bytes: u64,
    max_rows: usize,
}

impl Table<'_> {
    /// The columns in the order of `self.columns`; `check` judges each value of column k > 0 (the times are
    /// checked here: from 0 s, increasing).
    fn read(
        &self,
        path: &Path,
        check: impl Fn(usize, f64) -> std::result::Result<(), String>,
    ) -> Result<Vec<Vec<f64>>> {
        let columns = self.columns;
        let text = read_input(path, self.what, self.max_bytes)?;
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let Some((header_line, header)) = lines.next() else {
            return Err(Error::in_file(
                path,
                None,
                format!("empty: expected a header `{}` and rows", columns.join(",")),
            ));
        };
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let mut order = Vec::with_capacity(columns.len());
        for column in columns {
            order.push(names.iter().position(|n| n == column).ok_or_else(|| {
                Error::in_file(
                    path,
                    Some(header_line),
                    format!(
                        "the header has no column `{column}` (it needs {})",
                        columns.join(", ")
                    ),
                )
            })?);
        }
        if let Some((c, extra)) = names.iter().enumerate().find(|(_, n)| !columns.contains(n)) {
            return Err(Error::at(
                path,
                header_line,
                c + 1,
                format!(
                    "unknown column `{extra}` (the columns are {})",
                    columns.join(", ")
                ),
            ));
        }
        let mut rows: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
        for (line, row) in lines {
            if rows[0].len() == self.max_rows {
                return Err(Error::in_file(
                    path,
                    Some(line),
                    format!("more than {} rows", self.max_rows),
                ));
            }
            let cells: Vec<&str> = row.split(',').map(str::trim).collect();
            if cells.len() != names.len() {
                return Err(Error::in_file(
                    path,
                    Some(line),
                    format!(
                        "{} values where the header names {}",
                        cells.len(),
                        names.len()
                    ),
                ));
            }
            for (k, column) in columns.iter().enumerate() {
                let at = order[k];
                let bad = |m: String| Error::at(path, line, at + 1, format!("`{column}`: {m}"));
                let v: f64 = cells[at]
                    .parse()
                    .map_err(|_| bad(format!("`{}` is not a number", cells[at])))?;
                if !v.is_finite() {
                    return Err(bad(format!("`{}` is not a finite number", cells[at])));
                }
                if k > 0 {
                    check(k, v).map_err(bad)?;
                } else {
                    if v < 0.0 {
                        return Err(bad(format!("{v} s: the times start from 0 s")));
                    }
                    if let Some(&before) = rows[0].last()
                        && v <= before
                    {
                        return Err(bad(format!(
                            "the times must increase ({before} s then {v} s)"
                        )));
                    }
                }
                rows[k].push(v);
            }
        }
        Ok(rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn history(text: &str) -> Result<History> {
        let dir = std::env::temp_dir().join(format!("gyrolab-history-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!("h{}.csv", text.len()));
        std::fs::write(&path, text).unwrap();
        let h = load_history(&path);
        std::fs::remove_file(&path).unwrap();
        h
    }

    #[test]
    fn a_history_reads_its_columns_in_any_order() {
        let h =
            history("# a comment\ntheta0_deg, t_s, phi_r_deg\n3, 0, 0\n3.5, 2.5, 10\n").unwrap();
        assert_eq!(h.knots.times(), &[0.0, 2.5]);
        assert_eq!(h.phi_r_deg, vec![0.0, 10.0]);
        assert_eq!(h.theta0_deg, vec![3.0, 3.5]);
    }

    #[test]
    fn bad_histories_name_the_line_and_the_column() {
        for (text, says) in [
            ("", "empty"),
            ("t_s,phi_r_deg\n0,1\n", "no column `theta0_deg`"),
            ("t_s,phi_r_deg,theta0_deg,x\n", ".csv:1:4: unknown column"),
            ("t_s,phi_r_deg,theta0_deg\n0,1\n", ".csv:2: 2 values"),
            (
                "t_s,phi_r_deg,theta0_deg\n0,1,2\n0,1,2\n",
                ".csv:3:1: `t_s`",
            ),
            ("t_s,phi_r_deg,theta0_deg\n0,x,2\n", ".csv:2:2: `phi_r_deg`"),
            (
                "t_s,phi_r_deg,theta0_deg\n0,1,NaN\n",
                ".csv:2:3: `theta0_deg`",
            ),
            ("t_s,phi_r_deg,theta0_deg\n0,91,2\n", "outside"),
            ("t_s,phi_r_deg,theta0_deg\n-1,1,2\n", "from 0 s"),
            ("t_s,phi_r_deg,theta0_deg\n", "knots"),
        ] {
            let e = history(text).expect_err(text).to_string();
            assert!(e.contains(says), "{text:?}: {e}");
        }
    }
}
