"""The words of family ex13 (identification of the dynamic coefficients, ``helpers.exercises.identification``):
its title, statement, worked solution and figure, and how the regressor, its coefficients and the
samples are printed.

``params`` is the family's draw (the robot's kind and friction, the trajectories A and B and their
printed samples ``A``, ``B``, with ``t``, ``q``, ``qd``, ``qdd``, ``tau`` and ``N``; the prediction state
``x_star``; the noise ``sigma``; the failure of B), ``sol`` its solution (the stacked regressors, their rank
information, the estimates, the prediction at x*, B's excitation and the true coefficients); the
regressor Y(q, qd, qdd) a = tau is that of ``estimation.identification``, printed from its ``Y_display``.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import sympy as sp

from helpers.estimation import identification as idn
from helpers.statements.wording import num, verified_list

DIGITS = 4                      # decimals of every printed sample (q, qd, qdd, tau); the family rounds to them
KIND_TEXT = {"pendulum": "pendulum", "2R_horizontal": "planar 2R arm in a horizontal plane",
             "2R_vertical": "planar 2R arm in a vertical plane"}
_NICE = {"I_1z": "I_1", "I_2z": "I_2", "d1": "d_1", "d2": "d_2", "l1": "l_1", "m1": "m_1", "m2": "m_2", "g0": "g_0",
         "F_v1": "F_{v1}", "F_v2": "F_{v2}"}


def _latex_symbols(reg: idn.Regressor) -> dict:
    sym = reg.symbolic()
    sub = {}
    for i, (q, qd, qdd) in enumerate(zip(sym.q, sym.qd, sym.qdd)):
        sub[q], sub[qd], sub[qdd] = (sp.Symbol(f"q_{i + 1}"), sp.Symbol(rf"\dot{{q}}_{i + 1}"),
                                     sp.Symbol(rf"\ddot{{q}}_{i + 1}"))
    for s in sym.params:
        sub[s] = sp.Symbol(_NICE.get(s.name, s.name))
    return sub


@lru_cache(maxsize=None)
def displayed_Y(kind: str, friction: bool) -> sp.Matrix:
    """The library's ``Y_display`` (cos(q1 + q2) by ``trigsimp``, a tenth of a second per entry), once per regressor."""
    return idn.Regressor(kind, friction).symbolic().Y_display()


def regressor_columns(reg: idn.Regressor) -> list[list[str]]:
    """Y's columns, each a list of n LaTeX entries (joint 1, joint 2), from ``Y_display``."""
    sym = reg.symbolic()
    trig = [f(x) for x in sym.q[1:] for f in (sp.cos, sp.sin)]
    Y = displayed_Y(reg.kind, reg.friction).applyfunc(lambda e: sp.collect(e, trig)).xreplace(_latex_symbols(reg))
    return [[sp.latex(Y[i, j]) for i in range(reg.n)] for j in range(reg.p)]


def coefficient_latex(reg: idn.Regressor) -> list[str]:
    return [sp.latex(e) for e in reg.symbolic().a.xreplace(_latex_symbols(reg))]


def units(reg: idn.Regressor) -> list[str]:
    """The unit of each coefficient: inertias kg m^2, gravity terms N m, friction N m s/rad."""
    out = []
    for j in range(reg.p):
        out.append("N m" if j in reg.gravity_columns else "N m s/rad" if j in reg.friction_columns else "kg m^2")
    return out


def _g(x, digits: int = 6) -> str:
    s = f"{float(x):.{digits}g}"
    return "0" if float(s) == 0 else s


def _vec(v, digits: int = 6, snap: bool = False) -> str:
    """(v_1, v_2, ...) with ``digits`` significant digits; ``snap``: entries below 1e-12 max(1, |v|) (a
    pseudoinverse's exact zeros, in floating point) printed as 0."""
    v = np.ravel(np.asarray(v, dtype=float))
    if snap:
        v = np.where(np.abs(v) <= 1e-12 * max(1.0, float(np.abs(v).max(initial=0.0))), 0.0, v)
    return "(" + ",\\ ".join(_g(x, digits) for x in v) + ")"


def _matrix(A) -> str:
    A = np.atleast_2d(A)
    return r"\begin{pmatrix} " + r" \\ ".join(" & ".join(_g(x, 5) for x in r) for r in A) + r" \end{pmatrix}"


