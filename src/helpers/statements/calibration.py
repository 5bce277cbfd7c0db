"""The words of family ex12 (kinematic calibration of a planar arm, ``helpers.exercises.calibration``):
its title, statement, worked solution and figure, and how its parameters are named and printed.

``params`` is the family's draw (arm, nominal and true parameters, configurations Q, measurements y),
``sol`` its solution (Phi at configuration 1, the step, the Gauss-Newton result and the identifiability);
the formulas are those of ``estimation.calibration``.
"""
from __future__ import annotations

import numpy as np

from helpers.estimation import calibration as cal
from helpers.statements.wording import matrix, num, row, vector, verified_list

DIGITS_Q = 2                             # joint readings printed with 2 decimals [rad]
DIGITS_Y = 4                             # measured positions printed with 4 decimals [m] (0.1 mm)
SYMBOLS = {"a": "a", "dtheta": r"\delta\theta", "beta": r"\beta"}


def tex_name(name: str) -> str:
    """a_1 -> a_1, dtheta_2 -> \\delta\\theta_2, beta -> \\beta."""
    if name == "beta":
        return r"\beta"
    base, i = name.split("_")
    return f"{SYMBOLS[base]}_{i}"


def plain_name(name: str) -> str:
    return name.replace("dtheta", "δθ").replace("beta", "β")


def order(setup: cal.Setup) -> str:
    return "(" + ", ".join(plain_name(x) for x in setup.names) + ")"


def title(params, sol=None) -> str:
    what = {"offsets": "lengths and offsets", "base": "lengths, offsets and base rotation",
            "held": f"joint {params.held} held"}[params.kind]
    noise = "noise-free" if params.sigma == 0 else f"noise {params.sigma * 1000:g} mm"
    return f"Calibration of a planar {params.n}R arm: {params.m} configurations, {what}, {noise}"


def figure_alt(params, sol=None) -> str:
    return (f"The nominal {params.n}R arm (links {', '.join(f'{a:g}' for a in params.a_nom)} m) drawn faintly at "
            f"each of the {params.m} measured configurations, with the measured end-effector positions as crosses "
            "and the nominal model's positions as circles, joined by the residual segments Δp.")


def _table(params) -> list[str]:
    n = params.n
    head = "| $k$ | " + " | ".join(f"$q_{i}$ [rad]" for i in range(1, n + 1)) + " | $p_x$ [m] | $p_y$ [m] |"
    lines = [head, "|" + "---|" * (n + 3)]
    for k, (q, p) in enumerate(zip(params.Q, params.y), start=1):
        lines.append(f"| {k} | " + " | ".join(num(x, DIGITS_Q) for x in q) + " | "
                     + " | ".join(num(x, DIGITS_Y) for x in p) + " |")
    return lines


