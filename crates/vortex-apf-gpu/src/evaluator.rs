//! The one switch between the GPU kernels and the f64 CPU reference.
//!
//! Every grid of the field and every basin map goes through an [`Evaluator`], opened once from
//! `--backend`. Callers ask for a grid or a map and never look at the backend themselves, so the
//! fallback rule below holds everywhere:
//!
//! - `cpu`: the f64 reference ([`FieldGrid::cpu`], [`basins_cpu`]), always;
//! - `gpu`: the WGSL kernels; any GPU failure is the caller's error;
//! - `auto`: the CPU reference when the adapter is a software one (lavapipe, llvmpipe,
//!   SwiftShader, WARP: it runs the kernels on the same cores, in lock-step and without the
//!   planner's early exits, several times slower than the f64 reference; the README's
//!   performance section has the figures). On a hardware adapter, the WGSL kernels until the
//!   first GPU failure (no adapter, a scene beyond f32's range or the adapter's limits, a device
//!   fault). That failure is reported in one warning line, and from then on this evaluator stays
//!   on the CPU, so the tiles of one figure or the frames of one session never mix evaluators.
//!
//! A solved field (`harmonic`) is solved by the same rule — the WGSL kernel
//! ([`crate::harmonic`]) or the f64 reference — once per scene into the model's solve cache; its
//! grids then sample that solve on the CPU (bilinear interpolation, far cheaper than the solve),
//! and its basin maps descend it by the same rule again (the basin kernel reads the solved grid,
//! [`crate::solved_grid`]).
//!
//! A basin map with a planner escape is the exception: always the CPU's (see
//! [`Evaluator::basins`]).
//!
//! A swarm ([`Evaluator::swarm`]) is stepped by the same rule: the swarm kernel, or the f64
//! reference beside a software adapter.
//!
//! Drawing is not the evaluator's: figures are drawn on the adapter whatever it is.

use std::cell::Cell;
use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use crate::harmonic::HarmonicPipeline;
use crate::swarm::{GpuSwarm, SwarmPipeline};
use crate::{AdapterSummary, BasinPipeline, FieldPipeline, GpuContext, GpuError, Kernel};
use vortex_apf_model::basins::{basins_cpu, basins_cpu_counted, BasinMap};
use vortex_apf_model::grid::{FieldGrid, GridSpec};
use vortex_apf_model::harmonic::{self, HarmonicField};
use vortex_apf_model::scene::{Escape, Scene};
use vortex_apf_model::swarm::{Swarm, SwarmRule};

/// Which evaluator fills grids (`--backend`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Backend {
    /// The GPU when it can do the work, else the CPU (with one warning line).
    #[default]
    Auto,
    /// The GPU, or an error.
    Gpu,
    /// The f64 reference model on the CPU.
    Cpu,
}

impl Backend {
    pub const ALL: [Backend; 3] = [Backend::Auto, Backend::Gpu, Backend::Cpu];

    pub fn name(self) -> &'static str {
        match self {
            Backend::Auto => "auto",
            Backend::Gpu => "gpu",
            Backend::Cpu => "cpu",
        }
    }
}

impl fmt::Display for Backend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Backend {
    type Err = String;

    fn from_str(s: &str) -> Result<Backend, String> {
        Backend::ALL
            .into_iter()
            .find(|b| b.name() == s)
            .ok_or_else(|| format!("unknown backend `{s}` (expected auto, gpu or cpu)"))
    }
}

/// What the GPU evaluators need: a device and each kernel's pipeline, built once.
pub struct GpuKernels {
    pub ctx: GpuContext,
    pub field: FieldPipeline,
    pub basins: BasinPipeline,
    pub harmonic: HarmonicPipeline,
}

impl GpuKernels {
    fn new(ctx: GpuContext) -> GpuKernels {
        GpuKernels {
            field: FieldPipeline::new(&ctx),
            basins: BasinPipeline::new(&ctx),
            harmonic: HarmonicPipeline::new(&ctx),
            ctx,
        }
    }
}

