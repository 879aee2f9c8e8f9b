//! A control history to fly (`simulate --procedure FILE.csv`): a header naming the columns `t_s`, `phi_r_deg`
//! and `theta0_deg` (in any order), then a row per knot, the controls linear between rows and held past the
//! last. Every value is checked: the message names the file, the line and the column.

use crate::control::Knots;
use crate::control::free_form::MAX_KNOTS;
use crate::error::{Error, Result};
use crate::files::read_input;
use std::path::Path;

/// Largest control history read [bytes]: its most rows, some 40 bytes each.
pub const MAX_HISTORY_BYTES: u64 = 4 << 20;

/// The columns, in the order [`History`] keeps them.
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
    let text = read_input(path, "the control history", MAX_HISTORY_BYTES)?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((header_line, header)) = lines.next() else {
        return Err(Error::in_file(
            path,
            None,
            format!("empty: expected a header `{}` and rows", COLUMNS.join(",")),
        ));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut order = [0usize; 3];
    for (k, column) in COLUMNS.iter().enumerate() {
        order[k] = names.iter().position(|n| n == column).ok_or_else(|| {
            Error::in_file(
                path,
                Some(header_line),
                format!(
                    "the header has no column `{column}` (it needs {})",
                    COLUMNS.join(", ")
                ),
            )
        })?;
    }
    if let Some((c, extra)) = names.iter().enumerate().find(|(_, n)| !COLUMNS.contains(n)) {
        return Err(Error::at(
            path,
            header_line,
            c + 1,
            format!(
                "unknown column `{extra}` (the columns are {})",
                COLUMNS.join(", ")
            ),
        ));
    }
    let mut rows: [Vec<f64>; 3] = Default::default();
    for (line, row) in lines {
        if rows[0].len() == MAX_KNOTS {
            return Err(Error::in_file(
                path,
                Some(line),
                format!("more than {MAX_KNOTS} rows"),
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
        for (k, column) in COLUMNS.iter().enumerate() {
            let at = order[k];
            let bad = |m: String| Error::at(path, line, at + 1, format!("`{column}`: {m}"));
            let v: f64 = cells[at]
                .parse()
                .map_err(|_| bad(format!("`{}` is not a number", cells[at])))?;
            if !v.is_finite() {
                return Err(bad(format!("`{}` is not a finite number", cells[at])));
            }
            if k > 0 && v.abs() > ANGLE_RANGE_DEG {
                return Err(bad(format!("{v} deg is outside ±{ANGLE_RANGE_DEG} deg")));
            }
            if k == 0 {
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
    let [t, phi_r_deg, theta0_deg] = rows;
    let knots = Knots::new(t).map_err(|e| Error::in_file(path, None, e))?;
    Ok(History {
        knots,
        phi_r_deg,
        theta0_deg,
    })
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
