//! The view from behind the aircraft that follows it, in perspective: the sky and the horizon, the runway with
//! its centre line, its distance marks and the target pole at X, and the gyroplane in its attitude (pod, mast,
//! tail, wheels, the rotor disc at the head's tilt with its blades turning, the propeller's disc), the ghost
//! beside it dimmer, in a lane of its own left of the centre line (`GHOST_LANE_M`), so that the two never hide
//! each other. Drawn with egui's painter, faces back to front.

use crate::app::playback::Pose;
use crate::app::playback::scene::BLADE_SLOWDOWN;
use crate::app::plots::palette;
use crate::model::Aircraft;
use egui::{Align2, Color32, FontId, Painter, Pos2, Rect, Shape, Stroke, pos2};

/// The camera: this far behind the aircraft and above it [m], pitched down by this [deg], with this vertical
/// field of view [deg].
const BEHIND_M: f64 = 19.0;
const ABOVE_M: f64 = 4.0;
const TILT_DEG: f64 = 6.0;
const FIELD_OF_VIEW_DEG: f64 = 50.0;
/// Nothing nearer the camera than this is drawn [m].
const NEAR_M: f64 = 0.3;
const RUNWAY_HALF_WIDTH_M: f64 = 12.0;
/// The runway drawn from behind the start to past the target [m].
const RUNWAY_BEFORE_M: f64 = 60.0;
const RUNWAY_AFTER_M: f64 = 600.0;
const MARK_EVERY_M: f64 = 50.0;
const POLE_HEIGHT_M: f64 = 12.0;
/// The ghost flies this far left of where it is [m].
pub const GHOST_LANE_M: f64 = 8.0;
/// Distance marks are labelled this far ahead of the camera [m].
const LABELS_WITHIN_M: f64 = 220.0;

const SKY_TOP: Color32 = Color32::from_rgb(70, 110, 170);
const SKY_LOW: Color32 = Color32::from_rgb(160, 190, 215);
const GRASS: Color32 = Color32::from_rgb(70, 100, 60);
const RUNWAY: Color32 = Color32::from_rgb(95, 95, 98);
const PAINT: Color32 = Color32::from_gray(225);

/// A point of the runway frame: along the runway, left of the centre line, up [m].
type Point = [f64; 3];

/// The camera behind the aircraft at `pose`, looking along the runway.
pub struct Chase {
    rect: Rect,
    eye: Point,
    focal: f64,
    tilt: (f64, f64),
}

impl Chase {
    /// The camera for the aircraft at `pose` in `rect`; it follows along the runway, not the aircraft's yaw,
    /// so that a swing shows as one.
    pub fn behind(rect: Rect, pose: &Pose) -> Chase {
        let focal = f64::from(rect.height()) / (2.0 * (FIELD_OF_VIEW_DEG.to_radians() / 2.0).tan());
        Chase {
            rect,
            eye: [pose.x - BEHIND_M, pose.lateral, pose.z.max(0.0) + ABOVE_M],
            focal,
            tilt: TILT_DEG.to_radians().sin_cos(),
        }
    }

    /// Depth along the view, right and up in the camera's frame [m].
    fn camera(&self, p: Point) -> [f64; 3] {
        let d = [p[0] - self.eye[0], p[1] - self.eye[1], p[2] - self.eye[2]];
        let (s, c) = self.tilt;
        [d[0] * c - d[2] * s, -d[1], d[0] * s + d[2] * c]
    }

    fn screen(&self, q: [f64; 3]) -> Pos2 {
        let centre = self.rect.center();
        pos2(
            centre.x + (self.focal * q[1] / q[0]) as f32,
            centre.y - (self.focal * q[2] / q[0]) as f32,
        )
    }

    /// A point on the screen, if it is in front of the camera.
    fn pos(&self, p: Point) -> Option<Pos2> {
        let q = self.camera(p);
        (q[0] > NEAR_M).then(|| self.screen(q))
    }

