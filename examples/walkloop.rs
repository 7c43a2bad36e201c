//! The default walk timed as the best of N runs (`cargo run --release --example walkloop -- N
//! [record]`): with `record` every tick's record is built and kept (`Recorded::all`), without it
//! the run has no observer and builds none. Robust against a noisy machine; see
//! benches/README.md.

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let record = args.next().is_some_and(|a| a == "record");
    let s = simulation::Scenario::paper();
    let mut best = f64::INFINITY;
    for _ in 0..n {
        let t = std::time::Instant::now();
        if record {
            let mut rec = simulation::Recorded::all();
            std::hint::black_box(simulation::simulate(std::hint::black_box(&s), &mut rec));
            std::hint::black_box(rec);
        } else {
            std::hint::black_box(simulation::simulate(std::hint::black_box(&s), &mut ()));
        }
        best = best.min(t.elapsed().as_secs_f64());
    }
    let what = if record { "recorded" } else { "no observer" };
    println!("best of {n} ({what}): {:.3} ms", best * 1e3);
}
