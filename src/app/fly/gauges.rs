//! The instruments a gyroplane has, as round dials: airspeed, altimeter, rotor tachometer (the floor and the
//! pre-rotation speed marked), vertical speed, the attitude indicator with its slip ball; and the stick's
//! position against its stops with the pedals, the throttle, the collective, the pre-rotator and the brakes.
//! The student's reading is the needle, the ghost's a hollow mark.

use super::chase::Attitude;
use crate::app::playback::Pose;
use crate::app::plots::{ROTOR_SPEED, palette};
use crate::control::Cockpit;
use crate::control::cockpit::RANGES;
use crate::sim::{Sample, Trajectory, state};
use crate::study::Study;
use egui::{Align2, Color32, FontId, Painter, Pos2, Rect, Sense, Shape, Stroke, pos2, vec2};
use std::f64::consts::PI;

const FACE: Color32 = Color32::from_gray(22);
const RIM: Color32 = Color32::from_gray(90);
const NEEDLE: Color32 = Color32::WHITE;
const GHOST: Color32 = palette::SKY_BLUE;
/// A dial's needle sweeps this much of the circle, from its lowest reading at the bottom left [rad].
const SWEEP: f64 = 1.5 * PI;

/// What the instruments read of a flight at one instant.
#[derive(Debug, Clone, Copy)]
pub struct Reading {
    pub pose: Pose,
    pub climb_mps: f64,
    /// The slip ball's deflection to the right [rad].
    pub slip: f64,
    /// The stick (−1 to 1: forward to back, left to right) and the pedals.
    pub stick: [f64; 2],
    pub pedal: f64,
}

impl Reading {
    /// The flight at time `t`; the stick from the head's tilt over its stops.
    pub fn at(study: &Study, flight: &Trajectory, t: f64) -> Option<Reading> {
        let pose = Pose::at(flight, t)?;
        let (a, b, _) = flight.bracket(t)?;
        let (a, b) = if std::ptr::eq(a, b) {
            let n = flight.samples.len();
            (&flight.samples[n.saturating_sub(2)], &flight.samples[n - 1])
        } else {
            (a, b)
        };
        let head = study.aircraft.head;
        let stick_pitch = head.map_or(0.0, |h| {
            let (lo, hi) = (h.pitch_min_deg.to_radians(), h.pitch_max_deg.to_radians());
            2.0 * (pose.head_pitch - lo) / (hi - lo) - 1.0
        });
        let stick_roll = head.map_or(0.0, |h| b.body.stick[1] / h.roll_max_deg.to_radians());
        Some(Reading {
            pose,
            climb_mps: b.state[state::VZ],
            slip: slip(a, b),
            stick: [stick_pitch, stick_roll],
            pedal: b.body.stick[2],
        })
    }
}

/// The ball's deflection between two samples: where the specific force (acceleration less gravity) leans in
/// the body's lateral plane [rad].
fn slip(a: &Sample, b: &Sample) -> f64 {
    let dt = b.t - a.t;
    if dt <= 0.0 {
        return 0.0;
    }
    let v = |s: &Sample| [s.state[state::VX], s.state[state::VY], s.state[state::VZ]];
    let (va, vb) = (v(a), v(b));
    let f = [
        (vb[0] - va[0]) / dt,
        (vb[1] - va[1]) / dt,
        (vb[2] - va[2]) / dt + 9.806_65,
    ];
    let [roll, pitch, yaw] = b.body.euler;
    let turn = Attitude::new(roll, pitch, yaw);
    let dot = |e: [f64; 3]| f[0] * e[0] + f[1] * e[1] + f[2] * e[2];
    dot(turn.apply([0.0, 1.0, 0.0])).atan2(dot(turn.apply([0.0, 0.0, 1.0])))
}

