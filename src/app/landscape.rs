//! The objective's landscape: H(X) over two design parameters across their boxes, the others held at the
//! draft's values, flown with the BET model on a thread of its own in coarse-to-fine order, so the picture
//! covers the boxes at once and sharpens as it fills; cancellable. The infeasible part (the linear constraints)
//! is shaded, the draft, the latest optimization's start, optimum and path are marked, and a click takes that
//! point into the draft (undoable). `sweep` with the same two `--param` boxes and counts writes the same
//! values headless.

use super::action::Action;
use super::document::Document;
use super::jobs::FreeForm;
use super::plots::{self, LIMIT, palette};
use crate::optim::IterationRecord;
use crate::study::{Axis, Grid, Study, SweepPoint, coarse_to_fine};
use crate::viz::colormap::FieldScale;
use egui::{Color32, ColorImage, TextureHandle, TextureOptions};
use egui_plot::{Line, PlotImage, PlotPoint, Points};
use rayon::prelude::*;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::thread;

/// Points along each axis: the default and the range offered.
pub const DEFAULT_POINTS: usize = 25;
const POINTS_RANGE: (usize, usize) = (5, 61);
/// The thread flies this many points at once (in parallel), in the coarse-to-fine order.
const BATCH: usize = 8;
/// A failed flight's cell.
const FAILED: Color32 = Color32::from_rgb(120, 30, 30);

/// A landscape being computed or done.
struct Run {
    /// The two parameters' indices and the study flown.
    axes: (usize, usize),
    study: Arc<Study>,
    grid: Grid,
    points: Vec<Option<SweepPoint>>,
    /// Which computed point each cell shows, and that point's stride in the coarse-to-fine order: the finest
    /// so far whose block covers the cell.
    shown: Vec<Option<(usize, usize)>>,
    /// Whether each point meets the linear constraints (known before any flight).
    feasible: Vec<bool>,
    /// The stride of the coarse-to-fine level that flies each point.
    strides: Vec<usize>,
    done: usize,
    cancel: Arc<AtomicBool>,
    results: mpsc::Receiver<(usize, SweepPoint)>,
    texture: Option<TextureHandle>,
    dirty: bool,
}

pub struct Landscape {
    /// The parameters along x and y (indices into the study's).
    pub x: usize,
    pub y: usize,
    /// Points along each axis.
    pub points: usize,
    run: Option<Run>,
}

impl Default for Landscape {
    fn default() -> Self {
        Landscape {
            x: 0,
            y: 1,
            points: DEFAULT_POINTS,
            run: None,
        }
    }
}

impl Landscape {
    /// Starts computing the landscape of `study` (its parameters at the draft's values) over the two parameters
    /// chosen; a run under way is cancelled.
    pub fn start(&mut self, study: Arc<Study>, ctx: &egui::Context) {
        self.cancel();
        let n = self.points;
        let axis = |i: usize| {
            let p = &study.parameters[i];
            Axis {
                name: p.name.clone(),
                lo: p.min,
                hi: p.max,
                count: n,
            }
        };
        let Ok(grid) = study.sweep_grid(&[axis(self.x), axis(self.y)]) else {
            return;
        };
        let order = coarse_to_fine(n, n);
        let mut strides = vec![1; n * n];
        for &(k, stride) in &order {
            strides[k] = stride;
        }
        let problem = study.problem();
        let feasible = (0..grid.len())
            .map(|k| problem.is_feasible(&grid.params(k)))
            .collect();
        let cancel = Arc::new(AtomicBool::new(false));
        let (tx, results) = mpsc::channel();
        let (s, g, stop, ctx) = (study.clone(), grid.clone(), cancel.clone(), ctx.clone());
        // A thread that cannot start leaves the landscape empty.
        let _ = thread::Builder::new()
            .name("landscape".into())
            .spawn(move || {
                for batch in order.chunks(BATCH) {
                    if stop.load(Ordering::Relaxed) {
                        return;
                    }
                    let flown: Vec<(usize, SweepPoint)> = batch
                        .par_iter()
                        .map(|&(k, _)| (k, s.sweep_point(&g, k, &stop)))
                        .collect();
                    for point in flown {
                        if tx.send(point).is_err() {
                            return;
                        }
                    }
                    ctx.request_repaint();
                }
            });
        self.run = Some(Run {
            axes: (self.x, self.y),
            study,
            grid,
            points: vec![None; n * n],
            shown: vec![None; n * n],
            feasible,
            strides,
            done: 0,
            cancel,
            results,
            texture: None,
            dirty: true,
        });
    }

