//! The Virtual Blade Model: a rotor as a disc zone whose cells each carry the time-averaged force of the blades
//! sweeping through them. A cell's air velocity gives the blade element's in-plane and through-disc velocities,
//! the same section tables as the BET model give lift and drag normal to and along the local relative wind, and
//! N_b / (2π r) of the element's force per unit span, times the disc area the cell stands for, goes into the
//! air, with the opposite sign on the rotor.

use super::disc::{Zone, dot};
use super::solver::Flow;
use crate::model::rotor::Section;

/// The blades of a rotor at one instant.
#[derive(Debug, Clone, Copy)]
pub struct Blades<'a> {
    pub section: Section<'a>,
    pub count: usize,
    /// Blade pitch [rad] (untwisted blades).
    pub collective: f64,
    /// Rotor speed [rad/s], positive about the zone's axis.
    pub omega: f64,
    /// Lift acts inboard of this radius only (the Wheatley tip-loss radius B R of the BET model) [m].
    pub lifting_radius: f64,
}

/// The loads of a blade zone on the rotor.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ZoneLoads {
    /// The rotor's aerodynamic force in the grid's axes [N].
    pub force: [f64; 3],
    /// Its component along the shaft [N].
    pub thrust: f64,
    /// Torque about the shaft, positive when it drives the rotor [N m].
    pub torque: f64,
    /// Mean velocity of the air through the disc, down the shaft, disc-area weighted [m/s].
    pub inflow: f64,
}

impl Zone {
    /// The blades' force on the air of each cell into `forces` (one per zone cell), from the flow as it is, and
    /// the loads on the rotor, which are their opposite.
    pub fn blade_forces(&self, flow: &Flow, blades: &Blades, forces: &mut [[f64; 3]]) -> ZoneLoads {
        let n = self.disc.axis;
        let mut loads = ZoneLoads::default();
        let mut area = 0.0;
        for ((cell, v), out) in self
            .cells
            .iter()
            .zip(self.velocities(flow))
            .zip(forces.iter_mut())
        {
            let r = cell.radius;
            let ut = blades.omega * r - dot(v, cell.tangential);
            let up = -dot(v, n);
            let lifting = r <= blades.lifting_radius;
            let e = blades.section.forces(blades.collective, ut, up, lifting);
            // N_b blades, each in the cell for its share dψ / 2π of a turn: force per unit area of disc.
            let share = blades.count as f64 * cell.area / (2.0 * std::f64::consts::PI * r);
            let on_rotor =
                [0, 1, 2].map(|c| share * (e.normal * n[c] - e.retarding * cell.tangential[c]));
            *out = on_rotor.map(|f| -f);
            for (total, f) in loads.force.iter_mut().zip(on_rotor) {
                *total += f;
            }
            loads.torque -= share * r * e.retarding;
            loads.inflow += up * cell.area;
            area += cell.area;
        }
        loads.thrust = dot(loads.force, n);
        loads.inflow /= area;
        loads
    }
}
