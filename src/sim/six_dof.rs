//! The 6-DOF equations of motion: the airframe a rigid body about its centre of gravity, moved by gravity, the
//! rotor's hub force and the teeter stop's moment, the propeller's thrust, torque and gyroscopic moment along
//! its thrust line, the pod's aerodynamics, the tail's surfaces and the gear's contacts, with the pilot model
//! flying the procedure's φ_R(t) and θ₀(t). Each subsystem is its own file in `model` (and the pilot in
//! `control`); this file puts their forces where they act and sums them.
//!
//! Translation is written for the centre of gravity's velocity in the runway frame (so that under a locked
//! attitude it is the 3-DOF model's equation), rotation for the body rates with Euler's equations, and the
//! position kept is the reference point's, the main wheels' contact point, whose height is H.

use super::state::{
    self, ATTITUDE, INFLOW, OMEGA, PILOT_DELAY, PILOT_INTEGRAL, RATES, STICK, TEETER, VX, VY, VZ,
    X, Y, Z,
};
use super::{BodySample, ContactState, Sample, Simulator, State};
use crate::control::pilot::{self, Cues, PilotSpec};
use crate::control::{Form, TrainerSpec};
use crate::model::Aircraft;
use crate::model::aero::{Aerodynamics, StepEnd, Teeter};
use crate::model::gear::{Contact, ContactMotion, WheelsSpec, heading};
use crate::model::head::{self, HeadSpec};
use crate::model::rigid_body::{BodySpec, Inertia};
use crate::model::rotor::RotorCondition;
use crate::model::rotor::teeter::TeeterCondition;
use crate::model::tail::{Surface, Wash};
use crate::model::vector::{AXES, Attitude, Vec3, add, cross, dot, lift, scale, sub};
use crate::real::Real;
use std::f64::consts::PI;

/// The aircraft prepared for the 6-DOF flight: its points from the reference point (body frame), its inertia,
/// its gear, tail and head, and the pilot.
#[derive(Debug, Clone)]
pub struct SixDof {
    pub inertia: Inertia,
    /// The centre of gravity, the hub, the propeller and the pod's centre from the reference point [m].
    pub cg: [f64; 3],
    pub hub: [f64; 3],
    pub propeller: [f64; 3],
    pub pod: [f64; 3],
    pub contacts: [Contact; 4],
    pub wheels: WheelsSpec,
    pub surfaces: Vec<Surface>,
    pub head: HeadSpec,
    pub body: BodySpec,
    pub pilot: PilotSpec,
    /// How a flight from the cockpit is flown: what the pilot model flies with the student, the engine's
    /// failure.
    pub trainer: TrainerSpec,
    pub teeter_stop: f64,
    /// The attitude held level and the lateral motion held at zero: 6 DOF under 3 DOF's constraint (the
    /// 3-DOF limit check).
    pub locked: bool,
}

impl SixDof {
    /// The aircraft's 6-DOF model flown by `pilot`; an error names what the aircraft preset lacks.
    pub fn new(aircraft: &Aircraft, pilot: PilotSpec) -> Result<SixDof, String> {
        let missing = |table: &str| {
            format!(
                "the aircraft has no `{table}` table, which the 6-DOF model needs (fly it with `--dynamics \
                 3dof`, or add the table: the presets in presets/aircraft show every key)"
            )
        };
        let body = aircraft.body.ok_or_else(|| missing("[body]"))?;
        let head = aircraft.head.ok_or_else(|| missing("[head]"))?;
        let tail = aircraft.tail.as_ref().ok_or_else(|| missing("[tail]"))?;
        let wheels = aircraft
            .gear
            .wheels
            .ok_or_else(|| missing("[gear.wheels]"))?;
        let hub_height = aircraft.rotor.spec.hub_height_m;
        let contacts = aircraft
            .gear
            .contacts(&wheels, body.cg_from_hub_m, hub_height)?;
        let inertia = Inertia::new(&body).ok_or(
            "[body]: the moments of inertia are not those of a body (each must be at most the sum of the other \
             two, and ixx izz > ixz²)",
        )?;
        // The reference point: the main wheels' contact midpoint, below the hub by its height.
        let reference = [wheels.main_from_hub_m[0], 0.0, -hub_height];
        let from_hub = |x: f64, y: f64, z: f64| [x - reference[0], y, z - reference[2]];
        let [cg_x, cg_z] = body.cg_from_hub_m;
        let [prop_x, prop_z] = aircraft.propeller.spec.centre_from_hub_m;
        let [pod_x, pod_z] = aircraft.airframe.fuselage.centre_from_hub_m;
        Ok(SixDof {
            inertia,
            cg: from_hub(cg_x, 0.0, cg_z),
            hub: from_hub(0.0, 0.0, 0.0),
            propeller: from_hub(prop_x, 0.0, prop_z),
            pod: from_hub(pod_x, 0.0, pod_z),
            contacts,
            wheels,
            surfaces: tail
                .surfaces
                .iter()
                .map(|s| Surface::new(s.clone(), reference))
                .collect(),
            head,
            body,
            pilot,
            trainer: TrainerSpec::default(),
            teeter_stop: aircraft.envelope().teeter_stop_deg.to_radians(),
            locked: false,
        })
    }

