//! Posture snapshots in the layout of the paper's figure 6: the robot drawn from its
//! collision shapes in orthographic side (x right, z up, seen from -y) and top (x right,
//! y up, seen from above) views, with the reproduced (blue) and desired (green) ellipsoids
//! at the hand. Each shape is drawn as the convex hull of its projected surface points
//! ([`Geometry::hull_points`](crate::scene::Geometry::hull_points)), far shapes first; an
//! ellipsoid `{c + s M^1/2 u}` projects on a coordinate plane as the ellipse of the 2 x 2
//! sub-matrix of `s^2 M` ([`crate::ellipsoid::projected_ellipse`]). Every panel shares one metric scale
//! per view, so that postures compare pixel for pixel.

use nalgebra::{Matrix3, Point3, Vector2, Vector3};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::ellipsoid::projected_ellipse;
use crate::kinematics::{Data, Model};
use crate::plot::{FONT_FAMILY, Figure, PlotError};
use crate::scene::{
    Posture, RobotShapes, SceneError, ellipsoid_center, posed_shapes, support_polygon,
};

/// An orthographic view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// From -y: x to the right, z up.
    Side,
    /// From above: x to the right, y up.
    Top,
}

impl View {
    /// The world axes drawn horizontally and vertically.
    fn axes(self) -> (usize, usize) {
        match self {
            View::Side => (0, 2),
            View::Top => (0, 1),
        }
    }

    /// How near a point is to the viewer (drawn later when nearer).
    fn nearness(self, p: &Point3<f64>) -> f64 {
        match self {
            View::Side => -p.y,
            View::Top => p.z,
        }
    }

    fn label(self) -> &'static str {
        match self {
            View::Side => "side (x, z)",
            View::Top => "top (x, y)",
        }
    }
}

/// One posture of a snapshot figure: its label, the world hull points of every shape (with
/// its link name) and the ellipsoids at the hand.
#[derive(Debug, Clone)]
pub struct Panel {
    /// The title of the panel (`start, t = 0.00 s`, ...).
    pub label: String,
    /// Per shape, its link and its hull points in the world.
    pub shapes: Vec<(String, Vec<Point3<f64>>)>,
    /// The reproduced and the desired ellipsoid as (centre, `s^2 M`), when known.
    pub ellipsoids: Option<(Vector3<f64>, Matrix3<f64>, Matrix3<f64>)>,
}

/// Where a view of a panel lies in the figure and how world points map to its pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewFrame {
    /// The panel's index.
    pub panel: usize,
    /// The view.
    pub view: View,
    /// Pixel of the world point with zero horizontal and vertical coordinates.
    origin: (f64, f64),
    /// Pixels per metre.
    scale: f64,
}

impl ViewFrame {
    /// The pixel (x right, y down) of the world point `p`.
    pub fn to_pixel(&self, p: &Point3<f64>) -> (i32, i32) {
        let (h, v) = self.view.axes();
        (
            (self.origin.0 + self.scale * p[h]).round() as i32,
            (self.origin.1 - self.scale * p[v]).round() as i32,
        )
    }
}

/// The reproduced and desired ellipsoid matrices `M`, `M_hat` of a posture and their
/// drawing scale s (m per unit of `sqrt(l)`).
pub type PostureEllipsoids = (Matrix3<f64>, Matrix3<f64>, f64);

/// Posture snapshots: one panel per posture, each with a side and a top view.
#[derive(Debug, Clone)]
pub struct Snapshots {
    /// The panels, left to right.
    pub panels: Vec<Panel>,
}

/// Pixel height of a panel's title row (the views are below it).
pub const TITLE_HEIGHT: u32 = 30;
/// Pixel margin around each view.
const MARGIN: f64 = 12.0;

