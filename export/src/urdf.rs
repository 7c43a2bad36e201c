//! URDF (ROS, Pinocchio): the links with their inertial data, the revolute joints q1..q6 about
//! −y with their ranges and torque limits, the heels and toes as collision spheres touching the
//! sole. [`Base::Fixed`]: the stance foot is the root link, fixed (the fixed-stance model,
//! Fig. 1). [`Base::Floating`]: URDF has no planar joint in the x–z plane (its `planar` type is
//! Pinocchio's x–y), so the floor link `floor` carries a prismatic joint along x, one along z
//! and a revolute one about −y through two massless links to the stance foot — the floating
//! coordinates x_O, y_O and the stance foot's angle θ0 (counter-clockwise positive).

use std::io;

use crate::robot::{Link, Robot};
use crate::xml::{Doc, element, empty, numbers};
use crate::{Base, CONTACT_RADIUS, SLIDE_RANGE};

/// The URDF of `robot` with base `base`.
pub fn write(robot: &Robot, base: Base) -> io::Result<String> {
    let mut w = crate::xml::document()?;
    element(&mut w, "robot", &[("name", robot.name.clone())], |w| {
        if base == Base::Floating {
            floating_root(w)?;
        }
        for (i, link) in robot.links.iter().enumerate() {
            write_link(w, robot, i, link)?;
        }
        for j in &robot.joints {
            joint(
                w,
                Revolute {
                    name: j.name,
                    parent: robot.links[j.parent].name,
                    child: robot.links[j.child].name,
                    origin: j.origin,
                    axis: [0.0, -1.0, 0.0],
                    range: j.range,
                    effort: j.effort,
                },
                "revolute",
            )?;
        }
        Ok(())
    })?;
    Ok(crate::xml::finish(w))
}

/// The floor link and the prismatic x, prismatic z and revolute −y joints down to the stance
/// foot.
fn floating_root(w: &mut Doc) -> io::Result<()> {
    for name in ["floor", "root_x_link", "root_z_link"] {
        empty(w, "link", &[("name", name.to_string())])?;
    }
    let chain = [
        (
            "root_x",
            "floor",
            "root_x_link",
            [1.0, 0.0, 0.0],
            "prismatic",
        ),
        (
            "root_z",
            "root_x_link",
            "root_z_link",
            [0.0, 0.0, 1.0],
            "prismatic",
        ),
        (
            "root_pitch",
            "root_z_link",
            "stance_foot",
            [0.0, -1.0, 0.0],
            "revolute",
        ),
    ];
    for (name, parent, child, axis, kind) in chain {
        joint(
            w,
            Revolute {
                name,
                parent,
                child,
                origin: [0.0, 0.0],
                axis,
                range: [-SLIDE_RANGE, SLIDE_RANGE],
                effort: 0.0,
            },
            kind,
        )?;
    }
    Ok(())
}

fn write_link(w: &mut Doc, robot: &Robot, i: usize, link: &Link) -> io::Result<()> {
    element(w, "link", &[("name", link.name.to_string())], |w| {
        element(w, "inertial", &[], |w| {
            origin(w, link.com)?;
            empty(w, "mass", &[("value", numbers(&[link.mass]))])?;
            let iyy = numbers(&[link.inertia]);
            let zero = "0".to_string();
            empty(
                w,
                "inertia",
                &[
                    ("ixx", iyy.clone()),
                    ("ixy", zero.clone()),
                    ("ixz", zero.clone()),
                    ("iyy", iyy.clone()),
                    ("iyz", zero),
                    ("izz", iyy),
                ],
            )
        })?;
        for c in robot.contacts.iter().filter(|c| c.link == i) {
            element(w, "collision", &[("name", c.name.to_string())], |w| {
                origin(w, [c.position[0], c.position[1] + CONTACT_RADIUS])?;
                element(w, "geometry", &[], |w| {
                    empty(w, "sphere", &[("radius", numbers(&[CONTACT_RADIUS]))])
                })
            })?;
        }
        Ok(())
    })
}

/// `<origin xyz="x 0 z" rpy="0 0 0"/>` of a planar point [x, z].
fn origin(w: &mut Doc, at: [f64; 2]) -> io::Result<()> {
    empty(
        w,
        "origin",
        &[
            ("xyz", numbers(&[at[0], 0.0, at[1]])),
            ("rpy", "0 0 0".to_string()),
        ],
    )
}

/// One joint's data.
struct Revolute<'a> {
    name: &'a str,
    parent: &'a str,
    child: &'a str,
    origin: [f64; 2],
    axis: [f64; 3],
    range: [f64; 2],
    effort: f64,
}

fn joint(w: &mut Doc, j: Revolute, kind: &str) -> io::Result<()> {
    element(
        w,
        "joint",
        &[("name", j.name.to_string()), ("type", kind.to_string())],
        |w| {
            empty(w, "parent", &[("link", j.parent.to_string())])?;
            empty(w, "child", &[("link", j.child.to_string())])?;
            origin(w, j.origin)?;
            empty(w, "axis", &[("xyz", numbers(&j.axis))])?;
            empty(
                w,
                "limit",
                &[
                    ("lower", numbers(&[j.range[0]])),
                    ("upper", numbers(&[j.range[1]])),
                    ("effort", numbers(&[j.effort])),
                    ("velocity", numbers(&[crate::VELOCITY_LIMIT])),
                ],
            )
        },
    )
}