def law_text(tr: idn.Trajectory, tex: bool = True) -> list[str]:
    """Each joint's motion law q_i(t) = B_i + V_i t + A_i sin(w_i t) in LaTeX (or plain text), zero terms left out."""
    out = []
    for i, (B, A, W, V) in enumerate(zip(tr.B, tr.A, tr.omega, tr.V)):
        terms = []
        if V:
            terms.append((V, f"{abs(V):g}\\,t" if tex else f"{abs(V):g} t"))
        if A[0]:
            terms.append((A[0], f"{abs(A[0]):g}\\sin({W[0]:g}\\,t)" if tex else f"{abs(A[0]):g} sin({W[0]:g} t)"))
        text = f"{B:g}" if B or not terms else ""
        for coef, body in terms:
            sign = "-" if coef < 0 else "+"
            text = f"{text} {sign} {body}" if text else (f"-{body}" if coef < 0 else body)
        out.append(f"q_{i + 1}(t) = {text}" if tex else f"q{i + 1}(t) = {text}")
    return out


def _table(params, S) -> str:
    n = params.n
    j = lambda base: [f"${base}_{i + 1}$" for i in range(n)]  # noqa: E731
    head = (["$k$", "$t$ [s]"] + [h + " [rad]" for h in j("q")] + [h + " [rad/s]" for h in j(r"\dot q")]
            + [h + " [rad/s²]" for h in j(r"\ddot q")] + [h + " [N m]" for h in j(r"\tau")])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for k in range(S.N):
        cells = [str(k + 1), f"{S.t[k]:g}"] + [num(x, DIGITS) for x in (*S.q[k], *S.qd[k], *S.qdd[k], *S.tau[k])]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def failure_text(params) -> str:
    return {"rest": "the pendulum held at rest", "constant_velocity": "both joints at constant velocity"
            if params.n == 2 else "the pendulum turning at constant velocity",
            "joint2_stretched": "joint 2 held at q_2 = 0, the arm stretched, while joint 1 moves",
            "joint2_rest": "joint 2 held at rest while joint 1 moves",
            "joint1_rest": "joint 1 held at rest while joint 2 moves"}[params.failure]


def title(params, sol=None) -> str:
    fr = " with viscous friction" if params.friction else ""
    noise = f", noise {params.sigma:g} N m" if params.sigma else ", noise-free"
    return (f"Identification of a {KIND_TEXT[params.kind]}{fr}: {params.A.N} samples{noise}; "
            f"second trajectory with {failure_text(params)}")


def _where(params) -> str:
    if params.kind == "pendulum":
        return ("a pendulum: one revolute joint in a vertical plane, gravity $g_0 = 9.81$ m/s² along $-\\boldsymbol y_0$, "
                "the angle $q_1$ measured from the horizontal axis $\\boldsymbol x_0$ (so $q_1 = -\\pi/2$ hangs straight down); "
                "link mass $m_1$, centre of mass on the link at $d_1$ from the joint, inertia $I_1$ about the centre of mass")
    where = ("in a vertical plane, gravity $g_0 = 9.81$ m/s² along $-\\boldsymbol y_0$" if params.gravity
             else "in a horizontal plane (no gravity acts in the plane of motion)")
    return (f"a planar 2R arm {where}; $q_1$ is the angle of link 1 from $\\boldsymbol x_0$, $q_2$ that of link 2 from "
            "link 1 (D-H angles); link $i$ has mass $m_i$, its centre of mass on the link at $d_i$ from joint $i$, "
            "inertia $I_i$ about the centre of mass (normal to the plane); $l_1$ is the length of link 1")


