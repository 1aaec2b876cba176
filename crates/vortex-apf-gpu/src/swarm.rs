//! A swarm stepped on the GPU: `shaders/swarm.wgsl` (after `shaders/model.wgsl`) applies the
//! model's synchronous swarm step ([`vortex_apf_model::swarm`]) to every robot at once, in f32.
//!
//! The robots stay on the GPU between steps, in two buffers that swap roles every step (one
//! read, one written). Each step bins them by cell on the GPU — a counting sort over a fixed
//! grid of cells at least the repulsion's reach wide, with each cell's list sorted by robot
//! index (cells of up to [`MAX_SORTED`] robots) so every run adds the same terms in the same
//! order — and then moves each robot by its
//! 3×3 block of cells: the work per step grows with the robot count, not its square. The grid
//! covers the starts and goals with a margin; a robot that wanders past it is kept in the edge
//! cells, which stays correct and costs only those cells' extra visits.
//!
//! [`SwarmPipeline`] compiles the kernels (lazily, one set per mode, law and turn);
//! [`GpuSwarm`] holds one swarm's buffers and steps it.

use bytemuck::{Pod, Zeroable};
use glam::{DVec2, Vec2};
use vortex_apf_model::scene::Bounds;
use vortex_apf_model::swarm::{Swarm, SwarmRule};
use wgpu::util::DeviceExt;

use crate::kernel::{output_buffer, staging_buffer};
use crate::model::{storage_entry, uniform_entry, GpuModel, PipelineCache, Variant};
use crate::{GpuContext, GpuError};

pub const SWARM_SHADER: &str = include_str!("../../../shaders/swarm.wgsl");

/// `@workgroup_size` of the per-robot and per-cell passes (mirrored in the shader).
pub const SWARM_WORKGROUP: u32 = 256;
/// Cells per block of the scan, one per invocation of a workgroup (mirrored in the shader).
pub const SCAN_BLOCK: u32 = 256;
/// The most robots a cell's list is sorted for (mirrored in the shader): past it the sort's
/// cost, the square of the cell's size, could pass a software driver's loop limit
/// (`kernel::MAX_LOOP_ITERATIONS`), so such a cell keeps the order its robots were binned in,
/// and only the last bits of its robots' sums vary between runs.
pub const MAX_SORTED: u32 = 256;

/// How much wider than the repulsion's reach a cell is: f32 rounding of a position may move it
/// by a few ten-thousandths of a cell, and must not put two robots within reach two cells apart.
const CELL_MARGIN: f64 = 1e-3;
/// Cells per robot, at most (the grid coarsens past it): a sparse swarm over a large area
/// would otherwise scan a table of mostly empty cells every step.
const CELLS_PER_ROBOT: usize = 4;
const MIN_CELLS: usize = 1024;
/// Cells one dispatch of the per-cell passes covers (65,535 workgroups, every adapter's least).
const MAX_CELLS: usize = SCAN_BLOCK as usize * 65535;
/// Robot steps one submission may hold: a submission of many steps of a large swarm could run
/// past a desktop driver's watchdog.
const ROBOT_STEPS_PER_SUBMISSION: usize = 1 << 24;

/// The passes of one step, in order (entry points of swarm.wgsl).
const PASSES: [&str; 7] = [
    "count_cells",
    "scan_blocks",
    "scan_sums",
    "scatter",
    "sort_cells",
    "gather",
    "step_robots",
];

/// Mirrors `SwarmParams` in swarm.wgsl (checked by a test against naga's layout).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct SwarmParams {
    pub grid_min: [f32; 2],
    pub inv_side: f32,
    pub count: u32,
    pub cells_x: u32,
    pub cells_y: u32,
    pub blocks: u32,
    pub diameter: f32,
    pub rho0: f32,
    pub step: f32,
    pub goal_tolerance: f32,
    pub _pad0: u32,
}

/// Mirrors `Robot` in swarm.wgsl: position and goal relative to the local origin, and whether
/// the robot has arrived (0 or 1).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct GpuRobot {
    pub position: [f32; 2],
    pub goal: [f32; 2],
    pub arrived: u32,
    pub _pad0: u32,
}

/// The swarm kernels' shader module and bind group layout, built once per device.
pub struct SwarmPipeline {
    cache: PipelineCache,
    layout: wgpu::BindGroupLayout,
}

impl SwarmPipeline {
    pub fn new(ctx: &GpuContext) -> SwarmPipeline {
        let layout = ctx
            .device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("swarm"),
                entries: &[
                    uniform_entry(0, false, size_of::<GpuModel>()),
                    uniform_entry(4, false, size_of::<SwarmParams>()),
                    storage_entry(5, true),
                    storage_entry(6, false),
                    storage_entry(7, false),
                    storage_entry(8, false),
                    storage_entry(9, false),
                ],
            });
        let cache = PipelineCache::new(&ctx.device, "swarm.wgsl", SWARM_SHADER, &layout);
        SwarmPipeline { cache, layout }
    }
}

