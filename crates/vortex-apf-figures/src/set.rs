//! The paper's figure set: figures 1–8 and a comparison of every planner, drawn on the GPU from
//! the same scene, planner and overlays as `render`, and further figures of our own; the report
//! page (`report`) builds on this module.
//!
//! A figure is a [`FigureSpec`]: a file name, a title, a drawing function and a caption written
//! from the study's numbers. [`catalog`] lists them in order; a figure added there (the basin
//! map, say) is drawn, written, counted by the progress bar and put in the report like the rest.

use std::path::Path;

use image::RgbaImage;

use crate::options::FigureOptions;
use crate::painter::Painter;
use crate::study::Study;
use crate::{basin_figure, flow, maps, moving_figure, paper, remedy_figures};
use vortex_apf_render::png::write_png_compact_atomic;
use vortex_apf_render::RenderError;
/// Draws one figure.
pub type DrawFn = fn(&Painter, &Study, &FigureOptions) -> Result<RgbaImage, RenderError>;
/// Writes one figure's caption from the study's numbers.
pub type CaptionFn = fn(&Study) -> String;

/// Where the report puts a figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Section {
    /// The scene's own figures.
    Figures,
    /// The remedies compared on their own scenes, with their table.
    Remedies,
    /// An obstacle that moves, with its table.
    Moving,
}

impl Section {
    pub fn heading(self) -> &'static str {
        match self {
            Section::Figures => "Figures",
            Section::Remedies => "Remedies",
            Section::Moving => "Moving obstacles",
        }
    }
}

/// One figure of the set.
#[derive(Clone, Copy)]
pub struct FigureSpec {
    /// The PNG's name in the output folder.
    pub file: &'static str,
    /// What the report calls it, e.g. "Figure 4. The SAROG local minimum".
    pub title: &'static str,
    pub draw: DrawFn,
    pub caption: CaptionFn,
    pub section: Section,
}

impl FigureSpec {
    /// The file name without `.png`, which `--only` matches (also its `figN` prefix).
    pub fn stem(&self) -> &'static str {
        self.file.trim_end_matches(".png")
    }
}

impl FigureSpec {
    fn new(file: &'static str, title: &'static str, draw: DrawFn, caption: CaptionFn) -> Self {
        FigureSpec {
            file,
            title,
            draw,
            caption,
            section: Section::Figures,
        }
    }

    fn under(self, section: Section) -> Self {
        FigureSpec { section, ..self }
    }
}

/// The figures in the order the report shows them: the paper's, then ours.
pub fn catalog() -> Vec<FigureSpec> {
    let mut figures = paper_figures();
    figures.extend(further_figures());
    figures
}

/// The paper's figures 1–8 and the comparison of every planner.
fn paper_figures() -> Vec<FigureSpec> {
    use paper::*;
    vec![
        FigureSpec::new(
            "fig1_attractive.png",
            "Figure 1. Attractive potential",
            attractive,
            attractive_caption,
        ),
        FigureSpec::new(
            "fig2_repulsive.png",
            "Figure 2. Repulsive potential",
            repulsive,
            repulsive_caption,
        ),
        FigureSpec::new(
            "fig3_total.png",
            "Figure 3. Total potential",
            total,
            total_caption,
        ),
        FigureSpec::new(
            "fig4_sarog_minimum.png",
            "Figure 4. The SAROG local minimum",
            sarog,
            sarog_caption,
        ),
        FigureSpec::new(
            "fig5_vortex_direction.png",
            "Figure 5. Vortex field direction",
            vortex_direction,
            vortex_direction_caption,
        ),
        FigureSpec::new(
            "fig6_configuration.png",
            "Figure 6. Configuration space",
            configuration,
            configuration_caption,
        ),
        FigureSpec::new(
            "fig7_conventional.png",
            "Figure 7. Path of conventional APF",
            conventional,
            conventional_caption,
        ),
        FigureSpec::new(
            "fig8_vortex.png",
            "Figure 8. Paths of APF with the vortex field",
            vortex,
            vortex_caption,
        ),
        FigureSpec::new(
            "comparison.png",
            "Comparison of every planner",
            comparison,
            comparison_caption,
        ),
    ]
}

