//! Distances from a position to obstacle bodies, with their gradients.
//!
//! The repulsive law needs ρ (distance to the body's boundary) and ∇ρ (the unit direction away
//! from the body). Both are computed here once per shape; `shaders/model.wgsl` mirrors these
//! functions line for line. [`influence_outline`], the curve ρ = ρ0 that figures draw, is
//! CPU-only.

use glam::DVec2;

/// Axis-aligned world rectangle, y-up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub min: DVec2,
    pub max: DVec2,
}

impl Bounds {
    pub fn contains(&self, p: DVec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    pub fn size(&self) -> DVec2 {
        self.max - self.min
    }
}

/// The shape of an obstacle's body.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    Point {
        center: DVec2,
    },
    Circle {
        center: DVec2,
        radius: f64,
    },
    /// Convex, vertices in counter-clockwise order (validation reorders clockwise input), grown
    /// by `rounding`: every point within that distance of the polygon, as a robot of radius
    /// `rounding` sees the polygon (0 for a polygon as written).
    Polygon {
        vertices: Vec<DVec2>,
        rounding: f64,
    },
}

/// Signed distance from `q` to the body's boundary (negative inside) and the unit vector along
/// which that distance grows fastest. At a point obstacle's exact centre the direction is zero:
/// the repulsion has no defined direction there, and a zero keeps every force finite.
///
/// Inlined: it is the innermost call of every field evaluation and planner step.
#[inline]
pub fn distance_and_normal(shape: &Shape, q: DVec2) -> (f64, DVec2) {
    match shape {
        Shape::Point { center } => radial(q, *center, 0.0),
        Shape::Circle { center, radius } => radial(q, *center, *radius),
        Shape::Polygon { vertices, rounding } => {
            let (d, normal) = polygon(vertices, q);
            (d - rounding, normal)
        }
    }
}

#[inline]
pub fn signed_distance(shape: &Shape, q: DVec2) -> f64 {
    distance_and_normal(shape, q).0
}

#[inline]
fn radial(q: DVec2, center: DVec2, radius: f64) -> (f64, DVec2) {
    let offset = q - center;
    let r = offset.length();
    let normal = if r > 0.0 { offset / r } else { DVec2::ZERO };
    (r - radius, normal)
}

/// One edge a→b of a convex polygon with what a distance to it needs: the edge vector, its
/// outward unit normal and its squared length. [`PreparedShape`] keeps them from evaluation to
/// evaluation; made on the fly or kept, they are the same numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    a: DVec2,
    edge: DVec2,
    outward: DVec2,
    length_squared: f64,
}

impl Edge {
    #[inline]
    fn new(a: DVec2, b: DVec2) -> Edge {
        let edge = b - a;
        Edge {
            a,
            edge,
            outward: DVec2::new(edge.y, -edge.x).normalize(),
            length_squared: edge.length_squared(),
        }
    }
}

/// The edges of a polygon's vertices, in order, the last closing it.
fn edges(vertices: &[DVec2]) -> impl Iterator<Item = Edge> + '_ {
    (0..vertices.len()).map(|i| Edge::new(vertices[i], vertices[(i + 1) % vertices.len()]))
}

/// Convex polygon, counter-clockwise. Outside: the distance to the nearest boundary point.
/// Inside: minus the distance to the nearest edge, with that edge's outward normal.
fn polygon(vertices: &[DVec2], q: DVec2) -> (f64, DVec2) {
    polygon_edges(edges(vertices), q)
}

#[inline]
fn polygon_edges(edges: impl Iterator<Item = Edge>, q: DVec2) -> (f64, DVec2) {
    let mut inside = true;
    // The nearest boundary point is kept by squared distance: the root is taken once, at the
    // end, and where two squares are too close to order their roots by
    // ([`crate::roots::nearer`]).
    let mut best_squared = f64::INFINITY;
    let mut best_outside_offset = DVec2::ZERO;
    let mut best_inside = f64::INFINITY;
    let mut best_inside_normal = DVec2::ZERO;
    for Edge {
        a,
        edge,
        outward,
        length_squared,
    } in edges
    {
        let height = (q - a).dot(outward);
        if height > 0.0 {
            inside = false;
        }
        let t = ((q - a).dot(edge) / length_squared).clamp(0.0, 1.0);
        let offset = q - (a + edge * t);
        let squared = offset.length_squared();
        if crate::roots::nearer(squared, best_squared) {
            best_squared = squared;
            best_outside_offset = offset;
        }
        if -height < best_inside {
            best_inside = -height;
            best_inside_normal = outward;
        }
    }
    let best_outside = best_squared.sqrt();
    // On the boundary itself (a vertex, by round-off "outside") the offset is zero and has no
    // direction: the nearest edge's normal does.
    if inside || best_outside == 0.0 {
        (-best_inside, best_inside_normal)
    } else {
        (best_outside, best_outside_offset / best_outside)
    }
}

