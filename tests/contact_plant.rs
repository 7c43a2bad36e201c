#![allow(clippy::needless_range_loop)]
//! The floating-base plant with foot–floor contact (`simulation::FloatingPlant`): its contact
//! forces enter the dynamics as Jᵀ F (the energy of an elastic floor is conserved),
//! re-rooting moves no body, and the semi-implicit step converges — each measured against this test's own geometry or a
//! conservation law.

mod common;

use common::{Rng, floating_bodies, models, velocities};
use controller::{DOF, FLOATING_DOF, standing_pose};
use simulation::{ContactModel, FloatingPlant, FloatingState, FrictionLaw};

const N: usize = FLOATING_DOF;

/// Re-rooting at the other foot is a change of coordinates: every body keeps its position,
/// angle and velocity in the floor frame (bodies are listed in the reverse order).
#[test]
fn rerooting_moves_no_body() {
    let mut rng = Rng(3);
    for model in models() {
        let p = model.parameters();
        for _ in 0..200 {
            let x: [f64; N] = core::array::from_fn(|_| rng.uniform(-0.8, 0.8));
            let u: [f64; N] = core::array::from_fn(|_| rng.uniform(-2.0, 2.0));
            let s = FloatingState {
                x,
                u,
                anchor: [None; 4],
            };
            let r = s.rerooted(model);
            let (a, b) = (floating_bodies(p, &s.x), floating_bodies(p, &r.x));
            let (va, vb) = (velocities(p, &s.x, &s.u), velocities(p, &r.x, &r.u));
            for k in 0..7 {
                let (ba, bb) = (&a[k], &b[6 - k]);
                for i in 0..2 {
                    assert!((ba.2[i] - bb.2[i]).abs() < 1e-12, "body {k} position");
                    assert!(
                        (va[k].0[i] - vb[6 - k].0[i]).abs() < 1e-7,
                        "body {k} velocity"
                    );
                }
                assert!((ba.3 - bb.3).abs() < 1e-15 && (va[k].1 - vb[6 - k].1).abs() < 1e-7);
            }
            // and back
            let back = r.rerooted(model);
            for i in 0..N {
                assert!((back.x[i] - s.x[i]).abs() < 1e-12 && (back.u[i] - s.u[i]).abs() < 1e-12);
            }
        }
    }
}

/// Total energy of the free biped on an elastic, frictionless floor: kinetic + gravity
/// (body by body, this test's geometry) + the contact points' elastic energy k δⁿ⁺¹/(n+1).
fn energy(plant: &FloatingPlant, s: &FloatingState) -> f64 {
    let p = plant.model().parameters();
    let law = plant.contact_model();
    let b = floating_bodies(p, &s.x);
    let v = velocities(p, &s.x, &s.u);
    let mut e = 0.0;
    for (b, (vb, r)) in b.iter().zip(&v) {
        e += 0.5 * b.0 * (vb[0] * vb[0] + vb[1] * vb[1]) + 0.5 * b.1 * r * r;
        e += b.0 * p.gravity * b.2[1];
    }
    for pos in plant.contact(s).position {
        let depth = (-pos[1]).max(0.0);
        e += law.stiffness * depth.powf(law.exponent + 1.0) / (law.exponent + 1.0);
    }
    e
}

/// Dropped 1 cm with no torques onto an elastic floor (no dissipation, no friction), the biped
/// bounces and tumbles but keeps its total energy: the contact forces do work only through
/// the points' motion, so a wrong Jᵀ F mapping, a force at the wrong point or a wrong sign
/// shows as energy made or lost.
#[test]
fn on_an_elastic_frictionless_floor_the_energy_is_conserved() {
    let law = ContactModel {
        dissipation: 0.0,
        friction: 0.0,
        ..ContactModel::default()
    };
    for model in models() {
        let plant = FloatingPlant::new(model, law);
        let q = standing_pose(model, [0.02, 0.86], 0.0, 0.0).expect("standing");
        let mut s = FloatingState::from_joints(&q, &[0.0; DOF], [0.0, 0.01]);
        let e0 = energy(&plant, &s);
        let mut touched = false;
        let mut worst = 0.0f64;
        for _ in 0..3000 {
            let (next, contact) = plant.step(&s, &[0.0; DOF], 1e-4).expect("finite");
            touched |= contact.force.iter().any(|f| f[1] > 0.0);
            s = next;
            worst = worst.max((energy(&plant, &s) - e0).abs());
        }
        assert!(touched, "the feet never reached the floor");
        assert!(
            worst < 1e-5 * e0.abs(),
            "{}: energy drift {worst} of {e0}",
            model.parameters().name
        );
    }
}

