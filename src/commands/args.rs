//! The command line's value syntaxes: `NAME=VALUE`, `NAME=LO:HI:N`, `LO:HI:STEP`.

use crate::study::{Axis, Limit};

/// Parses `NAME=VALUE` (the `--set` option).
pub fn parse_assignment(s: &str) -> Result<(String, f64), String> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=VALUE, got `{s}`"))?;
    let v: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("`{value}` is not a number"))?;
    if !v.is_finite() {
        return Err(format!("`{value}` is not a finite number"));
    }
    Ok((name.trim().to_string(), v))
}

/// Parses a limit's key (the `--pareto` option).
pub fn parse_limit(s: &str) -> Result<Limit, String> {
    Limit::from_key(s.trim()).ok_or_else(|| {
        let keys: Vec<&str> = Limit::ALL.iter().map(|l| l.key()).collect();
        format!("`{s}` is not a limit: one of {}", keys.join(", "))
    })
}

/// Most values of one swept parameter (and points of a whole sweep).
pub const MAX_SWEEP_POINTS: usize = 100_000;
/// Most airspeeds of a trim.
pub const MAX_TRIM_SPEEDS: usize = 10_000;

/// Parses `KEY=VALUE` (the `--condition` option); the key and value are checked by the study.
pub fn parse_condition(s: &str) -> Result<(String, String), String> {
    let (key, value) = s
        .split_once('=')
        .ok_or_else(|| format!("expected KEY=VALUE, got `{s}`"))?;
    Ok((key.trim().to_string(), value.trim().to_string()))
}

/// Parses `NAME=LO:HI:N` (the `--param` option of `sweep`): N evenly spaced values from LO to HI.
pub fn parse_axis(s: &str) -> Result<Axis, String> {
    let (name, range) = s
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=LO:HI:N, got `{s}`"))?;
    let parts: Vec<&str> = range.split(':').map(str::trim).collect();
    let bad = || format!("`{s}`: expected NAME=LO:HI:N with numbers LO <= HI and a count N >= 1");
    let [lo, hi, n] = parts[..] else {
        return Err(bad());
    };
    let (lo, hi): (f64, f64) = match (lo.parse(), hi.parse()) {
        (Ok(lo), Ok(hi)) => (lo, hi),
        _ => return Err(bad()),
    };
    let n: u128 = n.parse().map_err(|_| bad())?;
    if n > MAX_SWEEP_POINTS as u128 {
        return Err(format!(
            "`{s}`: {n} values is more than the {MAX_SWEEP_POINTS} a sweep may fly"
        ));
    }
    let count = n as usize;
    if !(lo.is_finite() && hi.is_finite() && lo <= hi && count >= 1) || (count == 1 && lo != hi) {
        return Err(bad());
    }
    Ok(Axis {
        name: name.trim().to_string(),
        lo,
        hi,
        count,
    })
}

/// Parses `LO:HI:STEP` (the `--speeds` option).
pub fn parse_range(s: &str) -> Result<(f64, f64, f64), String> {
    let parts: Vec<&str> = s.split(':').collect();
    let nums: Vec<f64> = parts.iter().filter_map(|p| p.trim().parse().ok()).collect();
    if parts.len() != 3 || nums.len() != 3 || nums.iter().any(|v| !v.is_finite()) {
        return Err(format!("expected LO:HI:STEP with three numbers, got `{s}`"));
    }
    let (lo, hi, step) = (nums[0], nums[1], nums[2]);
    if !(step > 0.0 && hi >= lo && lo > 0.0) {
        return Err(format!("`{s}`: needs 0 < LO <= HI and STEP > 0"));
    }
    let count = ((hi - lo) / step + 1e-9).floor() + 1.0;
    // Also refuses a count that is not a number.
    if count.is_nan() || count > MAX_TRIM_SPEEDS as f64 {
        return Err(format!(
            "`{s}`: {count:.3e} airspeeds is more than the {MAX_TRIM_SPEEDS} a trim may take"
        ));
    }
    Ok((lo, hi, step))
}
