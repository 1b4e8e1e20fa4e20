//! The hierarchy bench's configurations (`benches/support`) run for STEPS steps without
//! timing, for instruction counts that do not depend on the machine's load (valgrind's
//! callgrind, difference of two STEPS: `bash tests/bench_instructions.sh`), printing each
//! level's σ_min and damping at the end.
//!
//! `cargo run --release -p control --example hierarchy_steps -- arm7|spatial_tree|baxter STEPS`
//! (baxter: with EXAMPLE_ROBOT_DATA_DIR set at build time)

#[path = "../benches/support/mod.rs"]
mod support;

use control::MultiTaskController;
use robot_model::TreeModel;

struct Steps(usize);

impl support::Run for Steps {
    fn run<R: TreeModel<N, F> + Clone, const N: usize, const F: usize>(
        &mut self,
        name: &str,
        mut controller: MultiTaskController<R, N, F>,
        q: [f64; N],
        dq: [f64; N],
    ) {
        let mut out = controller.new_outputs();
        for _ in 0..self.0 {
            if let Err(error) = controller.step(
                1e-3,
                std::hint::black_box(&q),
                std::hint::black_box(&dq),
                &mut out,
            ) {
                eprintln!("{name}: {error}");
                std::process::exit(1);
            }
        }
        println!("{name}");
        for (level, report) in out.levels.iter().enumerate() {
            println!(
                "level {}: sigma_min {:.3e}, damping^2 {:.3e}",
                level + 1,
                report.sigma_min,
                report.damping_squared
            );
        }
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "arm7".to_owned());
    let mut steps = Steps(args.next().and_then(|s| s.parse().ok()).unwrap_or(1000));
    match which.as_str() {
        "spatial_tree" => support::spatial_tree(&mut steps),
        #[cfg(example_robot_data)]
        "baxter" => support::baxter(&mut steps),
        "arm7" => support::arm7(&mut steps),
        other => {
            eprintln!("unknown configuration {other} (arm7, spatial_tree, baxter)");
            std::process::exit(2);
        }
    }
}
