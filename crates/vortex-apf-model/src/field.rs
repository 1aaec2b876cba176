//! The potential-field model in f64: the reference every other evaluator is tested against.
//!
//! The model is the one of "Vortex Artificial Potential Field for Mobile Robot Path Planning";
//! equation numbers here and at each function are that paper's. Terms, in the order their f32
//! twin `shaders/model.wgsl` computes them:
//! - attractive: U_a and F_a = −∇U_a (eq. 1–2, or the conic / hybrid laws, which the paper
//!   does not have);
//! - repulsive, per obstacle: U_r and F_r = −∇U_r (eq. 3–6), zero beyond ρ0; ρ is the distance
//!   to the obstacle's body (eq. 4–5 for a point obstacle), clamped below at ρ_min;
//! - vortex, per obstacle: F_v = ±F_r turned by 90° (eq. 10), "+" being counter-clockwise;
//! - totals: U_t = U_a + Σ U_r (eq. 7) and F_t = F_a + Σ (the mode's share of F_r, F_v): eq. 9
//!   in conventional mode, where F_t = −∇U_t (eq. 8), with F_v in place of F_r in vortex mode.
//!
//! The vortex field is not the gradient of anything, so U_t is the same landscape in every mode:
//! it is what the robot circulates around in vortex mode and descends in conventional mode.

use glam::DVec2;

use crate::geometry::distance_and_normal;
use crate::remedies;
use crate::scene::{AttractiveLaw, Direction, FieldMode, Gains, Obstacle, Scene};

/// Every term of the model at one position.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    pub u_a: f64,
    pub u_r: f64,
    pub u_t: f64,
    pub f_a: DVec2,
    pub f_r: DVec2,
    pub f_v: DVec2,
    pub f_t: DVec2,
}

/// Sign of the vortex turn: +1 counter-clockwise (eq. 10's "+"), −1 clockwise.
pub(crate) const CCW: f64 = 1.0;
pub(crate) const CW: f64 = -1.0;

/// U_a and F_a at `q`: for the quadratic law, eq. 1 (U_a = ½ k_a |q − q_g|²) and eq. 2
/// (F_a = −∇U_a) of "Vortex Artificial Potential Field for Mobile Robot Path Planning". The
/// conic and hybrid laws are this crate's additions; F_a is −∇U_a for them too.
pub fn attractive(gains: &Gains, goal: DVec2, q: DVec2) -> (f64, DVec2) {
    let offset = q - goal;
    let d = offset.length();
    let quadratic = || (0.5 * gains.k_a * d * d, -gains.k_a * offset);
    // Beyond the switch distance the pull has constant size k_a·d_star (continuous with the
    // quadratic law at d = d_star); the conic law is the same with d_star = 1.
    let conic = |d_star: f64| {
        let direction = if d > 0.0 { offset / d } else { DVec2::ZERO };
        (gains.k_a * d_star * d, -gains.k_a * d_star * direction)
    };
    match gains.attractive {
        AttractiveLaw::Quadratic => quadratic(),
        AttractiveLaw::Conic => conic(1.0),
        AttractiveLaw::Hybrid if d <= gains.d_star => quadratic(),
        AttractiveLaw::Hybrid => {
            let (u, f) = conic(gains.d_star);
            (u - 0.5 * gains.k_a * gains.d_star * gains.d_star, f)
        }
    }
}

/// U_r and F_r of one obstacle at `q`: eq. 3 (U_r = ½ k_r (1/ρ − 1/ρ0)² within ρ0, zero beyond)
/// and eq. 6 (F_r = −∇U_r) of "Vortex Artificial Potential Field for Mobile Robot Path
/// Planning", with ρ the distance from `q` to the obstacle's body (eq. 4–5 for a point). ρ is
/// clamped below at ρ_min, so both stay finite inside bodies and at a point obstacle's centre
/// (where the direction, and so F_r, is zero).
pub fn repulsive(gains: &Gains, obstacle: &Obstacle, q: DVec2) -> (f64, DVec2) {
    let (distance, away) = distance_and_normal(&obstacle.shape, q);
    repulsion(gains, distance, away, obstacle.rho0)
}

/// Eq. 3 and 6 from a body's signed distance and the unit vector away from it, whatever the
/// body: a geometric obstacle or a map component.
pub fn repulsion(gains: &Gains, distance: f64, away: DVec2, rho0: f64) -> (f64, DVec2) {
    let rho = distance.max(gains.rho_min);
    if rho > rho0 {
        return (0.0, DVec2::ZERO);
    }
    let excess = 1.0 / rho - 1.0 / rho0;
    let u = 0.5 * gains.k_r * excess * excess;
    let f = gains.k_r * excess / (rho * rho) * away;
    (u, f)
}

