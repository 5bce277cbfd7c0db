"""The words of family ex9 (trajectory tracking of a 2R arm by computed torque,
``helpers.exercises.computed_torque``): its title, statement, worked solution and figure.

``params`` is the family's draw (the 2R arm in a vertical plane, gravity ``params.g0``, the gains' w_n and
zeta, the instant of question 2, e(0), ed(0) and t* of question 3, the regulation of question 4 with its
wrong link mass), ``sol`` its solution (the printed coefficients a1 ... a5 and those of the wrong model,
the law at the instant, e(t*) and e_ss); the formulas are those of ``control.computed_torque``.
"""
from __future__ import annotations

import numpy as np

from helpers.statements.wording import column, matrix, num, row, verified_list
from helpers.ui.drawing import planar_joint_positions


def title(params, sol=None) -> str:
    sign = "+" if params.percent > 0 else "−"
    return (f"Computed-torque tracking of a 2R arm: ω_n = ({params.omega_n[0]:g}, {params.omega_n[1]:g}) rad/s, "
            f"m{params.link} off by {sign}{abs(params.percent):g} %")


def figure_alt(params, sol=None) -> str:
    return (f"The 2R arm (links {params.lengths[0]:g} m and {params.lengths[1]:g} m) in a vertical plane with gravity "
            f"along minus y0: solid at the instant of question 2, q = ({params.q[0]:g}, {params.q[1]:g}) rad; dashed at "
            f"its reference q_d = ({params.q_d[0]:g}, {params.q_d[1]:g}) rad; dotted at the regulation set point of "
            f"question 4, ({params.q_reg[0]:g}, {params.q_reg[1]:g}) rad.")


