//! Fixed-point decimal text of a float, the same bytes as `format!("{x:.N}")` writes: the exact binary value
//! rounded half to even at N decimals. The standard formatter gets there through big-number arithmetic (Dragon4)
//! for most values, a tenth of a `simulate` process in a trajectory's 30 000 numbers; here it is one 128-bit
//! product and shift, as the value's mantissa times 10^N fits in 128 bits.

use std::fmt::Write as _;

/// 10^N for the decimals written this way.
const POWERS_OF_TEN: [u64; 7] = [1, 10, 100, 1_000, 10_000, 100_000, 1_000_000];
/// Magnitudes from which the standard formatter takes over (their integer part needs more than 2^53).
const LARGEST: f64 = 1e15;

/// Appends x with `decimals` digits after the point.
pub fn push_fixed(out: &mut String, x: f64, decimals: usize) {
    let Some(&scale) = POWERS_OF_TEN.get(decimals) else {
        let _ = write!(out, "{x:.decimals$}");
        return;
    };
    if !x.is_finite() || x.abs() >= LARGEST {
        let _ = write!(out, "{x:.decimals$}");
        return;
    }
    // x = m · 2^e exactly.
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (m, e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | 1 << 52, biased - 1075)
    };
    // x · 10^N = m · 10^N · 2^e, below 2^73, and e < 0 (x < 2^50): rounded half to even. Past 2^-126 the
    // product is under half a unit.
    let scaled = u128::from(m) * u128::from(scale);
    let k = (-e) as u32;
    let units = if k < 127 {
        let (whole, rest, half) = (scaled >> k, scaled & ((1 << k) - 1), 1u128 << (k - 1));
        whole + u128::from(rest > half || (rest == half && whole & 1 == 1))
    } else {
        0
    };
    if bits >> 63 == 1 {
        out.push('-');
    }
    // Both parts fit in 64 bits: the whole part is below 10^15, the decimals below 10^6.
    let scale = u128::from(scale);
    push_digits(out, (units / scale) as u64, 1);
    if decimals > 0 {
        out.push('.');
        push_digits(out, (units % scale) as u64, decimals);
    }
}

/// Appends n in decimal, zero-padded to at least `width` digits.
fn push_digits(out: &mut String, mut n: u64, width: usize) {
    let mut digits = [0u8; 20];
    let mut start = digits.len();
    while n > 0 || digits.len() - start < width {
        start -= 1;
        digits[start] = b'0' + (n % 10) as u8;
        n /= 10;
    }
    out.extend(digits[start..].iter().map(|&d| char::from(d)));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixed(x: f64, decimals: usize) -> String {
        let mut s = String::new();
        push_fixed(&mut s, x, decimals);
        s
    }

    #[test]
    fn writes_what_the_standard_formatter_writes() {
        // Ties at every precision (exact in binary), signed zeros, subnormals, the range's edges, the
        // non-finite, and 400 000 values spread over the magnitudes a trajectory holds.
        let mut values = vec![
            0.0,
            -0.0,
            0.5,
            1.5,
            2.5,
            -2.5,
            0.125,
            0.375,
            -0.0625,
            1e-300,
            -5e-324,
            f64::MIN_POSITIVE,
            0.00005,
            0.99995,
            999_999_999_999_999.0,
            1e15,
            -1e15,
            1e300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let unit = (state >> 11) as f64 / (1u64 << 53) as f64;
            let magnitude = 10f64.powi((state % 19) as i32 - 8);
            let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
            values.push(sign * unit * magnitude);
            // Exact ties at 4 decimals: k / 2 · 10^-4 is not exact in binary, k / 16 is.
            values.push((state % 100_000) as f64 / 16.0);
        }
        for x in values {
            for decimals in 0..=8 {
                assert_eq!(
                    fixed(x, decimals),
                    format!("{x:.decimals$}"),
                    "{x:e} at {decimals}"
                );
            }
        }
    }
}