/// The length of a leg (shank and thigh), m.
fn leg(model: &dyn controller::BipedModel) -> f64 {
    let p = model.parameters();
    p.shank.length + p.thigh.length
}

/// The torques that hold pose `q` at rest with the stance foot welded: T = −f(q, 0) (eq. 1),
/// and joint springs around it.
fn holding(
    model: &dyn controller::BipedModel,
    q0: &[f64; DOF],
    q: &[f64; DOF],
    w: &[f64; DOF],
) -> [f64; DOF] {
    let hold = model.forces(&controller::Trig::new(q0), &[0.0; DOF]);
    core::array::from_fn(|k| -hold[k] + 1000.0 * (q0[k] - q[k]) - 5.0 * w[k])
}

/// A standing pose of `model` (both feet level on the floor, 0.1 m apart).
fn standing(model: &dyn controller::BipedModel) -> [f64; DOF] {
    standing_pose(model, [0.05, 0.95 * leg(model)], 0.0, 0.1).expect("standing")
}

/// The semi-implicit step converges as it shrinks: 0.3 s of a landing — a standing pose let
/// down 2 mm onto the floor, held by the holding torques and joint springs — with the torques
/// of a 1 kHz controller held over its period and the plant taking 2, 4 or 8 steps in it; the
/// final states' differences shrink with the step and stay below 1e-3 (m, rad). Measured:
/// 1.8e-4 and 1.3e-4 — slower than first order through the impact of the landing.
#[test]
fn halving_the_semi_implicit_step_converges() {
    let model = models()[0];
    let plant = FloatingPlant::new(model, ContactModel::default());
    let q0 = standing(model);
    let run = |substeps: usize| {
        let mut s = FloatingState::from_joints(&q0, &[0.0; DOF], [0.0, 0.002]);
        let h = 1e-3 / substeps as f64;
        for _ in 0..300 {
            let (q, w) = s.joints();
            let torques = holding(model, &q0, &q, &w);
            for _ in 0..substeps {
                s = plant.step_semi_implicit(&s, &torques, h).expect("finite").0;
            }
        }
        s
    };
    let (a, b, c) = (run(2), run(4), run(8));
    let diff = |x: &FloatingState, y: &FloatingState| {
        x.x.iter()
            .zip(&y.x)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    };
    let (d1, d2) = (diff(&a, &b), diff(&b, &c));
    eprintln!("0.5 vs 0.25 ms: {d1:e}, 0.25 vs 0.125 ms: {d2:e}");
    assert!(d2 < d1 && d1 < 1e-3, "{d1} → {d2}");
}

/// The torques that hold pose `q` with the stance foot welded, T = −f(q, 0) (eq. 1: the
/// fixed-stance model's gravity torques at the measured pose), and soft joint springs towards
/// `q0` (slow enough for a 1 kHz sampled loop on the 0.2 kg foot).
fn balancing(
    model: &dyn controller::BipedModel,
    q0: &[f64; DOF],
    q: &[f64; DOF],
    w: &[f64; DOF],
) -> [f64; DOF] {
    let gravity = model.forces(&controller::Trig::new(q), &[0.0; DOF]);
    core::array::from_fn(|k| -gravity[k] + 200.0 * (q0[k] - q[k]) - 1.0 * w[k])
}

/// `ticks` control periods of 1 ms on `plant` from `s`, the torques of [`balancing`] towards
/// `q0` from the measured state (q1 the shank's angle to the floor) held over two semi-implicit
/// steps of 0.5 ms; `each_step(tick, contact)` sees every step's contact, `each_tick(state)`
/// the state after every tick.
fn balanced(
    plant: &FloatingPlant,
    q0: &[f64; DOF],
    s: &mut FloatingState,
    ticks: usize,
    mut each_step: impl FnMut(usize, &simulation::Contact),
    mut each_tick: impl FnMut(&FloatingState),
) {
    for k in 0..ticks {
        let (q, w) = measured(s);
        let torques = balancing(plant.model(), q0, &q, &w);
        for _ in 0..2 {
            let (next, c) = plant.step_semi_implicit(s, &torques, 5e-4).expect("finite");
            each_step(k, &c);
            *s = next;
        }
        each_tick(s);
    }
}

/// A pose of `model` on one foot: the stance foot under the hip's 6 cm forward lean, the
/// other foot lifted (knee bent 0.6 rad).
fn one_foot_pose(model: &dyn controller::BipedModel) -> [f64; DOF] {
    let mut q = standing_pose(model, [0.06, 0.95 * leg(model)], 0.0, 0.0).expect("standing");
    (q[3], q[4], q[5]) = (q[3] + 0.3, q[4] - 0.6, q[5] + 0.3);
    q
}

