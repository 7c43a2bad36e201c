//! The leg reach (`leg_reach` in a scenario, controller::leg_reach_height): the pelvis end
//! height held to what leaves both legs bent at the leg exchange — judged on the plant.

use simulation::{Outcome, Record, Scenario};

mod common;
use common::run;

/// paper.toml with `leg_reach` and the plant's trunk mass factor set, the mass estimate off
/// (it takes up much of a trunk's error).
fn experiment(reach: f64, trunk: f64) -> Scenario {
    common::paper_with(
        &[
            ("leg_reach", reach),
            ("trunk_mass", trunk),
            ("mass_estimate", 0.0),
        ],
        "leg_reach.toml",
    )
}

/// A trunk 20 % lighter than the controller's model: with the paper's pelvis height the
/// 0.8 m steps hold the ZMP at the toe's margin for the last quarter of every step, the
/// lighter plant's ZMP passes the toe, and the walk tips over (measured: at 10.0 s, the stop's
/// first step after the 0.8 m/s steps; at 6.0 s, in them, with the continuous barrier gains,
/// `sampled_barriers = false`). With
/// the pelvis end height held to 0.96 of the legs' length at the exchange (0.873 m for 0.8 m
/// steps) it completes the experiment: every knee in front of its ankle–hip line, the floor
/// pushing (F_y > 0 from tick to tick), the plant's ZMP inside the footprint between ticks.
/// The 0.4 m steps are not changed: the run is the same to the bit until the first 0.8 m step.
#[test]
fn a_lighter_trunk_walks_the_long_steps_with_bent_knees() {
    let (outcome, paper) = run(&experiment(0.0, 0.8));
    assert!(
        matches!(outcome, Outcome::Fell { t, .. } if (5.0..10.5).contains(&t)),
        "the paper's pelvis height: {outcome:?}"
    );
    let (outcome, reached) = run(&experiment(0.96, 0.8));
    assert_eq!(outcome, Outcome::Completed);
    common::physical(&reached);
    let before = |rec: &[Record]| rec.iter().take_while(|r| r.t < 5.0).count();
    let n = before(&paper);
    assert!(n > 4000 && n == before(&reached));
    assert!(paper[..n] == reached[..n], "the 0.4 m steps changed");
    assert!(paper[n..].iter().zip(&reached[n..]).any(|(a, b)| a != b));
}

/// A trunk 15 % heavier than the model: with the legs' reach alone (ρ = 0.96: 0.873 m for the
/// 0.8 m steps) the stance leg at the exchange bends its ankle by 0.71 rad, past the model's
/// 0.70, its barrier row takes the ankle's share of the support and the plant tips over in the
/// 0.8 m/s steps; held to the ankle's range (0.876 m) it completes, judged on the plant as
/// above, and the pelvis end height of a 0.8 m step is the one at which the test's own triangle
/// of shank, thigh and ankle–hip line leans the stance shank by the ankle's largest
/// dorsiflexion.
#[test]
fn a_heavier_trunk_walks_with_the_stance_ankle_inside_its_range() {
    let scenario = experiment(0.96, 1.15);
    let (outcome, rec) = run(&scenario);
    assert_eq!(outcome, Outcome::Completed);
    common::physical(&rec);
    // the end height of the first 0.8 m step: the pelvis at its planned end, from the record
    let p = scenario.model.parameters();
    let (b, a) = (p.shank.length, p.thigh.length);
    let lean = |step: f64, h: f64| {
        let d = (0.25 * step * step + h * h).sqrt();
        (0.5 * step / h).atan() + ((b * b + d * d - a * a) / (2.0 * b * d)).acos()
    };
    let h = controller::ankle_reach_height(0.8, b, a, p.limits.ankle.angle[1]).unwrap();
    assert!((lean(0.8, h) - p.limits.ankle.angle[1]).abs() < 1e-9);
    let reach = controller::leg_reach_height(0.9, 0.8, a + b, 0.96);
    assert!(
        lean(0.8, reach) > p.limits.ankle.angle[1] && h > reach,
        "the reach alone is inside the range: {reach} vs {h}"
    );
    let first = rec.iter().rfind(|r| r.step == 5).unwrap();
    assert!(
        (first.pelvis[1] - h).abs() < 0.01,
        "pelvis {:?}",
        first.pelvis
    );
}

/// A reach outside (0.5, 1] (other than 0, the paper's rule) is refused naming the field.
#[test]
fn a_bad_leg_reach_is_refused_with_the_field() {
    common::refused("leg_reach", "0.96", &["0.3", "1.2", "-0.5", "nan"]);
}
