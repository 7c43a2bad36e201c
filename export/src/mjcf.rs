//! MJCF (MuJoCo): the same tree as nested bodies, the joints q1..q6 as hinges about −y with
//! their ranges, a torque motor per joint limited to the model's T_max, the heels and toes as
//! spheres touching the sole with the floor's friction, and a floor plane. Every body's inertia
//! is explicit (`<inertial>`), so the visual capsules add nothing. [`Base::Floating`]: the
//! stance foot carries a slide joint along x, one along z and a hinge about −y (MuJoCo's planar
//! root: x_O, y_O and θ0); [`Base::Fixed`]: it is welded to the world.

use std::io;

use crate::robot::Robot;
use crate::xml::{Doc, element, empty, numbers};
use crate::{Base, CONTACT_RADIUS, SLIDE_RANGE};

/// The MJCF of `robot` with base `base`.
pub fn write(robot: &Robot, base: Base) -> io::Result<String> {
    let mut w = crate::xml::document()?;
    element(&mut w, "mujoco", &[("model", robot.name.clone())], |w| {
        empty(
            w,
            "compiler",
            &[("angle", "radian".into()), ("autolimits", "true".into())],
        )?;
        empty(
            w,
            "option",
            &[
                ("gravity", numbers(&[0.0, 0.0, -robot.gravity])),
                ("timestep", "0.0005".into()),
            ],
        )?;
        element(w, "worldbody", &[], |w| {
            empty(
                w,
                "geom",
                &[
                    ("name", "floor".into()),
                    ("type", "plane".into()),
                    ("size", "0 0 1".into()),
                    ("friction", friction(robot.friction)),
                ],
            )?;
            body(w, robot, 0, base)
        })?;
        element(w, "actuator", &[], |w| {
            for j in &robot.joints {
                empty(
                    w,
                    "motor",
                    &[
                        ("name", format!("T{}", &j.name[1..])),
                        ("joint", j.name.to_string()),
                        ("ctrlrange", numbers(&[-j.effort, j.effort])),
                    ],
                )?;
            }
            Ok(())
        })
    })?;
    Ok(crate::xml::finish(w))
}

/// Link `i` and, nested, its descendants.
fn body(w: &mut Doc, robot: &Robot, i: usize, base: Base) -> io::Result<()> {
    let link = &robot.links[i];
    let parent_joint = robot.joints.iter().find(|j| j.child == i);
    let pos = parent_joint.map_or([0.0, 0.0], |j| j.origin);
    element(
        w,
        "body",
        &[
            ("name", link.name.to_string()),
            ("pos", numbers(&[pos[0], 0.0, pos[1]])),
        ],
        |w| {
            match parent_joint {
                Some(j) => hinge(w, j.name, j.range)?,
                None if base == Base::Floating => {
                    for (name, axis) in [("root_x", [1.0, 0.0, 0.0]), ("root_z", [0.0, 0.0, 1.0])] {
                        empty(
                            w,
                            "joint",
                            &[
                                ("name", name.into()),
                                ("type", "slide".into()),
                                ("axis", numbers(&axis)),
                                ("range", numbers(&[-SLIDE_RANGE, SLIDE_RANGE])),
                            ],
                        )?;
                    }
                    hinge(w, "root_pitch", [-SLIDE_RANGE, SLIDE_RANGE])?;
                }
                None => {}
            }
            let i_yy = numbers(&[link.inertia, link.inertia, link.inertia]);
            empty(
                w,
                "inertial",
                &[
                    ("pos", numbers(&[link.com[0], 0.0, link.com[1]])),
                    ("mass", numbers(&[link.mass])),
                    ("diaginertia", i_yy),
                ],
            )?;
            {
                // the segment as a capsule: for the eye only
                let [a, b] = link.segment;
                empty(
                    w,
                    "geom",
                    &[
                        ("type", "capsule".into()),
                        ("fromto", numbers(&[a[0], 0.0, a[1], b[0], 0.0, b[1]])),
                        ("size", "0.02".into()),
                        ("contype", "0".into()),
                        ("conaffinity", "0".into()),
                        ("group", "1".into()),
                    ],
                )?;
            }
            for c in robot.contacts.iter().filter(|c| c.link == i) {
                empty(
                    w,
                    "geom",
                    &[
                        ("name", c.name.to_string()),
                        ("type", "sphere".into()),
                        ("size", numbers(&[CONTACT_RADIUS])),
                        (
                            "pos",
                            numbers(&[c.position[0], 0.0, c.position[1] + CONTACT_RADIUS]),
                        ),
                        ("friction", friction(robot.friction)),
                    ],
                )?;
            }
            if let Some(child) = robot.joints.iter().find(|j| j.parent == i) {
                body(w, robot, child.child, base)?;
            }
            Ok(())
        },
    )
}

fn hinge(w: &mut Doc, name: &str, range: [f64; 2]) -> io::Result<()> {
    empty(
        w,
        "joint",
        &[
            ("name", name.to_string()),
            ("type", "hinge".into()),
            ("axis", "0 -1 0".into()),
            ("range", numbers(&range)),
        ],
    )
}

/// MuJoCo's friction triple: sliding μ, torsional and rolling (small, for the spheres).
fn friction(mu: f64) -> String {
    numbers(&[mu, 0.005, 0.0001])
}
