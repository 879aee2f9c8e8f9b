//! The flow coupled to a flight: a box of air that travels along the runway with the aircraft, its floor the
//! ground (a no-slip wall moving back at the ground speed) and the rotor's virtual blades rising through it as
//! the aircraft climbs (the paper's dynamic mesh, turned around: the ground stays the floor and the disc moves).
//! The flight integrator asks for the rotor's loads at its own stage states on the flow as it is; after each of
//! its steps the flow is advanced to the new time under the blades' forces, with the frame's acceleration as a
//! uniform body force. The fuselage is a solid the flow goes round. The propeller, a few cells across, cannot
//! be resolved blade by blade: it is a disc zone that puts the propeller model's thrust and torque into the air,
//! so that its slipstream is there.

use super::blades::{Blades, ZoneLoads};
use super::boundary::{Boundaries, Boundary};
use super::disc::{Disc, Zone, cross, dot};
use super::fields::{PlaneField, speed_planes};
use super::grid::Grid;
use super::rotor_flow::FlowSettings;
use super::solid::Solid;
use super::solver::Flow;
use crate::model::Aircraft;
use crate::model::propeller::PropellerLoads;
use crate::model::rotor::{BetRotor, RotorCondition, RotorLoads};
use std::cell::Cell;

/// The flow around a flying aircraft's rotor.
pub struct CoupledFlow<'a> {
    pub flow: Flow,
    aircraft: &'a Aircraft,
    rotor: &'a BetRotor,
    density: f64,
    zone: Zone,
    /// The propeller's zone and its forces on the air, when its slipstream is in the flow.
    propeller: Option<Zone>,
    propeller_forces: Vec<[f64; 3]>,
    fuselage: bool,
    /// Velocity of the box along the runway [m/s].
    frame_speed: f64,
    courant: f64,
    forces: Vec<[f64; 3]>,
    /// The flap harmonics of the last load evaluation, where the next one starts.
    flap: Cell<[f64; 2]>,
}

