//! A rotor in a box of air, the part the held rotor and the flying aircraft share: the grid sized in rotor radii
//! from the settings, the rotor's zone of virtual blades on its shaft plane, its blades at one instant, and the
//! zone's loads in the rotor model's terms.

use super::blades::{Blades, ZoneLoads};
use super::settings::FlowSettings;
use crate::flow::Grid;
use crate::flow::{Disc, Zone, dot};
use crate::model::rotor::{BetRotor, RotorLoads};

/// The cell size and the horizontal extent of a box around a hub at x = y = 0.
#[derive(Debug, Clone, Copy)]
pub struct Sizing {
    /// Cell size [m].
    pub h: f64,
    behind: usize,
    ahead: usize,
    side: usize,
}

impl Sizing {
    pub fn new(settings: &FlowSettings, radius: f64) -> Sizing {
        let h = radius / settings.cells_per_radius.max(2) as f64;
        let cells = |radii: f64| whole_cells(radii * radius, h);
        Sizing {
            h,
            behind: cells(settings.behind_radii),
            ahead: cells(settings.ahead_radii),
            side: cells(settings.side_radii),
        }
    }

    /// The cells that cover `metres`, at least two.
    pub fn cells(&self, metres: f64) -> usize {
        whole_cells(metres, self.h)
    }

    /// The box with `nz` cells in height, its floor at `floor` [m].
    pub fn grid(&self, nz: usize, floor: f64) -> Grid {
        let h = self.h;
        Grid::uniform(
            [self.behind + self.ahead, 2 * self.side, nz],
            h,
            [-(self.behind as f64) * h, -(self.side as f64) * h, floor],
        )
    }
}

/// How finely a box resolves its rotor, as a flow run reports it (its `flow_grid`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridReport {
    pub cells: usize,
    pub disc_cells_per_radius: f64,
    /// Cells across the disc's thickness, over which its forces are spread.
    pub disc_cells_across: f64,
    pub smallest_cell_m: f64,
}

impl GridReport {
    /// The report for a disc of `radius` about `hub` in `grid`, measured by the cell at the hub.
    pub fn new(grid: &Grid, radius: f64, hub: [f64; 3]) -> GridReport {
        let [i, j, k] = grid.cell_of(hub);
        let [dx, dy, _] = grid.sizes(i, j, k);
        GridReport {
            cells: grid.cells(),
            disc_cells_per_radius: radius / dx.max(dy),
            disc_cells_across: DISC_CELLS_ACROSS,
            smallest_cell_m: grid.smallest_cell(),
        }
    }
}

/// The thickness of a disc zone about `hub`: `DISC_CELLS_ACROSS` of the height of the cell there [m].
pub fn disc_thickness(grid: &Grid, hub: [f64; 3]) -> f64 {
    let [i, j, k] = grid.cell_of(hub);
    DISC_CELLS_ACROSS * grid.sizes(i, j, k)[2]
}

/// The virtual blades' zones are this many cells thick.
pub const DISC_CELLS_ACROSS: f64 = 2.0;

fn whole_cells(metres: f64, h: f64) -> usize {
    (metres / h).round().max(2.0) as usize
}

/// The zone of the rotor's virtual blades: its disc about `hub`, the shaft tilted back by `shaft_tilt` [rad],
/// `DISC_CELLS_ACROSS` cells thick.
pub fn rotor_zone(
    grid: &Grid,
    rotor: &BetRotor,
    hub: [f64; 3],
    shaft_tilt: f64,
) -> Result<Zone, String> {
    let (s, c) = shaft_tilt.sin_cos();
    Zone::new(
        grid,
        Disc {
            hub,
            axis: [-s, 0.0, c],
            radius: rotor.spec.radius_m,
            root: rotor.spec.root_cutout_m,
            thickness: disc_thickness(grid, hub),
        },
    )
}

/// The disc's forward direction in its plane for a shaft tilted back by `shaft_tilt` [rad].
pub fn disc_forward(shaft_tilt: f64) -> [f64; 3] {
    let (s, c) = shaft_tilt.sin_cos();
    [c, 0.0, s]
}

/// The rotor's teetering blades at `omega` [rad/s] and `collective` [rad], the azimuth counted from `forward`,
/// the hub moving at `hub_velocity` through the grid [m/s].
pub fn rotor_blades<'a>(
    rotor: &'a BetRotor,
    omega: f64,
    collective: f64,
    forward: [f64; 3],
    hub_velocity: [f64; 3],
) -> Blades<'a> {
    let spec = &rotor.spec;
    Blades {
        section: rotor.section(),
        count: spec.blades,
        collective,
        omega,
        lifting_radius: spec.tip_loss_factor * spec.radius_m,
        teetering_forward: Some(forward),
        hub_velocity,
    }
}

/// A zone's loads as the rotor model gives them: the H-force back along `forward`, the side force along
/// `left`, and the induced velocity as the zone's mean inflow less the `free_inflow` the hub's own motion
/// makes [m/s].
pub fn rotor_loads(
    l: &ZoneLoads,
    forward: [f64; 3],
    left: [f64; 3],
    free_inflow: f64,
) -> RotorLoads {
    RotorLoads {
        thrust: l.thrust,
        h_force: -dot(l.force, forward),
        side_force: dot(l.force, left),
        torque: l.torque,
        flap_a1: l.flap[0],
        flap_b1: l.flap[1],
        induced_velocity: l.inflow - free_inflow,
        force: [l.force[0], l.force[2]],
    }
}
