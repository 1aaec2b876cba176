//! Progress bars on the terminal for work the library reports through
//! [`vortex_apf_gpu::evaluator::Progress`]. indicatif draws nothing when stderr is not a terminal, so
//! scripts and tests see only the command's own lines.

use indicatif::{ProgressBar, ProgressStyle};
use vortex_apf_gpu::evaluator::Progress;

/// A bar of `total` items of a study (`scenes`, `scenarios`), with the time left.
pub fn study_bar(total: u64, items: &str) -> ProgressBar {
    ProgressBar::new(total).with_style(
        ProgressStyle::with_template(&format!(
            "{{elapsed_precise}} [{{bar:40}}] {{pos}}/{{len}} {items}, {{eta}} left"
        ))
        .expect("the progress template is valid")
        .progress_chars("=> "),
    )
}

/// A bar for the robots of a basin map traced on the CPU, with the time left.
pub struct RobotBar(ProgressBar);

impl RobotBar {
    pub fn new() -> RobotBar {
        let bar = ProgressBar::hidden().with_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} robots on the CPU, {eta} left",
            )
            .expect("the progress template is valid")
            .progress_chars("=> "),
        );
        RobotBar(bar)
    }
}

impl Progress for RobotBar {
    fn begin(&self, robots: u64) {
        self.0
            .set_draw_target(indicatif::ProgressDrawTarget::stderr());
        self.0.reset();
        self.0.set_length(robots);
    }

    fn advance(&self, robots: u64) {
        self.0.inc(robots);
    }

    fn end(&self) {
        self.0.finish_and_clear();
    }
}