/// F_v from F_r: eq. 10 of "Vortex Artificial Potential Field for Mobile Robot Path Planning",
/// F_v = ±(∂U_r/∂y, −∂U_r/∂x), which is F_r = −∇U_r turned by 90°: counter-clockwise for
/// `sign` = +1 (the equation's "+"), clockwise for −1. Same size as F_r, new direction.
pub fn vortex(f_r: DVec2, sign: f64) -> DVec2 {
    sign * f_r.perp()
}

/// The static side rule of `auto`: turn toward the side of the obstacle–goal line the robot is
/// on, so it goes round by the shorter way. Exactly on the line (the SAROG case), clockwise.
pub(crate) fn side_sign(centre: DVec2, goal: DVec2, q: DVec2) -> f64 {
    let o = centre;
    let to_robot = q - o;
    let to_goal = goal - o;
    let side = to_robot.perp_dot(to_goal);
    // Relative tolerance, so the tie-break does not depend on where the scene sits in the plane.
    let tie = 1e-9 * to_robot.length() * to_goal.length();
    if side > tie {
        CCW
    } else {
        CW
    }
}

/// The fixed sign of a direction, or the side rule for `auto` about a body's `centre` (a
/// geometric obstacle's centroid, a map component's mean cell centre).
pub(crate) fn direction_sign(direction: Direction, centre: DVec2, goal: DVec2, q: DVec2) -> f64 {
    match direction {
        Direction::Cw => CW,
        Direction::Ccw => CCW,
        Direction::Auto => side_sign(centre, goal, q),
    }
}

/// The field at `q` with the scene's mode and direction, `auto` by the static side rule: the
/// totals of eq. 7–10, as `evaluate_with_signs` computes them. This visits every obstacle:
/// it is the reference; the planner and the CPU grids evaluate through
/// `obstacle_index::ObstacleIndex`, which gives the same sample from the nearby ones.
pub fn evaluate(scene: &Scene, q: DVec2) -> Sample {
    let direction = scene.field.direction;
    evaluate_with_signs(scene, q, |_, centre| {
        direction_sign(direction, centre, scene.goal, q)
    })
}

/// The field at `q` with the vortex sign of body `i` given by `sign(i, centre)`; the planner
/// uses this to keep the signs it latched. Bodies are the geometric obstacles, then the map's
/// components (body `obstacles.len() + c` is component c), each within its own influence.
///
/// The totals of "Vortex Artificial Potential Field for Mobile Robot Path Planning":
/// U_t = U_a + Σ U_r (eq. 7) in every mode; F_t = F_a + Σ F_r (eq. 9, equal to −∇U_t as in
/// eq. 8) in conventional mode, F_a + Σ F_v (eq. 10's field in place of the repulsion) in
/// vortex mode, and F_a + Σ (F_r + F_v) in hybrid mode.
pub(crate) fn evaluate_with_signs(
    scene: &Scene,
    q: DVec2,
    sign: impl FnMut(usize, DVec2) -> f64,
) -> Sample {
    evaluate_among(scene, 0..scene.obstacles.len(), q, sign)
}

/// [`evaluate_with_signs`] with the sum over the geometric obstacles `candidates` only (the map's
/// components are found by [`crate::map::MapBodies::near`] as before). Obstacles out of reach
/// add nothing — their terms are skipped, not added as zeros — so when `candidates` is ascending
/// and holds every obstacle within its ρ0 of `q`, the sample is the one over all obstacles, bit
/// for bit. The spatial index, `obstacle_index::ObstacleIndex`, supplies such candidates.
pub(crate) fn evaluate_among(
    scene: &Scene,
    candidates: impl IntoIterator<Item = usize>,
    q: DVec2,
    mut sign: impl FnMut(usize, DVec2) -> f64,
) -> Sample {
    if let Some(whole) = whole_field(scene, q) {
        return whole;
    }
    let mut sum = BodySum::new(scene, q);
    for i in candidates {
        let obstacle = &scene.obstacles[i];
        let measured = distance_and_normal(&obstacle.shape, q);
        sum.add(i, obstacle.centroid(), measured, obstacle.rho0, &mut sign);
    }
    if let Some(map) = &scene.map {
        let first = scene.obstacles.len();
        let rho0 = scene.gains.rho0;
        map.bodies.near(q, rho0, |c, distance, away| {
            let centre = map.bodies.components[c].centroid;
            sum.add(first + c, centre, (distance, away), rho0, &mut sign);
        });
    }
    sum.total()
}

