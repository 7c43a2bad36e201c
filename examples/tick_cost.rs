//! The control tick on the three states of the criterion bench (`benches/tick.rs`), in a
//! loop: `cargo run --release --example tick_cost -- CASE N` with CASE one of `inactive`
//! (paper's projection, nothing to project), `constrained-none` (the constraint block, no row
//! violated), `constrained-active` (two or more rows active). Prints the best mean of 200
//! rounds of N ticks. Under `valgrind --tool=callgrind --toggle-collect='*tick_loop*'` the
//! instructions divided by 200 N are the tick's instruction count, which a noisy machine does
//! not change (benches/README.md).

#[path = "common/states.rs"]
mod states;

use controller::models::paper::Paper;
use controller::{Controller, ControllerConfig, DOF, Projection};
use std::hint::black_box;
use std::time::Instant;

#[inline(never)]
fn tick_loop(c: &Controller<'_, Paper>, t: f64, q: &[f64; DOF], w: &[f64; DOF], n: usize) {
    for _ in 0..n {
        black_box(c.tick(black_box(t), black_box(q), black_box(w)));
    }
}

/// Rounds of N ticks; the fastest is reported (a noisy machine only slows rounds down).
const ROUNDS: usize = 200;

fn main() {
    let mut args = std::env::args().skip(1);
    let case = args.next().unwrap_or_else(|| "constrained-active".into());
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(10_000);
    let records = states::walk_records();
    let paper = states::planned(ControllerConfig::default().projection);
    let constrained = states::planned(Projection::Constrained);
    let active = |c: &Controller<'_, Paper>, r: &simulation::Record| {
        c.tick(r.t, &r.q, &r.w).zmp.active.is_some()
    };
    let (controller, record) = match case.as_str() {
        "inactive" | "constrained-none" => {
            let r = records
                .iter()
                .find(|r| !active(&paper, r) && !active(&constrained, r))
                .expect("a tick with nothing to project");
            let c = if case == "inactive" {
                &paper
            } else {
                &constrained
            };
            (c, r)
        }
        "constrained-active" => {
            let r = records
                .iter()
                .find(|r| {
                    constrained
                        .tick(r.t, &r.q, &r.w)
                        .constraints
                        .active
                        .count_ones()
                        >= 2
                })
                .expect("a tick with two rows active");
            (&constrained, r)
        }
        other => {
            eprintln!("unknown case {other:?}: inactive, constrained-none or constrained-active");
            std::process::exit(2);
        }
    };
    let mut best = f64::INFINITY;
    for _ in 0..ROUNDS {
        let start = Instant::now();
        tick_loop(controller, record.t, &record.q, &record.w, n);
        best = best.min(start.elapsed().as_secs_f64() / n.max(1) as f64);
    }
    let c = controller.tick(record.t, &record.q, &record.w).constraints;
    println!(
        "{case}: best of {ROUNDS} × {n} ticks: {:.1} ns (rows violated {:#b}, active {:#b})",
        best * 1e9,
        c.violated,
        c.active
    );
}
