//! The scene as the kernels read it: the `Model` uniform and the `Obstacle` records that mirror
//! model.wgsl, built from a [`Scene`] relative to a local origin and uploaded as bindings 0–3.

use std::sync::Arc;

use bytemuck::{Pod, Zeroable};
use glam::DVec2;
use wgpu::util::DeviceExt;

use super::limits::check_f32_range;
use crate::bins::{self, BinGrid};
use crate::mirror;
use crate::GpuError;
use vortex_apf_model::map::MapBodies;
use vortex_apf_model::scene::{Bounds, FieldMode, Scene, Shape};

/// Mirrors `Model` in model.wgsl (checked by a test against naga's layout).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct GpuModel {
    pub goal: [f32; 2],
    pub bin_min: [f32; 2],
    pub bin_inv_size: [f32; 2],
    pub bin_count: [u32; 2],
    /// Records: the geometric obstacles, then on a map scene its boundary cells.
    pub obstacle_count: u32,
    pub k_a: f32,
    pub k_r: f32,
    pub d_star: f32,
    pub rho_min: f32,
    /// ρ0 of every map component (the scene's `gains.rho0`).
    pub map_rho0: f32,
    /// Lower-left corner of the map's cell (0, 0), relative to the local origin.
    pub map_min: [f32; 2],
    /// Cells along x and y; zero without a map.
    pub map_size: [u32; 2],
    pub map_resolution: f32,
    /// Where the cells' component labels start in binding 3, after the bin table.
    pub labels_first: u32,
    /// Body index of component 0: the count of geometric obstacles.
    pub first_component: u32,
    /// Where the components' centroids start in binding 2, after the polygon vertices.
    pub centroids_first: u32,
    /// Ge & Cui's exponent n (`ge-cui`).
    pub ge_cui_n: f32,
    /// The navigation function's exponent k (`navigation`).
    pub nav_k: f32,
    /// The navigation function's world disc: its centre, relative to the local origin, and radius.
    pub world: [f32; 2],
    pub world_radius: f32,
    pub _pad0: u32,
}

/// Mirrors `Obstacle` in model.wgsl: a geometric obstacle, or one boundary cell of a map
/// component (shape `mirror::SHAPE_CELL`, `center` the cell's centre, `radius` half its side).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct GpuObstacle {
    pub center: [f32; 2],
    pub radius: f32,
    pub rho0: f32,
    pub shape: u32,
    pub first_vertex: u32,
    pub vertex_count: u32,
    /// The body the record belongs to: its own index for a geometric obstacle, the
    /// obstacle count plus c for a cell of map component c (as [`Scene::body_count`] counts).
    pub body: u32,
}

/// The scene as the shader reads it, every position relative to `origin`.
pub struct SceneData {
    pub origin: DVec2,
    pub model: GpuModel,
    /// The geometric obstacles in scene order, then the map's boundary cells by component.
    pub obstacles: Vec<GpuObstacle>,
    /// Polygon vertices, then the map components' centroids.
    pub vertices: Vec<[f32; 2]>,
    pub bins: Vec<u32>,
    /// The map whose cell labels follow `bins` in binding 3.
    pub(super) map: Option<Arc<MapBodies>>,
    /// Loop iterations of the longest visit of one bin: one per record, and one per vertex of a
    /// polygon (see `crate::kernel::MAX_LOOP_ITERATIONS`).
    pub bin_visit_cost: u64,
    /// The same for a visit of every record (the all-pairs kernel).
    pub all_visit_cost: u64,
}

/// One record per geometric obstacle, its polygon's vertices appended to `vertices`, each
/// record its own body.
fn geometric_records(
    scene: &Scene,
    rel: &impl Fn(DVec2) -> [f32; 2],
    vertices: &mut Vec<[f32; 2]>,
) -> Vec<GpuObstacle> {
    scene
        .obstacles
        .iter()
        .zip(0..)
        .map(|(o, body)| {
            let (radius, first_vertex, vertex_count) = match &o.shape {
                Shape::Point { .. } => (0.0, 0, 0),
                Shape::Circle { radius, .. } => (*radius as f32, 0, 0),
                Shape::Polygon {
                    vertices: vs,
                    rounding,
                } => {
                    let first = vertices.len() as u32;
                    vertices.extend(vs.iter().map(|&v| rel(v)));
                    (*rounding as f32, first, vs.len() as u32)
                }
            };
            GpuObstacle {
                center: rel(o.centroid()),
                radius,
                rho0: o.rho0 as f32,
                shape: mirror::shape_code(&o.shape),
                first_vertex,
                vertex_count,
                body,
            }
        })
        .collect()
}

