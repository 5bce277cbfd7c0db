"""The words of family ex3 (regulation of a planar robot with elastic joints by PD on the motors,
``helpers.exercises.elastic``): its title, statement, worked solution and figure.

``params`` is the family's draw (n links, gravity or not, the law "PD" or "PD+g", the links' l, d, m,
I, the joints' K, the motors' B_m, the gains K_P, K_D and the desired link position q_d), ``sol`` its
solution (theta_d, u_0, the equilibrium q_e, theta_e and the sag, V and Vdot for the data as sympy
expressions, under gravity alpha, k_min and lambda_min, and the horizon of the checked run). The
figure shows the solution: the arm at rest at q_e, and the motors at theta_e.
"""
from __future__ import annotations

from helpers.grading.answer import plain
from helpers.statements.wording import diag, num, pi_row, row, wrap_plain
from helpers.ui.latex import split_lines


def title(params, sol=None) -> str:
    """What tells this variant apart: the number of links, gravity, and the control law."""
    where = "under gravity" if params.gravity else "in a horizontal plane"
    law = "PD with gravity compensation" if params.law == "PD+g" else "PD on the motors"
    return f"Elastic joints: a planar {params.n}R arm {where}, {law}"


def figure_alt(params, sol) -> str:
    """The figure's text alternative (read by the exam writer, and stored in answers.json)."""
    rad = lambda v: ", ".join(f"{x:.3f}" for x in v)  # noqa: E731
    return (f"The planar {params.n}R arm with elastic joints, three poses drawn over each other: the desired link pose "
            f"q_d = ({rad(params.q_d)}) rad in grey, the motor positions theta_e = ({rad(sol.theta_e)}) rad "
            f"in faint red, and the links at rest at q_e = ({rad(sol.q_e)}) rad in blue with their joint labels"
            + (", with an arrow for gravity g0 pointing down." if params.gravity else ", in a horizontal plane (no gravity)."))


