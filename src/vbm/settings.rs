//! The flow solver's grid and run settings for a rotor in a box (a study preset's `[flow]` table).

use crate::bounds::{Bound, Bounded};
use serde::Deserialize;

/// The grid of the flow solver, in rotor radii, and its run settings (preset `[flow]`, all optional).
///
/// The box is fine about the rotor (a band of equal cubic cells around the disc, the pod and the propeller) and
/// coarse far away: outside the band the cells grow by `stretch` from one to the next until they are a radius
/// over `coarse_cells_per_radius` across.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlowSettings {
    /// Cells across a rotor radius in the fine band.
    pub cells_per_radius: usize,
    /// Growth of the cells from one to the next outside the fine band (1: equal cells throughout the box).
    pub stretch: f64,
    /// The coarsest cells: a rotor radius over this many.
    pub coarse_cells_per_radius: f64,
    /// Extent of the box from the hub: ahead, behind, to each side, above, below (when the ground is further).
    pub ahead_radii: f64,
    pub behind_radii: f64,
    pub side_radii: f64,
    pub above_radii: f64,
    pub below_radii: f64,
    /// Extent of the fine band from the hub, the same ways (above: half a radius holds the disc's front tip at
    /// the rotor head's full 20° of tilt, with half the disc's thickness).
    pub fine_ahead_radii: f64,
    pub fine_behind_radii: f64,
    pub fine_side_radii: f64,
    pub fine_above_radii: f64,
    pub fine_below_radii: f64,
    /// Smagorinsky constant of the eddy viscosity.
    pub smagorinsky: f64,
    /// Courant number of the time step.
    pub courant: f64,
    /// For a flight: how long the flow runs with the aircraft at rest before the start (the pre-rotated rotor's
    /// wake) [s].
    pub spin_up_s: f64,
    /// For a flight: whether the airframe (the pod, the mast and the hub, which closes the blades' root
    /// cutout) is a solid in the flow, and whether the propeller blows its slipstream into it.
    pub fuselage: bool,
    pub propeller: bool,
}

impl Default for FlowSettings {
    fn default() -> Self {
        FlowSettings {
            cells_per_radius: 16,
            stretch: 1.2,
            coarse_cells_per_radius: 2.0,
            ahead_radii: 2.5,
            behind_radii: 5.5,
            side_radii: 2.5,
            above_radii: 2.5,
            below_radii: 5.5,
            fine_ahead_radii: 1.1,
            fine_behind_radii: 1.3,
            fine_side_radii: 1.1,
            fine_above_radii: 0.5,
            fine_below_radii: 0.9,
            smagorinsky: 0.17,
            courant: 1.0,
            spin_up_s: 3.0,
            fuselage: true,
            propeller: true,
        }
    }
}

impl FlowSettings {
    /// The same box refined as a whole to `cells_per_radius` in the fine band: every cell split alike (the growth
    /// rate's r-th root, r times the coarsest cells, for r the ratio of fine cells), the box, the band and the
    /// disc fixed in radii. A systematic refinement, as a grid study needs (and `scripts/grid_convergence.py`
    /// writes into its presets).
    pub fn refined(&self, cells_per_radius: usize) -> FlowSettings {
        let r = cells_per_radius as f64 / self.cells_per_radius as f64;
        FlowSettings {
            cells_per_radius,
            stretch: self.stretch.powf(1.0 / r),
            coarse_cells_per_radius: self.coarse_cells_per_radius * r,
            ..*self
        }
    }
}

impl Bounded for FlowSettings {
    fn bounds(&self) -> Vec<Bound> {
        let radii = |key: &str, v: f64| Bound::new(key, v, 1.0, 50.0, "rotor radii");
        let fine = |key: &str, v: f64| Bound::new(key, v, 0.1, 50.0, "rotor radii");
        vec![
            Bound::new(
                "cells_per_radius",
                self.cells_per_radius as f64,
                2.0,
                40.0,
                "cells",
            ),
            Bound::new("stretch", self.stretch, 1.0, 1.5, ""),
            Bound::new(
                "coarse_cells_per_radius",
                self.coarse_cells_per_radius,
                0.5,
                40.0,
                "cells",
            ),
            radii("ahead_radii", self.ahead_radii),
            radii("behind_radii", self.behind_radii),
            radii("side_radii", self.side_radii),
            radii("above_radii", self.above_radii),
            radii("below_radii", self.below_radii),
            fine("fine_ahead_radii", self.fine_ahead_radii),
            fine("fine_behind_radii", self.fine_behind_radii),
            fine("fine_side_radii", self.fine_side_radii),
            fine("fine_above_radii", self.fine_above_radii),
            fine("fine_below_radii", self.fine_below_radii),
            Bound::new("smagorinsky", self.smagorinsky, 0.0, 0.5, ""),
            Bound::new("courant", self.courant, 0.05, 1.5, ""),
            Bound::new("spin_up_s", self.spin_up_s, 0.0, 60.0, "s"),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::FlowSettings;
    use crate::vbm::rotor_box::Sizing;

    /// Refined by 2, the default box is the same box with every cell halved: the fine cells, the coarsest cells
    /// and the extents in each direction.
    #[test]
    fn the_refined_box_splits_every_cell_alike() {
        let radius = 4.3;
        let base = FlowSettings::default();
        let fine = base.refined(2 * base.cells_per_radius);
        let box_of = |s: &FlowSettings| {
            Sizing::new(s, radius)
                .and_then(|sizing| sizing.grid(-s.below_radii * radius, s.above_radii * radius))
                .unwrap()
        };
        let (a, b) = (box_of(&base), box_of(&fine));
        for d in 0..3 {
            let (la, lb) = (a.line(d), b.line(d));
            let largest = |w: &[f64]| w.iter().cloned().fold(0.0, f64::max);
            assert!((lb.smallest() / la.smallest() - 0.5).abs() < 1e-9);
            assert!((largest(lb.widths()) / largest(la.widths()) - 0.5).abs() < 0.05);
            assert!(
                (lb.length() / la.length() - 1.0).abs() < 0.02,
                "direction {d}"
            );
        }
        let back = fine.refined(base.cells_per_radius);
        assert!((back.stretch - base.stretch).abs() < 1e-12);
        assert!((back.coarse_cells_per_radius - base.coarse_cells_per_radius).abs() < 1e-12);
        assert_eq!(back.cells_per_radius, base.cells_per_radius);
    }
}