/// What the paper does not show: the flow as LIC, the basin maps, a real map, the remedies and a
/// moving obstacle.
fn further_figures() -> Vec<FigureSpec> {
    vec![
        FigureSpec::new(
            "flow.png",
            "The flow: conventional against vortex, as line integral convolution",
            flow::flow,
            flow::flow_caption,
        ),
        FigureSpec::new(
            "basins.png",
            "Basin maps: from where each mode reaches the goal",
            basin_figure::basins,
            basin_figure::basins_caption,
        ),
        FigureSpec::new(
            "map_paths.png",
            "A real map: every planner in the TurtleBot3 world",
            maps::map_paths,
            maps::map_paths_caption,
        ),
        FigureSpec::new(
            "map_basins.png",
            "A real map: basin maps of the TurtleBot3 world",
            maps::map_basins,
            maps::map_basins_caption,
        ),
        FigureSpec::new(
            "remedies.png",
            "The remedies side by side: fields and paths",
            remedy_figures::remedies,
            remedy_figures::remedies_caption,
        )
        .under(Section::Remedies),
        FigureSpec::new(
            "remedies_basins.png",
            "The remedies side by side: basin maps",
            remedy_figures::remedies_basins,
            remedy_figures::remedies_basins_caption,
        )
        .under(Section::Remedies),
        FigureSpec::new(
            "moving.png",
            "A moving obstacle: the field at four instants",
            moving_figure::moving,
            moving_figure::moving_caption,
        )
        .under(Section::Moving),
    ]
}

/// A figure as written: where, and what the report says about it.
#[derive(Debug, Clone, PartialEq)]
pub struct WrittenFigure {
    pub file: &'static str,
    pub title: &'static str,
    pub caption: String,
    pub section: Section,
}

/// A figure drawn and not yet written: its pixels, and what the report says about it.
pub struct DrawnFigure {
    image: RgbaImage,
    pub figure: WrittenFigure,
}

impl DrawnFigure {
    /// Writes the figure into `dir` atomically, compressed well (the figures are kept and
    /// embedded in the report). It needs nothing but the pixels, so a caller may encode one
    /// figure while it draws the next.
    pub fn save(&self, dir: &Path) -> Result<(), RenderError> {
        write_png_compact_atomic(&self.image, &dir.join(self.figure.file))
    }
}

/// Draws `spec`. Errors name the file.
pub fn draw_figure(
    painter: &Painter,
    study: &Study,
    options: &FigureOptions,
    spec: &FigureSpec,
) -> Result<DrawnFigure, RenderError> {
    let name = |e: RenderError| match e {
        RenderError::BadInput(message) => {
            RenderError::BadInput(format!("{}: {message}", spec.file))
        }
        other => other,
    };
    let image = (spec.draw)(painter, study, options).map_err(name)?;
    let figure = WrittenFigure {
        file: spec.file,
        title: spec.title,
        caption: (spec.caption)(study),
        section: spec.section,
    };
    Ok(DrawnFigure { image, figure })
}

/// The catalog, or the part of it `only` names (`--only`: figure names such as `fig4` or
/// `comparison`, comma-separated; a paper figure also by its number alone).
pub fn select(only: Option<&str>) -> Result<Vec<FigureSpec>, RenderError> {
    let all = catalog();
    let Some(list) = only else {
        return Ok(all);
    };
    let wanted: Vec<&str> = list
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    // `fig4` names fig4_sarog_minimum; `remedies` names remedies alone, not remedies_basins.
    let matches = |spec: &FigureSpec, name: &str| {
        spec.stem() == name
            || (name.starts_with("fig") && spec.stem().split('_').next() == Some(name))
    };
    if let Some(unknown) = wanted
        .iter()
        .find(|name| !all.iter().any(|s| matches(s, name)))
    {
        let names: Vec<&str> = all.iter().map(FigureSpec::stem).collect();
        return Err(RenderError::BadInput(format!(
            "--only: no figure `{unknown}` (expected some of: {})",
            names.join(", ")
        )));
    }
    Ok(all
        .into_iter()
        .filter(|s| wanted.iter().any(|name| matches(s, name)))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_catalog_has_the_papers_figures_in_order() {
        let files: Vec<&str> = catalog().iter().map(|s| s.file).collect();
        assert_eq!(files.len(), 16);
        for (i, file) in files.iter().take(8).enumerate() {
            assert!(file.starts_with(&format!("fig{}_", i + 1)), "{file}");
        }
        assert_eq!(
            files[8..],
            [
                "comparison.png",
                "flow.png",
                "basins.png",
                "map_paths.png",
                "map_basins.png",
                "remedies.png",
                "remedies_basins.png",
                "moving.png"
            ]
        );
    }

    #[test]
    fn only_takes_a_figures_name_or_a_paper_figures_number() {
        let stems = |only: &str| -> Vec<&str> {
            select(Some(only))
                .unwrap()
                .iter()
                .map(FigureSpec::stem)
                .collect()
        };
        assert_eq!(stems("remedies"), ["remedies"]);
        assert_eq!(
            stems("fig4,remedies_basins"),
            ["fig4_sarog_minimum", "remedies_basins"]
        );
        assert!(select(Some("map")).is_err());
    }
}