def statement(params, sol) -> str:
    a = sol.coefficients
    k = params.link
    lines = [
        f"A planar 2R arm with link lengths $l_1 = {params.lengths[0]:g}$ m, $l_2 = {params.lengths[1]:g}$ m, masses "
        f"$m_1 = {params.masses[0]:g}$ kg, $m_2 = {params.masses[1]:g}$ kg, centres of mass on the link axes at "
        f"$d_1 = {params.com[0]:g}$ m, $d_2 = {params.com[1]:g}$ m from the joints, and inertias about the centres of mass "
        f"$I_1 = {params.inertia[0]:g}$ kg m$^2$, $I_2 = {params.inertia[1]:g}$ kg m$^2$ moves in a **vertical plane**: "
        f"gravity acts along $-\\boldsymbol y_0$ with $g_0 = {params.g0:g}$ m/s$^2$ ($q_1$ from $\\boldsymbol x_0$, $q_2$ relative "
        "to link 1, $c_{12} = \\cos(q_1 + q_2)$). Its model $\\boldsymbol M(\\boldsymbol q)\\ddot{\\boldsymbol q} + "
        "\\boldsymbol c(\\boldsymbol q, \\dot{\\boldsymbol q}) + \\boldsymbol g(\\boldsymbol q) = \\boldsymbol\\tau$ has",
        "",
        r"$$ \boldsymbol M = \begin{pmatrix} a_1 + 2a_2\cos q_2 & a_3 + a_2\cos q_2 \\ a_3 + a_2\cos q_2 & a_3 \end{pmatrix}, \quad "
        r"\boldsymbol c = a_2\sin q_2\begin{pmatrix} -(2\dot q_1\dot q_2 + \dot q_2^2) \\ \dot q_1^2 \end{pmatrix},\quad "
        r"\boldsymbol g = \begin{pmatrix} a_4\cos q_1 + a_5 c_{12} \\ a_5 c_{12} \end{pmatrix} $$",
        "",
        r"with $a_1 = I_1 + m_1d_1^2 + I_2 + m_2(l_1^2 + d_2^2)$, $a_2 = m_2l_1d_2$, $a_3 = I_2 + m_2d_2^2$, "
        r"$a_4 = g_0(m_1d_1 + m_2l_1)$, $a_5 = g_0m_2d_2$, here "
        f"$a_1 = {num(a[0], 6)}$, $a_2 = {num(a[1], 6)}$, $a_3 = {num(a[2], 6)}$ kg m$^2$, "
        f"$a_4 = {num(a[3], 6)}$, $a_5 = {num(a[4], 6)}$ N m.",
        "",
        "The arm tracks a reference $\\boldsymbol q_d(t)$ under the computed-torque law",
        "",
        r"$$ \boldsymbol\tau = \boldsymbol M(\boldsymbol q)\left(\ddot{\boldsymbol q}_d + \boldsymbol K_D\dot{\boldsymbol e} + "
        r"\boldsymbol K_P\boldsymbol e\right) + \boldsymbol c(\boldsymbol q, \dot{\boldsymbol q}) + \boldsymbol g(\boldsymbol q),"
        r"\qquad \boldsymbol e = \boldsymbol q_d - \boldsymbol q,\ \ \dot{\boldsymbol e} = \dot{\boldsymbol q}_d - \dot{\boldsymbol q}, $$",
        "",
        r"with diagonal gains $\boldsymbol K_P = \mathrm{diag}(K_{P,1}, K_{P,2})$, $\boldsymbol K_D = \mathrm{diag}(K_{D,1}, K_{D,2})$, "
        "and (questions 1-3) the controller's $\\boldsymbol M, \\boldsymbol c, \\boldsymbol g$ are exactly the arm's.",
        "",
        "Asked (SI units, angles in rad; give 4 significant digits):",
        "",
        f"1. the gains $K_{{P,1}}, K_{{P,2}}$ [1/s$^2$] and $K_{{D,1}}, K_{{D,2}}$ [1/s] that make the error of joint $i$ obey "
        f"$\\ddot e_i + 2\\zeta_i\\omega_{{n,i}}\\dot e_i + \\omega_{{n,i}}^2 e_i = 0$ with "
        f"$\\omega_n = {row(params.omega_n, 0)}$ rad/s and $\\zeta = {row(params.zeta, 2)}$;",
        f"2. with these gains, the torque $\\boldsymbol\\tau$ [N m] of the law at an instant where the arm is at "
        f"$\\boldsymbol q = {row(params.q, 2)}$ rad, $\\dot{{\\boldsymbol q}} = {row(params.qd, 2)}$ rad/s and the reference is "
        f"$\\boldsymbol q_d = {row(params.q_d, 2)}$ rad, $\\dot{{\\boldsymbol q}}_d = {row(params.qd_d, 2)}$ rad/s, "
        f"$\\ddot{{\\boldsymbol q}}_d = {row(params.qdd_d, 1)}$ rad/s$^2$;",
        f"3. the law (these gains, the exact model) acts from $t = 0$, when the error is $\\boldsymbol e(0) = {row(params.e0, 2)}$ rad, "
        f"$\\dot{{\\boldsymbol e}}(0) = {row(params.ed0, 2)}$ rad/s: the error $\\boldsymbol e(t^*) = (e_1(t^*), e_2(t^*))$ [rad] at "
        f"$t^* = {params.t_star:g}$ s;",
        f"4. now the controller's model has the mass of link {k} wrong, $\\hat m_{k} = {num(params.mass_hat, 4).rstrip('0').rstrip('.')}$ kg "
        f"(the true $m_{k} = {params.masses[k - 1]:g}$ kg, an error of {params.percent:+g} %), everything else exact: the law uses "
        f"$\\hat{{\\boldsymbol M}}, \\hat{{\\boldsymbol c}}, \\hat{{\\boldsymbol g}}$ (the formulas above with $\\hat m_{k}$), the gains of question 1, "
        f"and regulates to the constant $\\boldsymbol q_d = {row(params.q_reg, 2)}$ rad ($\\dot{{\\boldsymbol q}}_d = "
        "\\ddot{\\boldsymbol q}_d = \\boldsymbol 0$), the arm starting at rest at $\\boldsymbol q_d$. The arm comes to rest at "
        "$\\boldsymbol q_{ss}$ near $\\boldsymbol q_d$: the steady error $\\boldsymbol e_{ss} = \\boldsymbol q_d - \\boldsymbol q_{ss}$ [rad].",
        "",
        "(The figure shows the arm at the instant of question 2, its reference there, and the set point of question 4.)",
    ]
    return "\n".join(lines) + "\n"