/// The cell grid a swarm is binned on: where it starts, its side and its cells along x and y.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CellGrid {
    min: DVec2,
    side: f64,
    cells: [u32; 2],
}

impl CellGrid {
    /// Cells a little wider than `reach` over the box of every start and goal, grown by one
    /// cell on each side; coarser where that would be more than the cap.
    fn over(swarm: &Swarm, reach: f64) -> CellGrid {
        let points = swarm.positions.iter().chain(&swarm.goals);
        let (lo, hi) = points.fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), &q| {
            (lo.min(q), hi.max(q))
        });
        let most = (CELLS_PER_ROBOT * swarm.len()).clamp(MIN_CELLS, MAX_CELLS);
        let mut side = reach * (1.0 + CELL_MARGIN);
        loop {
            let min = lo - side;
            let along = |l: f64| ((l + 2.0 * side) / side).ceil().max(1.0);
            let size = hi - lo;
            let (x, y) = (along(size.x), along(size.y));
            if x * y <= most as f64 {
                return CellGrid {
                    min,
                    side,
                    cells: [x as u32, y as u32],
                };
            }
            side *= 2.0;
        }
    }

    fn count(&self) -> u32 {
        self.cells[0] * self.cells[1]
    }

    fn bounds(&self) -> Bounds {
        let size = DVec2::new(self.cells[0] as f64, self.cells[1] as f64) * self.side;
        Bounds {
            min: self.min,
            max: self.min + size,
        }
    }
}

/// One swarm on the GPU: its robots in two buffers that take turns, the cell table and the
/// lists the binning fills, and the bind groups and pipelines of its steps.
pub struct GpuSwarm {
    origin: DVec2,
    /// The goals as given, handed back by [`GpuSwarm::read`] unrounded.
    goals: Vec<DVec2>,
    robots: [wgpu::Buffer; 2],
    /// `bind_groups[k]` reads `robots[k]` and writes the other.
    bind_groups: [wgpu::BindGroup; 2],
    /// Which of `robots` holds the present state.
    current: usize,
    pipelines: Vec<wgpu::ComputePipeline>,
    /// Workgroups of the per-robot passes and of the per-cell passes.
    robot_groups: u32,
    cell_groups: u32,
    steps_taken: usize,
}

impl GpuSwarm {
    /// Uploads `swarm` to be stepped by `rule`. Refuses a swarm beyond what one dispatch or
    /// one storage binding holds, and a position or goal that is not finite.
    pub fn new(
        ctx: &GpuContext,
        pipeline: &SwarmPipeline,
        swarm: &Swarm,
        rule: &SwarmRule,
    ) -> Result<GpuSwarm, GpuError> {
        check_swarm(swarm, &ctx.device.limits())?;
        let grid = CellGrid::over(swarm, rule.reach());
        let origin = 0.5 * (grid.bounds().min + grid.bounds().max);
        let params = params(swarm, rule, &grid, origin);
        let robots = upload_robots(ctx, swarm, origin);
        let bind_groups = bind_groups(ctx, pipeline, rule, &params, &robots, &grid);
        let variant = Variant::for_swarm(rule.mode(), rule.gains().attractive, rule.direction());
        let pipelines = PASSES
            .iter()
            .map(|entry| pipeline.cache.get(&ctx.device, entry, variant))
            .collect();
        ctx.check()?;
        Ok(GpuSwarm {
            origin,
            goals: swarm.goals.clone(),
            robots,
            bind_groups,
            current: 0,
            pipelines,
            robot_groups: (swarm.len() as u32).div_ceil(SWARM_WORKGROUP).max(1),
            cell_groups: grid.count().div_ceil(SCAN_BLOCK),
            steps_taken: 0,
        })
    }

    /// How many robots the swarm has.
    pub fn len(&self) -> usize {
        self.goals.len()
    }

    /// Whether the swarm has no robots.
    pub fn is_empty(&self) -> bool {
        self.goals.is_empty()
    }

    /// Steps taken since the upload.
    pub fn steps_taken(&self) -> usize {
        self.steps_taken
    }

    /// Takes `steps` synchronous steps and waits until the GPU has finished them.
    pub fn step(&mut self, ctx: &GpuContext, steps: usize) -> Result<(), GpuError> {
        let per_submission = (ROBOT_STEPS_PER_SUBMISSION / self.len().max(1)).max(1);
        let mut left = steps;
        while left > 0 {
            let batch = left.min(per_submission);
            ctx.queue.submit([self.encode(ctx, batch)]);
            left -= batch;
        }
        ctx.wait()
    }

