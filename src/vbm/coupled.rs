//! The flow coupled to a flight: a box of air that travels with the aircraft's hub, along the runway and up as it
//! climbs (the paper's dynamic mesh, turned around: the box follows the aircraft and the ground moves through
//! it). The hub stays at the box's origin, where the grid is fine; the ground is an immersed solid under the
//! hub at its height, moving back at the ground speed and down at the climb rate, until it leaves the box's
//! floor. The flight integrator asks for the rotor's loads at its own stage states on the flow as it is; after
//! each of its steps the flow is advanced to the new time under the blades' forces, with the frame's
//! acceleration as a uniform body force. The airframe (pod, mast and the hub, which closes the blades' root
//! cutout) is a solid the flow goes round. The propeller, a few cells across, cannot be resolved blade by
//! blade: it is a disc zone that puts the propeller model's thrust and torque into the air, so that its
//! slipstream is there.

use super::blades::Blades;
use super::rotor_box::{
    GridReport, Sizing, disc_forward, disc_thickness, rotor_blades, rotor_loads, rotor_zone,
    stable_step,
};
use super::settings::FlowSettings;
use crate::flow::{Boundaries, Boundary, Flow, Grid, Solid};
use crate::flow::{Disc, Zone, cross, dot};
use crate::flow::{Plane, PlaneField, speed_planes};
use crate::model::Aircraft;
use crate::model::aero::{Aerodynamics, StepEnd};
use crate::model::propeller::PropellerLoads;
use crate::model::rotor::{BetRotor, RotorCondition, RotorLoads};
use crate::model::wind::Wind;
use std::cell::Cell;
use std::sync::Arc;

/// The flow around a flying aircraft's rotor.
pub struct CoupledFlow<'a> {
    flow: Flow,
    aircraft: &'a Aircraft,
    rotor: &'a BetRotor,
    density: f64,
    zone: Zone,
    /// The propeller's zone and its forces on the air, when its slipstream is in the flow.
    propeller: Option<Zone>,
    propeller_forces: Vec<[f64; 3]>,
    /// The airframe as a solid, when it is in the flow (at rest in the box).
    airframe: Option<Solid>,
    /// Velocity of the box along the runway and up [m/s], and the time it was last set [s].
    frame_speed: f64,
    frame_climb: f64,
    frame_time: f64,
    /// The hub's height above the ground at the last advance [m].
    height: f64,
    /// The wind over the runway, and the air's velocity over the ground at the hub at the last advance [m/s].
    wind: Arc<Wind>,
    hub_wind: [f64; 2],
    courant: f64,
    forces: Vec<[f64; 3]>,
    /// The flap harmonics of the last load evaluation, where the next one starts.
    flap: Cell<[f64; 2]>,
}