impl<'a> CoupledFlow<'a> {
    /// The box for an aircraft starting at rest with its rotor hub `height` above the ground, tall enough for
    /// the hub to climb `climb` metres.
    pub fn new(
        aircraft: &'a Aircraft,
        height: f64,
        climb: f64,
        settings: &FlowSettings,
    ) -> Result<CoupledFlow<'a>, String> {
        let (rotor, air) = (&aircraft.rotor, &aircraft.air);
        let radius = rotor.spec.radius_m;
        let h = radius / settings.cells_per_radius.max(2) as f64;
        let cells = |m: f64| (m / h).round().max(2.0) as usize;
        let behind = cells(settings.behind_radii * radius);
        let side = cells(settings.side_radii * radius);
        let grid = Grid {
            n: [
                behind + cells(settings.ahead_radii * radius),
                2 * side,
                cells(height + climb + settings.above_radii * radius),
            ],
            h,
            origin: [-(behind as f64) * h, -(side as f64) * h, 0.0],
        };
        let still = Boundary::Wall([0.0; 3]);
        let boundaries = Boundaries([
            [Boundary::Outflow, Boundary::Outflow],
            [Boundary::Outflow, Boundary::Outflow],
            [still, Boundary::Outflow],
        ]);
        let mut flow = Flow::new(grid, boundaries, air.viscosity / air.density)?;
        flow.smagorinsky = Some(settings.smagorinsky);
        let zone = Self::zone(&grid, rotor, height, 0.0)?;
        let propeller = settings
            .propeller
            .then(|| Self::propeller_zone(&grid, aircraft, height))
            .transpose()?;
        Ok(CoupledFlow {
            forces: vec![[0.0; 3]; zone.cells.len()],
            propeller_forces: Vec::new(),
            fuselage: settings.fuselage,
            flow,
            aircraft,
            rotor,
            density: air.density,
            zone,
            propeller,
            frame_speed: 0.0,
            courant: settings.courant,
            flap: Cell::new([0.0; 2]),
        })
    }

    fn zone(grid: &Grid, rotor: &BetRotor, height: f64, shaft_tilt: f64) -> Result<Zone, String> {
        let (s, c) = shaft_tilt.sin_cos();
        Zone::new(
            grid,
            Disc {
                hub: [0.0, 0.0, height],
                axis: [-s, 0.0, c],
                radius: rotor.spec.radius_m,
                root: rotor.spec.root_cutout_m,
                thickness: 2.0 * grid.h,
            },
        )
    }

    /// The propeller's disc, its thrust forward, with the rotor hub `height` above the ground.
    fn propeller_zone(grid: &Grid, aircraft: &Aircraft, height: f64) -> Result<Zone, String> {
        let spec = &aircraft.propeller.spec;
        let [ahead, up] = spec.centre_from_hub_m;
        Zone::new(
            grid,
            Disc {
                hub: [ahead, 0.0, height + up],
                axis: [1.0, 0.0, 0.0],
                radius: 0.5 * spec.diameter_m,
                root: 0.0,
                thickness: 2.0 * grid.h,
            },
        )
        .map_err(|e| format!("the propeller: {e}"))
    }

    /// The fuselage with the rotor hub `height` above the ground, climbing at `climb_rate` (the box follows the
    /// aircraft along the runway, not up).
    fn fuselage(grid: &Grid, aircraft: &Aircraft, height: f64, climb_rate: f64) -> Solid {
        let body = &aircraft.airframe.fuselage;
        let [ahead, up] = body.centre_from_hub_m;
        Solid::ellipsoid(
            grid,
            [ahead, 0.0, height + up],
            [body.length_m, body.width_m, body.height_m].map(|l| 0.5 * l),
            [0.0, 0.0, climb_rate],
        )
    }

    /// The force on the air of each cell of the propeller's zone: the thrust spread evenly over the disc and
    /// the torque as a swirl, both opposite to what the air does to the propeller.
    fn spread_propeller_loads(&mut self, zone: &Zone, loads: &PropellerLoads) {
        self.propeller_forces.resize(zone.cells.len(), [0.0; 3]);
        let area: f64 = zone.cells.iter().map(|c| c.area).sum();
        let moment: f64 = zone.cells.iter().map(|c| c.area * c.radius).sum();
        let torque =
            loads.shaft_power / (self.aircraft.propeller.spec.rpm * std::f64::consts::PI / 30.0);
        for (cell, f) in zone.cells.iter().zip(&mut self.propeller_forces) {
            let push = -loads.thrust * cell.area / area;
            let swirl = torque * cell.area / moment;
            *f = [0, 1, 2].map(|c| push * zone.disc.axis[c] + swirl * cell.tangential[c]);
        }
    }

    /// The blades at `condition` (its velocity over the ground, its rotor speed and collective), the disc where
    /// the last advance put it.
    fn blades(&self, condition: &RotorCondition) -> Blades<'a> {
        let spec = &self.rotor.spec;
        let (s, c) = condition.shaft_tilt.sin_cos();
        Blades {
            section: self.rotor.section(),
            count: spec.blades,
            collective: condition.collective,
            omega: condition.omega,
            lifting_radius: spec.tip_loss_factor * spec.radius_m,
            teetering_forward: Some([c, 0.0, s]),
            hub_velocity: [
                condition.velocity[0] - self.frame_speed,
                0.0,
                condition.velocity[1],
            ],
        }
    }

    /// Runs the flow for `seconds` before the flight's start with the aircraft held at `condition` (at rest,
    /// the propeller at `propeller`), so that the flight starts in the developed flow rather than in still air.
    pub fn spin_up(
        &mut self,
        seconds: f64,
        condition: &RotorCondition,
        propeller: &PropellerLoads,
    ) -> Result<(), String> {
        self.flow.time = -seconds;
        self.advance(0.0, condition, 0.0, propeller)
    }

    /// Where the hub is in the box [m].
    pub fn hub(&self) -> [f64; 3] {
        self.zone.disc.hub
    }

    /// The speed on the planes through the hub.
    pub fn planes(&self) -> [PlaneField; 2] {
        speed_planes(&self.flow, self.zone.disc.hub)
    }

    /// The rotor's loads at `condition` on the flow as it is (the flight integrator's stages).
    pub fn loads(&self, condition: &RotorCondition) -> RotorLoads {
        let blades = self.blades(condition);
        let l = self.zone.blade_loads(&self.flow, &blades, self.flap.get());
        self.flap.set(l.flap);
        self.rotor_loads(&l, &blades)
    }

    /// Advances the flow to time `t` with the aircraft at `condition`, accelerating along the runway at
    /// `acceleration` [m/s²], its propeller at `propeller`: the discs and the fuselage move to the hub's height
    /// (the rotor's to its tilt), the box to the aircraft's speed.
    pub fn advance(
        &mut self,
        t: f64,
        condition: &RotorCondition,
        acceleration: f64,
        propeller: &PropellerLoads,
    ) -> Result<(), String> {
        let height = condition.height;
        if height + self.rotor.spec.radius_m > self.flow.grid.extent()[2] {
            return Err(format!(
                "the rotor climbed out of the flow's box (hub {height:.1} m above the ground)"
            ));
        }
        let grid = self.flow.grid;
        self.zone = Self::zone(&grid, self.rotor, height, condition.shaft_tilt)?;
        self.forces.resize(self.zone.cells.len(), [0.0; 3]);
        if self.propeller.is_some() {
            let zone = Self::propeller_zone(&grid, self.aircraft, height)?;
            self.spread_propeller_loads(&zone, propeller);
            self.propeller = Some(zone);
        }
        if self.fuselage {
            let climb_rate = condition.velocity[1];
            self.flow.solid = Some(Self::fuselage(&grid, self.aircraft, height, climb_rate));
        }
        self.frame_speed = condition.velocity[0];
        let wind = [-self.frame_speed, 0.0, 0.0];
        self.flow.boundaries.0[0][1] = if self.frame_speed > 0.5 {
            Boundary::Inflow(wind)
        } else {
            Boundary::Outflow
        };
        self.flow.boundaries.0[2][0] = Boundary::Wall(wind);
        let blades = self.blades(condition);
        let loads = self
            .zone
            .blade_forces(&self.flow, &blades, self.flap.get(), &mut self.forces);
        self.flap.set(loads.flap);
        while self.flow.time < t - 1e-9 {
            self.flow.clear_force();
            // The box accelerates with the aircraft: in its frame the air feels -a.
            self.flow.force[0].data.fill(-acceleration);
            self.zone.apply(&mut self.flow, self.density, &self.forces);
            if let Some(zone) = &self.propeller {
                zone.apply(&mut self.flow, self.density, &self.propeller_forces);
            }
            let dt = self.flow.stable_step(self.courant).min(t - self.flow.time);
            self.flow.step(dt)?;
        }
        Ok(())
    }

    fn rotor_loads(&self, l: &ZoneLoads, blades: &Blades) -> RotorLoads {
        let n = self.zone.disc.axis;
        let forward = blades.teetering_forward.unwrap_or([1.0, 0.0, 0.0]);
        let free_inflow = dot(blades.hub_velocity, n) + dot([self.frame_speed, 0.0, 0.0], n);
        RotorLoads {
            thrust: l.thrust,
            h_force: -dot(l.force, forward),
            side_force: dot(l.force, cross(n, forward)),
            torque: l.torque,
            flap_a1: l.flap[0],
            flap_b1: l.flap[1],
            induced_velocity: l.inflow - free_inflow,
            force: [l.force[0], l.force[2]],
            flap_residual: 0.0,
        }
    }
}