impl SceneData {
    /// The scene, binned over `bounds` (the grid's), relative to the bounds' centre.
    pub fn new(scene: &Scene, bounds: &Bounds) -> Result<SceneData, GpuError> {
        check_f32_range(scene)?;
        // The bounds' centre: halves the largest coordinate and removes any offset of the scene
        // in the plane, which is where f32 loses its digits.
        let origin = (bounds.min + bounds.max) * 0.5;
        let rel = |p: DVec2| (p - origin).as_vec2().to_array();
        let mut vertices = Vec::new();
        let mut obstacles = geometric_records(scene, &rel, &mut vertices);
        // A cell's f32 position can be off by a few ulps of the world's size: pad the supports
        // by more than that so the bin it rounds into still lists every obstacle it feels; and
        // by ρ_min, so a bin also lists every point body (radius ρ_min) it overlaps, however
        // small ρ0 is.
        let margin = 1e-5 * bounds.size().max_element() + scene.gains.rho_min;
        let mut supports = bins::obstacle_supports(&scene.obstacles, margin);
        let g = &scene.gains;
        let (world_centre, world_radius) = scene.navigation_world();
        let mut model = GpuModel {
            goal: rel(scene.goal),
            k_a: g.k_a as f32,
            k_r: g.k_r as f32,
            d_star: g.d_star as f32,
            rho_min: g.rho_min as f32,
            first_component: scene.obstacles.len() as u32,
            centroids_first: vertices.len() as u32,
            ge_cui_n: g.ge_cui_n as f32,
            nav_k: g.nav_k as f32,
            world: rel(world_centre),
            world_radius: world_radius as f32,
            ..GpuModel::zeroed()
        };
        let map = scene.map.as_ref().map(|m| Arc::clone(&m.bodies));
        if let Some(bodies) = &map {
            let cells = map_cells(bodies, scene, &rel);
            // A cell feels a position within ρ0 of its square: within ρ0 plus half its
            // diagonal of its centre.
            let reach = g.rho0 + bodies.grid.resolution * std::f64::consts::FRAC_1_SQRT_2 + margin;
            supports.extend(cells.iter().map(|&(centre, _)| (centre, reach)));
            obstacles.extend(cells.into_iter().map(|(_, record)| record));
            vertices.extend(bodies.components.iter().map(|c| rel(c.centroid)));
            let grid = &bodies.grid;
            model.map_rho0 = g.rho0 as f32;
            model.map_min = rel(grid.origin);
            model.map_size = [grid.width, grid.height];
            model.map_resolution = grid.resolution as f32;
        }
        let bins = BinGrid::over(bounds, &supports);
        model.bin_min = rel(bins.min);
        model.bin_inv_size = bins.bin_size.recip().as_vec2().to_array();
        model.bin_count = bins.count;
        model.obstacle_count = obstacles.len() as u32;
        model.labels_first = bins.table.len() as u32;
        let (mut bin_visit_cost, all_visit_cost) = visit_costs(&obstacles, &bins);
        if scene.field.mode == FieldMode::Navigation {
            // navigation_sample() visits every record, whatever the bins say.
            bin_visit_cost = all_visit_cost;
        }
        Ok(SceneData {
            origin,
            model,
            obstacles,
            vertices,
            bins: bins.table,
            map,
            bin_visit_cost,
            all_visit_cost,
        })
    }

    /// The map's cell labels, which binding 3 holds after the bin table (none without a map).
    pub fn labels(&self) -> &[u32] {
        self.map.as_ref().map_or(&[], |m| m.labels())
    }

    /// A position relative to the local origin, as the shader sees it.
    pub fn relative(&self, p: DVec2) -> [f32; 2] {
        (p - self.origin).as_vec2().to_array()
    }

    /// The four scene buffers, in binding order 0–3, once [`SceneData::check_fits`] passes.
    pub fn upload(&self, device: &wgpu::Device) -> Result<[wgpu::Buffer; 4], GpuError> {
        self.check_fits(&device.limits())?;
        let init = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        Ok([
            init(
                "model",
                bytemuck::bytes_of(&self.model),
                wgpu::BufferUsages::UNIFORM,
            ),
            // Storage bindings cannot be empty: an unused zero element stands in for none.
            init(
                "obstacles",
                non_empty(&self.obstacles),
                wgpu::BufferUsages::STORAGE,
            ),
            init(
                "vertices",
                non_empty(&self.vertices),
                wgpu::BufferUsages::STORAGE,
            ),
            init("bins", &self.lookup_table(), wgpu::BufferUsages::STORAGE),
        ])
    }