/// The forces of [`evaluate_among`] (F_a, F_r, F_v, F_t; the potentials left 0 where the sum
/// would take them) from bodies already measured at `q`, in the order it would visit them: each
/// as (body, centre, signed distance, unit normal, ρ0), the geometric obstacles first, then the
/// map's components within ρ0. The same terms in the same order, so the same forces. The planner
/// follows forces only; the quadratic pull's potential alone would cost a square root a step.
pub(crate) fn evaluate_measured<'m>(
    scene: &Scene,
    measured: impl IntoIterator<Item = &'m Measured>,
    q: DVec2,
    mut sign: impl FnMut(usize, DVec2) -> f64,
) -> Sample {
    if let Some(whole) = whole_field(scene, q) {
        return whole;
    }
    let mut sum = BodySum::forces(scene, q);
    for m in measured {
        sum.add(m.body, m.centre, (m.distance, m.away), m.rho0, &mut sign);
    }
    sum.total()
}

/// `base`, a sample of `scene` at `q` (from [`evaluate_with_signs`]), with the terms of more
/// bodies measured at `q` added by the same law: the other robots of a crowd, beside the
/// world's bodies. Not for a mode that is not a sum over bodies.
pub(crate) fn with_more_bodies(
    scene: &Scene,
    base: Sample,
    q: DVec2,
    measured: &[Measured],
    mut sign: impl FnMut(usize, DVec2) -> f64,
) -> Sample {
    debug_assert!(
        whole_field(scene, q).is_none(),
        "a whole-field mode sums no bodies"
    );
    let goal = (scene.field.mode == FieldMode::GeCui)
        .then(|| remedies::GoalPowers::new(&scene.gains, scene.goal, q));
    let mut sum = BodySum {
        scene,
        s: base,
        goal,
    };
    for m in measured {
        sum.add(m.body, m.centre, (m.distance, m.away), m.rho0, &mut sign);
    }
    sum.total()
}

/// One body as seen from a position: which body (geometric obstacles first, then map components
/// after them), its centre for the `auto` side rule, its signed distance and unit normal there,
/// and its ρ0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Measured {
    pub body: usize,
    pub centre: DVec2,
    pub distance: f64,
    pub away: DVec2,
    pub rho0: f64,
}

/// The sample of a mode that is not a sum over nearby bodies (a solved field, the navigation
/// function), or `None` for one that is.
fn whole_field(scene: &Scene, q: DVec2) -> Option<Sample> {
    let mode = scene.field.mode;
    if mode.is_solved() {
        return Some(solved_sample(&crate::harmonic::field_for(scene), q));
    }
    if mode == FieldMode::Navigation {
        // A product over every body, not a sum of local terms: no candidate list applies.
        let n = remedies::navigation(scene, q);
        return Some(Sample {
            u_a: n.phi,
            u_t: n.phi,
            f_a: n.f_a,
            f_r: n.f_r,
            f_t: n.f_a + n.f_r,
            ..Sample::default()
        });
    }
    None
}

/// The sum of eq. 7–10 being taken at one position: the attraction, then each body's term.
struct BodySum<'a> {
    scene: &'a Scene,
    s: Sample,
    /// What Ge & Cui's law needs of the goal here, in that mode only.
    goal: Option<remedies::GoalPowers>,
}

impl<'a> BodySum<'a> {
    fn new(scene: &'a Scene, q: DVec2) -> Self {
        let (u_a, f_a) = attractive(&scene.gains, scene.goal, q);
        Self::with_pull(scene, q, u_a, f_a)
    }

    /// [`BodySum::new`] without U_a where a law's force needs no distance (the quadratic pull,
    /// −k_a (q − q_g), the same number as [`attractive`] gives).
    fn forces(scene: &'a Scene, q: DVec2) -> Self {
        match scene.gains.attractive {
            AttractiveLaw::Quadratic => {
                let f_a = -scene.gains.k_a * (q - scene.goal);
                Self::with_pull(scene, q, 0.0, f_a)
            }
            AttractiveLaw::Conic | AttractiveLaw::Hybrid => Self::new(scene, q),
        }
    }

    fn with_pull(scene: &'a Scene, q: DVec2, u_a: f64, f_a: DVec2) -> Self {
        let s = Sample {
            u_a,
            f_a,
            ..Sample::default()
        };
        let goal = (scene.field.mode == FieldMode::GeCui)
            .then(|| remedies::GoalPowers::new(&scene.gains, scene.goal, q));
        BodySum { scene, s, goal }
    }