    /// One command buffer of `steps` steps: seven dispatches each, the two robot buffers
    /// swapping roles after every step.
    fn encode(&mut self, ctx: &GpuContext, steps: usize) -> wgpu::CommandBuffer {
        let mut encoder = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("swarm steps"),
            });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("swarm steps"),
                timestamp_writes: None,
            });
            for _ in 0..steps {
                pass.set_bind_group(0, &self.bind_groups[self.current], &[]);
                let groups = [
                    self.robot_groups,
                    self.cell_groups,
                    1,
                    self.robot_groups,
                    self.cell_groups,
                    self.robot_groups,
                    self.robot_groups,
                ];
                for (pipeline, groups) in self.pipelines.iter().zip(groups) {
                    pass.set_pipeline(pipeline);
                    pass.dispatch_workgroups(groups, 1, 1);
                }
                self.current = 1 - self.current;
                self.steps_taken += 1;
            }
        }
        encoder.finish()
    }

    /// The swarm as it is now: positions and arrival flags read back (f32, back in world
    /// coordinates), the goals as they were given.
    pub fn read(&self, ctx: &GpuContext) -> Result<Swarm, GpuError> {
        let bytes = (self.len().max(1) * size_of::<GpuRobot>()) as u64;
        let staging = staging_buffer(&ctx.device, "swarm read-back", bytes);
        let mut encoder = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("swarm read-back"),
            });
        encoder.copy_buffer_to_buffer(&self.robots[self.current], 0, &staging, 0, bytes);
        ctx.queue.submit([encoder.finish()]);
        let robots: Vec<GpuRobot> =
            ctx.read_mapped(&staging, |b| bytemuck::cast_slice(b).to_vec())?;
        let robots = &robots[..self.len()];
        Ok(Swarm {
            positions: robots
                .iter()
                .map(|r| Vec2::from(r.position).as_dvec2() + self.origin)
                .collect(),
            goals: self.goals.clone(),
            arrived: robots.iter().map(|r| r.arrived != 0).collect(),
        })
    }
}

/// Refuses what one dispatch or one storage binding cannot hold, and non-finite positions.
fn check_swarm(swarm: &Swarm, limits: &wgpu::Limits) -> Result<(), GpuError> {
    let n = swarm.len() as u64;
    let groups = n.div_ceil(SWARM_WORKGROUP as u64);
    if groups > limits.max_compute_workgroups_per_dimension as u64 {
        return Err(GpuError::TooLarge(format!(
            "{n} robots need {groups} workgroups in one dispatch, more than the adapter's {}",
            limits.max_compute_workgroups_per_dimension
        )));
    }
    let largest = (size_of::<GpuRobot>() as u64 * n).max(12 * n);
    if largest > limits.max_storage_buffer_binding_size {
        return Err(GpuError::TooLarge(format!(
            "{n} robots need a storage binding of {largest} bytes, more than the adapter's {}",
            limits.max_storage_buffer_binding_size
        )));
    }
    let finite = |v: &[DVec2]| v.iter().all(|q| q.is_finite());
    if !(finite(&swarm.positions) && finite(&swarm.goals)) {
        return Err(GpuError::Unsupported(
            "a robot's position or goal is not finite".into(),
        ));
    }
    Ok(())
}

fn params(swarm: &Swarm, rule: &SwarmRule, grid: &CellGrid, origin: DVec2) -> SwarmParams {
    SwarmParams {
        grid_min: (grid.min - origin).as_vec2().to_array(),
        inv_side: (1.0 / grid.side) as f32,
        count: swarm.len() as u32,
        cells_x: grid.cells[0],
        cells_y: grid.cells[1],
        blocks: grid.count().div_ceil(SCAN_BLOCK),
        diameter: (2.0 * rule.radius()) as f32,
        rho0: rule.gains().rho0 as f32,
        step: rule.step() as f32,
        goal_tolerance: rule.goal_tolerance() as f32,
        _pad0: 0,
    }
}

/// The robots relative to `origin`, in the first buffer (the second one written by the first
/// step).
fn upload_robots(ctx: &GpuContext, swarm: &Swarm, origin: DVec2) -> [wgpu::Buffer; 2] {
    let rel = |q: DVec2| (q - origin).as_vec2().to_array();
    let mut robots: Vec<GpuRobot> = (0..swarm.len())
        .map(|i| GpuRobot {
            position: rel(swarm.positions[i]),
            goal: rel(swarm.goals[i]),
            arrived: swarm.arrived[i] as u32,
            _pad0: 0,
        })
        .collect();
    if robots.is_empty() {
        robots.push(GpuRobot::zeroed());
    }
    let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC;
    let first = ctx
        .device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("swarm robots"),
            contents: bytemuck::cast_slice(&robots),
            usage,
        });
    let bytes = (robots.len() * size_of::<GpuRobot>()) as u64;
    let second = output_buffer(&ctx.device, "swarm robots (next)", bytes);
    [first, second]
}