def statement(params, sol) -> str:
    setup, n = params.setup, params.n
    names = ", ".join(tex_name(x) for x in setup.names)
    a_text = ", ".join(f"a_{i} = {a:g}" for i, a in enumerate(params.a_nom, start=1))
    d_text = ("all joint offsets $\\delta\\theta_i = 0$" if not any(params.dtheta_nom) else
              "joint offsets $" + ", ".join(f"\\delta\\theta_{i} = {d:g}" for i, d in enumerate(params.dtheta_nom, 1))
              + "$ rad")
    base = (" The sensor's frame may also be rotated about joint 1's axis by an unknown angle $\\beta$ (nominal "
            "$\\beta = 0$), which is calibrated too." if setup.base_rotation else "")
    noise = ("The measurements are noise-free apart from their rounding to 0.1 mm." if params.sigma == 0 else
             f"The measurements carry independent Gaussian noise of standard deviation $\\sigma = {params.sigma * 1000:g}$ mm "
             "on each coordinate, and are rounded to 0.1 mm.")
    held = (f" (Joint {params.held} was at the same reading in every measurement.)" if params.held else "")
    lines = [
        f"A planar {n}R arm has joint readings ${', '.join(f'q_{i}' for i in range(1, n + 1))}$ [rad], but the true "
        "angle of joint $i$ is "
        f"$q_i + \\delta\\theta_i$ (an offset of the encoder's zero), and its true link lengths $a_i$ [m] differ from "
        f"the drawing's. Its base (joint 1) is at the origin of the sensor's frame, and the end-effector position is",
        "",
        r"$$ \boldsymbol p(\boldsymbol q;\boldsymbol\varphi) = \sum_{i=1}^{" + str(n) + r"} a_i\begin{pmatrix}\cos\theta_{1..i}\\ "
        r"\sin\theta_{1..i}\end{pmatrix},\qquad \theta_{1..i} = " + (r"\beta + " if setup.base_rotation else "")
        + r"\sum_{j\le i}(q_j + \delta\theta_j). $$",
        "",
        f"The nominal parameters are ${a_text}$ m and {d_text}.{base} The parameter vector is, in this order,",
        "",
        f"$$ \\boldsymbol\\varphi = ({names}) \\quad (P = {setup.size}\\text{{ entries}}). $$",
        "",
        f"The end-effector position was measured at {params.m} configurations.{held} {noise}",
        "",
        *_table(params),
        "",
        "Use the identification Jacobian $\\boldsymbol\\Phi(\\boldsymbol q) = \\partial\\boldsymbol p/\\partial\\boldsymbol\\varphi$ "
        "**evaluated at the nominal parameters**, the residual $\\Delta\\boldsymbol p = \\boldsymbol p_{measured} - "
        "\\boldsymbol p(\\boldsymbol q;\\boldsymbol\\varphi_{nom})$, and stack the configurations in the order of the table "
        "($\\Delta\\boldsymbol p$ and $\\boldsymbol\\Phi$ of configuration 1 first).",
        "",
        "Asked (give 4 significant digits; lengths in m, angles in rad; vectors in the order of $\\boldsymbol\\varphi$):",
        "",
        f"1. the $2\\times{setup.size}$ matrix $\\boldsymbol\\Phi(\\boldsymbol q^{{(1)}};\\boldsymbol\\varphi_{{nom}})$ at "
        "configuration 1, row by row (the $p_x$ row first), its columns in the order of $\\boldsymbol\\varphi$;",
        "2. the residual $\\Delta\\boldsymbol p^{(1)}$ [m] at configuration 1;",
        f"3. the least-squares correction step $\\Delta\\boldsymbol\\varphi = \\boldsymbol\\Phi^\\#\\Delta\\boldsymbol p$ of the "
        f"stacked data ($\\boldsymbol\\Phi$ is ${2 * params.m}\\times{setup.size}$, $\\boldsymbol\\Phi^\\#$ its Moore-Penrose "
        "pseudoinverse: if $\\boldsymbol\\Phi$ is rank deficient, the **minimum-norm** least-squares solution);",
        "4. the corrected parameters $\\boldsymbol\\varphi_{nom} + \\Delta\\boldsymbol\\varphi$ (one step);",
        "5. the rank of the stacked $\\boldsymbol\\Phi$ (singular values below $10^{-9}$ times the largest count as zero).",
        "",
        "(The figure shows the nominal arm at each configuration, the measured positions and the nominal model's.)",
    ]
    return "\n".join(lines) + "\n"


def _vec(v, digits=5) -> str:
    return vector(v, digits)