/// A body's shape with what every distance to it recomputes done once: a polygon's edges. Its
/// [`PreparedShape::distance_and_normal`] is [`distance_and_normal`] of the shape, bit for bit;
/// the planner asks it at every step, so a polygon's edge normals are not normalised again.
#[derive(Debug, Clone, PartialEq)]
pub enum PreparedShape {
    Radial {
        center: DVec2,
        radius: f64,
    },
    /// With the centroid of its vertices and the radius about it that holds the body.
    Polygon {
        edges: Vec<Edge>,
        rounding: f64,
        centre: DVec2,
        extent: f64,
    },
}

impl PreparedShape {
    pub fn new(shape: &Shape) -> PreparedShape {
        match shape {
            Shape::Point { center } => PreparedShape::Radial {
                center: *center,
                radius: 0.0,
            },
            Shape::Circle { center, radius } => PreparedShape::Radial {
                center: *center,
                radius: *radius,
            },
            Shape::Polygon { vertices, rounding } => {
                let centre = vertices.iter().copied().sum::<DVec2>() / vertices.len() as f64;
                let corners = vertices.iter().map(|v| v.distance(centre));
                PreparedShape::Polygon {
                    edges: edges(vertices).collect(),
                    rounding: *rounding,
                    centre,
                    extent: corners.fold(0.0, f64::max) + rounding,
                }
            }
        }
    }

    /// Whether the signed distance from `q` is surely more than `reach` (> 0): a body that far
    /// neither holds, repels nor turns a robot there. Told from squares, without a square root:
    /// a disc's or a point's distance comes from the same offset; a polygon lies within its
    /// extent of its centre, and is taken as reaching a billionth of the coordinates' size
    /// farther, far more than its distance's round-off. False, not known, where it is close.
    #[inline]
    pub fn beyond(&self, q: DVec2, reach: f64) -> bool {
        use crate::roots::sqrt_well_above;
        match self {
            PreparedShape::Radial { center, radius } => {
                sqrt_well_above((q - *center).length_squared(), radius + reach)
            }
            PreparedShape::Polygon { centre, extent, .. } => {
                let size = q.abs().max_element() + centre.abs().max_element() + extent;
                let slack = 1e-9 * size;
                sqrt_well_above((q - *centre).length_squared(), extent + reach + slack)
            }
        }
    }

    #[inline]
    pub fn distance_and_normal(&self, q: DVec2) -> (f64, DVec2) {
        match self {
            PreparedShape::Radial { center, radius } => radial(q, *center, *radius),
            PreparedShape::Polygon {
                edges, rounding, ..
            } => {
                let (d, normal) = polygon_edges(edges.iter().copied(), q);
                (d - rounding, normal)
            }
        }
    }
}

/// The closed curve at distance `rho0` (an obstacle's influence distance ρ0) from the body's
/// boundary: a circle, or for a convex polygon its edges pushed out by ρ0 joined by arcs about
/// the vertices. Figures draw it as the ring where the repulsion starts; it lives here because it
/// is the level set ρ = ρ0 of [`signed_distance`], not anything about drawing.
pub fn influence_outline(shape: &Shape, rho0: f64) -> Vec<DVec2> {
    const ARC_STEPS: usize = 96;
    let circle = |c: DVec2, r: f64| -> Vec<DVec2> {
        (0..=ARC_STEPS * 2)
            .map(|k| {
                c + r * DVec2::from_angle(k as f64 * std::f64::consts::TAU / (ARC_STEPS * 2) as f64)
            })
            .collect()
    };
    match shape {
        Shape::Point { center } => circle(*center, rho0),
        Shape::Circle { center, radius } => circle(*center, radius + rho0),
        Shape::Polygon { vertices, rounding } => {
            let rho0 = rho0 + rounding;
            let n = vertices.len();
            // Counter-clockwise vertices: the outward normal of edge a→b is (b − a) turned clockwise.
            let normal = |i: usize| {
                let e = vertices[(i + 1) % n] - vertices[i];
                DVec2::new(e.y, -e.x).normalize_or_zero()
            };
            let mut points = Vec::new();
            for (i, &vertex) in vertices.iter().enumerate() {
                let (n0, n1) = (normal((i + n - 1) % n), normal(i));
                let (a0, mut a1) = (n0.to_angle(), n1.to_angle());
                if a1 < a0 {
                    a1 += std::f64::consts::TAU;
                }
                let steps = ((a1 - a0) / std::f64::consts::TAU * ARC_STEPS as f64)
                    .ceil()
                    .max(1.0) as usize;
                points.extend((0..=steps).map(|k| {
                    vertex + rho0 * DVec2::from_angle(a0 + (a1 - a0) * k as f64 / steps as f64)
                }));
            }
            points.push(points[0]);
            points
        }
    }
}