def solution_text(params, sol, checks=()) -> str:
    law = sol.law
    k = params.link
    ah = sol.coefficients_hat
    lines = [
        f"**1.** Matching $s^2 + K_{{D,i}}s + K_{{P,i}}$ with $s^2 + 2\\zeta_i\\omega_{{n,i}}s + \\omega_{{n,i}}^2$: "
        f"$K_{{P,i}} = \\omega_{{n,i}}^2$, $K_{{D,i}} = 2\\zeta_i\\omega_{{n,i}}$, so $\\boldsymbol K_P = \\mathrm{{diag}}{row(law.K_P)}$ "
        f"1/s$^2$, $\\boldsymbol K_D = \\mathrm{{diag}}{row(law.K_D)}$ 1/s ({', '.join(law.regimes)}).",
        "",
        f"**2.** $\\boldsymbol e = {row(law.e)}$ rad, $\\dot{{\\boldsymbol e}} = {row(law.ed)}$ rad/s, the outer-loop acceleration "
        f"$\\boldsymbol a = \\ddot{{\\boldsymbol q}}_d + \\boldsymbol K_D\\dot{{\\boldsymbol e}} + \\boldsymbol K_P\\boldsymbol e = {row(law.a)}$ rad/s$^2$, and",
        "",
        f"$$ \\boldsymbol M = {matrix(law.M)},\\quad \\boldsymbol c = {column(law.c)},\\quad "
        f"\\boldsymbol g = {column(law.g)}, $$",
        "",
        f"$$ \\boldsymbol\\tau = \\boldsymbol M\\boldsymbol a + \\boldsymbol c + \\boldsymbol g = {column(law.tau)}\\ \\text{{N m}}. $$",
        "",
        "**3.** Substituting the law into the model gives $\\boldsymbol M(\\ddot{\\boldsymbol q} - \\boldsymbol a) = \\boldsymbol 0$, "
        "so $\\ddot{\\boldsymbol e} + \\boldsymbol K_D\\dot{\\boldsymbol e} + \\boldsymbol K_P\\boldsymbol e = \\boldsymbol 0$, whatever the "
        "reference. With $\\sigma = \\zeta\\omega_n$ and $k = \\dot e_0 + \\sigma e_0$: $e(t) = e^{-\\sigma t}(e_0\\cos\\omega_d t + "
        "k\\sin(\\omega_d t)/\\omega_d)$ for $\\zeta < 1$ ($\\omega_d = \\omega_n\\sqrt{1 - \\zeta^2}$), $e^{-\\omega_n t}(e_0 + "
        "(\\dot e_0 + \\omega_n e_0)t)$ for $\\zeta = 1$, $e^{-\\sigma t}(e_0\\cosh\\mu t + k\\sinh(\\mu t)/\\mu)$ for $\\zeta > 1$ "
        f"($\\mu = \\omega_n\\sqrt{{\\zeta^2 - 1}}$). At $t^* = {params.t_star:g}$ s: $\\boldsymbol e(t^*) = {row(sol.e_t, 6)}$ rad.",
        "",
        f"**4.** The model's coefficients with $\\hat m_{k}$: $\\hat a_1 = {num(ah[0], 6)}$, $\\hat a_2 = {num(ah[1], 6)}$, "
        f"$\\hat a_3 = {num(ah[2], 6)}$, $\\hat a_4 = {num(ah[3], 6)}$, $\\hat a_5 = {num(ah[4], 6)}$. At rest "
        "($\\dot{\\boldsymbol q} = \\boldsymbol 0$, $\\boldsymbol c = \\hat{\\boldsymbol c} = \\boldsymbol 0$) the law gives "
        "$\\boldsymbol\\tau = \\hat{\\boldsymbol M}(\\boldsymbol q)\\boldsymbol K_P\\boldsymbol e + \\hat{\\boldsymbol g}(\\boldsymbol q)$ and the "
        "arm needs $\\boldsymbol\\tau = \\boldsymbol g(\\boldsymbol q)$, so with $\\boldsymbol q = \\boldsymbol q_d - \\boldsymbol e$",
        "",
        r"$$ \hat{\boldsymbol M}(\boldsymbol q_d - \boldsymbol e)\boldsymbol K_P\boldsymbol e + \hat{\boldsymbol g}(\boldsymbol q_d - \boldsymbol e) "
        r"- \boldsymbol g(\boldsymbol q_d - \boldsymbol e) = \boldsymbol 0, $$",
        "",
        "two nonlinear equations, solved by Newton's method (scipy's `root`) from the first-order guess "
        "$\\boldsymbol K_P^{-1}\\hat{\\boldsymbol M}(\\boldsymbol q_d)^{-1}(\\boldsymbol g(\\boldsymbol q_d) - \\hat{\\boldsymbol g}(\\boldsymbol q_d))$: "
        f"$\\boldsymbol e_{{ss}} = {row(sol.e_ss, 6)}$ rad. The error does not vanish: only the exact model cancels gravity.",
        "",
    ]
    if checks:
        lines.append(verified_list(checks))
    return "\n".join(lines)


def draw_figure(fig, params, sol=None) -> None:
    """The arm at the instant of question 2 (solid), at its reference (dashed) and at the set point (dotted)."""
    from helpers.ui.drawing import draw_base, draw_planar_arm

    ax = fig.add_subplot()
    reach = sum(params.lengths)
    draw_base(ax)
    links, _ = draw_planar_arm(ax, params.q, params.lengths, label_joints=True)
    links.set_label(r"arm at $q$ (question 2)")
    for q, style, label in ((params.q_d, "--", r"reference $q_d$ (question 2)"),
                            (params.q_reg, ":", r"set point $q_d$ (question 4)")):
        pts = planar_joint_positions(q, params.lengths)
        ax.plot(pts[:, 0], pts[:, 1], ls=style, lw=2, marker="o", ms=4, label=label)
    corner = np.array([-reach - 0.05, reach - 0.05])
    ax.annotate("", xy=corner + [0, -0.3], xytext=corner, arrowprops=dict(arrowstyle="->", lw=1.5))
    ax.annotate("$g$", corner + [0, -0.3], xytext=(5, 0), textcoords="offset points", fontsize=10)
    lim = reach + 0.15
    ax.set(xlim=(-lim, lim), ylim=(-lim, lim), xlabel="$x_0$ [m]", ylabel="$y_0$ [m]", aspect="equal")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=7, framealpha=0.9)