    pub fn cancel(&mut self) {
        if let Some(run) = &self.run {
            run.cancel.store(true, Ordering::Relaxed);
        }
    }

    pub fn is_running(&self) -> bool {
        self.run
            .as_ref()
            .is_some_and(|r| r.done < r.points.len() && !r.cancel.load(Ordering::Relaxed))
    }

    /// How many points are done, of how many.
    pub fn progress(&self) -> Option<(usize, usize)> {
        self.run.as_ref().map(|r| (r.done, r.points.len()))
    }

    /// The value of each point computed so far (the first parameter slowest), `None` where none yet.
    pub fn values(&self) -> Vec<Option<Result<f64, String>>> {
        self.run.as_ref().map_or(Vec::new(), |r| {
            r.points
                .iter()
                .map(|p| p.as_ref().map(|p| p.objective.clone()))
                .collect()
        })
    }

    /// The view: the parameter choice, the picture, its scale and what is marked on it. `doc` holds the draft
    /// (its study is made only when Compute is pressed), `history` the latest optimization's iterations of the
    /// same study, `bound` its free-form bound. Returns the point clicked.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        doc: &Document,
        history: Option<&[IterationRecord]>,
        bound: Option<&FreeForm>,
    ) -> Vec<Action> {
        let mut actions = Vec::new();
        let names: Vec<String> = doc
            .loaded()
            .parameters
            .iter()
            .map(|p| p.name.clone())
            .collect();
        self.x = self.x.min(names.len().saturating_sub(1));
        self.y = self.y.min(names.len().saturating_sub(1));
        if let Some(run) = &mut self.run {
            run.take();
        }
        ui.horizontal_wrapped(|ui| {
            for (label, pick) in [("x", &mut self.x), ("y", &mut self.y)] {
                let label = ui.label(label);
                egui::ComboBox::from_id_salt(label.id)
                    .selected_text(&names[*pick])
                    .width(60.0)
                    .show_ui(ui, |ui| {
                        for (i, n) in names.iter().enumerate() {
                            ui.selectable_value(pick, i, n);
                        }
                    })
                    .response
                    .labelled_by(label.id);
            }
            let points = ui.label("points");
            ui.add(egui::DragValue::new(&mut self.points).range(POINTS_RANGE.0..=POINTS_RANGE.1))
                .labelled_by(points.id);
            if self.is_running() {
                if ui.button("Cancel").clicked() {
                    self.cancel();
                }
            } else if ui
                .add_enabled(self.x != self.y, egui::Button::new("Compute"))
                .on_hover_text(
                    "H(X) with the BET model at every point, the others at the draft's values",
                )
                .clicked()
            {
                self.start(Arc::new(doc.study()), ui.ctx());
            }
            if let Some((done, total)) = self.progress() {
                ui.label(format!("{done} of {total} flights"));
            }
        });
        let Some(run) = &mut self.run else {
            ui.label(
                "Pick two parameters and press Compute: H(X) over their boxes, the others held at the draft's \
                 values.",
            );
            return actions;
        };
        let (range, texture) = run.picture(ui.ctx());
        let (ix, iy) = run.axes;
        let (ax, ay) = (&run.grid.axes[0], &run.grid.axes[1]);
        ui.label(format!(
            "H({:.0} m) from {:.2} m (dark) to {:.2} m (bright); shaded: outside the constraints; dark red: the \
             flight failed. Click to take a point into the draft.",
            run.study.setup.target_distance_m, range.0, range.1
        ));
        // The bound holds over any procedure: the landscape's brightest point is a share of it.
        if let Some(b) = bound {
            let h = b.optimization.optimized.objective_m;
            ui.strong(format!(
                "The free-form bound: {h:.2} m at X (on {} knots); this landscape's best is {:.0} % of it.",
                b.study.parameters.len() / 2,
                100.0 * range.1 / h
            ));
        }
        let half = |a: &Axis| 0.5 * (a.hi - a.lo) / (a.count.max(2) - 1) as f64;
        let response = plots::plot("landscape")
            .height(ui.available_height() - 8.0)
            .default_x_bounds(ax.lo - half(ax), ax.hi + half(ax))
            .default_y_bounds(ay.lo - half(ay), ay.hi + half(ay))
            .x_axis_label(format!(
                "{} [{}]",
                ax.name,
                crate::control::Takeoff::unit(&ax.name)
            ))
            .y_axis_label(format!(
                "{} [{}]",
                ay.name,
                crate::control::Takeoff::unit(&ay.name)
            ))
            .show(ui, |plot| {
                plot.image(PlotImage::new(
                    "H(X)",
                    texture.id(),
                    PlotPoint::new(0.5 * (ax.lo + ax.hi), 0.5 * (ay.lo + ay.hi)),
                    egui::vec2(
                        (ax.hi - ax.lo + 2.0 * half(ax)) as f32,
                        (ay.hi - ay.lo + 2.0 * half(ay)) as f32,
                    ),
                ));
                let at = |p: &[f64]| [p[ix], p[iy]];
                if let Some(history) = history.filter(|h| !h.is_empty()) {
                    let path: Vec<[f64; 2]> = history.iter().map(|it| at(&it.x)).collect();
                    plot.line(Line::new("optimizer's path", path.clone()).color(palette::GREY));
                    plot.points(
                        Points::new("start", vec![path[0]])
                            .radius(6.0)
                            .color(palette::SKY_BLUE),
                    );
                    if let Some(last) = path.last() {
                        plot.points(
                            Points::new("optimum", vec![*last])
                                .radius(6.0)
                                .color(palette::ORANGE),
                        );
                    }
                }
                let draft_at = at(&doc.draft.params);
                plot.points(
                    Points::new("draft", vec![draft_at])
                        .radius(5.0)
                        .shape(egui_plot::MarkerShape::Cross)
                        .color(LIMIT),
                );
                plot.response()
                    .clicked()
                    .then(|| plot.pointer_coordinate())
                    .flatten()
            });
        if let Some(p) = response.inner {
            let mut params = doc.draft.params.clone();
            let snap = |v: f64, a: &Axis| ((v.clamp(a.lo, a.hi)) * 100.0).round() / 100.0;
            params[ix] = snap(p.x, ax);
            params[iy] = snap(p.y, ay);
            actions.push(Action::UseParameters(params));
        }
        actions
    }
}

