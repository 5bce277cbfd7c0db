"""An independent check of the Newton-Euler recursion: its vectors read off Pinocchio's RNEA.

The robot is the Pinocchio model of ``pinocchio_model.PinocchioBuilder``: joint i is placed at DH
frame i-1 and moves its joint frame; DH frame i is the joint frame moved by the constant X_i, and the
centre of mass C_i is DH frame i moved by ^ir_ci. With Pinocchio's spatial velocity v_j and spatial
acceleration a_j of joint frame j (``forwardKinematics``, in that frame), and the spatial force f_j that
the parent transmits through joint j (``rnea``, which includes gravity as the base acceleration -g_0):

    (^iw_i, ^iv_i)   = X_i^{-1} . v_j,    (^iwd_i, alpha_i) = X_i^{-1} . a_j    (a rigid offset)
    ^ia_i  = alpha_i + ^iw_i x ^iv_i - ^0R_i^T g_0       (classical acceleration from the spatial one)
    ^ia_ci : the same at the frame X_i (I, ^ir_ci)
    (^if_i, moment at O_i) = X_i^{-1} . f_j,   ^in_i = moment at O_i - ^ip_{i-1} x ^if_i

where ^ip_{i-1} is the origin O_{i-1} in frame i, read off Pinocchio's placements (oMi). These share no
code with ``newton_euler`` (no DH rotation, no cross product of the recursion).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from helpers.robots import checks
from helpers.robots.pinocchio_model import PinocchioBuilder, constant_part


def rnea_vectors(builder: PinocchioBuilder, values, q, qd, qdd, g0, physical: bool = True) -> dict[str, list[np.ndarray] | np.ndarray]:
    """{"omega", "omega_dot", "a", "a_c", "f", "n": one 3-vector per link in DH frame i, "tau": the torques}.

    ``g0``: gravity in frame 0; ``physical`` as in ``PinocchioBuilder.model``."""
    n = builder.table.n
    q, qd, qdd = (checks.finite_vector(x, n, name) for x, name in ((q, "q"), (qd, "qd"), (qdd, "qdd")))
    g0 = checks.finite_vector(g0, 3, "g0")
    x = builder.numbers(values)
    model = builder.model(values, physical)
    model.gravity = pin.Motion(g0, np.zeros(3))
    data = model.createData()
    tau = np.array(pin.rnea(model, data, q, qd, qdd), copy=True)
    pin.forwardKinematics(model, data, q, qd, qdd)
    out = {key: [] for key in ("omega", "omega_dot", "a", "a_c", "f", "n")}
    previous = pin.SE3.Identity()                      # DH frame 0
    for i in range(n):
        theta, d, a, alpha = x[17 * i: 17 * i + 4]
        X = constant_part(theta, d, a, alpha)
        frame = data.oMi[i + 1] * X                    # DH frame i in the base
        v_j, a_j = data.v[i + 1], data.a[i + 1]
        gravity_here = frame.rotation.T @ g0
        for key_w, key_a, offset in (("omega", "a", X), (None, "a_c", X * pin.SE3(np.eye(3), x[17 * i + 5: 17 * i + 8]))):
            v, acc = offset.actInv(v_j), offset.actInv(a_j)
            if key_w:
                out["omega"].append(np.array(v.angular))
                out["omega_dot"].append(np.array(acc.angular))
            out[key_a].append(np.array(acc.linear) + np.cross(v.angular, v.linear) - gravity_here)
        force = X.actInv(data.f[i + 1])
        p_prev = frame.actInv(previous.translation)    # O_{i-1} in frame i
        out["f"].append(np.array(force.linear))
        out["n"].append(np.array(force.angular) - np.cross(p_prev, force.linear))
        previous = frame
    out["tau"] = tau
    return out
