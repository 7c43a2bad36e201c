//! Pushes (`[[push]]` in a scenario): a force on the trunk or the pelvis for a while, on both
//! plants — validated, obeying Newton on the whole body, and survived up to a measured size.

use simulation::{Fall, Outcome};

mod common;
use common::{run, with_push};

/// Bad pushes name the entry, the field and the value.
#[test]
fn bad_pushes_are_refused_with_the_field() {
    for (push, field, value) in [
        (
            "start = 1.0\nduration = 0.0\nforce = [10.0, 0.0]",
            "push[0].duration",
            "0",
        ),
        (
            "start = 99.0\nduration = 0.1\nforce = [10.0, 0.0]",
            "push[0].start",
            "99",
        ),
        (
            "start = 1.0\nduration = 0.1\nforce = [1e5, 0.0]",
            "push[0].force[0]",
            "100000",
        ),
        (
            "start = 1.0\nduration = 0.1\nforce = [1.0, 0.0]\nbody = \"head\"",
            "push[0].body",
            "head",
        ),
    ] {
        let e = with_push("scenarios/paper.toml", push)
            .expect_err(push)
            .to_string();
        assert!(e.contains(field) && e.contains(value), "{push}: {e}");
    }
}

/// Newton on the whole body while it is pushed: the change of the centre of mass's momentum
/// over the push is the impulse of the push and of the floor's horizontal force, to 1 % of the
/// push's impulse — on the rigid foot (the floor's force from the plant's generated ground
/// reaction less the push) and on the contact plant (the contact forces). The centre of mass's
/// velocity comes from the generated centre-of-mass function, the floor's force from the
/// records: a push applied at the wrong point or counted twice fails it.
#[test]
fn a_push_changes_the_momentum_by_its_impulse() {
    for file in ["scenarios/paper.toml", "scenarios/contact.toml"] {
        let s = with_push(file, "start = 2.3\nduration = 0.1\nforce = [60.0, -20.0]").unwrap();
        let (_, rec) = run(&s);
        let m = s.plant.parameters().total_mass;
        let dt = 1.0 / s.rate;
        let (a, b) = (2300, 2400);
        // the CM velocity in the floor frame: relative to the stance ankle plus the ankle's own
        // (zero on the rigid foot; on the contact floor the foot rolls and the ankle moves with
        // it by millimetres a second), the ankle's by central differences of its floor x
        assert_eq!(
            rec[a - 1].step,
            rec[b + 1].step,
            "{file}: a touch-down inside the window"
        );
        let floor_velocity =
            |k: usize| rec[k].cm[2] + (rec[k + 1].stance_x - rec[k - 1].stance_x) / (2.0 * dt);
        let gained = m * (floor_velocity(b) - floor_velocity(a));
        let floor: f64 = rec[a..b].iter().map(|r| r.fx * dt).sum();
        let impulse = 60.0 * 0.1;
        assert!(
            (gained - floor - impulse).abs() < 0.01 * impulse,
            "{file}: momentum gained {gained} N s, floor {floor} N s + push {impulse} N s"
        );
    }
}

/// The walk at 0.4 m/s pushed at the trunk for 0.1 s in mid-step (t = 3.5 s) survives 20 N s
/// both ways on both plants (a capture step lengthens or shortens the step) and ends in a
/// physical fall beyond (measured limits, `biped robustness`: forwards 31.0 N s on the rigid
/// foot, 18.9 on the contact plant — where 25 and 30 N s complete too, 35 slips; backwards
/// 68.8 and 56.5 N s): 40 N s forwards on both.
#[test]
fn the_walk_survives_a_measured_push_and_falls_physically_beyond() {
    let cases: [(&str, &[(f64, bool)]); 2] = [
        (
            "scenarios/paper.toml",
            &[(100.0, true), (-200.0, true), (200.0, true), (400.0, false)],
        ),
        (
            "scenarios/contact.toml",
            &[(100.0, true), (-200.0, true), (200.0, true), (400.0, false)],
        ),
    ];
    for (file, pushes) in cases {
        for &(force, survives) in pushes {
            let push = format!("start = 3.5\nduration = 0.1\nforce = [{force:.1}, 0.0]");
            let (outcome, _) = run(&with_push(file, &push).unwrap());
            match (survives, outcome) {
                (true, Outcome::Completed) => {}
                (false, Outcome::Fell { fall, .. }) => assert!(
                    !matches!(fall, Fall::Diverged | Fall::NonFiniteTorques),
                    "{file}: {force} N: {fall}"
                ),
                (_, o) => panic!("{file}: {force} N for 0.1 s: {o:?}"),
            }
        }
    }
}
