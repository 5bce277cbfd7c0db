"""The ex14 notebook's slider panel: the controller's misalignment delta, the surface stiffness k_e and the force
gain k_f -> the normal force of the hybrid law, its steady error, and what a pure velocity command would do.

Under the hybrid law (``control.hybrid``, eqs. (5)-(6)) the arm is linear in the controller's frame,
xdd' = a, whatever the configuration, so the normal motion is the small linear system of eq. (8),

    u = v_t (1 - e^{-k_v t}),   xd_n = sin(delta) u + cos(delta) w,   wd = k_f (f_d - cos(delta) f_n) - k_d w,

with f_n = k_e min(x_n, 0) (the surface pushes only while pressed). ``normal_response`` steps it exactly by
its transition matrices over a uniform time grid (one in contact, one off it, chosen per step by the
sign of x_n; exact while the contact does not switch), from rest on the surface: numpy only, no sympy, no
integration, a fraction of the 30 ms rule. The steady value is the library's closed form
(``misaligned_steady_state``).

k_d is either the instance's (fixed: the steady error then does not depend on k_e) or retuned critical,
k_d = 2 sqrt(k_f k_e) (the error then grows as 2 v_t delta sqrt(k_e/k_f)): the "k_d" toggle.

The panel is built from a variant's ``data``, by default ex14 seed 3, the notebook's instance.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import ipywidgets as widgets
import numpy as np

from helpers.control import hybrid as hy
from helpers.ui.panel import Panel, persistent_draw, stepped

SEED = 3
DELTA_RANGE = (-15.0, 15.0, 0.5)         # deg: min, max, step
K_E_RANGE = (2000.0, 100000.0, 1000.0)   # N/m
K_F_RANGE = (0.05, 2.0, 0.05)            # m/(s^2 N)
SAMPLES = 400
CURVE = np.linspace(-15.0, 15.0, 121)    # deg: the steady force against delta
KD_MODES = ("fixed", "critical")


@dataclass(frozen=True)
class Task:
    """The data the panel keeps from a variant: the commanded v_t, f_n, the velocity gain and the instance's k_d."""

    v_t: float
    f_n: float
    k_v: float
    k_d: float
    horizon: float = 0.0

    @classmethod
    def from_data(cls, data: dict) -> "Task":
        c = data["controller"]
        return cls(float(data["task"]["v_t"]), float(data["task"]["f_n"]), float(c["k_v"]), float(c["k_d"]))


@dataclass
class Response:
    t: np.ndarray
    f_n: np.ndarray            # the true normal force under the hybrid law [N] (robot on surface)
    x_n: np.ndarray
    f_kinematic: np.ndarray    # under the pure velocity command in the misaligned frame, eq. (9), from the same start
    steady: hy.MisalignedSteadyState
    curve: np.ndarray          # f_n,ss over CURVE (nan where the contact is lost)
    task: Task
    delta_deg: float
    k_e: float
    k_f: float
    k_d: float
    k_d_mode: str


def exponential(M: np.ndarray, terms: int = 14) -> np.ndarray:
    """exp(M) of a small matrix by scaling and squaring of its Taylor series (|M / 2^s|_1 <= 1/4, 14 terms:
    a remainder below 1e-20 before the squarings); a few dozen 4 x 4 products, where ``scipy.linalg.expm``
    took milliseconds per call on the shared cores."""
    norm = float(np.abs(M).sum(axis=0).max())
    squarings = max(0, math.ceil(math.log2(norm / 0.25))) if norm > 0 else 0
    X = M / 2.0**squarings
    E, term = np.eye(M.shape[0]), np.eye(M.shape[0])
    for k in range(1, terms + 1):
        term = term @ X / k
        E = E + term
    for _ in range(squarings):
        E = E @ E
    return E


def _transition(a: float, b: float, k_f: float, k_e: float, k_d: float, k_v: float, v_t: float, f_d: float,
                contact: bool, dt: float) -> np.ndarray:
    """exp(A dt) of z = (x_n, w, u, 1): xd_n = b u + a w, wd = k_f f_d - k_f k_e a x_n [contact] - k_d w, ud = k_v (v_t - u)."""
    A = np.zeros((4, 4))
    A[0, 1], A[0, 2] = a, b
    A[1, 0] = -k_f * k_e * a if contact else 0.0
    A[1, 1], A[1, 3] = -k_d, k_f * f_d
    A[2, 2], A[2, 3] = -k_v, k_v * v_t
    return exponential(A * dt)


