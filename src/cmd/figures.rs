//! `figures`: the paper's figure set (and the report), its arguments checked before any work
//! starts, drawn under a progress bar.

use std::ops::RangeInclusive;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use clap::Args;
use vortex_apf::animate::{write_animation_on, AnimationRequest};
use vortex_apf::figures::study::Study;
use vortex_apf::figures::{
    draw_figure, select, DrawnFigure, FigureOptions, FigureSpec, Painter, Section, WrittenFigure,
};
use vortex_apf::report;
use vortex_apf::Scene;
use vortex_apf_gpu::GpuContext;
use vortex_apf_render::output::prepare_output_dir;
use vortex_apf_render::surface::{Clip, View};
use vortex_apf_render::{check_size, offscreen, FigureRenderer, RenderError, Scale};

use super::size::{parse_size, Unit};
use super::{check_lic_length, load_snapshot, placement_suffix, GlobalArgs, UsageError};

#[derive(Debug, Clone, Args)]
pub struct FiguresArgs {
    /// Folder for the PNGs (and report.html); created if missing.
    #[arg(long, value_name = "DIR", default_value = "figures")]
    pub out_dir: PathBuf,
    /// Also write report.html: the scene, every figure with its caption, the planners'
    /// outcomes and the remedies' table, in one self-contained file.
    #[arg(long)]
    pub report: bool,
    /// Size of one panel in pixels (two-panel figures are twice as wide).
    #[arg(
        long,
        value_name = "WxH",
        default_value = "1200x900",
        allow_hyphen_values = true
    )]
    pub size: String,
    /// 3-D view: the camera's direction in degrees, counter-clockwise from +x seen from above.
    #[arg(long, value_name = "DEG", default_value_t = -60.0, allow_negative_numbers = true)]
    pub azimuth: f64,
    /// 3-D view: the camera's height above the ground plane, in degrees (1 to 89).
    #[arg(long, value_name = "DEG", default_value_t = 30.0)]
    pub elevation: f64,
    /// Where the 3-D surfaces stop rising: `auto` (each figure's own: none for the attractive
    /// bowl, the 99th percentile where obstacles spike), `none`, a percentile `p95`, or a value.
    #[arg(long, value_name = "CLIP", default_value = "auto")]
    pub clip: String,
    /// How surface heights follow the potential: linear or log.
    #[arg(long, value_name = "SCALE", default_value = "linear")]
    pub heights: String,
    /// Field grid cells along the longer side for the 2-D figures.
    #[arg(long, value_name = "CELLS", default_value_t = 512)]
    pub grid: u32,
    /// Mesh cells along the longer side for the 3-D surfaces.
    #[arg(long, value_name = "CELLS", default_value_t = 256)]
    pub mesh: u32,
    /// Draw only these figures: names such as `fig4` or `comparison`, comma-separated.
    #[arg(long, value_name = "LIST")]
    pub only: Option<String>,
    /// The `flow` figure's LIC streak length in world units (default: a twelfth of the
    /// scene's longer side).
    #[arg(long, value_name = "LENGTH", allow_negative_numbers = true)]
    pub lic_length: Option<f64>,
    /// Print how long each figure and the report took, in the order drawn, and the report's
    /// animation (drawn on a thread of its own beside them) apart. The remedies' study runs
    /// beside them too, so the remedies' figures show only their own drawing.
    #[arg(long)]
    pub timings: bool,
}

const GRID_RANGE: RangeInclusive<u32> = 16..=4096;
const MESH_RANGE: RangeInclusive<u32> = 8..=1024;

fn cells_in(value: u32, range: RangeInclusive<u32>, flag: &str) -> Result<u32, UsageError> {
    if range.contains(&value) {
        Ok(value)
    } else {
        Err(UsageError(format!(
            "{flag} {value}: expected {} to {} cells",
            range.start(),
            range.end()
        )))
    }
}