/// The joint angles and rates of `s` as the controller measures them (q1 the shank's angle
/// to the floor).
fn measured(s: &FloatingState) -> ([f64; DOF], [f64; DOF]) {
    let (mut q, mut w) = s.joints();
    (q[0], w[0]) = (q[0] + s.x[2], w[0] + s.u[2]);
    (q, w)
}

/// Standing on one foot, the other lifted, held by the fixed-stance model's gravity torques:
/// the free biped on the contact floor stays on its foot (it turns by < 1 mrad), the floor
/// carries its weight, and the centre of pressure of the contact forces is the fixed-stance
/// model's ZMP of the pose, M_O / F_y at rest, to 1 mm — the two models' ground reactions
/// meet. Semi-implicit step, h = 0.5 ms (two per 1 ms control period; at 1 ms the CoP is
/// 4 cm off and F_y 33 % over the weight).
#[test]
fn on_one_foot_the_centre_of_pressure_is_the_fixed_stance_zmp() {
    let law = ContactModel::default();
    for model in models() {
        let p = model.parameters();
        let q0 = one_foot_pose(model);
        let plant = FloatingPlant::new(model, law);
        let weight = p.total_mass * p.gravity;
        let start = law.static_depth(weight / 2.0);
        let mut s = FloatingState::from_joints(&q0, &[0.0; DOF], [0.0, -start]);
        let deepest = -2.0 * law.static_depth(weight);
        let each_step = |_: usize, c: &simulation::Contact| {
            for (f, pos) in c.force.iter().zip(&c.position) {
                assert!(f[1] >= 0.0 && pos[1] > deepest);
            }
        };
        balanced(&plant, &q0, &mut s, 1000, each_step, |_| {});
        let contact = plant.contact(&s);
        let (q, _) = s.joints();
        let z = model.zmp_coefficients(&controller::Trig::new(&q), &[0.0; DOF]);
        let zmp = s.x[0] + z.moment0 / z.vertical0;
        let cop = contact.centre_of_pressure().expect("loaded");
        let fy: f64 = contact.force.iter().map(|f| f[1]).sum();
        assert!(
            s.x[2].abs() < 1e-3,
            "{}: the foot turned {} rad",
            p.name,
            s.x[2]
        );
        assert!(
            (fy - weight).abs() < 1e-3 * weight,
            "{}: F_y {fy} vs m g {weight}",
            p.name
        );
        assert!(
            (cop - zmp).abs() < 1e-3,
            "{}: CoP {cop} vs ZMP {zmp}",
            p.name
        );
        assert!(contact.force[2][1] == 0.0 && contact.force[3][1] == 0.0);
    }
}

/// The floor's prediction for a body at rest on a heel and a toe at floor x `heel`, `toe`
/// (m) under weight `weight` (N) with its centre of mass at floor x `cm`: the moment balance
/// gives each point's load, the contact law the depth that carries it, m.
fn static_sinks(law: &ContactModel, weight: f64, cm: f64, heel: f64, toe: f64) -> [f64; 2] {
    let on_toe = weight * (cm - heel) / (toe - heel);
    [law.static_depth(weight - on_toe), law.static_depth(on_toe)]
}

/// Dropped from 3 mm onto one foot (the other lifted), held by the fixed-stance gravity
/// torques, the biped comes to rest where the contact law predicts: each point of the foot
/// sunk to the depth that carries its share of the weight (the shares from the moment balance
/// about the centre of mass) to 1 %, the points at rest. A wrong exponent, a stiffness applied
/// twice or a force at the wrong point moves the sinks by far more.
#[test]
fn a_biped_dropped_on_one_foot_comes_to_rest_at_the_static_sink() {
    let law = ContactModel::default();
    for model in models() {
        let p = model.parameters();
        let q0 = one_foot_pose(model);
        let plant = FloatingPlant::new(model, law);
        let mut s = FloatingState::from_joints(&q0, &[0.0; DOF], [0.0, 0.003]);
        let mut touched = false;
        let each_step = |_: usize, c: &simulation::Contact| touched |= c.force[0][1] > 0.0;
        balanced(&plant, &q0, &mut s, 4000, each_step, |_| {});
        assert!(touched);
        let c = plant.contact(&s);
        let (q, w) = measured(&s);
        let cm = s.x[0]
            + model
                .centre_of_mass(&controller::Trig::new(&q), &w)
                .position[0];
        let weight = p.total_mass * p.gravity;
        let predicted = static_sinks(&law, weight, cm, c.position[0][0], c.position[1][0]);
        for (point, want) in predicted.into_iter().enumerate() {
            let depth = -c.position[point][1];
            assert!(
                (depth - want).abs() < 0.01 * want,
                "{}: point {point} sunk {depth} m, predicted {want} m",
                p.name
            );
            let speed = c.velocity[point][0].hypot(c.velocity[point][1]);
            assert!(
                speed < 1e-4,
                "{}: point {point} moves at {speed} m/s",
                p.name
            );
        }
    }
}