    /// The gear's contacts in state `y` with derivative `f`: heights, rates and accelerations.
    pub fn contact_states<T: Real>(&self, y: &State<T>, f: &State<T>) -> [ContactState<T>; 4] {
        let k = Kinematics::new(y);
        let accel: Vec3<T> = [f[VX], f[VY], f[VZ]];
        let alpha: Vec3<T> = [f[RATES], f[RATES + 1], f[RATES + 2]];
        self.contacts.map(|c| {
            let d = sub(lift(c.point), lift(self.cg));
            let relative = add(cross(alpha, d), cross(k.omega, cross(k.omega, d)));
            ContactState {
                z: k.position(c.point)[2],
                vz: k.velocity(self, c.point)[2],
                az: accel[2] + k.attitude.to_runway(relative)[2],
                spring: c.spring,
            }
        })
    }
}

/// The forces on the airframe (body frame) and their moment about the centre of gravity.
struct Resultant<T> {
    cg: [f64; 3],
    force: Vec3<T>,
    moment: Vec3<T>,
}

impl<T: Real> Resultant<T> {
    fn new(cg: [f64; 3]) -> Resultant<T> {
        Resultant {
            cg,
            force: [T::from(0.0); 3],
            moment: [T::from(0.0); 3],
        }
    }

    /// A force at a body point.
    fn apply(&mut self, f: Vec3<T>, point: [f64; 3]) {
        self.force = add(self.force, f);
        self.moment = add(self.moment, cross(sub(lift(point), lift(self.cg)), f));
    }

    /// A couple (a moment without a force).
    fn couple(&mut self, m: Vec3<T>) {
        self.moment = add(self.moment, m);
    }
}

/// Where the body is and how it moves, in one state.
struct Kinematics<T> {
    attitude: Attitude<T>,
    omega: Vec3<T>,
    velocity: Vec3<T>,
    reference: Vec3<T>,
}

impl<T: Real> Kinematics<T> {
    fn new(s: &State<T>) -> Kinematics<T> {
        let attitude = Attitude([0, 1, 2, 3].map(|i| s[ATTITUDE + i])).normalized();
        Kinematics {
            attitude,
            omega: [s[RATES], s[RATES + 1], s[RATES + 2]],
            velocity: [s[VX], s[VY], s[VZ]],
            reference: [s[X], s[Y], s[Z]],
        }
    }

    /// A body point's position in the runway frame.
    fn position(&self, point: [f64; 3]) -> Vec3<T> {
        add(self.reference, self.attitude.to_runway(lift(point)))
    }

    /// A body point's velocity over the ground, runway frame.
    fn velocity(&self, model: &SixDof, point: [f64; 3]) -> Vec3<T> {
        let d = sub(lift(point), lift(model.cg));
        add(self.velocity, self.attitude.to_runway(cross(self.omega, d)))
    }
}