def statement(params, sol=None) -> str:
    n, g = params.n, params.gravity
    link_eq = (r"\boldsymbol M(\boldsymbol q)\ddot{\boldsymbol q} + \boldsymbol c(\boldsymbol q, \dot{\boldsymbol q})"
               + (r" + \boldsymbol g(\boldsymbol q)" if g else "") + r" + \boldsymbol K(\boldsymbol q - \boldsymbol\theta) = \boldsymbol 0")
    law = (r"\boldsymbol u = \boldsymbol K_P(\boldsymbol\theta_d - \boldsymbol\theta) - \boldsymbol K_D\dot{\boldsymbol\theta}"
           + (r" + \boldsymbol g(\boldsymbol q_d)" if params.law == "PD+g" else ""))
    lines = [
        f"A planar {n}R arm with elastic joints moves in a {'vertical plane under gravity ($g_0 = 9.81$ m/s$^2$ along $-y_0$)' if g else 'horizontal plane (no gravity)'}. "
        f"Link $i$ has length $l_i$, mass $m_i$, centre of mass on its axis at distance $d_i$ from joint $i$, and "
        "inertia $I_i$ about the centre of mass; the joints have stiffness $\\boldsymbol K$ and the motors inertia $\\boldsymbol B_m$:",
        "",
        f"$$ {link_eq}, \\qquad \\boldsymbol B_m\\ddot{{\\boldsymbol\\theta}} + \\boldsymbol K(\\boldsymbol\\theta - \\boldsymbol q) = \\boldsymbol u, $$",
        "",
        "with link positions $\\boldsymbol q$ (D-H joint variables), motor positions $\\boldsymbol\\theta$ and state "
        "$\\boldsymbol x = (\\boldsymbol q, \\boldsymbol\\theta, \\dot{\\boldsymbol q}, \\dot{\\boldsymbol\\theta})$. The control law is",
        "",
        f"$$ {law}, $$",
        "",
    ]
    if params.law == "PD+g":
        lines += ["with the constant motor reference $\\boldsymbol\\theta_d$ chosen so that the link comes to rest at "
                  f"$\\boldsymbol q_d = {pi_row(params.q_d)}$ rad.", ""]
    else:
        lines += [f"with $\\boldsymbol\\theta_d = \\boldsymbol q_d = {pi_row(params.q_d)}$ rad, the desired link position.", ""]
    lines += [
        "| | " + " | ".join(f"link {i}" for i in range(1, n + 1)) + " |",
        "|---|" + "---|" * n,
        "| $l_i$ [m] | " + " | ".join(num(x, 2) for x in params.l) + " |",
        "| $d_i$ [m] | " + " | ".join(num(x, 3) for x in params.d) + " |",
        "| $m_i$ [kg] | " + " | ".join(num(x, 1) for x in params.m) + " |",
        "| $I_i$ [kg m$^2$] | " + " | ".join(num(x, 4) for x in params.I) + " |",
        "",
        f"$\\boldsymbol K = {diag(params.K, 0)}$ N m/rad, $\\boldsymbol B_m = {diag(params.B_m, 2)}$ kg m$^2$, "
        f"$\\boldsymbol K_P = {diag(params.K_P, 0)}$ N m/rad, $\\boldsymbol K_D = {diag(params.K_D, 0)}$ N m s/rad.",
        "",
        "Find (numbers to 4 significant digits):",
        "",
        "1. the equilibrium state $(\\boldsymbol q_e, \\boldsymbol\\theta_e, \\boldsymbol 0, \\boldsymbol 0)$ of the closed loop"
        + (" (and so the motor reference $\\boldsymbol\\theta_d$ and the compensation $\\boldsymbol u_0 = \\boldsymbol g(\\boldsymbol q_d)$)" if params.law == "PD+g" else "")
        + ";",
        "2. whether the link reaches $\\boldsymbol q_d$: give $\\boldsymbol q_e - \\boldsymbol q_d$ (its sag if it does not);",
        "3. the Lyapunov function $V(\\boldsymbol x)$ made of the kinetic energy of links and motors, the elastic energy of "
        "the joints and of the virtual spring $\\boldsymbol K_P$"
        + (", the potential energy $U(\\boldsymbol q)$ of gravity" if g else "")
        + (" and the term $-\\boldsymbol\\theta^T\\boldsymbol g(\\boldsymbol q_d)$" if params.law == "PD+g" else "")
        + ", plus the constant that makes $V = 0$ at the equilibrium, written out for these data in "
        + _variables_text(n) + "; and its time derivative $\\dot V$ along the closed loop;",
    ]
    if g:
        lines += [
            "4. the sufficient condition for a unique equilibrium is $\\lambda_{\\min}(\\boldsymbol A) > \\alpha$, with "
            "$\\boldsymbol A = \\begin{pmatrix} \\boldsymbol K & -\\boldsymbol K \\\\ -\\boldsymbol K & \\boldsymbol K + \\boldsymbol K_P \\end{pmatrix}$ "
            "and $\\alpha = \\max_{\\boldsymbol q}\\|\\partial\\boldsymbol g/\\partial\\boldsymbol q\\|_2$, the maximum over "
            "$\\boldsymbol q$ of the spectral norm (the largest singular value) of $\\partial\\boldsymbol g/\\partial\\boldsymbol q$: "
            "give $\\alpha$ [N m/rad] and, for $\\boldsymbol K = k\\boldsymbol I$ and the given $\\boldsymbol K_P$, the bound "
            "$k_{\\min}$ such that the condition holds for every $k > k_{\\min}$ (at $k = k_{\\min}$, "
            "$\\lambda_{\\min}(\\boldsymbol A) = \\alpha$: the inequality is strict, so $k_{\\min}$ is an infimum, "
            "not a stiffness that satisfies it).",
        ]
    return "\n".join(lines) + "\n"


def _variables_text(n: int) -> str:
    """The variables of V and Vdot as the statement names them: dot names for the rates (q1dot, not qd1,
    which reads like q_d); the checker reads qd1 and dq1 as q1dot too."""
    qs = ", ".join(f"`q{i}`" for i in range(1, n + 1))
    thetas = ", ".join(f"`theta{i}`" for i in range(1, n + 1))
    qdots = ", ".join(f"`q{i}dot`" for i in range(1, n + 1))
    thetadots = ", ".join(f"`thetadot{i}`" for i in range(1, n + 1))
    return (f"the variables {qs} (link positions), {thetas} (motor positions), {qdots} (the rates "
            f"$\\dot q_i$, also typed `dq1` or `qd1`; not to be confused with $q_{{d,i}}$) and {thetadots} "
            "(the rates $\\dot\\theta_i$)")