impl Snapshots {
    /// The panels of `postures` (label, posture, and the reproduced and desired ellipsoid
    /// matrices with their drawing scale), the robot's `shapes` posed by forward kinematics
    /// on `model`; the ellipsoids are centred on the mean of the links `hands`.
    pub fn new(
        model: &Model,
        shapes: &RobotShapes,
        postures: &[(String, Posture, Option<PostureEllipsoids>)],
        hands: &[crate::kinematics::LinkId],
    ) -> Result<Snapshots, SceneError> {
        let mut data = Data::new(model);
        let local: Vec<Vec<Point3<f64>>> = shapes
            .shapes
            .iter()
            .map(|s| s.geometry.hull_points())
            .collect();
        let mut panels = Vec::with_capacity(postures.len());
        for (label, posture, ellipsoids) in postures {
            let poses = posed_shapes(model, &mut data, shapes, &posture.configuration)?;
            let world = shapes
                .shapes
                .iter()
                .zip(&poses)
                .zip(&local)
                .map(|((s, pose), points)| {
                    (
                        s.link_name.clone(),
                        points.iter().map(|p| pose * p).collect(),
                    )
                })
                .collect();
            let hand_positions: Vec<Vector3<f64>> = hands
                .iter()
                .map(|&h| crate::kinematics::link_pose(&data, h).translation.vector)
                .collect();
            let center = ellipsoid_center(&hand_positions);
            panels.push(Panel {
                label: label.clone(),
                shapes: world,
                ellipsoids: ellipsoids.map(|(m, md, s)| (center, s * s * m, s * s * md)),
            });
        }
        Ok(Snapshots { panels })
    }

    /// The frames of every view of every panel in a figure of `size` pixels: the panels
    /// side by side, each split into its side (left) and top (right) view under a title
    /// row; one scale for all views, fitted to every panel's shapes and ellipsoids.
    pub fn layout(&self, size: (u32, u32)) -> Vec<ViewFrame> {
        let view_px = self.view_width(size);
        let view_w = f64::from(view_px) - 2.0 * MARGIN;
        let view_h = f64::from(size.1.saturating_sub(TITLE_HEIGHT)) - 2.0 * MARGIN;
        let mut frames = Vec::new();
        // The world extent of each view over all panels.
        let extent = |view: View| {
            let (h, v) = view.axes();
            let mut lo = Vector2::repeat(f64::INFINITY);
            let mut hi = Vector2::repeat(f64::NEG_INFINITY);
            let mut add = |x: f64, y: f64| {
                lo = lo.inf(&Vector2::new(x, y));
                hi = hi.sup(&Vector2::new(x, y));
            };
            for panel in &self.panels {
                for (_, points) in &panel.shapes {
                    for p in points {
                        add(p[h], p[v]);
                    }
                }
                if let Some((c, m, md)) = &panel.ellipsoids {
                    for e in [m, md] {
                        let (rx, ry) = (e[(h, h)].max(0.0).sqrt(), e[(v, v)].max(0.0).sqrt());
                        add(c[h] - rx, c[v] - ry);
                        add(c[h] + rx, c[v] + ry);
                    }
                }
            }
            if view == View::Side {
                // The ground line is in the side view.
                lo.y = lo.y.min(0.0);
                hi.y = hi.y.max(0.0);
            }
            (lo, hi)
        };
        let views = [View::Side, View::Top];
        let extents = views.map(extent);
        // One scale: the largest that fits both views.
        let scale = extents
            .iter()
            .map(|(lo, hi)| {
                let d = (hi - lo).map(|x| x.max(1e-6));
                (view_w / d.x).min(view_h / d.y)
            })
            .fold(f64::INFINITY, f64::min);
        let scale = if scale.is_finite() { scale } else { 1.0 };
        for panel in 0..self.panels.len() {
            for (k, (&view, (lo, hi))) in views.iter().zip(&extents).enumerate() {
                let x0 = f64::from((2 * panel + k) as u32 * view_px) + MARGIN;
                let y0 = f64::from(TITLE_HEIGHT) + MARGIN;
                // Centre the world extent in the view's box.
                let cx = (lo.x + hi.x) / 2.0;
                let cy = (lo.y + hi.y) / 2.0;
                frames.push(ViewFrame {
                    panel,
                    view,
                    origin: (
                        x0 + view_w / 2.0 - scale * cx,
                        y0 + view_h / 2.0 + scale * cy,
                    ),
                    scale,
                });
            }
        }
        frames
    }

    /// The width in pixels of one view in a figure of `size` pixels (a whole number, so
    /// that equal postures give equal pixels in every panel); a panel is two views wide.
    pub fn view_width(&self, size: (u32, u32)) -> u32 {
        size.0 / (2 * self.panels.len().max(1) as u32)
    }

