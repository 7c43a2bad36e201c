"""The exported URDF and MJCF loaded by Pinocchio and MuJoCo, checked against this project's
generated model (tests/engines.rs writes the states and our numbers, this script answers with
the largest relative differences as JSON on standard output).

Fixed stance (URDF, Pinocchio): crba (M), nonLinearEffects (C v + g = -f) and the joint
frames' positions (knees, hip, swing ankle) against the fixed-stance model's M, f and body
points. Floating base (URDF with Pinocchio, MJCF with MuJoCo: mj_fullM, qfrc_bias): the
engines' coordinates are (x, z, phi, q1..q6) with relative joint angles, ours (x_O, y_O,
theta0..theta6) absolute, u = T v with T the cumulative sum over the angles, so the engines'
M is T' M T and their bias -T' f.
"""

import json
import sys

import numpy as np


def rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(b)))))


def cumulative(n_angles):
    t = np.eye(2 + n_angles)
    t[2:, 2:] = np.tril(np.ones((n_angles, n_angles)))
    return t


def relative_angles(x):
    theta = np.asarray(x[2:], float)
    return np.concatenate([x[:2], [theta[0]], np.diff(theta)])


def fixed(spec, g, out):
    import pinocchio as pin

    model = pin.buildModelFromUrdf(spec["urdf"])
    model.gravity.linear = np.array([0.0, 0.0, -g])
    data = model.createData()
    ids = [model.getJointId(n) for n in ("q2", "q3", "q5", "q6")]
    err = {"pinocchio_fixed_M": 0.0, "pinocchio_fixed_nle": 0.0, "pinocchio_fixed_frames": 0.0}
    for s in spec["states"]:
        q, v = np.array(s["q"]), np.array(s["w"])
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        nle = pin.nonLinearEffects(model, data, q, v)
        pin.forwardKinematics(model, data, q)
        points = [data.oMi[i].translation[[0, 2]] for i in ids]
        err["pinocchio_fixed_M"] = max(err["pinocchio_fixed_M"], rel(m, s["M"]))
        err["pinocchio_fixed_nle"] = max(err["pinocchio_fixed_nle"], rel(nle, -np.array(s["f"])))
        err["pinocchio_fixed_frames"] = max(err["pinocchio_fixed_frames"], rel(points, s["points"]))
    out.update(err)


def full_mass_matrix(mujoco, m, d, dst):
    """mj_fullM: (m, d, dst) from MuJoCo 4, (m, dst, d.qM) before."""
    try:
        mujoco.mj_fullM(m, d, dst)
    except TypeError:
        mujoco.mj_fullM(m, dst, d.qM)


def floating(spec, g, out):
    import mujoco
    import pinocchio as pin

    t = cumulative(7)
    model = pin.buildModelFromUrdf(spec["urdf"])
    model.gravity.linear = np.array([0.0, 0.0, -g])
    data = model.createData()
    mj = mujoco.MjModel.from_xml_path(spec["mjcf"])
    md = mujoco.MjData(mj)
    full = np.zeros((mj.nv, mj.nv))
    err = {k: 0.0 for k in ("pinocchio_floating_M", "pinocchio_floating_nle", "mujoco_M", "mujoco_bias")}
    for s in spec["states"]:
        x, u = np.array(s["x"]), np.array(s["u"])
        q = relative_angles(x)
        v = np.linalg.solve(t, u)
        want_m = t.T @ np.array(s["M"]) @ t
        want_b = -t.T @ np.array(s["f"])
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        nle = pin.nonLinearEffects(model, data, q, v)
        err["pinocchio_floating_M"] = max(err["pinocchio_floating_M"], rel(m, want_m))
        err["pinocchio_floating_nle"] = max(err["pinocchio_floating_nle"], rel(nle, want_b))
        md.qpos[:] = q
        md.qvel[:] = v
        mujoco.mj_forward(mj, md)
        full_mass_matrix(mujoco, mj, md, full)
        err["mujoco_M"] = max(err["mujoco_M"], rel(full, want_m))
        err["mujoco_bias"] = max(err["mujoco_bias"], rel(md.qfrc_bias, want_b))
    out.update(err)


def main():
    spec = json.load(open(sys.argv[1]))
    out = {}
    for model in spec["models"]:
        errors = {}
        fixed(model["fixed"], model["gravity"], errors)
        floating(model["floating"], model["gravity"], errors)
        out[model["name"]] = errors
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
