//! Airfoil section data: XFOIL polar files, their extension to ±180° and a fast lookup in (α, Re).
//!
//! XFOIL converges only up to about stall. Rotor blades see every angle (reverse flow on the retreating side, stall
//! near the hub), so each polar is extended: Viterna & Corrigan's flat-plate model from the last converged point on
//! either side up to 90°, and beyond 90° the reflected branch with 0.7 of the lift and a linear return to zero lift
//! at ±180° (the usual AirfoilPrep construction). Each extended polar is sampled once on a uniform α grid so that a
//! lookup costs two index computations and two linear interpolations.

use crate::error::{Error, Result};
use crate::files::{MAX_POLAR_BYTES, read_input};
use crate::real::Real;
use std::f64::consts::PI;
use std::path::Path;

/// Sampling step of the extended tables [rad] (0.25°), and its inverse (a multiply is cheaper than a divide in
/// the innermost loop).
const TABLE_STEP: f64 = PI / 720.0;
const INV_TABLE_STEP: f64 = 720.0 / PI;
const TABLE_LEN: usize = 1441;

/// One polar as XFOIL writes it: points at a fixed Reynolds and Mach number.
#[derive(Clone)]
pub struct Polar {
    pub reynolds: f64,
    pub mach: f64,
    /// (α [rad], c_l, c_d), sorted by α, one point per α.
    pub points: Vec<(f64, f64, f64)>,
    /// The file it was read from and the line of its Reynolds number (for messages about it).
    pub source: std::path::PathBuf,
    pub reynolds_line: usize,
}

/// The file's name, not its folder: the same polar read by another path is the same polar (a study's
/// checksums, made from its `Debug`, must not tell them apart).
impl std::fmt::Debug for Polar {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Polar")
            .field("reynolds", &self.reynolds)
            .field("mach", &self.mach)
            .field("points", &self.points)
            .field("source", &self.source.file_name())
            .field("reynolds_line", &self.reynolds_line)
            .finish()
    }
}

/// The physical range of a polar's values: angles of attack [deg], lift and drag coefficients.
const ALPHA_RANGE_DEG: (f64, f64) = (-180.0, 180.0);
const CL_RANGE: (f64, f64) = (-5.0, 5.0);
const CD_RANGE: (f64, f64) = (0.0, 3.0);
/// Reynolds and Mach numbers a blade section's polar may be at.
const RE_RANGE: (f64, f64) = (1e3, 1e9);
const MACH_RANGE: (f64, f64) = (0.0, 0.95);

impl Polar {
    /// Reads XFOIL's polar output format (the file `PACC` writes): a regular UTF-8 file of at most
    /// `MAX_POLAR_BYTES`.
    pub fn read(path: &Path) -> Result<Polar> {
        let text = read_input(path, "polar file", MAX_POLAR_BYTES)?;
        Polar::parse(&text, path)
    }