impl<'a> CoupledFlow<'a> {
    /// The box for an aircraft starting at rest with its rotor hub `height` above the ground.
    pub fn new(
        aircraft: &'a Aircraft,
        height: f64,
        settings: &FlowSettings,
        wind: Arc<Wind>,
    ) -> Result<CoupledFlow<'a>, String> {
        let (rotor, air) = (&aircraft.rotor, &aircraft.air);
        let grid = Self::grid(aircraft, settings)?;
        let open = Boundary::Outflow([0.0; 3]);
        let boundaries = Boundaries([[open, open], [open, open], [open, open]]);
        let mut flow = Flow::new(grid.clone(), boundaries, air.viscosity / air.density)?;
        flow.set_smagorinsky(Some(settings.smagorinsky));
        let zone = rotor_zone(&grid, rotor, [0.0; 3], 0.0, -height)?;
        let propeller = settings
            .propeller
            .then(|| Self::propeller_zone(&grid, aircraft, -height))
            .transpose()?;
        let airframe = settings
            .fuselage
            .then(|| Self::airframe(&grid, aircraft, &zone));
        let mut coupled = CoupledFlow {
            forces: vec![[0.0; 3]; zone.cells.len()],
            propeller_forces: Vec::new(),
            airframe,
            flow,
            aircraft,
            rotor,
            density: air.density,
            zone,
            propeller,
            frame_speed: 0.0,
            frame_climb: 0.0,
            frame_time: 0.0,
            height,
            wind,
            hub_wind: [0.0; 2],
            courant: settings.courant,
            flap: Cell::new([0.0; 2]),
        };
        coupled.place_ground();
        Ok(coupled)
    }

    /// The box about the hub.
    pub fn grid(aircraft: &Aircraft, settings: &FlowSettings) -> Result<Grid, String> {
        let radius = aircraft.rotor.spec.radius_m;
        Sizing::new(settings, radius)?.grid(
            -settings.below_radii * radius,
            settings.above_radii * radius,
        )
    }

    /// The propeller's disc, its thrust forward, where it sits from the hub, its cells above `floor` [m].
    fn propeller_zone(grid: &Grid, aircraft: &Aircraft, floor: f64) -> Result<Zone, String> {
        let spec = &aircraft.propeller.spec;
        let [ahead, up] = spec.centre_from_hub_m;
        let centre = [ahead, 0.0, up];
        Zone::above(
            grid,
            Disc {
                hub: centre,
                axis: [1.0, 0.0, 0.0],
                radius: 0.5 * spec.diameter_m,
                root: 0.0,
                // As thick as the rotor's zone: thinner, its larger forces per cell would set the time step.
                thickness: disc_thickness(grid, centre, aircraft.rotor.spec.radius_m),
            },
            floor,
        )
        .map_err(|e| format!("the propeller: {e}"))
    }

    /// The airframe from the hub down: the pod, the mast from the hub to the pod's top, and the hub itself, a
    /// flat body that fills the blades' root cutout across the rotor zone's thickness (without it the disc's
    /// pressure drives a jet up through the unloaded middle of the disc).
    fn airframe(grid: &Grid, aircraft: &Aircraft, zone: &Zone) -> Solid {
        let body = &aircraft.airframe.fuselage;
        let [ahead, up] = body.centre_from_hub_m;
        let pod_top = up + 0.5 * body.height_m;
        let root = aircraft.rotor.spec.root_cutout_m;
        let mast = 0.1 * body.width_m.min(body.length_m);
        Solid::ellipsoids(
            grid,
            &[
                (
                    [ahead, 0.0, up],
                    [body.length_m, body.width_m, body.height_m].map(|l| 0.5 * l),
                ),
                ([0.0, 0.0, 0.5 * pod_top], [mast, mast, 0.5 * pod_top.abs()]),
                ([0.0; 3], [root, root, 0.5 * zone.disc.thickness]),
            ],
            [0.0; 3],
        )
    }

    /// The solids in the flow: the airframe, and the ground at the hub's height below, moving back at the
    /// ground speed and down at the climb rate, while it is above the box's floor.
    fn place_ground(&mut self) {
        let grid = self.flow.grid();
        let floor = grid.origin()[2];
        let mut solids: Vec<Solid> = self.airframe.iter().cloned().collect();
        if -self.height > floor {
            solids.push(Solid::below(
                grid,
                -self.height,
                [-self.frame_speed, 0.0, -self.frame_climb],
            ));
        }
        self.flow.set_solids(solids);
    }

    /// The force on the air of each cell of the propeller's zone: the thrust spread evenly over the disc and
    /// the torque as a swirl, both opposite to what the air does to the propeller.
    fn spread_propeller_loads(&mut self, loads: &PropellerLoads) {
        let Some(zone) = &self.propeller else {
            return;
        };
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

    /// The blades at `condition` (its velocity through the air, its rotor speed and collective), the disc where
    /// the last advance put it: they move through the box at their velocity over the ground less the box's.
    fn blades(&self, condition: &RotorCondition) -> Blades<'a> {
        let [wx, wz] = self.hub_wind;
        rotor_blades(
            self.rotor,
            condition.omega,
            condition.collective,
            disc_forward(condition.shaft_tilt),
            [
                condition.velocity[0] + wx - self.frame_speed,
                0.0,
                condition.velocity[1] + wz - self.frame_climb,
            ],
        )
    }

    /// Runs the flow for `seconds` before the flight's start with the aircraft held at `condition` (at rest,
    /// the propeller at `propeller`), so that the flight starts in the developed flow rather than in still air.
    pub fn spin_up(
        &mut self,
        seconds: f64,
        condition: &RotorCondition,
        propeller: &PropellerLoads,
    ) -> Result<(), String> {
        self.flow.set_time(-seconds);
        self.frame_time = -seconds;
        let hub_wind = self.wind.at(0.0, condition.height);
        self.advance(0.0, condition, hub_wind, 0.0, propeller)
    }

    /// How finely the box resolves the rotor.
    pub fn grid_report(&self) -> GridReport {
        GridReport::new(
            self.flow.grid(),
            self.rotor.spec.radius_m,
            self.zone.disc.hub,
        )
    }

    /// The flow as it is.
    pub fn flow(&self) -> &Flow {
        &self.flow
    }

    /// The speed on the planes through the hub, with the aircraft drawn on them.
    pub fn planes(&self) -> [PlaneField; 2] {
        let mut planes = speed_planes(&self.flow, self.zone.disc.hub);
        for p in &mut planes {
            p.outline = outline(self.aircraft, self.zone.disc.axis, self.height, p);
            if p.plane == Plane::Symmetry {
                p.ground_row = Some(p.cells_at([0.0, -self.height])[1]);
            }
        }
        planes
    }

    /// The rotor's loads at `condition` on the flow as it is (the flight integrator's stages).
    pub fn loads(&self, condition: &RotorCondition) -> RotorLoads {
        let blades = self.blades(condition);
        let l = blades.loads(&self.zone, &self.flow, self.flap.get());
        self.flap.set(l.flap);
        let n = self.zone.disc.axis;
        let forward = disc_forward(condition.shaft_tilt);
        // The air's velocity through the disc from the hub's own motion relative to the air at the hub.
        let [wx, wz] = self.hub_wind;
        let free_inflow = dot(blades.hub_velocity, n)
            + dot([self.frame_speed - wx, 0.0, self.frame_climb - wz], n);
        rotor_loads(&l, forward, cross(n, forward), free_inflow)
    }

    /// Advances the flow to time `t` with the aircraft at `condition` (its velocity through the air, the air at
    /// `hub_wind` over the ground), accelerating along the runway at `acceleration` [m/s²], its propeller at
    /// `propeller`: the rotor's disc turns to its tilt, the box takes the aircraft's velocity over the ground
    /// (its change since the last advance is the frame's acceleration up), the ground moves to the hub's height
    /// below, and the air enters at the wind's profile.
    pub fn advance(
        &mut self,
        t: f64,
        condition: &RotorCondition,
        hub_wind: [f64; 2],
        acceleration: f64,
        propeller: &PropellerLoads,
    ) -> Result<(), String> {
        let height = condition.height;
        let grid = self.flow.grid();
        self.zone = rotor_zone(grid, self.rotor, [0.0; 3], condition.shaft_tilt, -height)?;
        self.forces.resize(self.zone.cells.len(), [0.0; 3]);
        if self.propeller.is_some() {
            self.propeller = Some(Self::propeller_zone(grid, self.aircraft, -height)?);
        }
        self.spread_propeller_loads(propeller);
        self.hub_wind = hub_wind;
        let climb = condition.velocity[1] + hub_wind[1];
        let climb_acceleration = if t > self.frame_time + 1e-12 {
            (climb - self.frame_climb) / (t - self.frame_time)
        } else {
            0.0
        };
        self.frame_speed = condition.velocity[0] + hub_wind[0];
        self.frame_climb = climb;
        self.frame_time = t;
        self.height = height;
        self.place_ground();
        // The air enters at its velocity relative to the box: the wind less the box's speed.
        let inflow = [hub_wind[0] - self.frame_speed, 0.0, 0.0];
        // The open faces draw in the air round the box, which moves relative to it with the wind less the box's
        // speed and climb.
        let open = Boundary::Outflow([inflow[0], 0.0, hub_wind[1] - climb]);
        let front = if inflow[0] < -0.5 {
            Boundary::Inflow(inflow)
        } else {
            open
        };
        self.flow.set_boundary(0, 1, front);
        for (d, side) in [(0, 0), (1, 0), (1, 1), (2, 0), (2, 1)] {
            self.flow.set_boundary(d, side, open);
        }
        if self.wind.headwind_mps != 0.0 {
            // The steady wind's profile over the ground, relative to the hub's.
            let wind = &self.wind;
            self.flow.set_inflow_shear(|z| {
                wind.headwind_at(height) - wind.headwind_at((height + z).max(0.0))
            });
        }
        let blades = self.blades(condition);
        let loads = blades.forces(&self.zone, &self.flow, self.flap.get(), &mut self.forces);
        self.flap.set(loads.flap);
        while self.flow.time() < t - 1e-9 {
            self.flow.clear_force();
            // The box accelerates with the aircraft: in its frame the air feels the opposite.
            self.flow.set_uniform_force(0, -acceleration);
            self.flow.set_uniform_force(2, -climb_acceleration);
            self.zone.apply(&mut self.flow, self.density, &self.forces);
            if let Some(zone) = &self.propeller {
                zone.apply(&mut self.flow, self.density, &self.propeller_forces);
            }
            let dt = stable_step(&self.flow, self.courant, self.aircraft.air.speed_of_sound)?
                .min(t - self.flow.time());
            self.flow.step(dt)?;
        }
        Ok(())
    }
}