    /// Binding 3's bytes: the bin table, then the map's cell labels.
    fn lookup_table(&self) -> Vec<u8> {
        let mut bytes = Vec::with_capacity(4 * (self.bins.len() + self.labels().len()));
        bytes.extend_from_slice(bytemuck::cast_slice(&self.bins));
        bytes.extend_from_slice(bytemuck::cast_slice(self.labels()));
        bytes
    }
}

/// Loop iterations of the costliest bin's visit and of a visit of every record: a record costs
/// one, and a polygon one more per vertex (its distance loops over its edges).
fn visit_costs(obstacles: &[GpuObstacle], bins: &BinGrid) -> (u64, u64) {
    let cost = |k: u32| 1 + obstacles[k as usize].vertex_count as u64;
    let longest = (0..bins.count[1])
        .flat_map(|by| (0..bins.count[0]).map(move |bx| (bx, by)))
        .map(|(bx, by)| bins.bin(bx, by).iter().map(|&k| cost(k)).sum::<u64>())
        .max()
        .unwrap_or(0);
    let all = (0..obstacles.len() as u32).map(cost).sum();
    (longest, all)
}

/// The boundary cells of the map as obstacle records, ordered by component (then row and
/// column, so the order does not depend on MapBodies' index), each with its centre.
fn map_cells(
    bodies: &MapBodies,
    scene: &Scene,
    rel: &impl Fn(DVec2) -> [f32; 2],
) -> Vec<(DVec2, GpuObstacle)> {
    let mut cells: Vec<(u32, u32, u32)> = bodies.boundary_cells().collect();
    cells.sort_unstable_by_key(|&(i, j, c)| (c, j, i));
    let first = scene.obstacles.len() as u32;
    let grid = &bodies.grid;
    cells
        .into_iter()
        .map(|(i, j, c)| {
            let centre = grid.centre(i, j);
            let record = GpuObstacle {
                center: rel(centre),
                radius: (0.5 * grid.resolution) as f32,
                rho0: scene.gains.rho0 as f32,
                shape: mirror::SHAPE_CELL,
                first_vertex: 0,
                vertex_count: 0,
                body: first + c,
            };
            (centre, record)
        })
        .collect()
}

fn non_empty<T: Pod + Zeroable>(items: &[T]) -> &[u8] {
    const ZERO: [u8; 32] = [0; 32];
    if items.is_empty() {
        &ZERO[..size_of::<T>().max(4)]
    } else {
        bytemuck::cast_slice(items)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_scenes_upload_boundary_cells_by_component_and_their_labels() {
        let text = r#"
            start = [0.08, 2.0]
            goal = [0.08, -1.84]
            [gains]
            k_a = 1.0
            k_r = 0.3
            rho0 = 0.5
            [[obstacles]]
            center = [0.5, 2.0]
            [map]
            file = "builtin:turtlebot3_world/map.yaml"
        "#;
        let scene = Scene::from_toml_str(text, "tb3", &[]).unwrap();
        let bodies = &scene.map.as_ref().unwrap().bodies;
        let data = SceneData::new(&scene, &scene.bounds).unwrap();
        assert_eq!(data.obstacles[0].shape, mirror::SHAPE_POINT);
        let cells = &data.obstacles[1..];
        assert_eq!(cells.len(), bodies.boundary_cells().count());
        assert!(cells.iter().all(|c| c.shape == mirror::SHAPE_CELL));
        assert!(cells.windows(2).all(|w| w[0].body <= w[1].body));
        assert_eq!(
            cells[0].body, 1,
            "components count after the geometric obstacles"
        );
        // Each bin lists records in ascending order: one component's cells come together.
        let bins = data.model.bin_count[0] as usize * data.model.bin_count[1] as usize;
        assert!((0..bins).all(|b| {
            let list = &data.bins[data.bins[b] as usize..data.bins[b + 1] as usize];
            list.windows(2).all(|w| w[0] < w[1])
        }));
        assert_eq!(data.labels(), bodies.labels());
        assert_eq!(data.model.labels_first as usize, data.bins.len());
        assert_eq!(data.model.first_component, 1);
        let centroids = &data.vertices[data.model.centroids_first as usize..];
        assert_eq!(centroids.len(), bodies.components.len());
        assert_eq!(data.model.map_size, [384, 384]);
    }
}