def solution_text(params, sol, checks=()) -> str:
    g = params.gravity
    lines = ["**Equilibria.** At rest $\\boldsymbol c(\\boldsymbol q, \\boldsymbol 0) = \\boldsymbol 0$, and the closed loop gives",
             "",
             ("$$ \\boldsymbol g(\\boldsymbol q) + \\boldsymbol K(\\boldsymbol q - \\boldsymbol\\theta) = \\boldsymbol 0, \\qquad "
              if g else "$$ \\boldsymbol K(\\boldsymbol q - \\boldsymbol\\theta) = \\boldsymbol 0, \\qquad ")
             + "\\boldsymbol K(\\boldsymbol\\theta - \\boldsymbol q) = \\boldsymbol K_P(\\boldsymbol\\theta_d - \\boldsymbol\\theta)"
             + (" + \\boldsymbol g(\\boldsymbol q_d)" if params.law == "PD+g" else "") + ". $$", ""]
    if not g:
        lines += ["They are linear: the unique solution is $\\boldsymbol q_e = \\boldsymbol\\theta_e = \\boldsymbol\\theta_d$, "
                  f"here ${row(sol.q_e)}$ rad; the link reaches $\\boldsymbol q_d$."]
    elif params.law == "PD":
        lines += ["Eliminating $\\boldsymbol\\theta$: $\\boldsymbol q = \\boldsymbol\\theta_d - (\\boldsymbol K^{-1} + \\boldsymbol K_P^{-1})"
                  "\\boldsymbol g(\\boldsymbol q)$, solved numerically (Newton):",
                  "",
                  f"$$ \\boldsymbol q_e = {row(sol.q_e)}, \\qquad \\boldsymbol\\theta_e = {row(sol.theta_e)}\\ \\text{{rad}}. $$",
                  "",
                  f"The link does **not** reach $\\boldsymbol q_d$: it sags by $\\boldsymbol q_e - \\boldsymbol q_d = {row(sol.sag)}$ rad."]
    else:
        lines += ["With $\\boldsymbol\\theta_d = \\boldsymbol q_d + \\boldsymbol K^{-1}\\boldsymbol g(\\boldsymbol q_d)$ the state "
                  "$(\\boldsymbol q_d, \\boldsymbol\\theta_d, \\boldsymbol 0, \\boldsymbol 0)$ solves both, whatever $\\boldsymbol K_P$:",
                  "",
                  f"$$ \\boldsymbol u_0 = \\boldsymbol g(\\boldsymbol q_d) = {row(sol.u_0)}\\ \\text{{N m}}, \\qquad "
                  f"\\boldsymbol q_e = \\boldsymbol q_d = {row(sol.q_e)}, \\qquad \\boldsymbol\\theta_e = \\boldsymbol\\theta_d = {row(sol.theta_e)}\\ \\text{{rad}}; $$",
                  "",
                  "the link reaches $\\boldsymbol q_d$ ($\\boldsymbol q_e - \\boldsymbol q_d = \\boldsymbol 0$)."]
    V_text = plain(sol.V)
    lines += [
        "",
        "**Lyapunov function.**",
        "",
        "$$ " + split_lines("V", [
            "\\frac12\\dot{\\boldsymbol q}^T\\boldsymbol M(\\boldsymbol q)\\dot{\\boldsymbol q}",
            "\\frac12\\dot{\\boldsymbol\\theta}^T\\boldsymbol B_m\\dot{\\boldsymbol\\theta}",
            "\\frac12(\\boldsymbol q - \\boldsymbol\\theta)^T\\boldsymbol K(\\boldsymbol q - \\boldsymbol\\theta)",
            "\\frac12(\\boldsymbol\\theta_d - \\boldsymbol\\theta)^T\\boldsymbol K_P(\\boldsymbol\\theta_d - \\boldsymbol\\theta)"]
            + (["U(\\boldsymbol q)"] if g else [])
            + ([("-", "\\boldsymbol\\theta^T\\boldsymbol g(\\boldsymbol q_d)")] if params.law == "PD+g" else [])
            + (["\\text{const}"] if g else [])) + " $$",
        "",
        "for these data",
        "",
        "```text",
        wrap_plain(f"V = {V_text}"),
        "```",
        "",
        "Since $\\dot{\\boldsymbol M} - 2\\boldsymbol S$ is skew-symmetric, along the closed loop",
        "",
        f"$$ \\dot V = -\\dot{{\\boldsymbol\\theta}}^T\\boldsymbol K_D\\dot{{\\boldsymbol\\theta}} \\le 0, \\qquad \\text{{here }} "
        f"\\dot V = \\texttt{{{plain(sol.V_dot)}}}. $$",
        "",
        "$V$ is positive definite about $\\boldsymbol x_e$" + (" when the condition below holds" if g else "")
        + ", and LaSalle's invariance principle (on $\\dot{\\boldsymbol\\theta} \\equiv \\boldsymbol 0$ only $\\boldsymbol x_e$ remains) "
        "gives global asymptotic stability.",
    ]
    if g:
        lines += [
            "",
            "**Uniqueness.** Every entry of $\\partial\\boldsymbol g/\\partial\\boldsymbol q = \\partial^2 U/\\partial\\boldsymbol q^2$ is a "
            "sum of terms $-g_0 c_k\\sin(q_1 + \\dots + q_k)$ with $c_k \\ge 0$, largest in absolute value at the upright pose "
            "$\\boldsymbol q = (\\pi/2, 0, \\dots, 0)$; so "
            f"$\\alpha = \\|\\partial\\boldsymbol g/\\partial\\boldsymbol q(\\pi/2, 0, \\dots)\\|_2 = {num(sol.alpha)}$ N m/rad. "
            "$\\boldsymbol A$ splits into the $2\\times2$ blocks $\\begin{pmatrix} k & -k \\\\ -k & k + K_{Pi}\\end{pmatrix}$, whose smallest "
            "eigenvalue $\\big(2k + K_{Pi} - \\sqrt{4k^2 + K_{Pi}^2}\\big)/2$ grows with $k$ and equals $\\alpha$ at "
            "$k = \\alpha(K_{Pi} - \\alpha)/(K_{Pi} - 2\\alpha)$: "
            f"$k_{{\\min}} = {num(sol.k_min)}$ N m/rad. With $k = {num(params.K[0], 0)}$, "
            f"$\\lambda_{{\\min}}(\\boldsymbol A) = {num(sol.lambda_min)} > \\alpha$: the equilibrium is unique.",
        ]
    lines += [
        "",
        f"**Check.** A simulation from rest at $\\boldsymbol q = \\boldsymbol\\theta = \\boldsymbol 0$ over {sol.t_final:.2f} s "
        "reaches $\\boldsymbol x_e$ with $V$ non-increasing.",
    ]
    return "\n".join(lines) + "\n"