def statement(params, sol) -> str:
    reg = params.reg
    cols, meanings, unit = regressor_columns(reg), coefficient_latex(reg), units(reg)
    fr = " plus viscous friction $\\boldsymbol F_v\\dot{\\boldsymbol q}$ at the joints" if params.friction else ""
    joints = ", ".join(["joint 1", "joint 2"][:params.n])
    lines = [
        f"The robot is {_where(params)}. Its dynamic model{fr} is linear in {reg.p} dynamic coefficients "
        f"$\\boldsymbol a = (a_1, \\dots, a_{reg.p})$:",
        "",
        r"$$ \boldsymbol Y(\boldsymbol q, \dot{\boldsymbol q}, \ddot{\boldsymbol q})\,\boldsymbol a = \boldsymbol\tau, $$",
        "",
        f"with the columns $\\boldsymbol y_j$ of $\\boldsymbol Y$ (entries: {joints}) and the coefficients",
        "",
        "| coefficient | meaning | unit | column of $\\boldsymbol Y$ |",
        "|---|---|---|---|",
    ]
    for j in range(reg.p):
        lines.append(f"| $a_{j + 1}$ | ${meanings[j]}$ | {unit[j].replace('^2', '²')} | $\\boldsymbol y_{{{j + 1}}}$ |")
    # the columns below the table, one entry a line: in a table cell a long entry is cut on paper and on a phone
    entries = [rf"y_{{{i + 1},{j + 1}}} &= {cols[j][i]}" for j in range(reg.p) for i in range(params.n)]
    lines += ["", "where, entry by entry (row $i$ is joint $i$'s equation),", "",
              r"$$ \begin{aligned} " + r" \\ ".join(entries) + r" \end{aligned} $$"]
    noise = ("The torques are **noise-free** (exact up to the printed rounding)." if params.sigma == 0 else
             f"The torques carry white Gaussian measurement noise of standard deviation $\\sigma = {params.sigma:g}$ N m "
             "(already in the printed values).")
    A_law, B_law = (r",\quad ".join(law_text(tr)) for tr in (params.trajectory_A, params.trajectory_B))
    lines += [
        "",
        f"**Trajectory A**: ${A_law}$ (rad, t in s), sampled at the {params.A.N} instants below. "
        f"$\\dot q$ and $\\ddot q$ are its derivatives; all samples are rounded to {DIGITS} decimals, and each torque "
        "$\\tau$ was measured at the printed state $(q, \\dot q, \\ddot q)$. " + noise,
        "",
        _table(params, params.A),
        "",
        f"**Trajectory B** ({failure_text(params).replace('q_2 = 0', '$q_2 = 0$')}): ${B_law}$, sampled at",
        "",
        _table(params, params.B),
        "",
        "Stack the samples as $\\bar{\\boldsymbol Y} = [\\boldsymbol Y(t_1); \\dots; \\boldsymbol Y(t_N)]$ and "
        "$\\bar{\\boldsymbol\\tau} = [\\boldsymbol\\tau(t_1); \\dots; \\boldsymbol\\tau(t_N)]$ (rows by sample, then joint). "
        "Compute every answer **from the printed numbers** and give **4 significant digits**; the numerical rank "
        "counts the singular values of $\\bar{\\boldsymbol Y}$ above $\\max(Nn, p)\\,\\varepsilon\\,\\max(\\sigma_1, 1)$ "
        "(numpy's `matrix_rank` rule; with these data a singular value is either zero up to rounding, below 1e-12, or clearly not). Asked:",
        "",
        "1. the size (rows, columns) of the stacked regressor $\\bar{\\boldsymbol Y}_A$ of trajectory A;",
        "2. its rank;",
        f"3. the least-squares estimate $\\hat{{\\boldsymbol a}} = \\bar{{\\boldsymbol Y}}_A^{{\\#}}\\bar{{\\boldsymbol\\tau}}_A$ "
        f"(the vector $(a_1, \\dots, a_{reg.p})$, SI units as in the table);",
        "4. the 2-norm condition number $\\kappa(\\bar{\\boldsymbol Y}_A) = \\sigma_{\\max}/\\sigma_{\\min}$;",
        f"5. the torque $\\boldsymbol Y(\\boldsymbol x^*)\\hat{{\\boldsymbol a}}$ [N m] that the identified model predicts at "
        f"$\\boldsymbol q^* = {_vec(params.x_star[0])}$ rad, $\\dot{{\\boldsymbol q}}^* = {_vec(params.x_star[1])}$ rad/s, "
        f"$\\ddot{{\\boldsymbol q}}^* = {_vec(params.x_star[2])}$ rad/s²;",
        "6. the rank of the stacked regressor $\\bar{\\boldsymbol Y}_B$ of trajectory B;",
        "7. the least-squares estimate from B of **minimum norm**, $\\hat{\\boldsymbol a}_B = \\bar{\\boldsymbol Y}_B^{\\#}"
        "\\bar{\\boldsymbol\\tau}_B$ (the pseudoinverse);",
        "8. (in words, not graded) which coefficients, or which combination of them, trajectory B cannot identify, and why.",
    ]
    return "\n".join(lines) + "\n"