/// Pushed along the floor at its ankle while it stands on one foot, held by the gravity
/// torques, the biped slides when the push exceeds μ m g: the foot runs away, the floor's
/// friction is saturated at μ F_n (exactly, with the stick point; to v/√(v² + v_s²) with the
/// regularised law), and the centre of mass accelerates at (F − |ΣF_t|)/m (Newton on the whole
/// body: a contact force mapped to the wrong coordinates breaks it). Below μ m g the stick-point
/// law holds the foot: it moves by the springs' stretch F/(2 k_t) (to 5 %) and then not at
/// all (< 1 µm over the last 0.3 s); the regularised law creeps at its rate
/// v = v_s r/√(1 − r²), r = F/(μ m g) (the price of a continuous stateless law; soft-contact
/// engines creep alike), to 2 %.
#[test]
fn a_pushed_biped_slides_above_mu_weight_and_sticks_or_creeps_below() {
    let regularised = ContactModel {
        tangential: FrictionLaw::REGULARISED,
        ..ContactModel::default()
    };
    for law in [ContactModel::default(), regularised] {
        pushed_along_the_floor(law);
    }
}

fn pushed_along_the_floor(law: ContactModel) {
    let model = models()[0];
    let p = model.parameters();
    let weight = p.total_mass * p.gravity;
    let q0 = one_foot_pose(model);
    for ratio in [0.5, 1.1] {
        let push = ratio * law.friction * weight;
        let plant = FloatingPlant::new(model, law).with_push([push, 0.0]);
        let depth = law.static_depth(weight / 2.0);
        let mut s = FloatingState::from_joints(&q0, &[0.0; DOF], [0.0, -depth]);
        let (mut x, mut v_cm) = (Vec::new(), Vec::new());
        let mut impulse = 0.0; // ∫ (F + ΣF_t) dt over ticks 50..200, N s
        let each_step = |k: usize, c: &simulation::Contact| {
            let tangential: f64 = c.force.iter().map(|f| f[0]).sum();
            let normal: f64 = c.force.iter().map(|f| f[1]).sum();
            if ratio > 1.0 && (50..200).contains(&k) {
                impulse += (push + tangential) * 5e-4;
                let v = c.velocity[0][0];
                let saturated = match law.tangential {
                    FrictionLaw::Regularised { slip_velocity } => {
                        law.friction * normal * v / v.hypot(slip_velocity)
                    }
                    FrictionLaw::Stiction { .. } => law.friction * normal,
                };
                assert!(
                    (tangential + saturated).abs() < 1e-6 * saturated,
                    "sliding: friction {tangential} N, μ F_n = {saturated} N"
                );
            }
        };
        let each_tick = |s: &FloatingState| {
            let (q, w) = measured(s);
            let cm = model.centre_of_mass(&controller::Trig::new(&q), &w);
            x.push(s.x[0]);
            v_cm.push(s.u[0] + cm.velocity[0]);
        };
        balanced(&plant, &q0, &mut s, 400, each_step, each_tick);
        match law.tangential {
            _ if ratio > 1.0 => {
                assert!(x[199] > 0.05, "above μ m g: slid only {} m", x[199]);
                let gained = p.total_mass * (v_cm[199] - v_cm[49]);
                assert!(
                    (gained - impulse).abs() < 0.02 * impulse,
                    "momentum gained {gained} N s, impulse of push and friction {impulse} N s"
                );
            }
            FrictionLaw::Regularised { slip_velocity } => {
                let creep = slip_velocity * ratio / (1.0 - ratio * ratio).sqrt();
                let measured = (x[399] - x[199]) / 0.2;
                assert!(
                    (measured - creep).abs() < 0.02 * creep,
                    "below μ m g: creeps at {measured} m/s, the law's {creep}"
                );
            }
            FrictionLaw::Stiction { stiffness, .. } => {
                let stretch = push / (2.0 * stiffness);
                assert!(
                    (x[399] - stretch).abs() < 0.05 * stretch,
                    "below μ m g: moved {} m, the springs' stretch {stretch} m",
                    x[399]
                );
                assert!(
                    (x[399] - x[99]).abs() < 1e-6,
                    "below μ m g: crept {} m",
                    x[399] - x[99]
                );
            }
        }
    }
}