/// Where a warning line goes; the shells print it, tests may collect it.
pub type Warn = fn(&str);

/// Told how far a CPU basin map is: a shell shows it as a progress bar. The GPU's maps take
/// seconds; the CPU's (after a fallback, say) can take minutes on a dense scene.
pub trait Progress: Send + Sync {
    /// A map of `robots` runs begins.
    fn begin(&self, robots: u64);
    /// `robots` more runs ended (called from any thread).
    fn advance(&self, robots: u64);
    /// The map is done.
    fn end(&self);
}

/// Fills field grids and basin maps by the rule in the module's documentation.
pub struct Evaluator {
    requested: Backend,
    /// `None` for `cpu`, or under `auto` when no device could be opened.
    gpu: Option<GpuKernels>,
    /// Set by the first GPU failure under `auto`: the CPU does the rest.
    fell_back: Cell<bool>,
    /// Why `auto` chose the CPU from the start, when it did (said in summary lines).
    cpu_reason: Option<&'static str>,
    warn: Warn,
    progress: Option<Arc<dyn Progress>>,
}

/// Prints `warning: …` on stderr: the default [`Warn`].
pub fn warn_on_stderr(message: &str) {
    eprintln!("warning: {message}");
}

impl Evaluator {
    /// Opens a device of its own (headless) unless `backend` is `cpu`. Under `auto` a device
    /// that cannot be opened is the first failure: warned about, and the CPU does the work.
    pub fn open(backend: Backend) -> Result<Evaluator, GpuError> {
        Evaluator::open_with(backend, warn_on_stderr)
    }

    /// [`Evaluator::open`] with warnings sent to `warn`.
    pub fn open_with(backend: Backend, warn: Warn) -> Result<Evaluator, GpuError> {
        let ctx = match backend {
            Backend::Cpu => None,
            Backend::Gpu => Some(GpuContext::headless()?),
            Backend::Auto => match GpuContext::headless() {
                Ok(ctx) => Some(ctx),
                Err(e) => {
                    warn(&fallback_message(&e));
                    None
                }
            },
        };
        let mut evaluator = match &ctx {
            Some(ctx) => Evaluator::on(ctx, backend),
            None => Evaluator::on_cpu(backend),
        };
        evaluator.warn = warn;
        Ok(evaluator)
    }

    /// An evaluator on a device already open (the one a figure or a window draws with).
    pub fn on(ctx: &GpuContext, backend: Backend) -> Evaluator {
        let cpu_reason = cpu_reason(&ctx.info, backend);
        if backend == Backend::Cpu || cpu_reason.is_some() {
            return Evaluator {
                cpu_reason,
                ..Evaluator::on_cpu(backend)
            };
        }
        Evaluator {
            gpu: Some(GpuKernels::new(ctx.clone())),
            ..Evaluator::on_cpu(backend)
        }
    }

    /// The f64 reference only, whatever was requested.
    fn on_cpu(requested: Backend) -> Evaluator {
        Evaluator {
            requested,
            gpu: None,
            fell_back: Cell::new(false),
            cpu_reason: None,
            warn: warn_on_stderr,
            progress: None,
        }
    }

    /// Sends this evaluator's warnings to `warn` instead of stderr.
    pub fn with_warnings(mut self, warn: Warn) -> Evaluator {
        self.warn = warn;
        self
    }

    /// Reports the progress of every basin map computed on the CPU to `progress`.
    pub fn with_progress(mut self, progress: Arc<dyn Progress>) -> Evaluator {
        self.progress = Some(progress);
        self
    }

    /// The GPU kernels while they are in use (for the bench, which times them one by one).
    pub fn gpu(&self) -> Option<&GpuKernels> {
        self.gpu.as_ref().filter(|_| !self.fell_back.get())
    }

    /// Whether the work runs on the GPU from here on.
    pub fn on_gpu(&self) -> bool {
        self.gpu().is_some()
    }