/// The instrument panel in `ui`: the student's `me` with the ghost's readings beside them; where the student
/// drags the stick to in its box (pitch, roll: −1 to 1), if they do.
pub fn panel(
    ui: &mut egui::Ui,
    study: &Study,
    me: &Reading,
    ghost: Option<&Reading>,
    hands: &Cockpit,
) -> Option<[f64; 2]> {
    let size = ((ui.available_width() - 8.0) / 2.0).clamp(40.0, 150.0);
    let envelope = study.aircraft.envelope();
    let dials = [
        Dial {
            name: "airspeed",
            unit: "m/s",
            range: (0.0, 40.0),
            step: 5.0,
            marks: vec![],
            read: |r| r.pose.airspeed,
        },
        Dial {
            name: "altitude",
            unit: "m",
            range: (0.0, 50.0),
            step: 10.0,
            marks: vec![],
            read: |r| r.pose.z.max(0.0),
        },
        Dial {
            name: "rotor",
            unit: "rpm",
            range: (0.0, 100.0 * (envelope.rotor_max_rpm / 100.0).ceil()),
            step: 100.0,
            marks: vec![
                (envelope.rotor_floor_rpm, palette::VERMILLION),
                (study.setup.initial_rotor_rpm, palette::GREY),
                (envelope.rotor_max_rpm, palette::VERMILLION),
            ],
            read: |r| r.pose.rotor_rpm,
        },
        Dial {
            name: "climb",
            unit: "m/s",
            range: (-5.0, 5.0),
            step: 1.0,
            marks: vec![(0.0, palette::GREY)],
            read: |r| r.climb_mps,
        },
    ];
    let mut dragged = None;
    egui::Grid::new("dials")
        .spacing(vec2(4.0, 4.0))
        .show(ui, |ui| {
            for (k, dial) in dials.iter().enumerate() {
                let (rect, _) = ui.allocate_exact_size(vec2(size, size), Sense::hover());
                dial.draw(
                    &ui.painter_at(rect),
                    rect,
                    (dial.read)(me),
                    ghost.map(dial.read),
                );
                if k % 2 == 1 {
                    ui.end_row();
                }
            }
            let (rect, _) = ui.allocate_exact_size(vec2(size, size), Sense::hover());
            attitude(&ui.painter_at(rect), rect, me, ghost);
            let (rect, response) = ui.allocate_exact_size(vec2(size, size), Sense::drag());
            response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "stick"));
            let square = stick_box(&ui.painter_at(rect), rect, me, ghost, hands);
            if response.dragged()
                && let Some(p) = response.interact_pointer_pos()
            {
                let f = (p - square.center()) / (0.5 * square.size());
                dragged = Some([f.y, f.x].map(|v| f64::from(v).clamp(-1.0, 1.0)));
            }
            ui.end_row();
        });
    levers(ui, hands);
    dragged
}

/// A round dial.
struct Dial {
    name: &'static str,
    unit: &'static str,
    range: (f64, f64),
    step: f64,
    /// Readings marked on the scale (limits, reference speeds).
    marks: Vec<(f64, Color32)>,
    read: fn(&Reading) -> f64,
}

impl Dial {
    fn draw(&self, painter: &Painter, rect: Rect, value: f64, ghost: Option<f64>) {
        let (centre, r) = (rect.center(), 0.46 * rect.width());
        painter.circle(centre, r, FACE, Stroke::new(2.0, RIM));
        let (lo, hi) = self.range;
        let angle = |v: f64| {
            let f = ((v - lo) / (hi - lo)).clamp(0.0, 1.0);
            // From the bottom left, clockwise.
            1.25 * PI - f * SWEEP
        };
        let at =
            |a: f64, radius: f32| centre + vec2(radius * a.cos() as f32, -radius * a.sin() as f32);
        let ticks = ((hi - lo) / self.step).round() as usize;
        for k in 0..=ticks {
            let v = lo + k as f64 * self.step;
            let a = angle(v);
            painter.line_segment([at(a, 0.82 * r), at(a, r)], Stroke::new(1.5, RIM));
            if ticks <= 10 || k % 2 == 0 {
                painter.text(
                    at(a, 0.66 * r),
                    Align2::CENTER_CENTER,
                    format!("{v:.0}"),
                    FontId::proportional(0.11 * rect.width()),
                    Color32::from_gray(170),
                );
            }
        }
        for &(v, color) in &self.marks {
            let a = angle(v);
            painter.line_segment([at(a, 0.75 * r), at(a, r)], Stroke::new(3.0, color));
        }
        if let Some(g) = ghost {
            painter.circle_stroke(at(angle(g), 0.9 * r), 4.0, Stroke::new(2.0, GHOST));
        }
        painter.line_segment(
            [centre, at(angle(value), 0.85 * r)],
            Stroke::new(2.5, NEEDLE),
        );
        painter.circle_filled(centre, 3.0, NEEDLE);
        // The reading and the name in the scale's gap at the bottom.
        painter.text(
            centre + vec2(0.0, 0.62 * r),
            Align2::CENTER_CENTER,
            format!("{value:.1} {}", self.unit),
            FontId::monospace(0.1 * rect.width()),
            Color32::WHITE,
        );
        painter.text(
            centre + vec2(0.0, 0.84 * r),
            Align2::CENTER_CENTER,
            self.name,
            FontId::proportional(0.1 * rect.width()),
            if self.name == "rotor" {
                ROTOR_SPEED.color
            } else {
                Color32::from_gray(150)
            },
        );
    }
}

