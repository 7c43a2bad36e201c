//! The floating-base plant: the free biped of the generated floating-base equations
//! (`floating_mass_matrix`, `floating_forces`, `floating_contact_points`), its feet touching the
//! floor only through the contact forces of [`ContactModel`] at their heels and toes.
//!
//! State (floor frame, SI): x = (x_O, y_O, θ0, θ1..θ6) — the root ankle O, the root foot's and
//! the other bodies' absolute angles — and u = ẋ. The root is a choice of coordinates: which
//! foot is "stance" does not change the physics, and [`FloatingState::rerooted`] moves it to the
//! other foot exactly (a leg exchange without putting any foot anywhere).
//!
//! Forward dynamics M(x) u̇ = f(x, u) + Q_T + Q_c with Q_T of the joint torques (T_k at θ_k, −T_k
//! at θ_(k−1)) and Q_c = Σ_points J_pᵀ F_p of the contact forces; M by LDLᵀ. Integrated by the
//! classical fourth-order Runge–Kutta method with the torques held over a step.

use controller::{BipedModel, DOF, FLOATING_DOF, Trig, sin_cos, sin_cos_n};

use super::contact::ContactModel;
use super::floor::{Floor, LEVEL};
use super::ldlt::Ldlt;

const N: usize = FLOATING_DOF;

/// Number of contact points: root heel, root toe, other heel, other toe.
pub const CONTACT_POINTS: usize = 4;

/// The state of the free biped and of the floor's friction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloatingState {
    /// x_O, y_O (m), θ0..θ6 (rad).
    pub x: [f64; N],
    /// Their rates.
    pub u: [f64; N],
    /// Per contact point (root heel, root toe, other heel, other toe): its stick point, floor
    /// x in m ([`crate::FrictionLaw::Stiction`]; `None` off the floor or with the regularised
    /// law), as of the state's last contact evaluation.
    pub anchor: [Option<f64>; CONTACT_POINTS],
}

/// The feet's contact at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Contact {
    /// Per point (root heel, root toe, other heel, other toe): position in the floor frame, m.
    pub position: [[f64; 2]; CONTACT_POINTS],
    /// Per point: velocity, m/s.
    pub velocity: [[f64; 2]; CONTACT_POINTS],
    /// Per point: the floor's force [F_x, F_y] on the foot, N.
    pub force: [[f64; 2]; CONTACT_POINTS],
    /// Per point: the floor's height h(x) under it, m ([`Floor`]; 0 on the level floor).
    pub floor: [f64; CONTACT_POINTS],
}

impl Contact {
    /// Per point: its height above the floor under it, m (negative: sunk into it).
    pub fn height(&self, p: usize) -> f64 {
        self.position[p][1] - self.floor[p]
    }

    /// The total force of the floor on the root foot and on the other foot, [F_x, F_y], N.
    pub fn foot_forces(&self) -> [[f64; 2]; 2] {
        let sum = |a: usize| {
            [
                self.force[a][0] + self.force[a + 1][0],
                self.force[a][1] + self.force[a + 1][1],
            ]
        };
        [sum(0), sum(2)]
    }

    /// The centre of pressure of all contact forces on the floor, x in m (floor frame); `None`
    /// when no point carries a load.
    pub fn centre_of_pressure(&self) -> Option<f64> {
        let load: f64 = self.force.iter().map(|f| f[1]).sum();
        (load > 0.0).then(|| {
            (0..CONTACT_POINTS)
                .map(|p| self.force[p][1] * self.position[p][0])
                .sum::<f64>()
                / load
        })
    }
}

impl FloatingState {
    /// The free state of the fixed-stance state (q, ω) (joint angles and rates) with the stance
    /// ankle at `ankle` (floor frame, m) and the stance foot level and at rest.
    pub fn from_joints(q: &[f64; DOF], w: &[f64; DOF], ankle: [f64; 2]) -> FloatingState {
        let (theta, rates) = (controller::absolute(q), controller::absolute(w));
        let mut x = [0.0; N];
        let mut u = [0.0; N];
        (x[0], x[1]) = (ankle[0], ankle[1]);
        x[3..].copy_from_slice(&theta);
        u[3..].copy_from_slice(&rates);
        FloatingState {
            x,
            u,
            anchor: [None; CONTACT_POINTS],
        }
    }