def draw_figure(fig, params, sol) -> None:
    """The arm at rest at q_e (links) and theta_e (motors, faint), the desired pose q_d in grey, and gravity."""
    from helpers.ui.drawing import draw_base, draw_planar_arm

    ax = fig.add_subplot()
    reach = 1.15 * sum(params.l)
    draw_base(ax, size=0.06 * reach)
    draw_planar_arm(ax, params.q_d, params.l, color="0.7", alpha=0.6)
    draw_planar_arm(ax, sol.theta_e, params.l, color="#b03a2e", alpha=0.3)
    draw_planar_arm(ax, sol.q_e, params.l, label_joints=True)
    ax.plot([], [], color="0.7", lw=4, label=r"desired $q_d$")
    ax.plot([], [], color="#b03a2e", alpha=0.3, lw=4, label=r"motors $\theta_e$")
    ax.plot([], [], color="#1f4e79", lw=4, label=r"links at rest $q_e$")
    if params.gravity:
        ax.annotate("", xy=(0.85 * reach, 0.55 * reach), xytext=(0.85 * reach, 0.85 * reach),
                    arrowprops=dict(arrowstyle="->", lw=1.8))
        ax.annotate("$g_0$", (0.85 * reach, 0.7 * reach), xytext=(6, 0), textcoords="offset points")
    ax.set(xlim=(-reach, reach), ylim=(-reach, reach), aspect="equal", xlabel="$x_0$ [m]", ylabel="$y_0$ [m]")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