/// The attitude indicator: the horizon moved by the pitch (2 px per degree of a 100 px dial) and turned by the
/// bank, the ghost's horizon as a line, and the slip ball beneath.
fn attitude(painter: &Painter, rect: Rect, me: &Reading, ghost: Option<&Reading>) {
    let (centre, r) = (rect.center(), 0.46 * rect.width());
    let px_per_rad = f64::from(r) * 2.0;
    let horizon = |reading: &Reading| {
        let (s, c) = reading.pose.roll.sin_cos();
        let down = (reading.pose.pitch * px_per_rad) as f32;
        // Banked right, the horizon's right end rises; pitched up, it sinks. Its direction and the normal
        // towards the ground, on the screen.
        let (along, normal) = (vec2(c as f32, -s as f32), vec2(s as f32, c as f32));
        (centre + normal * down, along, normal)
    };
    let (through, along, normal) = horizon(me);
    let rim: Vec<Pos2> = (0..48)
        .map(|k| {
            let a = f64::from(k) * std::f64::consts::TAU / 48.0;
            centre + vec2(r * a.cos() as f32, r * a.sin() as f32)
        })
        .collect();
    let (ground, sky): (Vec<Pos2>, Vec<Pos2>) =
        rim.iter().partition(|p| (**p - through).dot(normal) > 0.0);
    painter.circle_filled(centre, r, Color32::from_rgb(60, 110, 170));
    if ground.len() >= 3 {
        // The ground: the rim's points below the horizon and the horizon's chord.
        let mut points = ground.clone();
        let chord = horizon_chord(centre, r, through, along);
        points.extend(chord);
        let hull = convex_hull(points);
        painter.add(Shape::convex_polygon(
            hull,
            Color32::from_rgb(130, 90, 50),
            Stroke::NONE,
        ));
    } else if sky.len() < 3 {
        painter.circle_filled(centre, r, Color32::from_rgb(130, 90, 50));
    }
    if let Some(g) = ghost {
        let (p, d, _) = horizon(g);
        let [a, b] = horizon_chord(centre, r, p, d);
        painter.line_segment([a, b], Stroke::new(2.0, GHOST));
    }
    painter.circle_stroke(centre, r, Stroke::new(2.0, RIM));
    // The aircraft symbol, fixed.
    let wing = Stroke::new(3.0, palette::YELLOW);
    painter.line_segment(
        [centre - vec2(0.5 * r, 0.0), centre - vec2(0.15 * r, 0.0)],
        wing,
    );
    painter.line_segment(
        [centre + vec2(0.15 * r, 0.0), centre + vec2(0.5 * r, 0.0)],
        wing,
    );
    painter.circle_filled(centre, 3.0, palette::YELLOW);
    // The slip ball in its tube.
    let tube = Rect::from_center_size(centre + vec2(0.0, 0.72 * r), vec2(0.9 * r, 0.16 * r));
    painter.rect_filled(tube, 0.08 * r, Color32::from_gray(200));
    let ball_x = (me.slip / 0.25).clamp(-1.0, 1.0) as f32 * 0.38 * r;
    painter.circle_filled(tube.center() + vec2(ball_x, 0.0), 0.07 * r, Color32::BLACK);
    painter.text(
        rect.left_top() + vec2(2.0, 2.0),
        Align2::LEFT_TOP,
        format!(
            "pitch {:+.0}°  bank {:+.0}°",
            me.pose.pitch.to_degrees(),
            me.pose.roll.to_degrees()
        ),
        FontId::proportional(0.09 * rect.width()),
        Color32::WHITE,
    );
}

/// Where a line through `p` along `d` crosses the circle about `c` of radius `r` (its ends, or `p` twice).
fn horizon_chord(c: Pos2, r: f32, p: Pos2, d: egui::Vec2) -> [Pos2; 2] {
    let m = p - c;
    let b = m.dot(d);
    let disc = b * b - (m.length_sq() - r * r);
    if disc <= 0.0 {
        return [p, p];
    }
    let s = disc.sqrt();
    [p + d * (-b - s), p + d * (-b + s)]
}

