//! The rules a scene file must meet, section by section; each error names the file and the key.

use glam::DVec2;

use super::check_motion::MotionKeys;
use super::harmonic_settings::{HarmonicSettings, MAX_CELLS};
use super::{
    raw, Bounds, Gains, Obstacle, PlannerConfig, SceneError, Shape, DEFAULT_GE_CUI_N,
    DEFAULT_NAV_K, DEFAULT_RHO_MIN, D_STAR_PER_RHO0,
};
use crate::geometry;
use crate::map::MapBodies;
use crate::scene::FieldConfig;

/// The rules a scene file must meet, section by section; each error names the file and the key.
pub(super) struct Check<'a> {
    pub source: &'a str,
}

impl Check<'_> {
    pub fn invalid(&self, key: &str, message: String) -> SceneError {
        SceneError::Invalid {
            source_name: self.source.to_string(),
            key: key.to_string(),
            message,
        }
    }

    pub fn finite(&self, key: &str, values: &[f64]) -> Result<(), SceneError> {
        if values.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(self.invalid(key, "must be a finite number (not nan or inf)".into()))
        }
    }

    pub fn positive(&self, key: &str, v: f64) -> Result<(), SceneError> {
        self.finite(key, &[v])?;
        if v > 0.0 {
            Ok(())
        } else {
            Err(self.invalid(key, format!("must be greater than 0, got {v}")))
        }
    }

    /// `bounds`: a non-empty box; the map's extent when the scene has a map and no bounds.
    pub fn bounds(
        &self,
        raw: Option<[f64; 4]>,
        map: Option<&MapBodies>,
    ) -> Result<Bounds, SceneError> {
        let Some(b) = raw else {
            return match map {
                Some(map) => Ok(map.grid.extent()),
                None => Err(self.invalid(
                    "bounds",
                    "required: [xmin, ymin, xmax, ymax] (only a scene with a [map] may leave it out)".into(),
                )),
            };
        };
        self.finite("bounds", &b)?;
        let [x0, y0, x1, y1] = b;
        if x1 <= x0 || y1 <= y0 {
            return Err(self.invalid(
                "bounds",
                format!(
                    "must be [xmin, ymin, xmax, ymax] with xmax > xmin and ymax > ymin, got {b:?}"
                ),
            ));
        }
        Ok(Bounds {
            min: DVec2::new(x0, y0),
            max: DVec2::new(x1, y1),
        })
    }

    /// `start` and `goal`: two distinct points inside the bounds, and on the map if there is one.
    pub fn endpoints(
        &self,
        raw: &raw::Scene,
        bounds: &Bounds,
        map: Option<&MapBodies>,
    ) -> Result<(DVec2, DVec2), SceneError> {
        let point = |key: &str, value: Option<[f64; 2]>| {
            let Some(p) = value else {
                let how = if map.is_some() {
                    format!("; for a map given as --scene, add --set {key}=[x,y]")
                } else {
                    String::new()
                };
                return Err(self.invalid(key, format!("required: [x, y]{how}")));
            };
            self.finite(key, &p)?;
            let q = DVec2::from_array(p);
            if !bounds.contains(q) {
                return Err(self.invalid(
                    key,
                    format!(
                        "{p:?} lies outside the bounds {:?}",
                        [bounds.min.x, bounds.min.y, bounds.max.x, bounds.max.y]
                    ),
                ));
            }
            if let Some(map) = map {
                if !map.grid.extent().contains(q) {
                    return Err(self.invalid(key, format!("{p:?} lies outside the map")));
                }
            }
            Ok(q)
        };
        let start = point("start", raw.start)?;
        let goal = point("goal", raw.goal)?;
        if start == goal {
            return Err(self.invalid("goal", "must differ from start".into()));
        }
        Ok((start, goal))
    }

    /// `[gains]`, with the defaults of the optional keys filled in.
    pub fn gains(&self, g: &raw::Gains) -> Result<Gains, SceneError> {
        self.positive("gains.k_a", g.k_a)?;
        self.finite("gains.k_r", &[g.k_r])?;
        if g.k_r < 0.0 {
            return Err(self.invalid("gains.k_r", format!("must not be negative, got {}", g.k_r)));
        }
        self.positive("gains.rho0", g.rho0)?;
        let d_star = g.d_star.unwrap_or(D_STAR_PER_RHO0 * g.rho0);
        self.positive("gains.d_star", d_star)?;
        let rho_min = g.rho_min.unwrap_or(DEFAULT_RHO_MIN);
        self.positive("gains.rho_min", rho_min)?;
        if rho_min >= g.rho0 {
            return Err(self.invalid(
                "gains.rho_min",
                format!("must be smaller than rho0 ({}), got {rho_min}", g.rho0),
            ));
        }
        let ge_cui_n = g.ge_cui_n.unwrap_or(DEFAULT_GE_CUI_N);
        self.positive("gains.ge_cui_n", ge_cui_n)?;
        let nav_k = g.nav_k.unwrap_or(DEFAULT_NAV_K);
        self.finite("gains.nav_k", &[nav_k])?;
        if nav_k < 1.0 {
            return Err(self.invalid("gains.nav_k", format!("must be at least 1, got {nav_k}")));
        }
        let k_v = self.velocity_gain("gains.k_v", g.k_v)?;
        let k_av = self.velocity_gain("gains.k_av", g.k_av)?;
        Ok(Gains {
            k_a: g.k_a,
            k_r: g.k_r,
            rho0: g.rho0,
            attractive: g.attractive,
            d_star,
            rho_min,
            ge_cui_n,
            nav_k,
            k_v,
            k_av,
        })
    }

    /// A velocity term's gain: finite and not negative, 0 (off) when not given.
    fn velocity_gain(&self, key: &str, gain: Option<f64>) -> Result<f64, SceneError> {
        let gain = gain.unwrap_or(0.0);
        self.finite(key, &[gain])?;
        if gain < 0.0 {
            return Err(self.invalid(key, format!("must not be negative, got {gain}")));
        }
        Ok(gain)
    }

    /// `[planner]`: positive step and tolerance, at least one iteration, a window of two.
    pub fn planner(&self, p: &raw::Planner, rho0: f64) -> Result<PlannerConfig, SceneError> {
        self.positive("planner.step", p.step)?;
        self.positive("planner.goal_tolerance", p.goal_tolerance)?;
        if p.max_iterations < 1 {
            return Err(self.invalid(
                "planner.max_iterations",
                format!("must be at least 1, got {}", p.max_iterations),
            ));
        }
        if p.stall_window < 2 {
            return Err(self.invalid(
                "planner.stall_window",
                format!("must be at least 2, got {}", p.stall_window),
            ));
        }
        for (key, value) in [
            ("planner.walk_steps", p.walk_steps),
            ("planner.walk_tries", p.walk_tries),
        ] {
            if value < 1 {
                return Err(self.invalid(key, format!("must be at least 1, got {value}")));
            }
        }
        // By default the guided robot aims one influence distance ahead: beyond the obstacles
        // that push it, not so far that the aim cuts a corner of the reference path.
        let lookahead = p.lookahead.unwrap_or(rho0);
        self.positive("planner.lookahead", lookahead)?;
        Ok(PlannerConfig {
            step: p.step,
            max_iterations: p.max_iterations as usize,
            goal_tolerance: p.goal_tolerance,
            stall_window: p.stall_window as usize,
            escape: p.escape,
            walk_steps: p.walk_steps as usize,
            walk_tries: p.walk_tries as usize,
            seed: p.seed,
            lookahead,
            speed: self.speed(p.speed)?,
        })
    }

    /// The `[field]` keys of the harmonic solve: at least 2 cells (at most [`MAX_CELLS`]), a
    /// positive tolerance and sweep budget.
    pub fn harmonic(&self, f: &raw::Field) -> Result<HarmonicSettings, SceneError> {
        let defaults = HarmonicSettings::default();
        let cells = f.harmonic_cells.unwrap_or(defaults.cells as i64);
        if !(2..=MAX_CELLS as i64).contains(&cells) {
            return Err(self.invalid(
                "field.harmonic_cells",
                format!("must be from 2 to {MAX_CELLS}, got {cells}"),
            ));
        }
        let tolerance = f.harmonic_tolerance.unwrap_or(defaults.tolerance);
        self.positive("field.harmonic_tolerance", tolerance)?;
        let max_sweeps = f.harmonic_max_sweeps.unwrap_or(defaults.max_sweeps as i64);
        if !(1..=u32::MAX as i64).contains(&max_sweeps) {
            return Err(self.invalid(
                "field.harmonic_max_sweeps",
                format!(
                    "must be a whole number from 1 to {}, got {max_sweeps}",
                    u32::MAX
                ),
            ));
        }
        Ok(HarmonicSettings {
            cells: cells as u32,
            tolerance,
            max_sweeps: max_sweeps as u32,
        })
    }

    /// `field.world`: the navigation function's world disc [cx, cy, r], r > 0.
    pub fn world(&self, world: Option<[f64; 3]>) -> Result<Option<[f64; 3]>, SceneError> {
        if let Some(w) = world {
            self.finite("field.world", &w)?;
            self.positive("field.world", w[2]).map_err(|_| {
                self.invalid(
                    "field.world",
                    format!("must be [cx, cy, r] with r > 0, got {w:?}"),
                )
            })?;
        }
        Ok(world)
    }

    /// `[[obstacles]]` entry `i`: a point, a disc or a convex polygon, and its influence distance
    /// (the scene's `rho0` unless it sets its own).
    pub fn obstacle(&self, i: usize, o: &raw::Obstacle, rho0: f64) -> Result<Obstacle, SceneError> {
        let key = |k: &str| format!("obstacles[{i}].{k}");
        let shape = self.shape(i, o)?;
        if let Some(r) = o.rho0 {
            self.positive(&key("rho0"), r)?;
        }
        let (velocity, path, repeat) = (key("velocity"), key("path"), key("repeat"));
        let motion = self.motion(MotionKeys {
            velocity: (&velocity, o.velocity),
            path: (&path, o.path.as_deref()),
            repeat: (&repeat, o.repeat),
        })?;
        Ok(Obstacle {
            shape,
            rho0: o.rho0.unwrap_or(rho0),
            rho0_overridden: o.rho0.is_some(),
            motion,
        })
    }

    fn shape(&self, i: usize, o: &raw::Obstacle) -> Result<Shape, SceneError> {
        let key = |k: &str| format!("obstacles[{i}].{k}");
        Ok(match (&o.center, o.radius, &o.vertices) {
            (Some(c), None, None) => {
                self.finite(&key("center"), c)?;
                Shape::Point {
                    center: DVec2::from_array(*c),
                }
            }
            (Some(c), Some(r), None) => {
                self.finite(&key("center"), c)?;
                self.positive(&key("radius"), r)?;
                Shape::Circle {
                    center: DVec2::from_array(*c),
                    radius: r,
                }
            }
            (None, None, Some(vs)) => {
                for v in vs {
                    self.finite(&key("vertices"), v)?;
                }
                let pts: Vec<DVec2> = vs.iter().map(|v| DVec2::from_array(*v)).collect();
                let ccw =
                    geometry::convex_ccw(&pts).map_err(|m| self.invalid(&key("vertices"), m))?;
                Shape::Polygon {
                    vertices: ccw,
                    rounding: 0.0,
                }
            }
            (None, Some(_), _) => {
                return Err(self.invalid(&key("radius"), "needs a `center`".into()))
            }
            (Some(_), _, Some(_)) => {
                return Err(self.invalid(
                    &key("vertices"),
                    "give either `center` (point or disc) or `vertices` (polygon), not both".into(),
                ))
            }
            (None, None, None) => {
                return Err(self.invalid(
                    &format!("obstacles[{i}]"),
                    "needs `center` (a point; add `radius` for a disc) or `vertices` (a convex \
                     polygon)"
                        .into(),
                ))
            }
        })
    }
}

/// The `[field]` section as written back: the harmonic keys only where they differ from their
/// defaults, so a scene that never set them writes none.
pub(super) fn raw_field(field: &FieldConfig) -> raw::Field {
    let (h, defaults) = (field.harmonic, HarmonicSettings::default());
    raw::Field {
        mode: field.mode,
        direction: field.direction,
        harmonic_cells: (h.cells != defaults.cells).then_some(h.cells as i64),
        harmonic_tolerance: (h.tolerance != defaults.tolerance).then_some(h.tolerance),
        harmonic_max_sweeps: (h.max_sweeps != defaults.max_sweeps).then_some(h.max_sweeps as i64),
        world: field.world,
    }
}