def normal_response(task: Task, delta: float, k_e: float, k_f: float, k_d: float, t_final: float,
                    samples: int = SAMPLES) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, x_n, f_n) on a uniform grid of [0, t_final], from rest on the surface (module docstring)."""
    if not (abs(delta) < 0.5 * math.pi and k_e > 0 and k_f > 0 and k_d > 0 and t_final > 0):
        raise ValueError(f"delta must lie within +-90 deg and k_e, k_f, k_d, t_final be positive, got delta = "
                         f"{math.degrees(delta):g} deg, k_e = {k_e:g}, k_f = {k_f:g}, k_d = {k_d:g}, t_final = {t_final:g}")
    t = np.linspace(0.0, t_final, samples)
    dt = t[1] - t[0]
    a, b = math.cos(delta), math.sin(delta)
    args = (k_f, k_e, k_d, task.k_v, task.v_t, task.f_n)
    inside, outside = _transition(a, b, *args, True, dt), _transition(a, b, *args, False, dt)
    z = np.zeros((samples, 4))
    z[0, 3] = 1.0
    for i in range(1, samples):
        z[i] = (inside if z[i - 1, 0] <= 0.0 else outside) @ z[i - 1]
    x_n = z[:, 0]
    return t, x_n, k_e * np.minimum(x_n, 0.0)


def horizon(task: Task, k_e: float, k_f: float, k_d: float) -> float:
    """12 time constants of the slowest mode (k_v, or the slower root of s^2 + k_d s + k_f k_e), on a 1-2-5 ladder [s]."""
    roots = np.roots([1.0, k_d, k_f * k_e])
    return stepped(12.0 / min(task.k_v, float(np.min(-roots.real))))


def compute(task: Task, delta_deg: float, k_e: float, k_f: float, k_d_mode: str = "fixed") -> Response:
    if k_d_mode not in KD_MODES:
        raise ValueError(f"k_d_mode must be one of {KD_MODES}, got {k_d_mode!r}")
    k_d = task.k_d if k_d_mode == "fixed" else hy.critical_damping(k_f, k_e)
    gains = hy.HybridGains(task.k_v, k_f, k_d)
    delta = math.radians(delta_deg)
    t, x_n, f_n = normal_response(task, delta, k_e, k_f, k_d, task.horizon or horizon(task, k_e, k_f, k_d))
    steady = hy.misaligned_steady_state(task.v_t, task.f_n, delta, gains)
    curve = np.array([s.f_n if s.contact else np.nan for s in
                      (hy.misaligned_steady_state(task.v_t, task.f_n, math.radians(d), gains) for d in CURVE)])
    f_kin = hy.kinematic_normal_force(t, task.v_t, delta, k_e)
    return Response(t, f_n, x_n, f_kin, steady, curve, task, float(delta_deg), float(k_e), float(k_f), float(k_d), k_d_mode)


def _build(fig, r: Response) -> dict:
    ax, ax_c = fig.subplots(2, 1)
    (f_line,) = ax.plot([], [], color="#b03a2e", lw=2, label="hybrid law, $f_n(t)$")
    (kin_line,) = ax.plot([], [], color="0.45", lw=1.2, ls="-.", label="velocity command only (9)")
    ax.axhline(r.task.f_n, color="k", ls=":", lw=1.2, label="$f_d$")
    ss_line = ax.axhline(r.steady.f_n, color="#117a65", ls="--", lw=1.2, label="$f_{n,ss}$ (8)")
    (c_line,) = ax_c.plot(CURVE, r.curve, color="#117a65", lw=2, label="$f_{n,ss}(\\delta)$")
    ax_c.axhline(r.task.f_n, color="k", ls=":", lw=1.2)
    (point,) = ax_c.plot([], [], marker="o", ms=8, color="#b03a2e", ls="none", label="this $\\delta$")
    for artist in (f_line, kin_line, ss_line, c_line, point):
        artist.set_animated(True)
    ax.set(xlabel="t [s]", ylabel="$f_n$ [N]")
    ax_c.set(xlabel="$\\delta$ [deg]", ylabel="$f_{n,ss}$ [N]")
    ax_c.set_xlim(CURVE[0], CURVE[-1])
    for a in (ax, ax_c):
        a.grid(alpha=0.3)
        a.legend(fontsize=7, loc="best")
    fig.tight_layout()
    return dict(axes=(ax, ax_c), f=f_line, kin=kin_line, ss=ss_line, curve=c_line, point=point)


def _update(a: dict, r: Response) -> None:
    a["f"].set_data(r.t, r.f_n)
    a["kin"].set_data(r.t, r.f_kinematic)
    a["ss"].set_ydata([r.steady.f_n] * 2)
    a["curve"].set_data(CURVE, r.curve)
    a["point"].set_data([r.delta_deg], [r.steady.f_n])
    ax, ax_c = a["axes"]
    ax.set_xlim(0.0, float(r.t[-1]))
    low = stepped(max(3.0 * abs(r.task.f_n), float(np.abs(r.f_n).max()) * 1.1))
    ax.set_ylim(-low, 0.1 * low)
    finite = r.curve[np.isfinite(r.curve)]
    c_low = stepped(max(2.0 * abs(r.task.f_n), float(np.abs(finite).max()) * 1.1 if finite.size else 1.0))
    ax_c.set_ylim(-c_low, 0.1 * c_low)


draw = persistent_draw(_build, _update)


def readout(r: Response) -> str:
    s = r.steady
    rate = hy.kinematic_force_rate(r.task.v_t, math.radians(r.delta_deg), r.k_e)
    alone = (f"a velocity command alone would press ever harder, by {-rate:.1f} N/s" if rate < 0 else
             "a velocity command alone would lift off the surface (v<sub>t</sub> sin &delta; &ge; 0)")
    kd = f"k<sub>d</sub> = {r.k_d:.1f} 1/s ({'the instance&#39;s' if r.k_d_mode == 'fixed' else 'critical, 2&radic;(k<sub>f</sub>k<sub>e</sub>)'})"
    if not s.contact:
        return (f"&delta; = {r.delta_deg:g}&deg;, {kd}: <b>the contact is lost</b>: the robot drifts off the surface at "
                f"{s.v_n:.4f} m/s (f<sub>d</sub> cos &delta; + (k<sub>d</sub>/k<sub>f</sub>) v<sub>t</sub> sin &delta; &ge; 0)")
    return (f"&delta; = {r.delta_deg:g}&deg;, {kd}: steady f<sub>n,ss</sub> = <b>{s.f_n:.3f} N</b> against "
            f"f<sub>d</sub> = {r.task.f_n:g} N, error <b>{s.f_n_error:+.3f} N</b> ({100 * s.f_n_error / abs(r.task.f_n):+.1f} %); "
            f"sliding speed {s.v_t:.4f} m/s; {alone}")


def picture_alt(r: Response) -> str:
    s = r.steady
    end = f"settling at {s.f_n:.2f} N against the desired {r.task.f_n:g} N" if s.contact else "losing the contact"
    return (f"Top: the normal force under the hybrid law with the controller's frame turned by {r.delta_deg:g} deg, "
            f"from zero on the surface, {end}; dash-dotted, the force under a pure velocity command in the same "
            f"frame, growing without bound or dropping to zero. Bottom: the steady force against delta from -15 to "
            f"15 deg for k_f = {r.k_f:g}, k_e = {r.k_e:g} N/m, k_d = {r.k_d:.1f} 1/s, with this delta marked.")


def _slider(description: str, value: float, bounds: tuple[float, float, float], fmt: str) -> widgets.FloatSlider:
    lo, hi, step = bounds
    value = min(max(lo + round((value - lo) / step) * step, lo), hi)
    return widgets.FloatSlider(value=round(value, 10), min=lo, max=hi, step=step, description=description,
                               readout_format=fmt, style={"description_width": "initial"},
                               layout=widgets.Layout(width="330px"))


def build_panel(data: dict | None = None) -> Panel:
    """The panel for a variant's data (default: ex14 seed 3), its sliders at that variant's delta, k_e and k_f."""
    if data is None:
        from helpers.exercises import generate

        data = generate("ex14", SEED).data
    task = Task.from_data(data)
    c, k_e = data["controller"], data["surface"]["k_e"]
    task = replace(task, horizon=horizon(task, k_e, c["k_f"], c["k_d"]))
    controls = {"delta_deg": _slider("δ (misalignment) [deg]", c["delta_deg"], DELTA_RANGE, ".1f"),
                "k_e": _slider("k_e (surface) [N/m]", k_e, K_E_RANGE, ".0f"),
                "k_f": _slider("k_f (force gain) [m/(s² N)]", c["k_f"], K_F_RANGE, ".2f"),
                "k_d_mode": widgets.ToggleButtons(options=KD_MODES, value="fixed", description="k_d",
                                                  style={"button_width": "80px"})}
    return Panel(controls, lambda delta_deg, k_e, k_f, k_d_mode: compute(task, delta_deg, k_e, k_f, k_d_mode),
                 draw, readout, figsize=(6.0, 5.0), alt=picture_alt)


def worked_instance(seed: int = SEED):
    """(params, solution, variant) of ex14 ``seed``: the draws as ``variant.run`` makes them (redrawn while
    rejected), solved by the family, and the verified variant of ``generate`` (which the tests compare)."""
    from helpers.exercises import generate
    from helpers.exercises import hybrid as F
    from helpers.exercises.variant import MAX_DRAWS

    rng = np.random.default_rng(seed)
    for _ in range(MAX_DRAWS):
        params = F.draw(rng)
        if F.reject(params) is None:
            break
    return params, F.solve(params), generate("ex14", seed)