/// The convex hull of points (monotone chain), counter-clockwise.
fn convex_hull(mut points: Vec<Pos2>) -> Vec<Pos2> {
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let cross = |o: Pos2, a: Pos2, b: Pos2| (a - o).x * (b - o).y - (a - o).y * (b - o).x;
    let mut hull: Vec<Pos2> = Vec::with_capacity(points.len() + 1);
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Pos2>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// The stick's travel as a square (forward up, right to the right) with the stick as a dot (the head's
/// tilt it gave, a yellow ring), the ghost's as a blue ring, and the pedals as a bar beneath; the square.
fn stick_box(
    painter: &Painter,
    rect: Rect,
    me: &Reading,
    ghost: Option<&Reading>,
    hands: &Cockpit,
) -> Rect {
    let square = Rect::from_center_size(
        rect.center() - vec2(0.0, 0.08 * rect.height()),
        rect.size() * 0.66,
    );
    painter.rect_filled(square, 4.0, FACE);
    painter.rect_stroke(
        square,
        4.0,
        Stroke::new(2.0, palette::VERMILLION),
        egui::StrokeKind::Inside,
    );
    let at = |[pitch, roll]: [f64; 2]| {
        square.center()
            + vec2(
                (roll.clamp(-1.0, 1.0) * 0.5) as f32 * square.width(),
                (pitch.clamp(-1.0, 1.0) * 0.5) as f32 * square.height(),
            )
    };
    painter.line_segment(
        [square.center_top(), square.center_bottom()],
        Stroke::new(1.0, RIM),
    );
    painter.line_segment(
        [square.left_center(), square.right_center()],
        Stroke::new(1.0, RIM),
    );
    if let Some(g) = ghost {
        painter.circle_stroke(at(g.stick), 6.0, Stroke::new(2.0, GHOST));
    }
    painter.circle_filled(at([hands.stick_pitch, hands.stick_roll]), 6.0, NEEDLE);
    painter.circle_stroke(at(me.stick), 3.0, Stroke::new(1.5, palette::YELLOW));
    painter.text(
        square.center_top() + vec2(0.0, 2.0),
        Align2::CENTER_TOP,
        "forward",
        FontId::proportional(0.08 * rect.width()),
        Color32::from_gray(150),
    );
    let bar = Rect::from_center_size(
        pos2(rect.center().x, square.bottom() + 0.1 * rect.height()),
        vec2(square.width(), 0.06 * rect.height()),
    );
    painter.rect_filled(bar, 2.0, FACE);
    let x_of = |pedal: f64| bar.center().x + (pedal.clamp(-1.0, 1.0) * 0.5) as f32 * bar.width();
    if let Some(g) = ghost {
        painter.circle_stroke(
            pos2(x_of(g.pedal), bar.center().y),
            5.0,
            Stroke::new(2.0, GHOST),
        );
    }
    let x = x_of(hands.pedal);
    painter.line_segment(
        [pos2(x, bar.top() - 2.0), pos2(x, bar.bottom() + 2.0)],
        Stroke::new(3.0, NEEDLE),
    );
    painter.text(
        bar.center_bottom() + vec2(0.0, 2.0),
        Align2::CENTER_TOP,
        "pedals",
        FontId::proportional(0.08 * rect.width()),
        Color32::from_gray(150),
    );
    square
}

/// The throttle and the collective as bars, the pre-rotator and the brakes as lamps.
fn levers(ui: &mut egui::Ui, hands: &Cockpit) {
    let (lo, hi) = RANGES[4];
    ui.horizontal(|ui| {
        ui.add(
            egui::ProgressBar::new(hands.throttle as f32)
                .desired_width(110.0)
                .text(format!("throttle {:.0} %", 100.0 * hands.throttle)),
        );
        ui.add(
            egui::ProgressBar::new(((hands.collective_deg - lo) / (hi - lo)) as f32)
                .desired_width(110.0)
                .text(format!("collective {:.1}°", hands.collective_deg)),
        );
    });
    ui.horizontal(|ui| {
        for (name, on) in [
            ("pre-rotator (P)", hands.prerotator > 0.5),
            ("brakes (B)", hands.brake > 0.5),
        ] {
            let color = if on {
                palette::ORANGE
            } else {
                Color32::from_gray(70)
            };
            ui.label(
                egui::RichText::new(format!("{name} {}", if on { "on" } else { "off" }))
                    .color(color),
            );
        }
    });
}