    /// A polygon's outline on the screen, cut at the near plane; its mean depth.
    fn polygon(&self, points: &[Point]) -> Option<(Vec<Pos2>, f64)> {
        let q: Vec<[f64; 3]> = points.iter().map(|&p| self.camera(p)).collect();
        let mut kept = Vec::with_capacity(q.len() + 2);
        for (i, a) in q.iter().enumerate() {
            let b = q[(i + 1) % q.len()];
            if a[0] > NEAR_M {
                kept.push(*a);
            }
            if (a[0] > NEAR_M) != (b[0] > NEAR_M) {
                let f = (NEAR_M - a[0]) / (b[0] - a[0]);
                kept.push([0, 1, 2].map(|k| a[k] + f * (b[k] - a[k])));
            }
        }
        if kept.len() < 3 {
            return None;
        }
        let depth = kept.iter().map(|q| q[0]).sum::<f64>() / kept.len() as f64;
        Some((kept.into_iter().map(|q| self.screen(q)).collect(), depth))
    }

    fn segment(&self, painter: &Painter, a: Point, b: Point, stroke: Stroke) {
        let (qa, qb) = (self.camera(a), self.camera(b));
        if qa[0] <= NEAR_M && qb[0] <= NEAR_M {
            return;
        }
        let cut = |inside: [f64; 3], outside: [f64; 3]| {
            let f = (NEAR_M - inside[0]) / (outside[0] - inside[0]);
            [0, 1, 2].map(|k| inside[k] + f * (outside[k] - inside[k]))
        };
        let (qa, qb) = match (qa[0] > NEAR_M, qb[0] > NEAR_M) {
            (true, false) => (qa, cut(qa, qb)),
            (false, true) => (cut(qb, qa), qb),
            _ => (qa, qb),
        };
        painter.line_segment([self.screen(qa), self.screen(qb)], stroke);
    }

    /// The sky, the ground to the horizon, the runway and its marks, and the target pole at `target_m`.
    pub fn world(&self, painter: &Painter, target_m: f64) {
        let rect = self.rect;
        if !rect.is_positive() {
            return;
        }
        let (s, c) = self.tilt;
        let horizon = (f64::from(rect.center().y) - self.focal * s / c) as f32;
        let horizon = horizon.clamp(rect.top(), rect.bottom());
        let sky = Rect::from_min_max(rect.left_top(), pos2(rect.right(), horizon));
        let mut mesh = egui::Mesh::default();
        mesh.colored_vertex(sky.left_top(), SKY_TOP);
        mesh.colored_vertex(sky.right_top(), SKY_TOP);
        mesh.colored_vertex(sky.right_bottom(), SKY_LOW);
        mesh.colored_vertex(sky.left_bottom(), SKY_LOW);
        mesh.add_triangle(0, 1, 2);
        mesh.add_triangle(0, 2, 3);
        painter.add(Shape::mesh(mesh));
        painter.rect_filled(
            Rect::from_min_max(pos2(rect.left(), horizon), rect.right_bottom()),
            0.0,
            GRASS,
        );
        let (x0, x1) = (-RUNWAY_BEFORE_M, target_m + RUNWAY_AFTER_M);
        let w = RUNWAY_HALF_WIDTH_M;
        if let Some((outline, _)) =
            self.polygon(&[[x0, w, 0.0], [x1, w, 0.0], [x1, -w, 0.0], [x0, -w, 0.0]])
        {
            painter.add(Shape::convex_polygon(outline, RUNWAY, Stroke::NONE));
        }
        // The centre line's dashes, and a bar across the runway with its distance every 50 m.
        let near = (self.eye[0] - 5.0).max(x0);
        let mut x = (near / 12.0).floor() * 12.0;
        while x < (self.eye[0] + 400.0).min(x1) {
            self.segment(
                painter,
                [x, 0.0, 0.0],
                [x + 6.0, 0.0, 0.0],
                Stroke::new(2.0, PAINT),
            );
            x += 12.0;
        }
        let mut mark = (near / MARK_EVERY_M).ceil().max(0.0) * MARK_EVERY_M;
        while mark < (self.eye[0] + 500.0).min(x1) {
            self.segment(
                painter,
                [mark, w, 0.0],
                [mark, w - 3.0, 0.0],
                Stroke::new(3.0, PAINT),
            );
            self.segment(
                painter,
                [mark, -w, 0.0],
                [mark, 3.0 - w, 0.0],
                Stroke::new(3.0, PAINT),
            );
            if mark - self.eye[0] < LABELS_WITHIN_M
                && let Some(at) = self.pos([mark, -w - 1.5, 0.0])
            {
                painter.text(
                    at,
                    Align2::LEFT_BOTTOM,
                    format!("{mark:.0} m"),
                    FontId::proportional(12.0),
                    PAINT,
                );
            }
            mark += MARK_EVERY_M;
        }
        // The target: a line across the runway and a pole at its right edge.
        let red = Stroke::new(3.0, palette::VERMILLION);
        self.segment(painter, [target_m, w, 0.0], [target_m, -w, 0.0], red);
        let pole = |z: f64| [target_m, -w - 1.0, z];
        self.segment(
            painter,
            pole(0.0),
            pole(POLE_HEIGHT_M),
            Stroke::new(4.0, PAINT),
        );
        for k in 0..4 {
            let z = f64::from(k) * 3.0;
            self.segment(
                painter,
                pole(z),
                pole(z + 1.5),
                Stroke::new(4.0, palette::VERMILLION),
            );
        }
        if let Some(at) = self.pos(pole(POLE_HEIGHT_M)) {
            painter.text(
                at,
                Align2::CENTER_BOTTOM,
                format!("X = {target_m:.0} m"),
                FontId::proportional(14.0),
                Color32::WHITE,
            );
        }
    }

