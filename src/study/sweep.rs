//! Sweeps: H(X) over a grid of one or two design parameters, the others held, the flights one batch.

use super::Study;
use super::executor::{Ask, Executor, Flight, FlightValue, Progress, fly_here};
use super::fidelity::Fidelity;
use crate::error::{Error, Result};
use std::sync::atomic::AtomicBool;

/// One swept parameter: `count` values evenly spaced from `lo` to `hi` (made one at a time, never stored).
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub name: String,
    pub lo: f64,
    pub hi: f64,
    pub count: usize,
}

impl Axis {
    /// The `i`-th value.
    pub fn value(&self, i: usize) -> f64 {
        if self.count == 1 {
            self.lo
        } else {
            self.lo + (self.hi - self.lo) * i as f64 / (self.count - 1) as f64
        }
    }
}

/// One point of a sweep.
#[derive(Debug, Clone)]
pub struct SweepPoint {
    pub params: Vec<f64>,
    /// H at the target distance, or why the flight failed.
    pub objective: std::result::Result<f64, String>,
    pub feasible: bool,
}

/// A sweep's grid, checked against the study: the swept parameters' places among the study's, and the values
/// every other parameter is held at.
#[derive(Debug, Clone)]
pub struct Grid {
    pub axes: Vec<Axis>,
    index: Vec<usize>,
    base: Vec<f64>,
}

impl Grid {
    /// The number of points.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.count).product()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The parameters of point `k` (the first axis varies slowest).
    pub fn params(&self, k: usize) -> Vec<f64> {
        let mut params = self.base.clone();
        let mut rest = k;
        for (a, &i) in self.axes.iter().zip(&self.index).rev() {
            params[i] = a.value(rest % a.count);
            rest /= a.count;
        }
        params
    }
}

impl Study {
    /// The grid of `axes`, the other parameters at their start values. Each axis must name a parameter and lie
    /// inside its physical range.
    pub fn sweep_grid(&self, axes: &[Axis]) -> Result<Grid> {
        let index: Vec<usize> = axes
            .iter()
            .map(|a| {
                self.parameters
                    .iter()
                    .position(|p| p.name == a.name)
                    .ok_or_else(|| {
                        Error::input(format!(
                            "--param {}: no such parameter in {} (it has {})",
                            a.name,
                            self.path.display(),
                            self.takeoff.parameter_names().join(", ")
                        ))
                    })
            })
            .collect::<Result<_>>()?;
        for a in axes {
            let (lo, hi) = self.takeoff.span(&a.name);
            if !(a.lo >= lo && a.hi <= hi) {
                return Err(Error::input(format!(
                    "--param {}={:?}:{:?}:{}: outside the range [{lo}, {hi}] {} a {} can take",
                    a.name,
                    a.lo,
                    a.hi,
                    a.count,
                    crate::control::Takeoff::unit(&a.name),
                    a.name
                )));
            }
        }
        Ok(Grid {
            axes: axes.to_vec(),
            index,
            base: self.parameter_values(),
        })
    }

    /// Point `k` of `grid` flown here with the BET model (to X only); raising `stop` ends its flight with an
    /// error.
    pub fn sweep_point(&self, grid: &Grid, k: usize, stop: &AtomicBool) -> SweepPoint {
        let params = grid.params(k);
        let flight = Flight {
            study: self,
            params: &params,
        };
        let value = fly_here(&flight, Fidelity::Bet, Ask::Objective, Some(stop));
        self.swept(params, value)
    }

    fn swept(&self, params: Vec<f64>, value: FlightValue) -> SweepPoint {
        SweepPoint {
            feasible: self.problem().is_feasible(&params),
            params,
            objective: value.map(|v| v.objective),
        }
    }

    /// H(X) over the grid of `axes` (the first axis varies slowest), the other parameters at their start values;
    /// the flights are one batch of `executor`'s, `on_point` is called as each one finishes; raising `stop`
    /// ends the flights still to fly with an error.
    pub fn sweep(
        &self,
        axes: &[Axis],
        executor: &dyn Executor,
        on_point: &mut dyn FnMut(),
        stop: &AtomicBool,
    ) -> Result<Vec<SweepPoint>> {
        let grid = self.sweep_grid(axes)?;
        let params: Vec<Vec<f64>> = (0..grid.len()).map(|k| grid.params(k)).collect();
        let flights = Flight::each(self, &params);
        let mut progress = |p: Progress| {
            if let Progress::Finished { .. } = p {
                on_point();
            }
        };
        let values = executor.fly(
            &flights,
            Fidelity::Bet,
            Ask::Objective,
            Some(stop),
            &mut progress,
        )?;
        Ok(params
            .into_iter()
            .zip(values)
            .map(|(params, value)| self.swept(params, value))
            .collect())
    }
}

/// The points of an `nx` × `ny` grid (the first axis slowest) in coarse-to-fine order, each with the stride of
/// the level that visits it: every 2^L-th point of both axes first, then the points halfway between, and so on
/// to every point, each once; so a picture drawn from the points so far covers the grid from the start (a
/// point standing for the stride × stride block it starts) and sharpens as it fills.
pub fn coarse_to_fine(nx: usize, ny: usize) -> Vec<(usize, usize)> {
    let mut stride = 1;
    while stride * 2 < nx.max(ny) {
        stride *= 2;
    }
    let mut order = Vec::with_capacity(nx * ny);
    let mut seen = vec![false; nx * ny];
    loop {
        for i in (0..nx).step_by(stride) {
            for j in (0..ny).step_by(stride) {
                let k = i * ny + j;
                if !seen[k] {
                    seen[k] = true;
                    order.push((k, stride));
                }
            }
        }
        if stride == 1 {
            return order;
        }
        stride /= 2;
    }
}

#[cfg(test)]
mod tests {
    use super::coarse_to_fine;

    #[test]
    fn coarse_to_fine_visits_every_point_once_coarse_first() {
        for (nx, ny) in [(1, 1), (2, 3), (25, 25), (7, 40)] {
            let order = coarse_to_fine(nx, ny);
            let mut sorted: Vec<usize> = order.iter().map(|&(k, _)| k).collect();
            sorted.sort_unstable();
            assert_eq!(sorted, (0..nx * ny).collect::<Vec<_>>());
        }
        // 25 × 25: the first 16 points are every 8th along both axes (0, 8, 16, 24), the corners among them;
        // each point's stride is the coarsest level it lies on (16 the first).
        let order = coarse_to_fine(25, 25);
        let first: Vec<(usize, usize)> =
            order[..16].iter().map(|(k, _)| (k / 25, k % 25)).collect();
        assert!(first.iter().all(|(i, j)| i % 8 == 0 && j % 8 == 0));
        assert!(first.contains(&(24, 24)));
        for &(k, stride) in &order {
            let (i, j) = (k / 25, k % 25);
            assert!(i.is_multiple_of(stride) && j.is_multiple_of(stride));
            let coarser = 2 * stride;
            assert!(stride == 16 || !(i.is_multiple_of(coarser) && j.is_multiple_of(coarser)));
        }
    }
}