    /// Where the compute work runs, for a summary line, when `auto` put it on the CPU from the
    /// start: `fields and basin maps on the CPU: software adapter`. `None` otherwise (`cpu` and
    /// `gpu` were asked for by name; a fallback has already said so in a warning).
    pub fn placement(&self) -> Option<String> {
        self.cpu_reason.map(placement_text)
    }

    /// U_t and F_t at every cell centre of `spec`, of the scene as it is at its time
    /// ([`Scene::snapshot`]).
    pub fn field(&self, scene: &Scene, spec: GridSpec) -> Result<FieldGrid, GpuError> {
        self.field_by(scene, spec, Kernel::Binned)
    }

    /// [`Evaluator::field`] with the GPU's kernel named (the CPU has one way only).
    pub fn field_by(
        &self,
        scene: &Scene,
        spec: GridSpec,
        kernel: Kernel,
    ) -> Result<FieldGrid, GpuError> {
        let scene = &*scene.snapshot();
        if scene.field.mode.is_solved() {
            self.solved(scene)?;
            return Ok(FieldGrid::cpu(scene, spec));
        }
        self.either(
            |gpu| gpu.field.compute(&gpu.ctx, scene, spec, kernel),
            || FieldGrid::cpu(scene, spec),
        )
    }

    /// The solved field of a `harmonic` scene, from the model's cache or solved now: by the
    /// WGSL kernel on the GPU, by the f64 reference on the CPU (the fallback rule as for grids).
    pub fn solved(&self, scene: &Scene) -> Result<Arc<HarmonicField>, GpuError> {
        let mut failure = None;
        let field = harmonic::field_with(scene, |grid, settings| {
            match self.either(
                |gpu| gpu.harmonic.solve(&gpu.ctx, grid, settings),
                || harmonic::solve(grid, settings),
            ) {
                Ok(solution) => solution,
                Err(e) => {
                    failure = Some(e);
                    harmonic::solve(grid, settings)
                }
            }
        });
        match failure {
            // `gpu` asked for by name: its failure is the caller's error, and the f64 solve made
            // meanwhile leaves the cache; nothing of it is shown.
            Some(e) => {
                harmonic::forget(scene);
                Err(e)
            }
            None => Ok(field),
        }
    }

    /// A robot started at every cell centre of `spec`, each run to its outcome. A solved field
    /// is solved by the rule above first, then descended by the same rule (the basin kernel
    /// reads the solved grid); a scene in time, and a unicycle (`robot.model`), step every robot
    /// in lockstep with the bodies. A planner escape (`planner.escape`) runs on the CPU whatever
    /// the backend: the basin kernel has no random walks and no guide, and a map without them
    /// would not be the planner's.
    pub fn basins(&self, scene: &Scene, spec: GridSpec) -> Result<BasinMap, GpuError> {
        if scene.field.mode.is_solved() {
            self.solved(scene)?;
        }
        if scene.planner.escape != Escape::None {
            return Ok(self.basins_on_cpu(scene, spec));
        }
        self.either(
            |gpu| gpu.basins.compute(&gpu.ctx, scene, spec),
            || self.basins_on_cpu(scene, spec),
        )
    }

    /// `swarm` after `steps` synchronous steps by `rule`: on the GPU's swarm kernel (f32),
    /// or by the f64 reference, by the fallback rule as for grids.
    pub fn swarm(&self, swarm: &Swarm, rule: &SwarmRule, steps: usize) -> Result<Swarm, GpuError> {
        self.either(
            |gpu| {
                let pipeline = SwarmPipeline::new(&gpu.ctx);
                let mut on_gpu = GpuSwarm::new(&gpu.ctx, &pipeline, swarm, rule)?;
                on_gpu.step(&gpu.ctx, steps)?;
                on_gpu.read(&gpu.ctx)
            },
            || {
                let mut stepped = swarm.clone();
                stepped.run(rule, steps);
                stepped
            },
        )
    }