    /// The gyroplane at `pose`, at `alpha` of its full colour (the ghost's dimmer), moved `left_m` to the left.
    pub fn aircraft(
        &self,
        painter: &Painter,
        aircraft: &Aircraft,
        pose: &Pose,
        alpha: f32,
        left_m: f64,
    ) {
        let ink = |c: Color32| c.gamma_multiply(alpha);
        let rotor = &aircraft.rotor.spec;
        let body = &aircraft.airframe.fuselage;
        let prop = &aircraft.propeller.spec;
        let wheels = aircraft.gear.wheels;
        let hub_ahead = wheels.map_or(0.0, |w| -w.main_from_hub_m[0]);
        let turn = Attitude::new(pose.roll, pose.pitch, pose.yaw);
        // A point given from the hub in body axes (forward, left, up), in the runway frame.
        let at = |d: Point| {
            let b = turn.apply([hub_ahead + d[0], d[1], rotor.hub_height_m + d[2]]);
            [pose.x + b[0], pose.lateral + left_m + b[1], pose.z + b[2]]
        };
        let mut faces: Vec<(Vec<Pos2>, f64, Color32)> = Vec::new();
        let mut face = |points: &[Point], color: Color32| {
            let world: Vec<Point> = points.iter().map(|&p| at(p)).collect();
            if let Some((outline, depth)) = self.polygon(&world) {
                faces.push((outline, depth, ink(color)));
            }
        };
        // The pod as a box narrowing to its nose, its faces shaded by how they face the light.
        let [cx, cz] = body.centre_from_hub_m;
        let (l, w, h) = (0.5 * body.length_m, 0.5 * body.width_m, 0.5 * body.height_m);
        let corner = |i: usize| {
            let nose = if i & 1 == 0 { 1.0 } else { 0.55 };
            [
                cx + if i & 1 == 0 { -l } else { l },
                nose * if i & 2 == 0 { -w } else { w },
                cz + nose * if i & 4 == 0 { -h } else { h },
            ]
        };
        let pod = Color32::from_rgb(70, 110, 160);
        for (quad, shade) in [
            ([4, 5, 7, 6], 1.0),
            ([0, 1, 3, 2], 0.45),
            ([0, 1, 5, 4], 0.7),
            ([2, 3, 7, 6], 0.8),
            ([0, 2, 6, 4], 0.6),
            ([1, 3, 7, 5], 0.9),
        ] {
            face(&quad.map(corner), pod.gamma_multiply(shade));
        }
        // The tail fin at the boom's end.
        let tail_x = cx - l - 1.1 * body.length_m;
        face(
            &[
                [tail_x, 0.0, cz],
                [tail_x + 0.35 * body.height_m, 0.0, cz],
                [tail_x, 0.0, cz + 1.2 * h],
                [tail_x - 0.15 * body.height_m, 0.0, cz + 1.2 * h],
            ],
            Color32::from_gray(185),
        );
        // The rotor's disc, tilted back by the head and the teeter.
        let (s, c) = (pose.head_pitch + pose.teeter).sin_cos();
        let disc = |psi: f64, r: f64| [r * c * psi.cos(), r * psi.sin(), r * s * psi.cos()];
        let rim: Vec<Point> = (0..32)
            .map(|k| disc(f64::from(k) * std::f64::consts::TAU / 32.0, rotor.radius_m))
            .collect();
        face(&rim, Color32::from_white_alpha(40));
        // The propeller's disc behind the pod.
        let [px, pz] = prop.centre_from_hub_m;
        let blade = 0.5 * prop.diameter_m;
        let prop_rim: Vec<Point> = (0..20)
            .map(|k| {
                let a = f64::from(k) * std::f64::consts::TAU / 20.0;
                [px, blade * a.cos(), pz + blade * a.sin()]
            })
            .collect();
        face(&prop_rim, Color32::from_white_alpha(30));
        faces.sort_by(|a, b| b.1.total_cmp(&a.1));
        for (outline, _, color) in faces {
            painter.add(Shape::convex_polygon(outline, color, Stroke::NONE));
        }
        // Mast, boom, gear legs and wheels, and the two blades.
        let frame = Stroke::new(2.5, ink(Color32::from_gray(200)));
        self.segment(painter, at([0.0, 0.0, cz + h]), at([0.0, 0.0, 0.0]), frame);
        self.segment(painter, at([cx - l, 0.0, cz]), at([tail_x, 0.0, cz]), frame);
        if let Some(w) = wheels {
            let [main_x, half_track] = w.main_from_hub_m;
            let ground = -rotor.hub_height_m;
            for wheel in [
                [main_x, half_track, ground],
                [main_x, -half_track, ground],
                [w.nose_from_hub_m, 0.0, ground],
            ] {
                self.segment(painter, at([wheel[0], 0.0, cz - h]), at(wheel), frame);
                if let Some(p) = self.pos(at(wheel)) {
                    painter.circle_filled(p, 4.0, ink(Color32::from_gray(30)));
                }
            }
        }
        let psi = pose.rotor_azimuth / BLADE_SLOWDOWN;
        let blades = Stroke::new(3.0, ink(Color32::from_gray(240)));
        self.segment(
            painter,
            at(disc(psi, rotor.radius_m)),
            at(disc(psi + std::f64::consts::PI, rotor.radius_m)),
            blades,
        );
        if let Some(tip) = self.pos(at(disc(psi, rotor.radius_m))) {
            painter.circle_filled(tip, 3.0, ink(palette::VERMILLION));
        }
    }
}