    /// Body `i`'s term by the mode's repulsion law, from its distance and the unit vector away
    /// from it; a body out of reach (a zero term) is skipped.
    #[inline]
    fn add(
        &mut self,
        i: usize,
        centre: DVec2,
        (distance, away): (f64, DVec2),
        rho0: f64,
        sign: &mut impl FnMut(usize, DVec2) -> f64,
    ) {
        let (scene, mode) = (self.scene, self.scene.field.mode);
        let (u_r, f_r) = match &self.goal {
            Some(goal) => remedies::ge_cui_term(&scene.gains, goal, (distance, away), rho0),
            None => repulsion(&scene.gains, distance, away, rho0),
        };
        if u_r == 0.0 && f_r == DVec2::ZERO {
            return;
        }
        self.s.u_r += u_r;
        self.s.f_r += f_r;
        if mode.has_vortex() {
            self.s.f_v += vortex(f_r, sign(i, centre));
        }
    }

    fn total(self) -> Sample {
        let mut s = self.s;
        s.u_t = s.u_a + s.u_r;
        s.f_t = s.f_a
            + match self.scene.field.mode {
                FieldMode::Vortex => s.f_v,
                FieldMode::Hybrid => s.f_r + s.f_v,
                FieldMode::Harmonic => unreachable!("a solved field is sampled apart"),
                FieldMode::Conventional | FieldMode::GeCui | FieldMode::Navigation => s.f_r,
            };
        s
    }
}

/// A solved field's U and F at `q` as a sample: the whole field is the attraction to the goal,
/// with the obstacles inside it, so U_a = U_t and F_a = F_t, and the repulsive and vortex parts
/// are zero.
pub fn solved_sample(field: &crate::harmonic::HarmonicField, q: DVec2) -> Sample {
    let (u, f) = field.sample(q);
    Sample {
        u_a: u,
        u_t: u,
        f_a: f,
        f_t: f,
        ..Sample::default()
    }
}

/// How a stationary point of F_t behaves, from the real parts of the Jacobian's eigenvalues.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StationaryKind {
    /// Both real parts negative: nearby robots are drawn in and stop.
    Minimum,
    /// Real parts of both signs.
    Saddle,
    /// Both real parts positive: nearby robots are pushed away.
    Maximum,
}