fn options(args: &FiguresArgs) -> Result<FigureOptions> {
    let (w, h) = parse_size("--size", &args.size, Unit::Pixels)?;
    check_size(w, h)?;
    let heights: Scale = args.heights.parse()?;
    if heights == Scale::Asinh {
        return Err(UsageError("--heights asinh: expected linear or log".into()).into());
    }
    Ok(FigureOptions {
        size: (w, h),
        grid: cells_in(args.grid, GRID_RANGE, "--grid")?,
        mesh: cells_in(args.mesh, MESH_RANGE, "--mesh")?,
        view: View::checked(args.azimuth, args.elevation)?,
        clip: match args.clip.trim() {
            "auto" => None,
            text => Some(text.parse::<Clip>()?),
        },
        heights,
        lic_length: check_lic_length(args.lic_length)?,
    })
}

/// Draws the figure set of the scene into `--out-dir`, and the report with `--report`. The field
/// grids come from `--backend`; the drawing always needs a GPU adapter (a software one will do).
pub fn run(global: &GlobalArgs, args: FiguresArgs) -> Result<()> {
    let started = Instant::now();
    let options = options(&args)?;
    let specs = select(args.only.as_deref())?;
    let scene = load_snapshot(global)?;
    super::refuse_crowd(global, &scene, "figures")?;
    prepare_output_dir(&args.out_dir)?;
    let mut progress = Progress::new(specs.len() as u64 + 2 * u64::from(args.report));
    let painter = Painter::new(global.backend)?;
    let study = Study::new(&scene);
    progress.lap("(the adapter and the scene)");

    // The remedies' study and the report's animation run from the start, each on a thread of
    // its own beside the figures that need neither; the remedies' figures are drawn last, then
    // put back in catalog order.
    let (remedies, others): (Vec<FigureSpec>, Vec<FigureSpec>) = specs
        .iter()
        .cloned()
        .partition(|spec| spec.section == Section::Remedies);
    let mut written = std::thread::scope(|scope| -> Result<Vec<WrittenFigure>> {
        if !remedies.is_empty() {
            study.start_remedies(scope, &painter.ctx, global.backend);
        }
        let animation = args.report.then(|| {
            let request = AnimationRequest::preview(
                args.out_dir.join(report::ANIMATION_FILE),
                options.size,
                global.backend,
            );
            let (ctx, scene) = (&painter.ctx, &scene);
            scope.spawn(move || animate_beside(ctx, scene, &request))
        });
        let draw = |specs: &[FigureSpec], progress: &mut Progress| {
            draw_and_save(specs, &args.out_dir, |spec| {
                progress.bar.set_message(spec.file);
                let drawn = draw_figure(&painter, &study, &options, spec);
                progress.lap(spec.file);
                drawn
            })
        };
        let mut written = draw(&others, &mut progress)?;
        written.extend(draw(&remedies, &mut progress)?);
        if let Some(animation) = animation {
            progress.bar.set_message(report::ANIMATION_FILE);
            let seconds = animation.join().expect("the animation does not panic")?;
            progress.beside(report::ANIMATION_FILE, seconds);
        }
        Ok(written)
    })?;
    written.sort_by_key(|w| specs.iter().position(|spec| spec.file == w.file));
    if args.report {
        progress.bar.set_message(report::FILE_NAME);
        let about = report::About {
            adapter: format!("{} ({})", painter.ctx.info.name, painter.ctx.info.backend),
            options,
            animation: Some(report::ANIMATION_FILE.to_string()),
        };
        report::write(&args.out_dir, &study, &written, &about)?;
        progress.lap(report::FILE_NAME);
    }
    progress.bar.finish_and_clear();
    if args.timings {
        progress.timings.print();
    }
    eprintln!("{}", summary(&args, written.len(), started, &painter));
    Ok(())
}