    /// The joint angles q_k = θ_k − θ_(k−1) (θ_0 the root foot's angle) and rates, as the
    /// robot's encoders measure them.
    pub fn joints(&self) -> ([f64; DOF], [f64; DOF]) {
        let q = core::array::from_fn(|k| self.x[3 + k] - self.x[2 + k]);
        let w = core::array::from_fn(|k| self.u[3 + k] - self.u[2 + k]);
        (q, w)
    }

    /// The same physical state with the other foot as root: its ankle becomes O, the body
    /// order reverses (the legs' absolute angles are defined alike, so each body keeps its
    /// angle), the rates likewise. `model` gives the other ankle's position and velocity.
    pub fn rerooted(&self, model: &dyn BipedModel) -> FloatingState {
        let (trig, _) = trig_of(&self.x);
        // the other ankle relative to O: the fixed-stance task coordinates 3, 4 (they depend on
        // θ1..θ6 only); its velocity from J = ∂p/∂q with ∂p/∂θ_k = J_k − J_(k+1) (θ = T q)
        let task = model.task_coordinates(&trig);
        let jac = model.task_jacobian(&trig);
        let ankle_velocity = [3, 4].map(|r| {
            (0..DOF)
                .map(|k| {
                    let next = if k + 1 < DOF { jac[r][k + 1] } else { 0.0 };
                    (jac[r][k] - next) * self.u[3 + k]
                })
                .sum::<f64>()
        });
        let a = self.anchor;
        let mut next = FloatingState {
            x: [0.0; N],
            u: [0.0; N],
            anchor: [a[2], a[3], a[0], a[1]],
        };
        next.x[0] = self.x[0] + task[3];
        next.x[1] = self.x[1] + task[4];
        next.u[0] = self.u[0] + ankle_velocity[0];
        next.u[1] = self.u[1] + ankle_velocity[1];
        // bodies: root foot θ0, shank θ1, thigh θ2, trunk θ3, thigh θ4, shank θ5, foot θ6
        for k in 0..7 {
            next.x[2 + k] = self.x[2 + 6 - k];
            next.u[2 + k] = self.u[2 + 6 - k];
        }
        next
    }
}

/// `Trig` of θ1..θ6 and (sin θ0, cos θ0) of state coordinates `x`.
fn trig_of(x: &[f64; N]) -> (Trig, [f64; 2]) {
    let angle: [f64; DOF] = core::array::from_fn(|k| x[3 + k]);
    let (sin, cos) = sin_cos_n(&angle);
    let (s0, c0) = sin_cos(x[2]);
    (Trig { sin, cos, angle }, [s0, c0])
}

/// The free biped of `model` on a floor of `contact`.
#[derive(Clone, Copy)]
pub struct FloatingPlant<'m> {
    model: &'m dyn BipedModel,
    contact: ContactModel,
    /// The floor's profile.
    floor: &'m Floor,
    /// A generalized external force held constant, on x_O, y_O, θ0..θ6 (N, N m).
    external: [f64; N],
}

impl<'m> FloatingPlant<'m> {
    /// The plant of `model` with the contact law `contact`.
    pub fn new(model: &'m dyn BipedModel, contact: ContactModel) -> FloatingPlant<'m> {
        FloatingPlant {
            model,
            contact,
            floor: &LEVEL,
            external: [0.0; N],
        }
    }

    /// The same plant on the floor profile `floor` (level at 0 by default).
    pub fn on_floor(self, floor: &'m Floor) -> FloatingPlant<'m> {
        FloatingPlant { floor, ..self }
    }

    /// The floor's profile.
    pub fn floor(&self) -> &'m Floor {
        self.floor
    }

    /// The same plant with a constant external force `force` ([F_x, F_y], N, floor frame) at
    /// the root ankle O (its generalized force is the force itself on x_O, y_O).
    pub fn with_push(self, force: [f64; 2]) -> FloatingPlant<'m> {
        let mut external = [0.0; N];
        (external[0], external[1]) = (force[0], force[1]);
        self.with_external(external)
    }

