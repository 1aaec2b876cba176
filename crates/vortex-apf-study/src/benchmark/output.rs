//! The study's files: runs.csv (every run) and summary.md (the per-variant and per-bucket
//! tables); the chart of success per bucket is drawn by the figures crate.

use std::fmt::Write as _;

use super::{ScenarioResult, Summary, MATCH_TOLERANCE};
use vortex_apf_model::planner::Outcome;

/// runs.csv: one row per scenario and variant, in file order.
pub fn runs_csv(results: &[ScenarioResult]) -> String {
    let mut out = String::from(
        "scenario,bucket,start_x,start_y,goal_x,goal_y,optimal_length,astar_length,variant,mode,direction,outcome,iterations,path_length,distance_to_goal,length_ratio,map_clearance\n",
    );
    let opt = |v: Option<f64>| v.map(|x| format!("{x:.6}")).unwrap_or_default();
    for r in results {
        let s = &r.scenario;
        for run in &r.runs {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{:.6},{},{},{},{},{},{},{:.6},{:.6},{},{}",
                r.index,
                s.bucket,
                s.start.0,
                s.start.1,
                s.goal.0,
                s.goal.1,
                s.optimal_length,
                opt(r.astar_length),
                run.variant.label(),
                run.variant.mode.name(),
                run.variant.direction.name(),
                run.outcome.name(),
                run.iterations,
                run.path_length,
                run.distance_to_goal,
                opt(r.length_ratio(run)),
                opt(run.map_clearance),
            );
        }
    }
    out
}

fn ratio_text(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.3}")).unwrap_or_else(|| "–".into())
}

/// The per-variant table, in Markdown: reached and each outcome's share, and the median ratio.
pub fn variant_table(summary: &Summary) -> String {
    let mut out = String::from(
        "| variant | reached | trapped | collided | iteration limit | unreachable | median length ratio |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for v in &summary.variants {
        let t = &v.all;
        let pct = |o: Outcome| format!("{:.1}%", 100.0 * t.share(o));
        let _ = writeln!(
            out,
            "| {} | {} ({}/{}) | {} | {} | {} | {} | {} |",
            v.variant.label(),
            pct(Outcome::Reached),
            t.count(Outcome::Reached),
            t.scenarios,
            pct(Outcome::Trapped),
            pct(Outcome::Collided),
            pct(Outcome::IterationLimit),
            pct(Outcome::Unreachable),
            ratio_text(t.median_length_ratio),
        );
    }
    let a = &summary.astar;
    let _ = writeln!(
        out,
        "| A* (octile, no corner cutting) | {:.1}% ({}/{}) | – | – | – | – | {} |",
        100.0 * share(a.found, summary.scenarios),
        a.found,
        summary.scenarios,
        ratio_text(a.median_length_ratio),
    );
    out
}

/// The per-bucket table, in Markdown: each variant's reached share and median ratio.
pub fn bucket_table(summary: &Summary) -> String {
    let mut out = String::from("| bucket | scenarios |");
    for v in &summary.variants {
        let _ = write!(out, " {} |", v.variant.label());
    }
    out.push_str("\n|---|---|");
    out.push_str(&"---|".repeat(summary.variants.len()));
    out.push('\n');
    for (k, bucket) in summary.buckets().into_iter().enumerate() {
        let count = summary.variants[0].buckets[k].1.scenarios;
        let _ = write!(out, "| {bucket} | {count} |");
        for v in &summary.variants {
            let t = &v.buckets[k].1;
            let _ = write!(
                out,
                " {:.0}% ({}) |",
                100.0 * t.reached(),
                ratio_text(t.median_length_ratio)
            );
        }
        out.push('\n');
    }
    out
}

fn share(count: usize, total: usize) -> f64 {
    if total == 0 {
        0.0
    } else {
        count as f64 / total as f64
    }
}

/// summary.md: the study's inputs, the per-variant table and the per-bucket table.
pub fn summary_markdown(summary: &Summary) -> String {
    format!(
        "# Moving AI benchmark\n\n\
         Map `{}`, scenarios `{}`: {} scenario(s), each planned from the start cell's centre to \
         the goal cell's centre. Our A* (octile, diagonal √2, no corner cutting) matches the \
         file's optimal length within {} relative on {} of them.\n\n\
         Shares count every scenario. Length ratio: path length (plus the last gap to the goal) \
         over the file's optimal length, median over reached runs; an APF path is not held to \
         grid moves, so it can be shorter than the octile optimum.\n\n\
         ## Per variant\n\n{}\n## Per bucket\n\nReached share (median length ratio).\n\n{}",
        summary.map,
        summary.scen,
        summary.scenarios,
        MATCH_TOLERANCE,
        summary.astar.matched,
        variant_table(summary),
        bucket_table(summary),
    )
}