/// The line that ends a figure set: what was written where, how long it took and on what.
fn summary(args: &FiguresArgs, figures: usize, started: Instant, painter: &Painter) -> String {
    format!(
        "wrote {} figure{}{} to {} in {:.1} s on {} ({}){}",
        figures,
        if figures == 1 { "" } else { "s" },
        if args.report {
            " and report.html (with animation.gif)"
        } else {
            ""
        },
        args.out_dir.display(),
        started.elapsed().as_secs_f64(),
        painter.ctx.info.name,
        painter.ctx.info.backend,
        placement_suffix(painter.evaluator.placement())
    )
}

/// Draws the report's animation on `ctx` with a renderer of its own (the figures' renderer is
/// busy on the other thread): the seconds it took.
fn animate_beside(
    ctx: &GpuContext,
    scene: &Scene,
    request: &AnimationRequest,
) -> Result<f64, RenderError> {
    let started = Instant::now();
    let renderer = FigureRenderer::new(&ctx.device, offscreen::FORMAT);
    write_animation_on(ctx, &renderer, scene, request, &mut |_| {})?;
    Ok(started.elapsed().as_secs_f64())
}

/// The progress bar over the pieces of a figure set, and the seconds each took.
struct Progress {
    bar: indicatif::ProgressBar,
    timings: Timings,
}

impl Progress {
    fn new(steps: u64) -> Progress {
        let bar = indicatif::ProgressBar::new(steps).with_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} [{bar:30}] {pos}/{len} {msg}",
            )
            .expect("the progress template is valid")
            .progress_chars("=> "),
        );
        Progress {
            bar,
            timings: Timings::default(),
        }
    }

    /// A piece done on a thread of its own, in `seconds`: noted apart from the laps, whose
    /// time it overlapped.
    fn beside(&mut self, name: &'static str, seconds: f64) {
        self.bar.inc(1);
        self.timings.beside.push((name, seconds));
        self.timings
            .lap("(waiting for the pieces beside the figures)");
    }

    /// One piece done: its time noted, the bar one step on (the set-up is not a step).
    fn lap(&mut self, name: &'static str) {
        if !self.timings.laps.is_empty() {
            self.bar.inc(1);
        }
        self.timings.lap(name);
    }
}

/// Draws each of `specs` with `draw` and writes it into `dir`, the PNG of one figure encoded on
/// a thread of its own while the next is drawn (one at a time, so at most two figures' pixels
/// are held): encoding is serial work, drawing and planning keep the other core busy. The files
/// are the same bytes as encoded in turn.
fn draw_and_save(
    specs: &[FigureSpec],
    dir: &Path,
    mut draw: impl FnMut(&FigureSpec) -> Result<DrawnFigure, RenderError>,
) -> Result<Vec<WrittenFigure>> {
    std::thread::scope(|scope| {
        let mut written = Vec::new();
        let mut encoding: Option<std::thread::ScopedJoinHandle<_>> = None;
        for spec in specs {
            let drawn = draw(spec)?;
            if let Some(previous) = encoding.take() {
                previous.join().expect("the PNG encoder does not panic")?;
            }
            written.push(drawn.figure.clone());
            encoding = Some(scope.spawn(move || drawn.save(dir)));
        }
        if let Some(last) = encoding {
            last.join().expect("the PNG encoder does not panic")?;
        }
        Ok(written)
    })
}

/// Seconds per piece of the figure set, each from the end of the one before.
struct Timings {
    last: Instant,
    laps: Vec<(&'static str, f64)>,
    /// Pieces drawn on threads of their own, whose time overlapped the laps.
    beside: Vec<(&'static str, f64)>,
}

impl Default for Timings {
    fn default() -> Self {
        Timings {
            last: Instant::now(),
            laps: Vec::new(),
            beside: Vec::new(),
        }
    }
}

impl Timings {
    fn lap(&mut self, name: &'static str) {
        let now = Instant::now();
        self.laps.push((name, (now - self.last).as_secs_f64()));
        self.last = now;
    }

    fn print(&self) {
        for (name, seconds) in &self.laps {
            eprintln!("{seconds:7.2} s  {name}");
        }
        for (name, seconds) in &self.beside {
            eprintln!("{seconds:7.2} s  {name} (on a thread of its own, beside the figures)");
        }
    }
}