impl Run {
    /// The points the thread has flown since the last frame: each shown on the cells around it that only a
    /// coarser point covered.
    fn take(&mut self) {
        let (nx, ny) = (self.grid.axes[0].count, self.grid.axes[1].count);
        while let Ok((k, point)) = self.results.try_recv() {
            let (i0, j0) = (k / ny, k % ny);
            let stride = self.strides[k];
            for i in i0..(i0 + stride).min(nx) {
                for j in j0..(j0 + stride).min(ny) {
                    let cell = &mut self.shown[i * ny + j];
                    if cell.is_none_or(|(_, s)| s > stride) {
                        *cell = Some((k, stride));
                    }
                }
            }
            self.points[k] = Some(point);
            self.done += 1;
            self.dirty = true;
        }
    }

    /// The picture (a pixel per point, x right and y up) and the value range its colours span.
    fn picture(&mut self, ctx: &egui::Context) -> ((f64, f64), TextureHandle) {
        let values: Vec<f64> = self
            .points
            .iter()
            .flatten()
            .filter_map(|p| p.objective.as_ref().ok().copied())
            .collect();
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        // One value (or none yet) spans a metre around it.
        let range = match (values.is_empty(), lo < hi) {
            (true, _) => (0.0, 1.0),
            (false, true) => (lo, hi),
            (false, false) => (lo - 0.5, lo + 0.5),
        };
        let image = self.dirty.then(|| self.image(range));
        self.dirty = false;
        let texture = self.texture.get_or_insert_with(|| {
            ctx.load_texture(
                "landscape",
                ColorImage::filled([1, 1], Color32::BLACK),
                TextureOptions::NEAREST,
            )
        });
        if let Some(image) = image {
            texture.set(image, TextureOptions::NEAREST);
        }
        (range, texture.clone())
    }

    /// A pixel per point, x right and y up: each cell the colour of the point it shows, dimmed outside the
    /// constraints.
    fn image(&self, range: (f64, f64)) -> ColorImage {
        let scale = FieldScale {
            name: "H(X)",
            unit: "m",
            range,
        };
        let (nx, ny) = (self.grid.axes[0].count, self.grid.axes[1].count);
        let mut image = ColorImage::filled([nx, ny], Color32::from_gray(30));
        for i in 0..nx {
            for j in 0..ny {
                let shown = self.shown[i * ny + j].and_then(|(k, _)| self.points[k].as_ref());
                let Some(point) = shown else { continue };
                let mut color = match &point.objective {
                    Ok(h) => {
                        let [r, g, b] = scale.color(*h);
                        Color32::from_rgb(r, g, b)
                    }
                    Err(_) => FAILED,
                };
                if !self.feasible[i * ny + j] {
                    color = color.gamma_multiply(0.35);
                }
                // Rows run down the image, y up the plot.
                image[(i, ny - 1 - j)] = color;
            }
        }
        image
    }
}
