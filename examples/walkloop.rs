fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1);
    let s = simulation::Scenario::paper();
    let mut best = f64::INFINITY;
    for _ in 0..n {
        let t = std::time::Instant::now();
        let run = simulation::simulate(std::hint::black_box(&s), &mut ());
        best = best.min(t.elapsed().as_secs_f64());
        std::hint::black_box(run);
    }
    println!("best of {n}: {:.3} ms", best * 1e3);
}