impl StationaryKind {
    pub fn name(self) -> &'static str {
        match self {
            StationaryKind::Minimum => "minimum",
            StationaryKind::Saddle => "saddle",
            StationaryKind::Maximum => "maximum",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stationary {
    pub kind: StationaryKind,
    /// Complex eigenvalues: the flow turns around the point while it approaches or leaves.
    pub spirals: bool,
}

/// Classifies a stationary point by the Jacobian [[∂Fx/∂x, ∂Fx/∂y], [∂Fy/∂x, ∂Fy/∂y]] of F_t.
/// In conventional mode J = −Hessian(U_t), so a minimum of U_t comes out as `Minimum`.
pub fn classify(j: [[f64; 2]; 2]) -> Stationary {
    let trace = j[0][0] + j[1][1];
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let discriminant = trace * trace - 4.0 * det;
    let (re1, re2) = if discriminant < 0.0 {
        (0.5 * trace, 0.5 * trace)
    } else {
        let root = discriminant.sqrt();
        (0.5 * (trace - root), 0.5 * (trace + root))
    };
    let kind = if re1 < 0.0 && re2 < 0.0 {
        StationaryKind::Minimum
    } else if re1 > 0.0 && re2 > 0.0 {
        StationaryKind::Maximum
    } else {
        StationaryKind::Saddle
    };
    Stationary {
        kind,
        spirals: discriminant < 0.0,
    }
}

/// Central-difference Jacobian of F_t at `q`, with step `h`, for any force function.
pub fn jacobian(force: impl Fn(DVec2) -> DVec2, q: DVec2, h: f64) -> [[f64; 2]; 2] {
    let dx = (force(q + DVec2::X * h) - force(q - DVec2::X * h)) / (2.0 * h);
    let dy = (force(q + DVec2::Y * h) - force(q - DVec2::Y * h)) / (2.0 * h);
    [[dx.x, dy.x], [dx.y, dy.y]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Shape;

    fn scene_with(mode: &str, attractive: &str) -> Scene {
        let text = format!(
            r#"
            bounds = [0.0, 0.0, 100.0, 100.0]
            start = [5.0, 5.0]
            goal = [90.0, 80.0]
            [gains]
            k_a = 0.7
            k_r = 3000.0
            rho0 = 30.0
            attractive = "{attractive}"
            d_star = 40.0
            [field]
            mode = "{mode}"
            direction = "ccw"
            [[obstacles]]
            center = [50.0, 50.0]
            [[obstacles]]
            center = [30.0, 60.0]
            radius = 6.0
            [[obstacles]]
            vertices = [[60.0, 20.0], [75.0, 25.0], [70.0, 40.0]]
            rho0 = 20.0
            "#
        );
        Scene::from_toml_str(&text, "test", &[]).unwrap()
    }

    /// Points that are inside some influence but well clear of every clamp and every kink
    /// (ρ0 rings, the hybrid switch, polygon corners' normals are smooth outside the body).
    fn probe_points(scene: &Scene) -> Vec<DVec2> {
        let mut points = Vec::new();
        for i in 0..40 {
            for j in 0..40 {
                let q = DVec2::new(1.0 + 2.5 * i as f64, 1.0 + 2.5 * j as f64);
                let clear = scene.obstacles.iter().all(|o| {
                    let d = crate::geometry::signed_distance(&o.shape, q);
                    d > 2.0 && (d - o.rho0).abs() > 0.5
                });
                let dg = q.distance(scene.goal);
                if clear && (dg - scene.gains.d_star).abs() > 0.5 && dg > 0.5 {
                    points.push(q);
                }
            }
        }
        points
    }

    #[test]
    fn forces_are_minus_the_gradient_of_the_potentials() {
        for law in ["quadratic", "conic", "hybrid"] {
            let scene = scene_with("conventional", law);
            let h = 1e-5;
            let mut checked_inside_influence = 0;
            for q in probe_points(&scene) {
                let s = evaluate(&scene, q);
                let u = |p: DVec2| evaluate(&scene, p).u_t;
                let grad = DVec2::new(
                    (u(q + DVec2::X * h) - u(q - DVec2::X * h)) / (2.0 * h),
                    (u(q + DVec2::Y * h) - u(q - DVec2::Y * h)) / (2.0 * h),
                );
                let err = (s.f_t + grad).length();
                assert!(
                    err <= 1e-5 * (1.0 + s.f_t.length()),
                    "{law} at {q}: F_t {:?} vs −∇U {:?}",
                    s.f_t,
                    -grad
                );
                if s.u_r > 0.0 {
                    checked_inside_influence += 1;
                }
            }
            assert!(
                checked_inside_influence > 20,
                "the probe grid must reach inside the obstacles' influence"
            );
        }
    }

    #[test]
    fn vortex_is_the_repulsion_turned_a_quarter() {
        let scene = scene_with("vortex", "quadratic");
        for q in probe_points(&scene) {
            let s = evaluate(&scene, q);
            assert!((s.f_v.length() - s.f_r.length()).abs() <= 1e-9 * (1.0 + s.f_r.length()));
            assert!(s.f_v.dot(s.f_r).abs() <= 1e-9 * (1.0 + s.f_r.length_squared()));
            // ccw: F_r × F_v points out of the plane (positive z) for a counter-clockwise turn.
            if s.f_r.length() > 1e-9 {
                assert!(s.f_r.perp_dot(s.f_v) > 0.0);
            }
            assert_eq!(s.f_t, s.f_a + s.f_v);
        }
    }

    #[test]
    fn everything_is_finite_on_centres_bodies_and_goal() {
        for mode in ["conventional", "vortex", "hybrid"] {
            let scene = scene_with(mode, "conic");
            let mut points = vec![
                scene.goal,
                scene.start,
                DVec2::new(0.0, 0.0),
                DVec2::new(100.0, 100.0),
            ];
            for o in &scene.obstacles {
                points.push(o.centroid());
                if let Shape::Polygon { vertices, .. } = &o.shape {
                    points.extend(vertices.iter().copied());
                }
            }
            for q in points {
                let s = evaluate(&scene, q);
                for v in [
                    s.u_a, s.u_r, s.u_t, s.f_t.x, s.f_t.y, s.f_r.x, s.f_r.y, s.f_v.x, s.f_v.y,
                ] {
                    assert!(v.is_finite(), "{mode}: non-finite value at {q}: {s:?}");
                }
            }
        }
    }

    #[test]
    fn classification_of_simple_flows() {
        assert_eq!(
            classify([[-1.0, 0.0], [0.0, -2.0]]).kind,
            StationaryKind::Minimum
        );
        assert_eq!(
            classify([[-1.0, 0.0], [0.0, 2.0]]).kind,
            StationaryKind::Saddle
        );
        assert_eq!(
            classify([[1.0, 0.0], [0.0, 2.0]]).kind,
            StationaryKind::Maximum
        );
        let spiral = classify([[-0.1, -1.0], [1.0, -0.1]]);
        assert_eq!(spiral.kind, StationaryKind::Minimum);
        assert!(spiral.spirals);
    }
}