def solution_text(params, sol, checks=()) -> str:
    setup, step, idf = params.setup, sol.step, sol.result.identifiability
    est = sol.result.calibration
    names = ", ".join(tex_name(x) for x in setup.names)
    cols = [r"\frac{\partial\boldsymbol p}{\partial a_i} = \begin{pmatrix}\cos\theta_{1..i}\\ \sin\theta_{1..i}\end{pmatrix}",
            r"\frac{\partial\boldsymbol p}{\partial\delta\theta_i} = \sum_{j\ge i} a_j\begin{pmatrix}-\sin\theta_{1..j}\\ "
            r"\cos\theta_{1..j}\end{pmatrix}"]
    if setup.base_rotation:
        cols.append(r"\frac{\partial\boldsymbol p}{\partial\beta} = \frac{\partial\boldsymbol p}{\partial\delta\theta_1}")
    theta = cal.angles(params.Q[0], params.phi_nom, setup)
    p1 = cal.direct_kinematics(params.Q[0], params.phi_nom, setup)
    lines = [
        "**1.** Differentiating $\\boldsymbol p$ (the offset column $i$ is $\\boldsymbol z\\times(\\boldsymbol p - \\boldsymbol p_{i-1})$, "
        "the turn of the arm beyond joint $i$):",
        "",
        "$$ " + ",\\qquad ".join(cols) + ". $$",
        "",
        f"At configuration 1 with the nominal parameters $\\theta_{{1..i}} = {row(theta)}$ rad, so",
        "",
        f"$$ \\boldsymbol\\Phi(\\boldsymbol q^{{(1)}}) = {matrix(sol.Phi1)} $$",
        "",
        f"(columns ${names}$).",
        "",
        f"**2.** $\\boldsymbol p(\\boldsymbol q^{{(1)}};\\boldsymbol\\varphi_{{nom}}) = {row(p1, 5)}$ m, so "
        f"$\\Delta\\boldsymbol p^{{(1)}} = {row(params.y[0], DIGITS_Y)} - {row(p1, 5)} = {_vec(sol.Dp1)}$ m.",
        "",
        f"**3.** Stacking the {params.m} configurations: $\\boldsymbol\\Phi$ is ${2 * params.m}\\times{setup.size}$, "
        f"$\\Delta\\boldsymbol p = {_vec(step.Dp)}$ m, and",
        "",
        f"$$ \\Delta\\boldsymbol\\varphi = \\boldsymbol\\Phi^\\#\\Delta\\boldsymbol p = {_vec(step.Dphi, 6)} $$",
        "",
    ]
    if idf.identifiable:
        lines.append("($\\boldsymbol\\Phi$ has full column rank: $\\boldsymbol\\Phi^\\# = (\\boldsymbol\\Phi^T\\boldsymbol\\Phi)^{-1}"
                     "\\boldsymbol\\Phi^T$, the normal equations.)")
    else:
        lines.append("($\\boldsymbol\\Phi$ is rank deficient: among the least-squares solutions, the pseudoinverse gives the one of "
                     "minimum norm, with no component along the unidentifiable directions below.)")
    lines += [
        "",
        f"**4.** $\\boldsymbol\\varphi_{{nom}} + \\Delta\\boldsymbol\\varphi = {_vec(step.phi, 6)}$. The residual norm "
        f"$|\\Delta\\boldsymbol p|$ drops from {num(step.residual_before * 1000, 3)} mm to {num(step.residual_after * 1000, 3)} mm "
        f"(by the kinematics, not the linearization). Iterating the step (Gauss-Newton, {est.iterations} steps) reaches "
        f"$\\boldsymbol\\varphi = {_vec(est.phi, 6)}$ with residual {num(est.residual_norms[-1] * 1000, 4)} mm; the "
        f"measurements were generated from $\\boldsymbol\\varphi_{{true}} = {_vec(params.phi_true, 6)}$.",
        "",
        f"**5.** $\\operatorname{{rank}}\\boldsymbol\\Phi = {idf.rank}$ of $P = {setup.size}$.",
    ]
    if idf.identifiable:
        lines[-1] += " Every parameter is identifiable from these data."
    else:
        lines[-1] += (f" The null space has dimension {setup.size - idf.rank}; the combinations that change no measurement "
                     "(to first order) are")
        lines.append("")
        for name, reason in zip(idf.names, idf.reasons):
            lines.append(f"- ${_tex_combination(name)}$: {reason}.")
        lines.append("")
        if setup.base_rotation:
            lines.append("Only $\\beta + \\delta\\theta_1$ is determined: the minimum-norm step shares its correction equally "
                         f"between $\\beta$ and $\\delta\\theta_1$ ({num(step.Dphi[setup.index('beta')], 6)} rad each).")
        if params.held:
            lines.append(f"With joint {params.held} never moved, the data determine the arm only at configurations with "
                         f"$q_{params.held} = {params.Q[0][params.held - 1]:g}$ rad; measure with joint {params.held} at "
                         "other angles to identify every parameter.")
    lines.append("")
    if checks:
        lines.append(verified_list(checks))
    return "\n".join(lines)


def _tex_combination(name: str) -> str:
    out = name
    for plain, tex in (("dtheta_", r"\delta\theta_"), ("beta", r"\beta")):
        out = out.replace(plain, tex)
    return out


def draw_figure(fig, params, sol=None) -> None:
    """The nominal arm at every configuration, the measured and the nominal end-effector positions."""
    from helpers.ui.drawing import draw_base

    ax = fig.add_subplot()
    setup = params.setup
    nom = cal.stacked_kinematics(params.Q, params.phi_nom, setup)
    y = np.array(params.y)
    for k, q in enumerate(params.Q):
        theta = cal.angles(q, params.phi_nom, setup)
        pts = np.vstack([np.zeros(2), np.cumsum(np.column_stack([np.array(params.a_nom) * np.cos(theta),
                                                                  np.array(params.a_nom) * np.sin(theta)]), axis=0)])
        ax.plot(pts[:, 0], pts[:, 1], color="#1f4e79", lw=3, alpha=0.35, solid_capstyle="round", zorder=2)
        ax.plot(pts[:-1, 0], pts[:-1, 1], "o", ms=5, mfc="white", mec="#1f4e79", alpha=0.6, zorder=3)
        ax.plot([nom[k, 0], y[k, 0]], [nom[k, 1], y[k, 1]], color="#c0392b", lw=1.2, zorder=4)
        ax.annotate(f"{k + 1}", y[k], xytext=(5, 5), textcoords="offset points", fontsize=9)
    ax.plot(nom[:, 0], nom[:, 1], "o", ms=6, mfc="none", mec="#566573", ls="none", zorder=5, label="nominal model")
    ax.plot(y[:, 0], y[:, 1], "x", ms=8, mew=2, color="#c0392b", ls="none", zorder=6, label="measured")
    draw_base(ax, size=0.08)
    reach = sum(params.a_nom) * 1.1
    ax.set(xlim=(-reach, reach), ylim=(-reach, reach), xlabel="$x$ [m]", ylabel="$y$ [m]", aspect="equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8, framealpha=0.9)
