//! The constraint block (rows and QP) timed on every tick of the default walk
//! (`cargo run --release --example constraint_timing -- [repeats]`): the walk is simulated once
//! with every record kept; each tick's block is then run again on the recorded state and
//! requested ω̇ with the previous tick's active set as warm start, `repeats` times in a row
//! (default 20), three times; the fastest mean of the three is that tick's time. Prints the median, the 99th percentile and the worst, for
//! ticks with no row violated and for ticks with rows active. See benches/README.md.

use controller::{ConstraintInputs, Trig, constrained_ctrl, forward_kinematics};
use simulation::{Recorded, Scenario, simulate};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let repeats: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20);
    let scenario = Scenario::paper();
    let mut rec = Recorded::all();
    simulate(&scenario, &mut rec);
    let model = scenario.model;
    let p = model.parameters();
    let margin = scenario.controller.zmp_margin;
    let footprint = [p.footprint_min + margin, p.footprint_max - margin];
    let set = controller::ConstraintSet::new(&scenario.controller.constraints, p);
    let (mut free, mut active) = (Vec::new(), Vec::new());
    let mut hint = 0;
    let mut most_rows = 0;
    for r in &rec.records {
        let trig = Trig::new(&r.q);
        let terms = model.tick_terms(&trig, &r.w);
        let task = forward_kinematics(&terms, &r.w);
        let inputs = ConstraintInputs {
            q: &r.q,
            w: &r.w,
            terms: &terms,
            task: &task,
            foot: [trig.sin[5], trig.cos[5]],
            footprint,
            stance_load: None,
            swing_acceleration: None,
        };
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            let t = Instant::now();
            for _ in 0..repeats {
                black_box(constrained_ctrl(
                    black_box(&inputs),
                    &set,
                    black_box(&r.requested),
                    hint,
                ));
            }
            best = best.min(t.elapsed().as_secs_f64() / repeats as f64);
        }
        let c = constrained_ctrl(&inputs, &set, &r.requested, hint);
        hint = c.active;
        most_rows = most_rows.max(c.active.count_ones());
        if c.violated == 0 {
            free.push(best);
        } else {
            active.push(best);
        }
    }
    for (what, times) in [("no row violated", &mut free), ("rows active", &mut active)] {
        times.sort_by(f64::total_cmp);
        if times.is_empty() {
            println!("{what}: no ticks");
            continue;
        }
        let at = |q: f64| times[((times.len() - 1) as f64 * q).round() as usize] * 1e9;
        println!(
            "{what}: {} ticks, median {:.0} ns, 99th percentile {:.0} ns, worst {:.0} ns",
            times.len(),
            at(0.5),
            at(0.99),
            at(1.0)
        );
    }
    println!("most rows active at one tick: {most_rows}");
}