/// The two bind groups of a swarm's steps (robots read from one buffer, written to the other),
/// over the same model, parameters, cell table and lists.
fn bind_groups(
    ctx: &GpuContext,
    pipeline: &SwarmPipeline,
    rule: &SwarmRule,
    params: &SwarmParams,
    robots: &[wgpu::Buffer; 2],
    grid: &CellGrid,
) -> [wgpu::BindGroup; 2] {
    let device = &ctx.device;
    let uniform = |label, contents: &[u8]| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage: wgpu::BufferUsages::UNIFORM,
        })
    };
    let model = uniform("swarm model", bytemuck::bytes_of(&gains_model(rule)));
    let params = uniform("swarm params", bytemuck::bytes_of(params));
    // Counts, offsets and block offsets: zero to begin with, and the scan clears the counts.
    let cell_words = 2 * grid.count() as u64 + grid.count().div_ceil(SCAN_BLOCK) as u64;
    let cells = output_buffer(device, "swarm cells", 4 * cell_words);
    let list_words = 3 * robot_slots(robots) as u64;
    let lists = output_buffer(device, "swarm lists", 4 * list_words.max(3));
    let sorted_bytes = (robot_slots(robots) * size_of::<[f32; 2]>()) as u64;
    let sorted = output_buffer(device, "swarm positions by cell", sorted_bytes);
    [0, 1].map(|k| {
        let entries = [
            (0, &model),
            (4, &params),
            (5, &robots[k]),
            (6, &robots[1 - k]),
            (7, &cells),
            (8, &lists),
            (9, &sorted),
        ]
        .map(|(binding, buffer)| wgpu::BindGroupEntry {
            binding,
            resource: buffer.as_entire_binding(),
        });
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("swarm"),
            layout: &pipeline.layout,
            entries: &entries,
        })
    })
}

/// Robots a robot buffer holds (at least one: an empty swarm still binds a record).
fn robot_slots(robots: &[wgpu::Buffer; 2]) -> usize {
    robots[0].size() as usize / size_of::<GpuRobot>()
}

/// The `Model` uniform with the gains the swarm's terms read (the pull's k_a and d_star, the
/// repulsion's k_r and ρ_min); the rest of a scene's model is unused by the swarm kernels.
fn gains_model(rule: &SwarmRule) -> GpuModel {
    let g = rule.gains();
    GpuModel {
        k_a: g.k_a as f32,
        k_r: g.k_r as f32,
        d_star: g.d_star as f32,
        rho_min: g.rho_min as f32,
        ..GpuModel::zeroed()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::tests::rust_layout;
    use crate::shader_check::{shader_layout, validated_module, wgsl_constant};

    #[test]
    fn the_swarm_shader_uses_the_hosts_layouts_and_sizes() {
        let module = validated_module(SWARM_SHADER);
        assert_eq!(
            shader_layout(&module, "SwarmParams"),
            rust_layout!(
                SwarmParams,
                grid_min,
                inv_side,
                count,
                cells_x,
                cells_y,
                blocks,
                diameter,
                rho0,
                step,
                goal_tolerance,
                _pad0
            )
        );
        assert_eq!(
            shader_layout(&module, "Robot"),
            rust_layout!(GpuRobot, position, goal, arrived, _pad0)
        );
        for (name, value) in [
            ("SWARM_WORKGROUP", SWARM_WORKGROUP),
            ("SCAN_BLOCK", SCAN_BLOCK),
            ("MAX_SORTED", MAX_SORTED),
        ] {
            assert_eq!(wgsl_constant(&module, name), value as f64, "{name}");
        }
    }

    #[test]
    fn the_cell_grid_covers_starts_and_goals_with_cells_wider_than_the_reach() {
        let swarm = Swarm::new(
            vec![DVec2::new(0.0, 0.0), DVec2::new(10.0, 3.0)],
            vec![DVec2::new(-5.0, 20.0), DVec2::new(0.0, 0.0)],
        );
        let grid = CellGrid::over(&swarm, 2.0);
        assert!(grid.side > 2.0);
        let b = grid.bounds();
        assert!(b.min.cmple(DVec2::new(-5.0, 0.0) - 2.0).all(), "{b:?}");
        assert!(b.max.cmpge(DVec2::new(10.0, 20.0) + 2.0).all(), "{b:?}");
        // A thousand robots spread over a huge box get coarser cells, at most the cap.
        let far: Vec<DVec2> = (0..1000).map(|i| DVec2::splat(i as f64 * 1e3)).collect();
        let sparse = CellGrid::over(&Swarm::new(far.clone(), far), 2.0);
        assert!(sparse.count() as usize <= CELLS_PER_ROBOT * 1000);
    }
}