    fn basins_on_cpu(&self, scene: &Scene, spec: GridSpec) -> BasinMap {
        let Some(progress) = &self.progress else {
            return basins_cpu(scene, spec);
        };
        progress.begin(spec.cells() as u64);
        let map = basins_cpu_counted(scene, spec, &|n| progress.advance(n));
        progress.end();
        map
    }

    /// The one fallback rule: the GPU while it works; under `auto` its first failure moves this
    /// evaluator to the CPU for good.
    fn either<T>(
        &self,
        on_gpu: impl FnOnce(&GpuKernels) -> Result<T, GpuError>,
        on_cpu: impl FnOnce() -> T,
    ) -> Result<T, GpuError> {
        let Some(gpu) = self.gpu() else {
            return Ok(on_cpu());
        };
        match on_gpu(gpu) {
            Ok(value) => Ok(value),
            Err(e) if self.requested == Backend::Auto => {
                (self.warn)(&fallback_message(&e));
                self.fell_back.set(true);
                Ok(on_cpu())
            }
            Err(e) => Err(e),
        }
    }
}

/// Why `auto` computes on the CPU beside `adapter`, when it does.
fn cpu_reason(adapter: &AdapterSummary, backend: Backend) -> Option<&'static str> {
    (backend == Backend::Auto && adapter.software).then_some("software adapter")
}

fn placement_text(reason: &str) -> String {
    format!("fields and basin maps on the CPU: {reason}")
}

/// [`Evaluator::placement`] for an evaluator that `backend` would open on `adapter`, for callers
/// that draw on the adapter and leave the evaluator to a step below them.
pub fn placement(adapter: &AdapterSummary, backend: Backend) -> Option<String> {
    cpu_reason(adapter, backend).map(placement_text)
}

fn fallback_message(e: &GpuError) -> String {
    format!("{e}; computing on the CPU instead")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU64, Ordering};
    use std::sync::Mutex;

    /// Keeps what a CPU basin map reported.
    #[derive(Default)]
    struct Tally {
        begun: Mutex<Vec<u64>>,
        done: AtomicU64,
        ended: AtomicU64,
    }

    impl Progress for Tally {
        fn begin(&self, robots: u64) {
            self.begun.lock().unwrap().push(robots);
        }
        fn advance(&self, robots: u64) {
            self.done.fetch_add(robots, Ordering::Relaxed);
        }
        fn end(&self) {
            self.ended.fetch_add(1, Ordering::Relaxed);
        }
    }

    #[test]
    fn a_cpu_basin_map_reports_every_robot_and_the_same_map() {
        let scene = Scene::default_scene();
        let spec = GridSpec::new(scene.bounds, 12, 10).unwrap();
        let tally = Arc::new(Tally::default());
        let evaluator = Evaluator::open(Backend::Cpu)
            .unwrap()
            .with_progress(tally.clone());
        let map = evaluator.basins(&scene, spec).unwrap();
        assert_eq!(map, basins_cpu(&scene, spec));
        assert_eq!(*tally.begun.lock().unwrap(), [120]);
        assert_eq!(tally.done.load(Ordering::Relaxed), 120);
        assert_eq!(tally.ended.load(Ordering::Relaxed), 1);
    }

    #[test]
    fn backends_parse_by_name() {
        for b in Backend::ALL {
            assert_eq!(b.name().parse::<Backend>(), Ok(b));
        }
        assert!("vulkan".parse::<Backend>().is_err());
    }

    #[test]
    fn cpu_evaluator_is_the_reference() {
        let scene = Scene::default_scene();
        let spec = GridSpec::new(scene.bounds, 9, 7).unwrap();
        let evaluator = Evaluator::open(Backend::Cpu).unwrap();
        assert!(!evaluator.on_gpu());
        assert_eq!(
            evaluator.field(&scene, spec).unwrap(),
            FieldGrid::cpu(&scene, spec)
        );
        assert_eq!(
            evaluator.basins(&scene, spec).unwrap(),
            basins_cpu(&scene, spec)
        );
    }
}