    /// The same plant with the generalized external force `external` on x_O, y_O, θ0..θ6
    /// (N, N m), held constant (as the torques are over a step).
    pub fn with_external(self, external: [f64; N]) -> FloatingPlant<'m> {
        FloatingPlant { external, ..self }
    }

    /// The model.
    pub fn model(&self) -> &'m dyn BipedModel {
        self.model
    }

    /// The contact law.
    pub fn contact_model(&self) -> &ContactModel {
        &self.contact
    }

    /// The contact points' positions, velocities and forces at `s`.
    pub fn contact(&self, s: &FloatingState) -> Contact {
        self.contact_and_anchors(s).0
    }

    /// [`Self::contact`] and the stick points it used (`s`'s, updated to the state).
    pub fn contact_and_anchors(
        &self,
        s: &FloatingState,
    ) -> (Contact, [Option<f64>; CONTACT_POINTS]) {
        let (trig, foot) = trig_of(&s.x);
        let points = self.model.floating_contact_points(&trig, &foot);
        contact_at(&self.contact, self.floor, s, &points)
    }

    /// u̇ at `s` for joint torques `torques` (q1..q6, N m) and the contact there; `None` if M
    /// is not positive definite or u̇ not finite.
    pub fn accelerations(
        &self,
        s: &FloatingState,
        torques: &[f64; DOF],
    ) -> Option<([f64; N], Contact)> {
        let e = self.equations(s, torques);
        let a = Ldlt::new(&e.mass)?.solve(&e.force)?;
        Some((a, e.contact))
    }

    /// M, the total generalized force f + Q_T + Q_c and the contact at `s` under `torques`.
    fn equations(&self, s: &FloatingState, torques: &[f64; DOF]) -> Equations {
        let (trig, foot) = trig_of(&s.x);
        let rates: [f64; 7] = core::array::from_fn(|k| s.u[2 + k]);
        let mass = self.model.floating_mass_matrix(&trig, &foot);
        let mut force = self.model.floating_forces(&trig, &foot, &rates);
        for k in 0..DOF {
            force[3 + k] += torques[k];
            force[2 + k] -= torques[k];
        }
        for (f, e) in force.iter_mut().zip(&self.external) {
            *f += e;
        }
        let points = self.model.floating_contact_points(&trig, &foot);
        let (contact, anchor) = contact_at(&self.contact, self.floor, s, &points);
        for p in 0..CONTACT_POINTS {
            for axis in 0..2 {
                let j = point_row(&points, p, axis);
                for i in 0..N {
                    force[i] += contact.force[p][axis] * j[i];
                }
            }
        }
        Equations {
            mass,
            force,
            points,
            contact,
            anchor,
        }
    }

    /// One classical Runge–Kutta step of `h` seconds with the torques held; the contact (and
    /// the stick points, for every stage) at the step's start. `None` when the dynamics are
    /// not finite on the way.
    pub fn step(
        &self,
        s: &FloatingState,
        torques: &[f64; DOF],
        h: f64,
    ) -> Option<(FloatingState, Contact)> {
        let e = self.equations(s, torques);
        let a1 = Ldlt::new(&e.mass)?.solve(&e.force)?;
        let (contact, anchor) = (e.contact, e.anchor);
        let at = |k: &[f64; N], a: &[f64; N], c: f64| FloatingState {
            x: core::array::from_fn(|i| s.x[i] + c * k[i]),
            u: core::array::from_fn(|i| s.u[i] + c * a[i]),
            anchor,
        };
        let s2 = at(&s.u, &a1, 0.5 * h);
        let (a2, _) = self.accelerations(&s2, torques)?;
        let s3 = at(&s2.u, &a2, 0.5 * h);
        let (a3, _) = self.accelerations(&s3, torques)?;
        let s4 = at(&s3.u, &a3, h);
        let (a4, _) = self.accelerations(&s4, torques)?;
        let next = FloatingState {
            x: core::array::from_fn(|i| {
                s.x[i] + h / 6.0 * (s.u[i] + 2.0 * s2.u[i] + 2.0 * s3.u[i] + s4.u[i])
            }),
            u: core::array::from_fn(|i| {
                s.u[i] + h / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i])
            }),
            anchor,
        };
        let finite = next.x.iter().chain(&next.u).all(|v| v.is_finite());
        finite.then_some((next, contact))
    }
}