/// The rotor's loads come from the flow around it; the flow is advanced after each step of the flight.
impl Aerodynamics for CoupledFlow<'_> {
    fn loads(&self, condition: &RotorCondition, _inflow: f64) -> RotorLoads {
        CoupledFlow::loads(self, condition)
    }

    /// The induced velocity is the flow's own: the integrator's inflow state rests.
    fn inflow_rate(&self, _: &RotorCondition, _: f64, _: &RotorLoads) -> f64 {
        0.0
    }

    fn initial_inflow(&self, _: &RotorCondition) -> f64 {
        0.0
    }

    fn after_step(&mut self, end: &dyn Fn() -> StepEnd) -> Result<(), String> {
        let end = end();
        self.advance(
            end.t,
            &end.condition,
            end.wind,
            end.acceleration,
            &end.propeller,
        )
        .map_err(|e| format!("the flow solver: {e}"))
    }
}

/// The aircraft on a plane through its hub, the shaft along `axis`: on the symmetry plane the rotor disc (edge
/// on, at its tilt), the mast, the pod, the propeller's disc and the ground; on the horizontal plane the disc
/// seen from above, the pod and the propeller. In the plane's cells.
fn outline(
    aircraft: &Aircraft,
    axis: [f64; 3],
    height: f64,
    plane: &PlaneField,
) -> Vec<Vec<[f64; 2]>> {
    let radius = aircraft.rotor.spec.radius_m;
    let body = &aircraft.airframe.fuselage;
    let [pod_ahead, pod_up] = body.centre_from_hub_m;
    let prop = &aircraft.propeller.spec;
    let [prop_ahead, prop_up] = prop.centre_from_hub_m;
    let half_prop = 0.5 * prop.diameter_m;
    // The disc's direction forward in its plane: the shaft turned a quarter forward.
    let forward = [axis[2], -axis[0]];
    let ellipse = |centre: [f64; 2], half: [f64; 2]| -> Vec<[f64; 2]> {
        (0..=48)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 48.0;
                [centre[0] + half[0] * a.cos(), centre[1] + half[1] * a.sin()]
            })
            .collect()
    };
    let shapes: Vec<Vec<[f64; 2]>> = match plane.plane {
        Plane::Symmetry => {
            let pod = [pod_ahead, pod_up];
            let half = [0.5 * body.length_m, 0.5 * body.height_m];
            // Seen from the side the ground is the hub's height below the hub (under the picture once it has
            // left the box).
            let ground = -height;
            let (left, right) = (
                -plane.through[0] * plane.cell_m,
                (plane.width as f64 - plane.through[0]) * plane.cell_m,
            );
            vec![
                vec![
                    [-radius * forward[0], -radius * forward[1]],
                    [radius * forward[0], radius * forward[1]],
                ],
                vec![[0.0, 0.0], [0.0, pod_up + half[1]]],
                ellipse(pod, half),
                vec![
                    [prop_ahead, prop_up - half_prop],
                    [prop_ahead, prop_up + half_prop],
                ],
                vec![[left, ground], [right, ground]],
            ]
        }
        Plane::Horizontal => vec![
            ellipse([0.0, 0.0], [radius * forward[0].abs(), radius]),
            ellipse([pod_ahead, 0.0], [0.5 * body.length_m, 0.5 * body.width_m]),
            vec![[prop_ahead, -half_prop], [prop_ahead, half_prop]],
        ],
    };
    shapes
        .into_iter()
        .map(|line| line.into_iter().map(|p| plane.cells_at(p)).collect())
        .collect()
}