    pub fn parse(text: &str, path: &Path) -> Result<Polar> {
        let bad = |line: usize, msg: &str| Error::in_file(path, Some(line), msg.to_string());
        let mut reynolds = None;
        let mut mach = None;
        let mut in_table = None;
        let mut points = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let n = i + 1;
            let trimmed = line.trim();
            if in_table.is_none() {
                if let Some(after_mach) = trimmed.strip_prefix("Mach =") {
                    // " Mach =   0.200     Re =     1.000 e 6     Ncrit =   9.000"
                    let (m, rest) = after_mach
                        .split_once("Re =")
                        .ok_or_else(|| bad(n, "`Re`: expected `Re =` after `Mach =`"))?;
                    let m = parse_num(m.trim())
                        .filter(|m| (MACH_RANGE.0..=MACH_RANGE.1).contains(m))
                        .ok_or_else(|| {
                            bad(
                                n,
                                &format!(
                                    "`Mach`: `{}` is not a Mach number in [{}, {}]",
                                    m.trim(),
                                    MACH_RANGE.0,
                                    MACH_RANGE.1
                                ),
                            )
                        })?;
                    mach = Some(m);
                    let re_text = rest.split("Ncrit").next().unwrap_or("");
                    let re_text: String = re_text.split_whitespace().collect::<Vec<_>>().join("");
                    let re = parse_num(&re_text)
                        .filter(|r| (RE_RANGE.0..=RE_RANGE.1).contains(r))
                        .ok_or_else(|| {
                            bad(
                                n,
                                &format!(
                                    "`Re`: `{re_text}` is not a Reynolds number in [{:e}, {:e}]",
                                    RE_RANGE.0, RE_RANGE.1
                                ),
                            )
                        })?;
                    reynolds = Some((re, n));
                } else if trimmed.starts_with("------") {
                    in_table = Some(n);
                }
                continue;
            }
            if trimmed.is_empty() {
                continue;
            }
            let cols: Vec<&str> = trimmed.split_whitespace().collect();
            if cols.len() < 3 {
                return Err(bad(
                    n,
                    "`alpha CL CD`: a polar row needs at least these three",
                ));
            }
            // Each column with its name and physical range (drag strictly positive).
            let num = |k: usize, name: &str, (lo, hi): (f64, f64)| {
                let v = cols[k]
                    .parse::<f64>()
                    .map_err(|_| bad(n, &format!("`{name}`: unreadable number `{}`", cols[k])))?;
                if v >= lo && v <= hi && !(k == 2 && v == 0.0) {
                    Ok(v)
                } else {
                    Err(bad(
                        n,
                        &format!("`{name}`: {v} is outside the physical range [{lo}, {hi}]"),
                    ))
                }
            };
            let alpha = num(0, "alpha", ALPHA_RANGE_DEG)?;
            let cl = num(1, "CL", CL_RANGE)?;
            let cd = num(2, "CD", CD_RANGE)?;
            points.push((alpha.to_radians(), cl, cd));
        }
        let (reynolds, reynolds_line) = reynolds
            .ok_or_else(|| bad(1, "`Re`: not an XFOIL polar: no `Mach = ... Re = ...` line"))?;
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        points.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-9);
        let table = in_table.unwrap_or(reynolds_line);
        if points.len() < 4 {
            return Err(bad(table, "`alpha`: a polar needs at least 4 points"));
        }
        let (amin, amax) = (points[0].0, points[points.len() - 1].0);
        if !(amin < 0.0 && amax > 0.0) {
            return Err(bad(
                table,
                "`alpha`: the polar must span negative and positive angles of attack",
            ));
        }
        Ok(Polar {
            reynolds,
            mach: mach.unwrap_or(0.0),
            points,
            source: path.to_path_buf(),
            reynolds_line,
        })
    }

    /// Linear interpolation in the converged data (α inside its range).
    fn interpolate(&self, alpha: f64) -> (f64, f64) {
        let p = &self.points;
        let k = p.partition_point(|q| q.0 <= alpha).clamp(1, p.len() - 1);
        let (a0, l0, d0) = p[k - 1];
        let (a1, l1, d1) = p[k];
        let s = (alpha - a0) / (a1 - a0);
        (l0 + s * (l1 - l0), d0 + s * (d1 - d0))
    }

    /// c_l, c_d at any α in [-π, π]: the data inside its range, the extension outside (its constants found
    /// once, not per angle).
    pub fn extension(&self, cd_max: f64) -> impl Fn(f64) -> (f64, f64) + '_ {
        let first = self.points[0];
        let last = self.points[self.points.len() - 1];
        let cd_min = self
            .points
            .iter()
            .map(|p| p.2)
            .fold(f64::INFINITY, f64::min);
        let above = PostStall::new(last.0, last.1, last.2, cd_max, cd_min);
        // Mirror of the positive construction, built on the negative stall point.
        let below = PostStall::new(-first.0, -first.1, first.2, cd_max, cd_min);
        move |alpha| {
            if alpha > last.0 {
                above.at(alpha)
            } else if alpha < first.0 {
                let (cl, cd) = below.at(-alpha);
                (-cl, cd)
            } else {
                self.interpolate(alpha)
            }
        }
    }
}

