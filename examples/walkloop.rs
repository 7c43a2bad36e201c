//! The default walk timed as the best of N runs (`cargo run --release --example walkloop -- N
//! [record] [SCENARIO.toml]`): with `record` every tick's record is built and kept
//! (`Recorded::all`), without it the run has no observer and builds none; a scenario file
//! replaces the default. Robust against a noisy machine; see benches/README.md.

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let rest: Vec<String> = args.collect();
    let record = rest.iter().any(|a| a == "record");
    let s = match rest.iter().find(|a| a.ends_with(".toml")) {
        Some(path) => simulation::Scenario::from_path(std::path::Path::new(path))
            .unwrap_or_else(|e| panic!("{e}")),
        None => simulation::Scenario::paper(),
    };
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
