// TEMPORARY timing scratch (deleted before hand-off).
use std::time::Instant;
use vortex_apf::bench::cases;
use vortex_apf::gpu::{FieldPipeline, GpuContext, Kernel};
fn main() {
    let which: Vec<String> = std::env::args().skip(1).collect();
    let ctx = GpuContext::headless().unwrap();
    let p = FieldPipeline::new(&ctx);
    for case in cases() {
        if !which.iter().any(|w| w == case.name) {
            continue;
        }
        for kernel in [Kernel::Binned, Kernel::AllPairs] {
            if kernel == Kernel::AllPairs
                && case.scene.obstacles.len() > 3
                && !which.iter().any(|w| w == "ap")
            {
                continue;
            }
            let mut spec = case.spec;
            if kernel == Kernel::AllPairs && case.scene.obstacles.len() > 3 {
                spec.height = 64;
            }
            p.compute(&ctx, &case.scene, spec, kernel).unwrap();
            let mut t1 = vec![];
            let mut t2 = vec![];
            for _ in 0..3 {
                let t = Instant::now();
                p.compute(&ctx, &case.scene, spec, kernel).unwrap();
                t1.push(t.elapsed().as_secs_f64());
                let t = Instant::now();
                p.compute_without_readback(&ctx, &case.scene, spec, kernel)
                    .unwrap();
                t2.push(t.elapsed().as_secs_f64());
            }
            t1.sort_by(f64::total_cmp);
            t2.sort_by(f64::total_cmp);
            let cells = spec.cells() as f64;
            println!(
                "{:<16} {:?}: with {:.4}s ({:.1} Mc/s)  without {:.4}s ({:.1} Mc/s) pairs/s {:.3}G",
                case.name,
                kernel,
                t1[1],
                cells / t1[1] / 1e6,
                t2[1],
                cells / t2[1] / 1e6,
                cells * case.scene.obstacles.len() as f64 / t2[1] / 1e9
            );
        }
    }
}
