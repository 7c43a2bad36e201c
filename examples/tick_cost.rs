//! The control tick on the states of the criterion bench (`benches/tick.rs`), in a loop:
//! `cargo run --release --example tick_cost -- CASE N` with CASE one of `inactive` (paper's
//! projection, nothing to project), `constrained-none` (the constraint block, no row violated),
//! `constrained-active` (two or more rows active), `projected` (the paper's perpendicular
//! projection acting), `protected` (the swing-protected projection acting). Prints the best
//! mean of 200 rounds of N ticks. Under
//! `valgrind --tool=callgrind --toggle-collect='*tick_loop*'` the instructions divided by 200 N
//! are the tick's instruction count, which a noisy machine does not change
//! (benches/README.md). CASE `ratios`: the three cases' rounds interleaved in one
//! process (inactive, none, active, inactive, …), so that a slow spell of the machine slows all
//! three alike; prints each case's best and median and the medians of the per-round ratios
//! none / inactive and active / inactive.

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

/// A case: its name, the controller and the recorded state it ticks on.
type Case<'a> = (
    &'static str,
    &'a Controller<'a, Paper>,
    &'a simulation::Record,
);

/// The three cases, in the order `ratios` interleaves them (the first is the ratios' base).
type Cases<'a> = [Case<'a>; 3];

/// Rounds of N ticks; the fastest is reported (a noisy machine only slows rounds down).
const ROUNDS: usize = 200;

fn main() {
    let mut args = std::env::args().skip(1);
    let case = args.next().unwrap_or_else(|| "constrained-active".into());
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(10_000);
    let records = states::walk_records();
    let paper = states::planned(ControllerConfig::default().projection);
    let constrained = states::planned(Projection::Constrained);
    let states::BenchStates {
        free,
        projected,
        limited,
    } = states::bench_states(&records);
    let cases: Cases = [
        ("inactive", &paper, free),
        ("constrained-none", &constrained, free),
        ("constrained-active", &constrained, limited),
    ];
    if case == "ratios" {
        return interleaved(&cases, n);
    }
    // the paper's operators acting
    let protected = states::planned(Projection::SwingProtected);
    let single: [Case; 2] = [
        ("projected", &paper, projected),
        ("protected", &protected, projected),
    ];
    let all = || cases.iter().chain(&single);
    let Some(&(_, controller, record)) = all().find(|(name, ..)| *name == case) else {
        let names: Vec<&str> = all().map(|(name, ..)| *name).collect();
        eprintln!("unknown case {case:?}: {} or ratios", names.join(", "));
        std::process::exit(2);
    };
    // one tick first: the constraint block's warm start then has its hint, as in a walk
    controller.tick(record.t, &record.q, &record.w);
    let mut best = f64::INFINITY;
    for _ in 0..ROUNDS {
        best = best.min(round(controller, record, n));
    }
    let c = controller.tick(record.t, &record.q, &record.w).constraints;
    println!(
        "{case}: best of {ROUNDS} × {n} ticks: {:.1} ns (rows violated {:#b}, active {:#b})",
        best * 1e9,
        c.violated,
        c.active
    );
}

/// One round: the mean time of `n` ticks of `controller` on `record`, s.
fn round(controller: &Controller<'_, Paper>, record: &simulation::Record, n: usize) -> f64 {
    let start = Instant::now();
    tick_loop(controller, record.t, &record.q, &record.w, n);
    start.elapsed().as_secs_f64() / n.max(1) as f64
}

/// The three cases' rounds interleaved ([`ROUNDS`] of each, `n` ticks a round): each case's
/// best and median, and the medians of the per-round ratios to the first case.
fn interleaved(cases: &Cases, n: usize) {
    // rounds[k][c]: round k of case c, s a tick
    let mut rounds = [[0.0; 3]; ROUNDS];
    for times in rounds.iter_mut() {
        for (time, (_, controller, record)) in times.iter_mut().zip(cases) {
            *time = round(controller, record, n);
        }
    }
    let median = |mut v: [f64; ROUNDS]| {
        v.sort_by(f64::total_cmp);
        v[ROUNDS / 2]
    };
    let of = |c: usize| -> [f64; ROUNDS] { core::array::from_fn(|k| rounds[k][c]) };
    let ratio = |c: usize| median(core::array::from_fn(|k| rounds[k][c] / rounds[k][0]));
    for (c, (name, ..)) in cases.iter().enumerate() {
        let best = of(c).iter().fold(f64::INFINITY, |m, t| m.min(*t));
        let (best, mid) = (best * 1e9, median(of(c)) * 1e9);
        println!("{name}: best {best:.1} ns, median {mid:.1} ns");
    }
    let (none, active) = (ratio(1), ratio(2));
    println!(
        "median per-round ratio to inactive ({ROUNDS} rounds of {n} ticks each): none {none:.3}, \
         active {active:.3}"
    );
}