impl FloatingPlant<'_> {
    /// One semi-implicit step of `h` seconds with the torques held: the velocities by
    /// (M − h Σ_p J_pᵀ (D_p + h K_p) J_p) (u⁺ − u) = h (f + Q_T + Q_c + h Σ_p J_pᵀ K_p J_p u)
    /// — the contact forces' damping D_p = diag(∂F_x/∂v_x, ∂F_y/∂v_y) ≤ 0 (the friction's
    /// damper or steep viscous slope, the Hunt–Crossley dissipation) and the stick point's
    /// spring K_p = diag(∂F_x/∂x, 0) ≤ 0 taken implicitly (a linearised backward Euler step of
    /// the contact forces, as MuJoCo treats its soft contacts' damping) — then the positions by
    /// x⁺ = x + h u⁺ (symplectic Euler). First order, but stable where the explicit step is
    /// not: the friction's stiffness and slope on a foot of 0.2 kg. The contact at the step's
    /// start, its stick points the next state's.
    pub fn step_semi_implicit(
        &self,
        s: &FloatingState,
        torques: &[f64; DOF],
        h: f64,
    ) -> Option<(FloatingState, Contact)> {
        let Equations {
            mut mass,
            mut force,
            points,
            contact,
            anchor,
        } = self.equations(s, torques);
        for p in 0..CONTACT_POINTS {
            let stretch = stretch(&contact, &anchor, p);
            // the normal force is the contact's (contact_at computed it with this law)
            let slopes = self.contact.slopes_under(
                contact.force[p][1],
                contact.height(p),
                contact.velocity[p],
                stretch,
            );
            for (axis, d) in slopes.damping.into_iter().enumerate() {
                let spring = if axis == 0 { slopes.stiffness } else { 0.0 };
                let d = d + h * spring;
                if d == 0.0 {
                    continue;
                }
                let j = point_row(&points, p, axis);
                let spring = h * spring * contact.velocity[p][axis];
                for i in 0..N {
                    force[i] += spring * j[i];
                    for k in 0..=i {
                        mass[i][k] -= h * d * j[i] * j[k];
                    }
                }
            }
        }
        let du = Ldlt::new(&mass)?.solve(&force.map(|v| h * v))?;
        let u: [f64; N] = core::array::from_fn(|i| s.u[i] + du[i]);
        let next = FloatingState {
            x: core::array::from_fn(|i| s.x[i] + h * u[i]),
            u,
            anchor,
        };
        let finite = next.x.iter().chain(&next.u).all(|v| v.is_finite());
        finite.then_some((next, contact))
    }
}

/// The terms of the forward dynamics at one state.
struct Equations {
    mass: [[f64; N]; N],
    force: [f64; N],
    points: [[[f64; 8]; 2]; 4],
    contact: Contact,
    /// The stick points the contact used.
    anchor: [Option<f64>; CONTACT_POINTS],
}

/// The Jacobian row of contact point `p`'s coordinate `axis` over u:
/// (1, 0 | ∂p/∂θ0..θ6) for x and (0, 1 | …) for y.
#[inline]
fn point_row(points: &[[[f64; 8]; 2]; 4], p: usize, axis: usize) -> [f64; N] {
    core::array::from_fn(|i| match i {
        0 | 1 => f64::from(u8::from(i == axis)),
        _ => points[p][axis][i - 1],
    })
}

/// The stretch x − x_a of point `p` from its stick point (0 without one), m.
#[inline]
fn stretch(c: &Contact, anchor: &[Option<f64>; CONTACT_POINTS], p: usize) -> f64 {
    anchor[p].map_or(0.0, |a| c.position[p][0] - a)
}

/// The contact of state `s` from the generated points (relative to O, with derivatives), and
/// the stick points `s`'s became there.
fn contact_at(
    law: &ContactModel,
    floor: &Floor,
    s: &FloatingState,
    points: &[[[f64; 8]; 2]; 4],
) -> (Contact, [Option<f64>; CONTACT_POINTS]) {
    let mut c = Contact::default();
    let mut anchor = [None; CONTACT_POINTS];
    for p in 0..CONTACT_POINTS {
        for axis in 0..2 {
            let d = &points[p][axis];
            c.position[p][axis] = s.x[axis] + d[0];
            c.velocity[p][axis] = s.u[axis] + (0..7).map(|j| d[1 + j] * s.u[2 + j]).sum::<f64>();
        }
        c.floor[p] = floor.height(c.position[p][0]);
        let normal = law.normal(c.height(p), c.velocity[p][1]);
        anchor[p] = law.stick_point(c.position[p][0], normal, s.anchor[p]);
        let tangential = law.tangential(normal, c.velocity[p][0], stretch(&c, &anchor, p));
        c.force[p] = [tangential, normal];
    }
    (c, anchor)
}