/// The body's attitude: roll right, pitch up, yaw right [rad], turning body axes (forward, left, up) into the
/// runway frame's.
pub(super) struct Attitude {
    roll: (f64, f64),
    pitch: (f64, f64),
    yaw: (f64, f64),
}

impl Attitude {
    pub(super) fn new(roll: f64, pitch: f64, yaw: f64) -> Attitude {
        Attitude {
            roll: roll.sin_cos(),
            pitch: pitch.sin_cos(),
            yaw: yaw.sin_cos(),
        }
    }

    /// Roll about the forward axis (the left side up), pitch (the nose up), then yaw (the nose right).
    pub(super) fn apply(&self, [x, y, z]: Point) -> Point {
        let (s, c) = self.roll;
        let (y, z) = (y * c - z * s, y * s + z * c);
        let (s, c) = self.pitch;
        let (x, z) = (x * c - z * s, x * s + z * c);
        let (s, c) = self.yaw;
        [x * c + y * s, -x * s + y * c, z]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_attitude_turns_the_nose_and_the_wings_the_way_its_angles_say() {
        let up = Attitude::new(0.0, 0.3, 0.0).apply([1.0, 0.0, 0.0]);
        assert!(up[2] > 0.29 && up[0] > 0.95);
        let right = Attitude::new(0.0, 0.0, 0.3).apply([1.0, 0.0, 0.0]);
        assert!(right[1] < -0.29, "yawing right moves the nose to -y");
        let left_wing = Attitude::new(0.3, 0.0, 0.0).apply([0.0, 1.0, 0.0]);
        assert!(left_wing[2] > 0.29, "rolling right raises the left side");
    }
}
