//! The report's remedies table: every remedy (a row) on every scene (a column), with the share
//! of basin starts it brings to the goal, the share it leaves trapped, and the median ratio of
//! the reached starts' path length to an A* path.

use std::fmt::Write as _;

use super::escape;
use crate::remedies::{RemedyRun, RemedyStudy, REMEDIES};
use vortex_apf_model::planner::Outcome;

/// The section's introduction and table.
pub(super) fn table(page: &mut String, study: &RemedyStudy) {
    page.push_str(
        "<p>Each remedy from the literature on the scenes that trap conventional APF, beside \
         the vortex field and the harmonic potential (which has no local minimum by \
         construction). Each cell gives the share of basin starts that reach the goal, the \
         share trapped, and the median over the reached ones (a subsample of at most 256 \
         starts) of path length over the A* path's length. The figures below draw the same \
         runs.</p>\n<table>\n<tr><th>remedy</th>",
    );
    for scene in &study.scenes {
        let _ = write!(page, "<th>{}</th>", escape(scene.name));
    }
    page.push_str("</tr>\n");
    for (i, variant) in REMEDIES.iter().enumerate() {
        let _ = write!(page, "<tr><td><code>{}</code></td>", variant.label());
        for scene in &study.scenes {
            let _ = write!(page, "<td class=\"n\">{}</td>", cell(&scene.runs[i]));
        }
        page.push_str("</tr>\n");
    }
    page.push_str("</table>\n");
}

/// "reached 99.7%, trapped 0.0%, ×1.04", or why the remedy does not apply.
fn cell(run: &RemedyRun) -> String {
    match &run.result {
        Err(_) => "does not apply".to_string(),
        Ok(r) => format!(
            "reached {:.1}%, trapped {:.1}%, {}",
            100.0 * r.share(Outcome::Reached),
            100.0 * r.share(Outcome::Trapped),
            r.median_ratio
                .map_or("no ratio".to_string(), |x| format!("×{x:.2}"))
        ),
    }
}
