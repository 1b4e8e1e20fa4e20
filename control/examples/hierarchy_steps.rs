//! The hierarchy bench's configurations (`benches/support`) run for STEPS steps without
//! timing, for instruction counts that do not depend on the machine's load (valgrind's
//! callgrind, difference of two STEPS: `bash tests/bench_instructions.sh`), printing each
//! level's σ_min and damping at the end.
//!
//! `cargo run --release -p control --example hierarchy_steps -- arm7|spatial_tree|baxter STEPS`
//! (baxter: with EXAMPLE_ROBOT_DATA_DIR set at build time); with `time` instead of STEPS it
//! times `step` (the AVX2 encoding where the CPU has it) and `step_baseline` in
//! alternating batches instead.

#[path = "../benches/support/mod.rs"]
mod support;

use control::MultiTaskController;
use robot_model::TreeModel;

struct Steps(usize);

/// Per-step times of `step` and `step_baseline` in alternating batches.
struct Timing;

impl support::Run for Timing {
    fn run<R: TreeModel<N, F> + Clone, const N: usize, const F: usize>(
        &mut self,
        name: &str,
        controller: MultiTaskController<R, N, F>,
        q: [f64; N],
        dq: [f64; N],
    ) {
        const BATCHES: usize = 200;
        const STEPS: usize = 1000;
        let mut controllers = [controller.clone(), controller];
        let mut out = controllers[0].new_outputs();
        let mut per_step = [Vec::with_capacity(BATCHES), Vec::with_capacity(BATCHES)];
        for _ in 0..BATCHES {
            for (encoding, controller) in controllers.iter_mut().enumerate() {
                let start = std::time::Instant::now();
                for _ in 0..STEPS {
                    let q = std::hint::black_box(&q);
                    let dq = std::hint::black_box(&dq);
                    let result = if encoding == 0 {
                        controller.step(1e-3, q, dq, &mut out)
                    } else {
                        controller.step_baseline(1e-3, q, dq, &mut out)
                    };
                    if let Err(error) = result {
                        eprintln!("{name}: {error}");
                        std::process::exit(1);
                    }
                }
                per_step[encoding].push(start.elapsed().as_secs_f64() / STEPS as f64 * 1e6);
            }
        }
        let [step, baseline] = per_step.map(|mut times| {
            times.sort_by(f64::total_cmp);
            (times[0], times[BATCHES / 2])
        });
        println!(
            "{name}: step min {:.3} µs, median {:.3} µs; baseline encoding min {:.3} µs, \
             median {:.3} µs (baseline/step {:.3}), {BATCHES} alternating batches of {STEPS}",
            step.0,
            step.1,
            baseline.0,
            baseline.1,
            baseline.1 / step.1
        );
    }
}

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
    let steps = args.next();
    if steps.as_deref() == Some("time") {
        configuration(&which, &mut Timing);
    } else {
        let mut steps = Steps(steps.and_then(|s| s.parse().ok()).unwrap_or(1000));
        configuration(&which, &mut steps);
    }
}

fn configuration(which: &str, runner: &mut impl support::Run) {
    match which {
        "spatial_tree" => support::spatial_tree(runner),
        #[cfg(example_robot_data)]
        "baxter" => support::baxter(runner),
        "arm7" => support::arm7(runner),
        other => {
            eprintln!("unknown configuration {other} (arm7, spatial_tree, baxter)");
            std::process::exit(2);
        }
    }
}