def _term(coef: float, name: str, first: bool) -> str:
    sign = "-" if coef < 0 else ("" if first else "+")
    mag = abs(coef)
    c = "" if math.isclose(mag, 1.0) else f"{mag:g}\\,"
    return f"{sign} {c}{name}".strip()


def combination_text(w: np.ndarray) -> str:
    parts, first = [], True
    for j, x in enumerate(w):
        if abs(x) > 1e-12:
            parts.append(_term(float(x), f"a_{j + 1}", first))
            first = False
    return " ".join(parts)


def identified_combinations(v: np.ndarray) -> list[np.ndarray]:
    """For a null direction v with several nonzero entries: the combinations w of consecutive pairs of its
    support with w . v = 0 (first entry 1), e.g. a1 + 2 a2 and a2 + a3 for v = (1, -1/2, 1/2)."""
    support = [j for j, x in enumerate(v) if abs(x) > 1e-12]
    out = []
    for j, k in zip(support, support[1:]):
        w = np.zeros_like(v)
        w[j], w[k] = v[k], -v[j]
        w = w / w[j]
        out.append(np.round(w, 10) + 0.0)
    return out


def excitation_text(params, sol) -> list[str]:
    reg = params.reg
    lines = []
    for d in sol.excitation_B.directions:
        if len(d.coefficients) == 1:
            j = int(d.coefficients[0][1:]) - 1
            lines.append(f"- $a_{j + 1} = {coefficient_latex(reg)[j]}$ is not identifiable: its column of $\\boldsymbol Y$ "
                         f"vanishes at every sample of B ({_cause_text(d)}); $\\hat a_{{B,{j + 1}}} = 0$ (minimum norm).")
        else:
            combos = identified_combinations(d.v)
            values = ", ".join(f"${combination_text(w)} = {_g(w @ sol.a_hat_B, 5)}$ (true {_g(w @ sol.a_true, 5)})"
                               for w in combos)
            lines.append(f"- ${', '.join(f'a_{x[1:]}' for x in d.coefficients)}$ are not identifiable separately: "
                         f"$\\bar{{\\boldsymbol Y}}_B\\boldsymbol v = 0$ for $\\boldsymbol v = {_vec(d.v, 4)}$, so "
                         f"$\\boldsymbol a$ and $\\boldsymbol a + t\\boldsymbol v$ give the same torques ({_cause_text(d)}). "
                         f"Only the combinations orthogonal to $\\boldsymbol v$ are identified: {values}.")
    return lines


def _cause_text(d: idn.NullDirection) -> str:
    texts = []
    for c in d.causes:
        if c[0] == "rest":
            t = f"joint {c[1]} at rest at $q_{c[1]} = {c[2]:g}$, so $\\dot q_{c[1]} = \\ddot q_{c[1]} = 0$"
            if d.value_matters:
                t += (f", and at this very angle ($\\sin q_{c[1]} = {math.sin(c[2]):.3g}$, "
                      f"$\\cos q_{c[1]} = {math.cos(c[2]):.3g}$)")
            texts.append(t)
        elif c[0] == "constant_velocity":
            texts.append(f"$\\ddot q_{c[1]} = 0$ with $\\dot q_{c[1]} = {c[2]:g}$ rad/s constant")
    return "; ".join(texts)


