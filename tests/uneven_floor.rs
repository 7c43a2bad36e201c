//! The contact plant on a floor that is not level (`[contact] floor`), and the controller's
//! late landing (`reach_speed`): judged on the plant — where the feet are against the floor
//! under them, the floor's forces — not on the controller's bookkeeping.

use std::path::Path;

use simulation::{Floor, Outcome, Record, Recorded, Run, Scenario, simulate};

/// scenarios/contact.toml with `edits` (find, replace) applied to its text and the floor
/// profile `floor` ([[x, h], …], m) written into its `[contact]` section.
fn scenario(floor: &[[f64; 2]], edits: &[(&str, &str)]) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/contact.toml");
    let mut text = std::fs::read_to_string(&path).expect("scenarios/contact.toml");
    for (find, replace) in edits {
        assert!(text.contains(find), "{find:?} not in the scenario");
        text = text.replace(find, replace);
    }
    let section = "\n[contact]";
    assert!(text.contains(section), "no [contact] section");
    let vertices: Vec<String> = floor.iter().map(|[x, h]| format!("[{x}, {h}]")).collect();
    let line = format!("{section}\nfloor = [{}]", vertices.join(", "));
    Scenario::from_toml(&text.replacen(section, &line, 1), &path).expect("valid scenario")
}

fn recorded(s: &Scenario) -> (Run, Vec<Record>) {
    let mut rec = Recorded::all();
    let run = simulate(s, &mut rec);
    (run, rec.records)
}

/// A step of `h` m in the floor from x = 1.45 m on (a 2 cm ramp): between the third and the
/// fourth footholds of the experiment's 0.4 m steps.
fn step(h: f64) -> [[f64; 2]; 2] {
    [[1.45, 0.0], [1.47, h]]
}

/// The floor's height under `x` (m) in `s`.
fn floor_at(s: &Scenario, x: f64) -> f64 {
    match s.plant_type {
        simulation::PlantType::Contact(c) => c.floor.height(x),
        simulation::PlantType::RigidFoot => panic!("not the contact plant"),
    }
}

/// The physics does not depend on where the floor is: the experiment on a floor raised by
/// 13 mm everywhere is the experiment on the level floor, every body 13 mm higher — the same
/// joint states (to 1e-9: the contact's depth is y − h, rounded once more), touch-downs and
/// outcome. (Regression: a floor height added to the forces but not to the start state, or to
/// one of the contact's two evaluations, fails it.)
#[test]
fn a_floor_raised_everywhere_changes_nothing_but_the_height() {
    let (level, level_rec) = recorded(&scenario(&[], &[]));
    let raised = scenario(&[[0.0, 0.013]], &[]);
    let (run, rec) = recorded(&raised);
    assert_eq!(run.outcome, level.outcome);
    assert_eq!(run.touch_downs.len(), level.touch_downs.len());
    assert_eq!(rec.len(), level_rec.len());
    let mut worst = 0.0f64;
    for (a, b) in rec.iter().zip(&level_rec) {
        for k in 0..6 {
            worst = worst
                .max((a.q[k] - b.q[k]).abs())
                .max((a.w[k] - b.w[k]).abs() * 1e-2);
        }
        let (ha, hb) = (a.feet.lowest(), b.feet.lowest());
        assert!((ha[0] - hb[0]).abs() < 1e-9 && (ha[1] - hb[1]).abs() < 1e-9);
        assert!((a.feet.ankle_height - b.feet.ankle_height - 0.013).abs() < 1e-9);
    }
    assert!(worst < 1e-9, "joint states differ by {worst}");
}

/// A floor 1 cm lower beyond an edge between two footholds. The paper's end state holds the
/// swing foot at the stance sole's level, 1 cm above the floor there, and the robot topples
/// over it; with the late landing (reach_speed, contact.toml's 0.25 m/s) the foot goes on
/// down, lands on the lower floor and the experiment completes. Judged on the plant: every
/// foothold after the edge is on the lower floor (its ankle 1 cm lower, less the sink), no
/// point of the swing foot, from its lift-off to its landing, is below the floor under it by
/// more than the static sink (a foot pressed through the lower floor would be), and the floor
/// never pulls.
#[test]
fn a_floor_one_centimetre_lower_is_reached_by_the_late_landing() {
    let floor = step(-0.01);
    let off = scenario(&floor, &[("reach_speed = 0.25", "reach_speed = 0.0")]);
    let run = simulate(&off, &mut ());
    assert!(
        matches!(run.outcome, Outcome::Fell { .. }),
        "without the late landing: {:?}",
        run.outcome
    );
    let on = scenario(&floor, &[]);
    let (run, rec) = recorded(&on);
    assert_eq!(run.outcome, Outcome::Completed, "with it");
    let p = on.plant.parameters();
    let depth = match on.plant_type {
        simulation::PlantType::Contact(c) => c.law.static_depth(0.25 * p.total_mass * p.gravity),
        simulation::PlantType::RigidFoot => unreachable!(),
    };
    let beyond = run.stance_positions.iter().filter(|&&x| x > 1.5).count();
    assert!(beyond >= 5, "{beyond} footholds beyond the edge");
    let (mut step, mut lifted) = (usize::MAX, false);
    for r in &rec {
        // the stance ankle on the floor under it (3 mm: its sink, and its rise as the foot
        // rolls on the toe; the step is 10 mm)
        let under = floor_at(&on, r.stance_x);
        assert!(
            (r.feet.ankle_height - under).abs() < 3e-3,
            "t = {}: stance ankle {} m over a floor at {under} m",
            r.t,
            r.feet.ankle_height
        );
        // the swing foot from its lift-off to its landing (the reach pressing it down
        // included), over the floor under it
        if r.step != step {
            (step, lifted) = (r.step, false);
        }
        lifted |= r.feet.force[2][1] == 0.0 && r.feet.force[3][1] == 0.0;
        if lifted && on.phases[r.phase].task.step_size > 0.0 {
            let lowest = r.feet.lowest()[1];
            assert!(
                lowest >= -depth,
                "t = {}: swing foot {lowest} m in the floor",
                r.t
            );
        }
        assert!(
            r.feet.force.iter().all(|f| f[1] >= 0.0),
            "t = {}: pulls",
            r.t
        );
    }
}