impl<T: Real> Simulator<'_, T> {
    /// The air's velocity over the ground at a point of the runway frame.
    fn wind_at(&self, p: Vec3<T>) -> Vec3<T> {
        let height = p[2].max(T::from(0.0));
        let [wx, wz] = self.setup.wind.at(p[0], height);
        [wx, self.setup.wind.lateral_at(p[0], height), wz]
    }

    /// A body point's velocity through the air, body frame.
    fn airspeed_at(&self, m: &SixDof, k: &Kinematics<T>, point: [f64; 3]) -> Vec3<T> {
        let over_ground = k.velocity(m, point);
        k.attitude
            .to_body(sub(over_ground, self.wind_at(k.position(point))))
    }

    /// The flight at rest on its wheels: level, every wheel compressed alike by the weight, the rotor at its
    /// pre-rotation with its inflow and teeter in equilibrium, the pilot holding the procedure's first command.
    pub(super) fn six_dof_initial_state(
        &self,
        m: &SixDof,
        aero: &impl Aerodynamics<T>,
    ) -> State<T> {
        let ac = self.aircraft;
        let mut s = [T::from(0.0); state::LEN];
        s[Z] = T::from(-ac.weight() / ac.gear.stiffness_n_per_m);
        s[OMEGA] = T::from(self.setup.initial_rotor_rpm * PI / 30.0);
        s[ATTITUDE] = T::from(1.0);
        let mut controls = self.procedure.controls(T::from(0.0));
        if let Some(phi_r) = self.hands(m, 0.0, &s).command {
            controls.phi_r = phi_r;
        }
        let k = Kinematics::new(&s);
        let cues = self.cues(&k, &s);
        let (commands, _) = pilot::commands(&m.pilot, controls.phi_r, &cues);
        for (i, c) in commands.into_iter().enumerate() {
            s[PILOT_DELAY + i] = c;
            s[STICK + i] = c;
        }
        if self.setup.aerodynamics {
            let (pitch, roll) = self.hands(m, 0.0, &s).head;
            let axes = head::shaft_axes(pitch, roll);
            let hub_air = self.airspeed_at(m, &k, m.hub);
            let condition = self.teeter_condition(m, (&k, &s), (&axes, hub_air), controls.theta0);
            s[INFLOW] = aero.initial_teeter_inflow(&condition);
            // The teeter's balance on the blade elements' own inflow, whatever the backend (a flow's inflow is
            // its own, not a state).
            let inflow = ac.rotor.teeter_steady_inflow(&condition);
            let [a1, b1] = ac.rotor.teeter_at_balance(&condition, inflow);
            (s[TEETER], s[TEETER + 1]) = (a1, b1);
        }
        s
    }

    /// Where the 6-DOF flight is in state `s` at time `t`, for a backend that follows it.
    pub(super) fn six_dof_step_end(&self, m: &SixDof, t: f64, s: &State<T>) -> StepEnd<T> {
        let ac = self.aircraft;
        let controls = self.procedure.controls(T::from(t));
        let k = Kinematics::new(s);
        let hands = self.hands(m, t, s);
        let (head_pitch, head_roll) = hands.head;
        let axes = head::shaft_axes(head_pitch, head_roll);
        let wind = self.wind_at(k.position(m.hub));
        let hub_air = sub(k.velocity(m, m.hub), wind);
        let c = self.teeter_condition(
            m,
            (&k, s),
            (&axes, k.attitude.to_body(hub_air)),
            controls.theta0,
        );
        let prop_air = self.airspeed_at(m, &k, m.propeller);
        StepEnd {
            t,
            omega: c.omega,
            collective: c.collective,
            air_velocity: hub_air,
            wind,
            height: c.height,
            shaft: axes.map(|a| k.attitude.to_runway(a)),
            body: AXES.map(|e| k.attitude.to_runway(lift(e))),
            teeter: Some(Teeter {
                angles: c.teeter,
                rates: c.rates,
            }),
            propeller: ac
                .propeller
                .throttled_loads(controls.theta_p, prop_air[0], hands.throttle),
        }
    }

    /// What the pilot sees in state `s`.
    fn cues(&self, k: &Kinematics<T>, s: &State<T>) -> Cues<T> {
        let [roll, pitch, yaw] = k.attitude.euler();
        Cues {
            roll,
            pitch,
            yaw,
            roll_rate: k.omega[0],
            pitch_rate: -k.omega[1],
            yaw_rate: -k.omega[2],
            lateral: s[Y],
            drift: s[VY],
            integrals: [s[PILOT_INTEGRAL], s[PILOT_INTEGRAL + 1]],
        }
    }

    /// The rotor's condition in its shaft frame, the shaft at `axes` and the hub moving through the air at
    /// `hub_air` (body frame).
    fn teeter_condition(
        &self,
        m: &SixDof,
        (k, s): (&Kinematics<T>, &State<T>),
        (axes, hub_air): (&[Vec3<T>; 3], Vec3<T>),
        collective: T,
    ) -> TeeterCondition<T> {
        let velocity = head::to_shaft(axes, hub_air);
        let rates = head::to_shaft(axes, k.omega);
        TeeterCondition {
            omega: s[OMEGA],
            collective,
            velocity,
            rates: [rates[0], rates[1]],
            height: k.position(m.hub)[2].max(T::from(0.0)),
            teeter: [s[TEETER], s[TEETER + 1]],
            stop: m.teeter_stop,
        }
    }

    /// State derivative and the sample of everything at (t, s), in 6 DOF.
    pub(super) fn six_dof_derivative(
        &self,
        m: &SixDof,
        aero: &impl Aerodynamics<T>,
        t: T,
        s: &State<T>,
    ) -> (State<T>, Sample<T>) {
        let ac = self.aircraft;
        let sc = self.setup;
        let zero = T::from(0.0);
        let mut controls = self.procedure.controls(t);
        let k = Kinematics::new(s);
        let hands = self.hands(m, t.re(), s);
        let (head_pitch, head_roll) = hands.head;
        let axes = head::shaft_axes(head_pitch, head_roll);
        let pedal = hands.pedal;
        let drive_torque = match hands.clutch {
            0.0 => zero,
            1.0 => ac
                .prerotator
                .torque(s[OMEGA], sc.initial_rotor_rpm * PI / 30.0),
            share => {
                ac.prerotator
                    .torque(s[OMEGA], sc.initial_rotor_rpm * PI / 30.0)
                    * share
            }
        };
        let mut sum = Resultant::new(m.cg);
        let hub_air = self.airspeed_at(m, &k, m.hub);
        let condition = self.teeter_condition(m, (&k, s), (&axes, hub_air), controls.theta0);
        let (rotor, propeller, teeter_rate, inflow_rate, spin) = if sc.aerodynamics {
            let shaft = axes.map(|a| k.attitude.to_runway(a));
            let loads = aero.teeter_loads(&condition, s[INFLOW], &shaft);
            sum.apply(head::to_body(&axes, loads.force), m.hub);
            let prop_air = self.airspeed_at(m, &k, m.propeller);
            let propeller =
                ac.propeller
                    .throttled_loads(controls.theta_p, prop_air[0], hands.throttle);
            sum.apply([propeller.thrust, zero, zero], m.propeller);
            let (pod_force, pod_moment) = ac
                .airframe
                .loads_3d(ac.air.density, self.airspeed_at(m, &k, m.pod));
            sum.apply(pod_force, m.pod);
            sum.couple(pod_moment);
            let wash = self.wash(
                &axes,
                prop_air[0],
                propeller.thrust,
                loads.loads.induced_velocity,
            );
            for surface in &m.surfaces {
                let air = scale(self.airspeed_at(m, &k, surface.centre), T::from(-1.0));
                sum.apply(
                    surface.force(ac.air.density, air, &wash, pedal),
                    surface.centre,
                );
            }
            // The teeter stop's moment and the propeller's torque reaction act on the airframe as couples.
            let prop_torque = propeller.shaft_power / ac.propeller.omega();
            sum.couple(head::to_body(&axes, loads.stop_moment));
            sum.couple([-(prop_torque * m.body.propeller_turning), zero, zero]);
            let spin_x =
                m.body.propeller_turning * m.body.propeller_inertia_kgm2 * ac.propeller.omega();
            let inflow_rate = aero.teeter_inflow_rate(&condition, s[INFLOW], &loads.loads);
            (
                loads.loads,
                propeller,
                loads.teeter_rate,
                inflow_rate,
                [T::from(spin_x), zero, zero],
            )
        } else {
            (
                Default::default(),
                Default::default(),
                [zero; 2],
                zero,
                [zero; 3],
            )
        };
        // The pre-rotator's drive reacts on the airframe about the shaft.
        sum.couple(head::to_body(&axes, [zero, zero, -drive_torque]));
        // The gear, in the runway frame.
        let surface = sc.runway.surface.map(|s| s.friction());
        let friction = surface.unwrap_or((ac.gear.rolling_friction, ac.gear.brake_friction));
        let nose_axis = k.attitude.to_runway(lift([1.0, 0.0, 0.0]));
        let mut wheel_loads = [zero; 4];
        for (i, c) in m.contacts.iter().enumerate() {
            let steer = if c.steered {
                pedal * m.wheels.nose_steering_deg.to_radians()
            } else {
                zero
            };
            let motion = ContactMotion {
                height: k.position(c.point)[2],
                velocity: k.velocity(m, c.point),
                heading: heading(nose_axis, steer),
            };
            let (f, normal) = c.force(&motion, hands.brake, friction, &m.wheels);
            wheel_loads[i] = normal;
            sum.apply(k.attitude.to_body(f), c.point);
        }
        let (sin_slope, cos_slope) = sc.runway.angle().sin_cos();
        let weight = ac.weight();
        let gravity = [-(weight * sin_slope), 0.0, -(weight * cos_slope)];
        let force = k.attitude.to_runway(sum.force);
        let acceleration = scale(add(force, lift(gravity)), T::from(1.0 / ac.mass_kg));
        let mut d = [zero; state::LEN];
        // The reference point moves with the centre of gravity and the rotation about it.
        let reference_rate = add(
            k.velocity,
            k.attitude
                .to_runway(cross(k.omega, scale(lift(m.cg), T::from(-1.0)))),
        );
        (d[X], d[Y], d[Z]) = (reference_rate[0], reference_rate[1], reference_rate[2]);
        (d[VX], d[VY], d[VZ]) = (acceleration[0], acceleration[1], acceleration[2]);
        let alpha = m.inertia.angular_acceleration(k.omega, sum.moment, spin);
        let q_rate = k.attitude.rate(k.omega);
        d[RATES..RATES + 3].copy_from_slice(&alpha);
        d[ATTITUDE..ATTITUDE + 4].copy_from_slice(&q_rate);
        if m.locked {
            for i in [
                Y,
                VY,
                RATES,
                RATES + 1,
                RATES + 2,
                ATTITUDE,
                ATTITUDE + 1,
                ATTITUDE + 2,
                ATTITUDE + 3,
            ] {
                d[i] = zero;
            }
            (d[X], d[Z]) = (s[VX], s[VZ]);
        }
        d[OMEGA] = (rotor.torque + drive_torque) / ac.rotor.spec.inertia_kgm2;
        d[INFLOW] = inflow_rate;
        (d[TEETER], d[TEETER + 1]) = (teeter_rate[0], teeter_rate[1]);
        let cues = self.cues(&k, s);
        // The pilot model flies a procedure, and from the cockpit what the assist gives it; else its states
        // rest.
        let cockpit = matches!(self.procedure.form, Form::Cockpit(_));
        if !cockpit || m.trainer.assist.lateral() {
            let phi_r = hands.command.unwrap_or(controls.phi_r);
            let (commands, errors) = pilot::commands(&m.pilot, phi_r, &cues);
            for (i, c) in commands.into_iter().enumerate() {
                let [delay, stick] =
                    pilot::channel_rates(&m.pilot, c, s[PILOT_DELAY + i], s[STICK + i]);
                d[PILOT_DELAY + i] = delay;
                d[STICK + i] = stick;
            }
            (d[PILOT_INTEGRAL], d[PILOT_INTEGRAL + 1]) = (errors[0], errors[1]);
        }
        let body_z = k.attitude.to_runway(lift([0.0, 0.0, 1.0]));
        let load_factor = dot(force, body_z) / weight;
        let gear_force = wheel_loads.iter().fold(zero, |a, &b| a + b);
        // The shaft's tilt back from the runway's vertical and the hub's velocity through the air in the
        // runway's vertical plane: the rotor's condition as the 3-DOF sample has it.
        let hub_air_runway = k.attitude.to_runway(hub_air);
        let shaft = k.attitude.to_runway(axes[2]);
        let shaft_tilt = (-shaft[0]).atan2(shaft[2]);
        if matches!(self.procedure.form, Form::Cockpit(_)) {
            // From the cockpit, φ_R is what the stick made of the disc's pitch to the horizon.
            controls.phi_r = shaft_tilt;
        }
        let sample = Sample {
            t: t.re(),
            state: *s,
            controls,
            condition: RotorCondition {
                omega: s[OMEGA],
                collective: controls.theta0,
                shaft_tilt,
                velocity: [hub_air_runway[0], hub_air_runway[2]],
                height: condition.height,
            },
            rotor,
            propeller,
            gear_force,
            drive_torque,
            body: BodySample {
                euler: [cues.roll, cues.pitch, cues.yaw],
                rates: [k.omega[0], -k.omega[1], -k.omega[2]],
                teeter: [s[TEETER], s[TEETER + 1]],
                stick: [head_pitch, head_roll, pedal],
                load_factor,
                wheel_loads,
                tail_height: k.position(m.contacts[3].point)[2],
            },
        };
        (d, sample)
    }

    /// The propeller's slipstream (its fully developed speed increment, momentum theory) and the rotor's
    /// downwash at the disc, for the tail.
    fn wash(&self, axes: &[Vec3<T>; 3], axial_speed: T, thrust: T, induced: T) -> Wash<T> {
        let v = axial_speed.max(T::from(0.0));
        let disc = self.aircraft.propeller.disc_area();
        let density = self.aircraft.air.density;
        // The slipstream's far speed less the flight speed, sqrt(v² + k) − v, written without the cancellation.
        let k = thrust.max(T::from(0.0)) * (2.0 / (density * disc));
        let zero = T::from(0.0);
        let jet = if k.re() > 0.0 {
            k / ((v * v + k).sqrt() + v)
        } else {
            zero
        };
        Wash {
            propeller: jet,
            rotor: head::to_body(axes, [zero, zero, -induced]),
        }
    }
}