/// Checks that the vertices form a convex polygon with positive area and returns them in
/// counter-clockwise order. The error is a sentence for the scene validator.
pub(crate) fn convex_ccw(vertices: &[DVec2]) -> Result<Vec<DVec2>, String> {
    if vertices.len() < 3 {
        return Err(format!(
            "a polygon needs at least 3 vertices, got {}",
            vertices.len()
        ));
    }
    let doubled_area: f64 = (0..vertices.len())
        .map(|i| vertices[i].perp_dot(vertices[(i + 1) % vertices.len()]))
        .sum();
    if doubled_area.abs() <= f64::EPSILON * scale(vertices).powi(2) {
        return Err("the polygon has no area (its vertices are collinear or repeated)".into());
    }
    let mut ccw = vertices.to_vec();
    if doubled_area < 0.0 {
        ccw.reverse();
    }
    let n = ccw.len();
    for i in 0..n {
        let (a, b, c) = (ccw[i], ccw[(i + 1) % n], ccw[(i + 2) % n]);
        if a == b {
            return Err(format!("vertex {} repeats the one before it", (i + 1) % n));
        }
        if (b - a).perp_dot(c - b) <= 0.0 {
            return Err(format!(
                "the polygon is not strictly convex at vertex {:?}; split it into convex parts",
                b.to_array()
            ));
        }
    }
    Ok(ccw)
}

fn scale(vertices: &[DVec2]) -> f64 {
    vertices
        .iter()
        .map(|v| v.abs().max_element())
        .fold(1.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Shape {
        Shape::Polygon {
            vertices: vec![
                DVec2::new(0.0, 0.0),
                DVec2::new(2.0, 0.0),
                DVec2::new(2.0, 2.0),
                DVec2::new(0.0, 2.0),
            ],
            rounding: 0.0,
        }
    }

    #[test]
    fn polygon_distances() {
        let (d, n) = distance_and_normal(&square(), DVec2::new(3.0, 1.0));
        assert!((d - 1.0).abs() < 1e-12 && (n - DVec2::X).length() < 1e-12);
        let (d, n) = distance_and_normal(&square(), DVec2::new(3.0, 3.0));
        assert!((d - 2f64.sqrt()).abs() < 1e-12);
        assert!((n - DVec2::new(1.0, 1.0).normalize()).length() < 1e-12);
        let (d, n) = distance_and_normal(&square(), DVec2::new(1.0, 0.5));
        assert!((d + 0.5).abs() < 1e-12 && (n + DVec2::Y).length() < 1e-12);
    }

    #[test]
    fn influence_outline_of_a_square_keeps_its_distance() {
        let square = Shape::Polygon {
            vertices: vec![DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y],
            rounding: 0.0,
        };
        for p in influence_outline(&square, 0.5) {
            let d = signed_distance(&square, p);
            assert!((d - 0.5).abs() < 1e-3, "{p} is {d} from the square");
        }
    }

    #[test]
    fn convexity_is_checked() {
        let cw = [
            DVec2::new(0.0, 0.0),
            DVec2::new(0.0, 1.0),
            DVec2::new(1.0, 0.0),
        ];
        let ccw = convex_ccw(&cw).unwrap();
        assert_eq!(ccw[0], DVec2::new(1.0, 0.0));
        let dart = [
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(1.0, 1.0),
        ];
        assert!(convex_ccw(&dart)
            .unwrap_err()
            .contains("not strictly convex"));
        assert!(convex_ccw(&cw[..2]).is_err());
    }
}