/// On the level floor the late landing changes nothing: the default contact experiment
/// (reach_speed 0.25 m/s) is the same run, record for record, as with it off — its landings
/// all come in time.
#[test]
fn on_the_level_floor_the_late_landing_never_acts() {
    let (a, ra) = recorded(&scenario(&[], &[]));
    let (b, rb) = recorded(&scenario(
        &[],
        &[("reach_speed = 0.25", "reach_speed = 0.0")],
    ));
    assert_eq!(a.outcome, Outcome::Completed);
    assert_eq!(a.outcome, b.outcome);
    // Debug: NaN fields (a ZMP without load) compare equal as text
    assert_eq!(ra.len(), rb.len());
    for (x, y) in ra.iter().zip(&rb) {
        assert_eq!(format!("{x:?}"), format!("{y:?}"), "t = {}", x.t);
    }
}

/// A floor profile that is not one is refused, naming the field and the value.
#[test]
fn a_bad_floor_profile_is_refused_with_its_field() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/contact.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    for bad in [
        "[[1.0, 0.0], [0.5, 0.0]]",
        "[[0.0, 0.0], [0.01, 0.05]]",
        "[[0.0, 2.0]]",
    ] {
        let edited = text.replacen("\n[contact]", &format!("\n[contact]\nfloor = {bad}"), 1);
        let e = Scenario::from_toml(&edited, &path).unwrap_err().to_string();
        assert!(e.contains("contact.floor"), "{e}");
        assert!(e.contains("contact.toml"), "{e}");
    }
    assert!(Floor::new(&[[0.0, 0.0]; 33]).is_err());
}

/// One tick past a step's planned end with the foot not landed, the swing ankle level with the
/// stance sole and at rest. With the late landing the swing ankle is asked down and the
/// constraint block lets it go (the floor-clearance rows keep the sole above the lowered
/// floor): ÿ_a of the block's ω̇*, from the model's J, is far below 0; without the rule the
/// end state is held (ÿ_a ≈ 0). Either way the tick reports the bodies' own task
/// state, not the one relative to the lowered floor the block was given. (Regression: the
/// block given the actual height holds the sole at the model's floor, ÿ_a ≥ 0.)
#[test]
fn a_late_tick_asks_the_swing_foot_down_and_reports_the_actual_task_state() {
    use controller::models::paper::Paper;
    use controller::{
        BipedModel, Controller, ControllerConfig, DOF, Projection, TaskParameters, Trig,
        standing_pose,
    };
    let task = TaskParameters {
        step_size: 0.4,
        speed: 0.4,
        pelvis_height: 0.9,
        swing_height: 0.02,
    };
    let controller = |reach_speed| {
        let config = ControllerConfig {
            projection: Projection::Constrained,
            reach_speed,
            ..ControllerConfig::default()
        };
        Controller::new(&Paper, config, task, 0.0)
    };
    let (on, off) = (controller(0.25), controller(0.0));
    let q = standing_pose(&Paper, [0.2, 0.88], 0.05, 0.4).expect("reachable");
    let w = [0.0; DOF];
    let t = on.plan().end + 0.04;
    let (late, held) = (on.tick(t, &q, &w), off.tick(t, &q, &w));
    let j = Paper.task_jacobian(&Trig::new(&q));
    let ankle = |dw: &[f64; DOF]| (0..DOF).map(|k| j[4][k] * dw[k]).sum::<f64>();
    // the law after the target 0.25 m/s × 0.04 s = 1 cm down, moving down at 0.25 m/s
    assert!(
        late.task_acceleration[4] < -100.0,
        "{}",
        late.task_acceleration[4]
    );
    // ω̇* goes down too (the ZMP's rows take part of so steep a command at rest; the sole's
    // rows at the model's floor would allow ÿ_a ≥ 0 only)
    let achieved = ankle(&late.zmp.dw);
    assert!(achieved < -100.0, "ÿ_a of ω̇* {achieved}");
    assert!(ankle(&held.zmp.dw).abs() < 1.0, "{}", ankle(&held.zmp.dw));
    assert_eq!(format!("{:?}", late.task), format!("{:?}", held.task));
    assert!(
        late.task.position[4].abs() < 1e-12,
        "{}",
        late.task.position[4]
    );
}