def solution_text(params, sol, checks=()) -> str:
    iA, iB = sol.info_A, sol.info_B
    rows, p = sol.Y_A.shape
    lines = [
        f"**1-2.** $\\bar{{\\boldsymbol Y}}_A$ stacks {params.A.N} samples of {params.n} equation(s): "
        f"**{rows} × {p}**. Its singular values are ${_vec(iA.singular_values, 5)}$, all above the tolerance "
        f"{iA.tolerance:.1e}: rank **{iA.rank}** = p, every coefficient is identifiable.",
        "",
        f"**3.** $\\hat{{\\boldsymbol a}} = \\bar{{\\boldsymbol Y}}_A^{{\\#}}\\bar{{\\boldsymbol\\tau}}_A = "
        f"(\\bar{{\\boldsymbol Y}}_A^T\\bar{{\\boldsymbol Y}}_A)^{{-1}}\\bar{{\\boldsymbol Y}}_A^T\\bar{{\\boldsymbol\\tau}}_A = "
        f"{_vec(sol.a_hat)}$, residual $|\\bar{{\\boldsymbol\\tau}}_A - \\bar{{\\boldsymbol Y}}_A\\hat{{\\boldsymbol a}}| = "
        f"{_g(np.linalg.norm(sol.residual_A), 3)}$ N m. The data were generated with "
        f"$\\boldsymbol a = {_vec(sol.a_true)}$: "
        + ("the difference comes from the rounding of the printed torques only."
           if params.sigma == 0 else f"the difference comes from the noise ($\\sigma = {params.sigma:g}$ N m; the "
           f"standard deviations $\\sigma\\sqrt{{\\mathrm{{diag}}(\\bar{{\\boldsymbol Y}}^T\\bar{{\\boldsymbol Y}})^{{-1}}}}$ are "
           f"${_vec(idn.standard_deviations(sol.Y_A, params.sigma), 3)}$)."),
        "",
        f"**4.** $\\kappa = \\sigma_{{\\max}}/\\sigma_{{\\min}} = {_g(iA.singular_values[0])}/{_g(iA.singular_values[-1])} = "
        f"{_g(iA.condition_number)}$ (not $\\kappa(\\bar{{\\boldsymbol Y}}^T\\bar{{\\boldsymbol Y}}) = \\kappa^2$).",
        "",
        f"**5.** $\\boldsymbol Y(\\boldsymbol x^*) = {_matrix(sol.Y_star)}$, so $\\boldsymbol Y(\\boldsymbol x^*)\\hat{{\\boldsymbol a}} = "
        f"{_vec(sol.tau_star)}$ N m.",
        "",
        f"**6.** $\\bar{{\\boldsymbol Y}}_B$ ({sol.Y_B.shape[0]} × {p}) has the singular values ${_vec(iB.singular_values, 4)}$: "
        f"rank **{iB.rank}** < p = {p}; {p - iB.rank} direction(s) of $\\boldsymbol a$ are not excited.",
        "",
        f"**7.** $\\hat{{\\boldsymbol a}}_B = \\bar{{\\boldsymbol Y}}_B^{{\\#}}\\bar{{\\boldsymbol\\tau}}_B = {_vec(sol.a_hat_B, snap=True)}$: the "
        "pseudoinverse keeps only the excited directions, so $\\hat{\\boldsymbol a}_B$ is orthogonal to every null vector below "
        "(its components along them are set to zero, not estimated).",
        "",
        "**8.** The null space of $\\bar{\\boldsymbol Y}_B$ (reduced echelon basis):",
        "",
        *excitation_text(params, sol),
        "",
    ]
    if checks:
        lines.append(verified_list(checks))
    return "\n".join(lines)


def figure_alt(params, sol=None) -> str:
    joints = "the joint angle" if params.n == 1 else "the two joint angles"
    return (f"{joints.capitalize()} of the {KIND_TEXT[params.kind]} against time: trajectory A (solid, sines) with its "
            f"{params.A.N} sample instants marked by dots, and trajectory B (dashed, {failure_text(params)}) with its "
            f"{params.B.N} sample instants marked by crosses.")


def draw_figure(fig, params, sol=None) -> None:
    """q_i(t) of trajectories A and B, their sample instants marked."""
    axes = fig.subplots(params.n, 1, sharex=True, squeeze=False)[:, 0]
    T = max(params.A.t[-1], params.B.t[-1]) * 1.05
    t = np.linspace(0.0, T, 400)
    QA, QB = params.trajectory_A.sample(t)[0], params.trajectory_B.sample(t)[0]
    for i, ax in enumerate(axes):
        ax.plot(t, QA[:, i], color="#1f4e79", lw=2, label="A")
        ax.plot(np.array(params.A.t), np.array(params.A.q)[:, i], "o", color="#1f4e79", ms=5)
        ax.plot(t, QB[:, i], color="#c0392b", lw=1.6, ls="--", label="B")
        ax.plot(np.array(params.B.t), np.array(params.B.q)[:, i], "x", color="#c0392b", ms=7, mew=2)
        ax.set_ylabel(f"$q_{i + 1}$ [rad]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="best")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