fn parse_num(s: &str) -> Option<f64> {
    s.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Post-stall branch for α ∈ (α_s, π], continuous with the stall point (α_s, c_ls, c_ds).
struct PostStall {
    a_s: f64,
    cl_s: f64,
    cd_max: f64,
    cd_min: f64,
    /// Viterna's constants A₂, B₂, and the drag the branch has at the reflected stall angle.
    a2: f64,
    b2: f64,
    cd_edge: f64,
}

impl PostStall {
    fn new(a_s: f64, cl_s: f64, cd_s: f64, cd_max: f64, cd_min: f64) -> PostStall {
        let (ss, cs) = a_s.sin_cos();
        let mut branch = PostStall {
            a_s,
            cl_s,
            cd_max,
            cd_min,
            a2: (cl_s - cd_max * ss * cs) * ss / (cs * cs),
            b2: (cd_s - cd_max * ss * ss) / cs,
            cd_edge: 0.0,
        };
        branch.cd_edge = branch.viterna(a_s).1;
        branch
    }

    fn viterna(&self, a: f64) -> (f64, f64) {
        let (s, c) = a.sin_cos();
        (
            self.cd_max / 2.0 * (2.0 * a).sin() + self.a2 * c * c / s,
            self.cd_max * s * s + self.b2 * c,
        )
    }

    fn at(&self, alpha: f64) -> (f64, f64) {
        if alpha <= PI / 2.0 {
            self.viterna(alpha)
        } else if alpha <= PI - self.a_s {
            let (cl, cd) = self.viterna(PI - alpha);
            (-0.7 * cl, cd)
        } else {
            // Near ±180° the section flies backwards: thin-airfoil-like lift returning to zero, drag to its
            // minimum.
            let s = (PI - alpha) / self.a_s;
            (
                -0.7 * self.cl_s * s,
                self.cd_min + (self.cd_edge - self.cd_min) * s,
            )
        }
    }
}

/// Writes the nodes of one polar's table that spans -180°..180° (`values`, at every `TABLE_STEP`) with their
/// slopes (central differences, wrapping around) into every `stride`-th entry of `nodes`, the interleaved
/// table of all polars.
fn write_nodes(values: &[(f64, f64)], nodes: &mut [[f64; 4]], stride: usize) {
    let n = values.len();
    for (k, node) in nodes.iter_mut().step_by(stride).enumerate().take(n) {
        // The first and last nodes are the same angle (±180°): their neighbours are k + 1 and n - 2 or 1.
        let prev = if k == 0 { n - 2 } else { k - 1 };
        let next = if k == n - 1 { 1 } else { k + 1 };
        let slope = |v: fn(&(f64, f64)) -> f64| {
            (v(&values[next]) - v(&values[prev])) * 0.5 * INV_TABLE_STEP
        };
        *node = [values[k].0, values[k].1, slope(|v| v.0), slope(|v| v.1)];
    }
}

/// Section coefficients at one (α, Re), with their slopes for Newton iterations.
#[derive(Debug, Clone, Copy)]
pub struct Coefficients<T = f64> {
    pub cl: T,
    pub cd: T,
    /// dc_l/dα, dc_d/dα [1/rad], continuous in α (node slopes interpolated). Values only: they size Newton
    /// steps (`section::Section::slopes`).
    pub cl_alpha: f64,
    pub cd_alpha: f64,
    /// The interpolant's own derivatives ∂(c_l, c_d)/∂(α, Re), constant between table nodes: what the
    /// dual numbers of `cl` and `cd` carry, for a caller that computes in values and chains them itself
    /// (`section::Section::forces_batch`).
    pub partials: [[f64; 2]; 2],
}

/// A section: its polars at several Reynolds numbers, extended and tabulated.
#[derive(Debug, Clone)]
pub struct Airfoil {
    pub name: String,
    pub polars: Vec<Polar>,
    /// The polars' Reynolds numbers, increasing, and 1 / (the next one - this one) for the interpolation.
    reynolds: Vec<f64>,
    inv_gap: Vec<f64>,
    /// (c_l, c_d, dc_l/dα, dc_d/dα) at every grid angle of every polar, angle-major: a lookup's two angles and
    /// two polars lie side by side in memory. The slopes are central differences at the nodes, so that
    /// interpolated they are continuous in α: Newton's Jacobian for the flap harmonics uses them, and a slope
    /// that jumped at every node would make the (fixed-count) Newton result jump with it.
    nodes: Vec<[f64; 4]>,
}

impl Airfoil {
    /// Builds the section from XFOIL polars. `aspect_ratio` (blade span / chord) sets the flat-plate drag
    /// c_d,max = 1.11 + 0.018 AR of Viterna's model (capped at the 2-D value 2.0).
    pub fn from_polars(name: &str, mut polars: Vec<Polar>, aspect_ratio: f64) -> Result<Airfoil> {
        if polars.is_empty() {
            return Err(Error::input(format!("airfoil `{name}` has no polar")));
        }
        polars.sort_by(|a, b| a.reynolds.total_cmp(&b.reynolds));
        for w in polars.windows(2) {
            if w[0].reynolds == w[1].reynolds {
                return Err(Error::in_file(
                    &w[1].source,
                    Some(w[1].reynolds_line),
                    format!(
                        "`Re`: airfoil `{name}` already has a polar at Re = {:.3e} ({})",
                        w[0].reynolds,
                        w[0].source.display()
                    ),
                ));
            }
        }
        let cd_max = (1.11 + 0.018 * aspect_ratio).min(2.0);
        // Built in place, interleaved (angle-major): no table per polar to copy, no growing vector.
        let mut nodes = vec![[0.0; 4]; TABLE_LEN * polars.len()];
        let mut values = Vec::with_capacity(TABLE_LEN);
        for (j, p) in polars.iter().enumerate() {
            let at = p.extension(cd_max);
            values.clear();
            values.extend((0..TABLE_LEN).map(|k| at(-PI + k as f64 * TABLE_STEP)));
            write_nodes(&values, &mut nodes[j..], polars.len());
        }
        let reynolds: Vec<f64> = polars.iter().map(|p| p.reynolds).collect();
        let inv_gap = reynolds
            .iter()
            .enumerate()
            .map(|(i, re)| reynolds.get(i + 1).map_or(0.0, |next| 1.0 / (next - re)))
            .collect();
        Ok(Airfoil {
            name: name.to_string(),
            polars,
            reynolds,
            inv_gap,
            nodes,
        })
    }

    /// Reads every polar file and builds the section.
    pub fn load(name: &str, files: &[impl AsRef<Path>], aspect_ratio: f64) -> Result<Airfoil> {
        let polars = files
            .iter()
            .map(|f| Polar::read(f.as_ref()))
            .collect::<Result<Vec<_>>>()?;
        Airfoil::from_polars(name, polars, aspect_ratio)
    }

    /// c_l, c_d at angle of attack `alpha` [rad, any value] and Reynolds number `re` (clamped to the polars' range;
    /// linear in Re between polars: a logarithm per lookup would cost more than the rest of it).
    #[inline(always)]
    pub fn coefficients<T: Real>(&self, alpha: T, re: T) -> Coefficients<T> {
        let wrapped = wrap_angle(alpha.re());
        // The wrap is a constant shift: the derivatives pass through it.
        let a = if wrapped == alpha.re() {
            alpha
        } else {
            (alpha - alpha.re()) + wrapped
        };
        let unclamped = (a + PI) * INV_TABLE_STEP;
        let last = (TABLE_LEN - 1) as f64 - 1e-9;
        let pos = unclamped.clamp(0.0, last);
        // ∂(position)/∂α: a clamped position is a constant, as in `Real::clamp`.
        let by_alpha = if (0.0..=last).contains(&unclamped.re()) {
            INV_TABLE_STEP
        } else {
            0.0
        };
        // Through i32, whose conversions are single instructions (the position is below 1441).
        let node = pos.re() as i32;
        let s = pos - f64::from(node);
        let k = node as usize;
        let n = self.reynolds.len();
        let s_value = s.re();
        let sample = |j: usize| lerp(&self.nodes[k * n + j], &self.nodes[(k + 1) * n + j], s);
        let slopes = |j: usize| {
            lerp_slopes(
                &self.nodes[k * n + j],
                &self.nodes[(k + 1) * n + j],
                s_value,
            )
        };
        // The polars at or below `re`, counted without branches (there are a handful).
        let re_value = re.re();
        let j = self
            .reynolds
            .iter()
            .map(|&r| usize::from(r <= re_value))
            .sum::<usize>();
        // ∂(c_l, c_d)/∂α of one polar's interpolant: its nodes' difference.
        let gaps = |j: usize| {
            let (a, b) = (&self.nodes[k * n + j], &self.nodes[(k + 1) * n + j]);
            [(b[0] - a[0]) * by_alpha, (b[1] - a[1]) * by_alpha]
        };
        let ([cl, cd], [cl_alpha, cd_alpha], partials) = if j == 0 || j == n {
            let j = j.min(n - 1);
            let [cl_by_alpha, cd_by_alpha] = gaps(j);
            (
                sample(j),
                slopes(j),
                [[cl_by_alpha, 0.0], [cd_by_alpha, 0.0]],
            )
        } else {
            let w = (re - self.reynolds[j - 1]) * self.inv_gap[j - 1];
            let (lo, hi) = (sample(j - 1), sample(j));
            let (lo_slope, hi_slope) = (slopes(j - 1), slopes(j));
            let (lo_gap, hi_gap) = (gaps(j - 1), gaps(j));
            let w_value = w.re();
            let gap = self.inv_gap[j - 1];
            let partial = |q: usize| {
                [
                    lo_gap[q] + w_value * (hi_gap[q] - lo_gap[q]),
                    (hi[q].re() - lo[q].re()) * gap,
                ]
            };
            (
                [lo[0] + (hi[0] - lo[0]) * w, lo[1] + (hi[1] - lo[1]) * w],
                [
                    lo_slope[0] + w_value * (hi_slope[0] - lo_slope[0]),
                    lo_slope[1] + w_value * (hi_slope[1] - lo_slope[1]),
                ],
                [partial(0), partial(1)],
            )
        };
        Coefficients {
            cl,
            cd,
            cl_alpha,
            cd_alpha,
            partials,
        }
    }
}

/// a + s (b - a) of the coefficients (c_l, c_d) of two table nodes (written out: the compiler keeps it in
/// registers).
#[inline(always)]
fn lerp<T: Real>(a: &[f64; 4], b: &[f64; 4], s: T) -> [T; 2] {
    [s * (b[0] - a[0]) + a[0], s * (b[1] - a[1]) + a[1]]
}

/// The same of their slopes (dc_l/dα, dc_d/dα), in values.
#[inline(always)]
fn lerp_slopes(a: &[f64; 4], b: &[f64; 4], s: f64) -> [f64; 2] {
    [a[2] + s * (b[2] - a[2]), a[3] + s * (b[3] - a[3])]
}

/// Wraps an angle into [-π, π).
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    if (-PI..PI).contains(&a) {
        a
    } else {
        (a + PI).rem_euclid(2.0 * PI) - PI
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = "
       XFOIL         Version 6.99

 Calculated polar for: TEST

 1 1 Reynolds number fixed          Mach number fixed

 xtrf =   1.000 (top)        1.000 (bottom)
 Mach =   0.200     Re =     1.000 e 6     Ncrit =   9.000

   alpha    CL        CD       CDp       CM     Top_Xtr  Bot_Xtr
  ------ -------- --------- --------- -------- -------- --------
  -10.000  -1.0000   0.02000   0.00986  -0.0147   0.5447   1.0000
   -5.000  -0.5500   0.01000   0.00249  -0.0147   0.5447   1.0000
    0.000   0.0000   0.00800   0.00249  -0.0147   0.5447   1.0000
    5.000   0.5500   0.01000   0.00249  -0.0147   0.5447   1.0000
   12.000   1.2000   0.03000   0.00249  -0.0147   0.5447   1.0000
";

    fn sample_airfoil() -> Airfoil {
        let p = Polar::parse(SAMPLE, Path::new("t.pol")).unwrap();
        Airfoil::from_polars("t", vec![p], 20.0).unwrap()
    }

    #[test]
    fn reads_xfoil_header_and_rows() {
        let p = Polar::parse(SAMPLE, Path::new("t.pol")).unwrap();
        assert_eq!(p.reynolds, 1.0e6);
        assert_eq!(p.mach, 0.2);
        assert_eq!(p.points.len(), 5);
        assert!((p.points[4].0 - 12f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn extension_is_continuous_at_the_stall_points_and_at_180() {
        let p = Polar::parse(SAMPLE, Path::new("t.pol")).unwrap();
        let cd_max = 1.47;
        let extended = p.extension(cd_max);
        for a_deg in [12.0_f64, -10.0] {
            let a = a_deg.to_radians();
            let inside = extended(a);
            let outside = extended(a + 1e-9 * a.signum());
            assert!((inside.0 - outside.0).abs() < 1e-6 && (inside.1 - outside.1).abs() < 1e-6);
        }
        // Flat-plate limits: at 90° the drag is c_d,max and the lift is nearly zero; at 180° no lift.
        let (cl90, cd90) = extended(PI / 2.0);
        assert!(
            (cd90 - cd_max).abs() < 0.05 && cl90.abs() < 0.1,
            "{cl90} {cd90}"
        );
        let (l_p, _) = extended(PI - 1e-9);
        let (l_m, _) = extended(-PI + 1e-9);
        assert!(l_p.abs() < 1e-6 && l_m.abs() < 1e-6);
    }

    #[test]
    fn reverse_flow_lift_has_the_sign_of_a_plate_hit_from_behind() {
        // A section pitched up by θ in flow from its trailing edge sits at α = θ - 180°: its lift (taken normal to
        // the reversed flow) is positive, which pushes the blade down.
        let a = sample_airfoil();
        assert!(a.coefficients(5f64.to_radians() - PI, 1e6).cl > 0.0);
        assert!(a.coefficients(PI - 5f64.to_radians(), 1e6).cl < 0.0);
    }

    #[test]
    fn table_lookup_matches_the_data_and_wraps() {
        let a = sample_airfoil();
        let c = a.coefficients(5f64.to_radians(), 1e6);
        assert!((c.cl - 0.55).abs() < 1e-9 && (c.cd - 0.01).abs() < 1e-9);
        let wrapped = a.coefficients(5f64.to_radians() + 2.0 * PI, 1e6);
        assert!((wrapped.cl - c.cl).abs() < 1e-9);
        let mid = a.coefficients(2.6f64.to_radians(), 1e6);
        assert!((mid.cl_alpha - 0.55 / 5f64.to_radians()).abs() < 1e-6);
    }

    #[test]
    fn bad_rows_name_their_line() {
        let text = SAMPLE.replace("0.5500   0.01000", "0.5500   abc");
        let e = Polar::parse(&text, Path::new("t.pol"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("t.pol:14:"), "{e}");
        assert!(Polar::parse("nothing here", Path::new("x.pol")).is_err());
    }
}