    /// Draws the panels on `area` (in its own pixel coordinates).
    pub fn draw_on<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), PlotError> {
        let size = area.dim_in_pixel();
        let view_px = self.view_width(size) as i32;
        let panel_w = 2 * view_px;
        for (p, panel) in self.panels.iter().enumerate() {
            area.draw(&Text::new(
                panel.label.clone(),
                (p as i32 * panel_w + 10, 6),
                (FONT_FAMILY, 17).into_font().color(&BLACK),
            ))
            .map_err(PlotError::draw)?;
        }
        for frame in self.layout(size) {
            let panel = &self.panels[frame.panel];
            let (h, v) = frame.view.axes();
            let view_x = view_px * (2 * frame.panel + usize::from(frame.view == View::Top)) as i32;
            area.draw(&Text::new(
                frame.view.label(),
                (view_x + 10, TITLE_HEIGHT as i32 - 4),
                (FONT_FAMILY, 13).into_font().color(&BLACK.mix(0.7)),
            ))
            .map_err(PlotError::draw)?;
            if frame.view == View::Side {
                // The ground line, z = 0, under the whole view.
                let left = frame.to_pixel(&Point3::new(-1e3, 0.0, 0.0));
                let right = frame.to_pixel(&Point3::new(1e3, 0.0, 0.0));
                let (a, b) = (view_x, view_x + view_px);
                area.draw(&PathElement::new(
                    [(left.0.max(a), left.1), (right.0.min(b), right.1)],
                    BLACK.mix(0.6).stroke_width(2),
                ))
                .map_err(PlotError::draw)?;
            }
            let mut order: Vec<(f64, usize)> = panel
                .shapes
                .iter()
                .enumerate()
                .map(|(i, (_, points))| {
                    let near = points.iter().map(|p| frame.view.nearness(p)).sum::<f64>()
                        / points.len().max(1) as f64;
                    (near, i)
                })
                .collect();
            order.sort_by(|a, b| a.0.total_cmp(&b.0));
            for (_, i) in order {
                let points: Vec<Vector2<f64>> = panel.shapes[i]
                    .1
                    .iter()
                    .map(|p| Vector2::new(p[h], p[v]))
                    .collect();
                let outline: Vec<(i32, i32)> = convex_hull_2d(&points)
                    .iter()
                    .map(|q| {
                        let mut p = Point3::origin();
                        p[h] = q.x;
                        p[v] = q.y;
                        frame.to_pixel(&p)
                    })
                    .collect();
                if outline.len() < 3 {
                    continue;
                }
                area.draw(&Polygon::new(
                    outline.clone(),
                    RGBColor(200, 200, 205).filled(),
                ))
                .map_err(PlotError::draw)?;
                let mut closed = outline;
                closed.push(closed[0]);
                area.draw(&PathElement::new(
                    closed,
                    RGBColor(60, 60, 70).stroke_width(1),
                ))
                .map_err(PlotError::draw)?;
            }
            if let Some((c, m, md)) = &panel.ellipsoids {
                let place = |e: &Matrix3<f64>| -> Vec<(i32, i32)> {
                    projected_ellipse(e, h, v, 64)
                        .into_iter()
                        .map(|(x, y)| {
                            let mut p = Point3::from(*c);
                            p[h] += x;
                            p[v] += y;
                            frame.to_pixel(&p)
                        })
                        .collect()
                };
                area.draw(&Polygon::new(place(md), GREEN.mix(0.35).filled()))
                    .map_err(PlotError::draw)?;
                area.draw(&PathElement::new(place(m), BLUE.stroke_width(2)))
                    .map_err(PlotError::draw)?;
            }
        }
        Ok(())
    }
}

impl Figure for Snapshots {
    fn size(&self) -> (u32, u32) {
        (1400, 420)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        self.draw_on(root)
    }
}

/// The convex hull of 2-D points, counter-clockwise (Andrew's monotone chain).
fn convex_hull_2d(points: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    let feet: Vec<Vector3<f64>> = points.iter().map(|p| Vector3::new(p.x, p.y, 0.0)).collect();
    support_polygon(&feet)
}
