"""The ex10 notebook's slider panel: the adaptation gain Gamma, K_D, Lambda and the reference's richness
(a set point or a sum of sinusoids) -> the run of a pendulum under the Slotine-Li law.

The pendulum (``control.adaptive``, kinds ``pendulum`` and ``pendulum_friction``) has M = a1,
g = a2 sin q, F_v = a3 and the regressor Y = (qdd_r, sin q [, qd_r]) (the library's, checked against
``model(kind).Y_num`` in the tests); ``simulate`` integrates the closed loop of ``adaptive_sim`` for it
with ``odeint`` on a hand-written right-hand side of a few float operations (no sympy, no lambdified
call; the tests compare it with ``adaptive_sim.simulate``). One run takes 2-400 ms, so the panel
computes the whole grid of its sliders once when it is built (``Grid``: 4 x 4 x 4 x 2 runs, a few
seconds) and a move only looks a run up, well under the 30 ms rule.

The readout: the final tracking error (max |e| over the last 10 % of the run), ||a_hat - a|| at the end
against the start, and lambda_min(W)/T of the reference (``adaptive_sim.excitation``, once per reference).
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import ipywidgets as widgets
import numpy as np
from scipy.integrate import odeint

from helpers.control import adaptive as ad
from helpers.control import adaptive_sim as sim
from helpers.ui.panel import Panel, persistent_draw

SEED = 21                         # ex10 seed 21: a pendulum with viscous friction
T_PANEL = 8.0                     # [s] the run's horizon in the panel
SAMPLES = 161
GAMMA_FACTORS = (0.1, 0.3, 1.0, 3.0)   # on the variant's Gamma
K_D_FACTORS = (0.25, 0.5, 1.0, 2.0)     # on the variant's K_D
LAMBDAS = (1.0, 2.0, 5.0, 10.0)         # 1/s
RTOL, ATOL = 1e-6, 1e-9
DEFAULT_SINUSOIDS = ((0.4, 0.3), (1.3, 2.8))   # amplitudes [rad], omegas [rad/s] when the variant has a set point


@dataclass(frozen=True)
class Pendulum:
    """A pendulum variant's data for the panel: its kind, true a, estimates, gains, start and references."""

    kind: str
    a: np.ndarray
    a_hat0: np.ndarray
    Gamma: np.ndarray               # the variant's diagonal
    K_D: float
    Lambda: float
    q0: float
    offset: float
    amplitudes: tuple[float, ...]
    omegas: tuple[float, ...]

    @classmethod
    def from_data(cls, data: dict) -> "Pendulum":
        kind = data["kind"]
        if not kind.startswith("pendulum"):
            raise ValueError(f"the panel needs a pendulum variant, got {kind!r}")
        run = data["run"]
        a = ad.model(kind).a_num(data["parameters"])
        if run["reference"] == "sinusoids":
            amplitudes, omegas = tuple(run["amplitudes"][0]), tuple(run["omegas"])
        else:
            amplitudes, omegas = DEFAULT_SINUSOIDS
        return cls(kind, a, np.array(run["a_hat0"], dtype=float), np.array(data["gains"]["Gamma"], dtype=float),
                   float(data["gains"]["K_D"][0]), float(data["gains"]["Lambda"][0]), float(run["q0"][0]),
                   float(run["offset"][0]), amplitudes, omegas)

    def reference(self, rich: bool) -> sim.Reference:
        if rich:
            return sim.sinusoids([self.offset], [list(self.amplitudes)], list(self.omegas))
        return sim.set_point([self.offset])


@dataclass
class AdaptiveResponse:
    t: np.ndarray
    e: np.ndarray                   # q_d - q [rad]
    a_hat: np.ndarray               # N x p
    V: np.ndarray                   # (5) [J]
    e_final: float                  # max |e| over the last 10 %
    a_error_initial: float
    a_error_final: float
    excitation_rate: float          # lambda_min(W) / T
    rank: int
    rich: bool
    pendulum: Pendulum
    limits: tuple = ()              # (e span, V bottom, V top): the grid's, so that the axes never move


_EXCITATION: dict = {}


def excitation(p: Pendulum, rich: bool) -> sim.Excitation:
    key = (p.kind, p.offset, p.amplitudes, p.omegas, rich)
    if key not in _EXCITATION:
        _EXCITATION[key] = sim.excitation(p.kind, p.reference(rich), T_PANEL)
    return _EXCITATION[key]


def simulate(p: Pendulum, gamma_scale: float, K_D: float, Lambda: float, rich: bool) -> AdaptiveResponse:
    """The closed loop (0)-(4) of ``control.adaptive`` for the pendulum, by ``odeint`` (LSODA) on a
    right-hand side of plain float operations (tens of ms: the panel precomputes its grid with it)."""
    if not (K_D > 0 and Lambda > 0 and gamma_scale > 0):
        raise ValueError("K_D, Lambda and the factor on Gamma must be > 0")
    a1, a2 = float(p.a[0]), float(p.a[1])
    a3 = float(p.a[2]) if p.a.size > 2 else 0.0
    friction = p.a.size > 2
    G = [float(x) for x in p.Gamma * gamma_scale]
    c = p.offset
    waves = tuple(zip(p.amplitudes, p.omegas)) if rich else ()

    def ref(t):
        q_d, qd_d, qdd_d = c, 0.0, 0.0
        for A, w in waves:
            sn, cs = math.sin(w * t), math.cos(w * t)
            q_d += A * sn
            qd_d += A * w * cs
            qdd_d -= A * w * w * sn
        return q_d, qd_d, qdd_d

    def rhs(x, t):
        q, qd = x[0], x[1]
        q_d, qd_d, qdd_d = ref(t)
        e, ed = q_d - q, qd_d - qd
        qd_r, qdd_r = qd_d + Lambda * e, qdd_d + Lambda * ed
        s = qd_r - qd
        sq = math.sin(q)
        if friction:
            tau = x[2] * qdd_r + x[3] * sq + x[4] * qd_r + K_D * s
            return [qd, (tau - a2 * sq - a3 * qd) / a1, G[0] * qdd_r * s, G[1] * sq * s, G[2] * qd_r * s]
        tau = x[2] * qdd_r + x[3] * sq + K_D * s
        return [qd, (tau - a2 * sq) / a1, G[0] * qdd_r * s, G[1] * sq * s]

    t = np.linspace(0.0, T_PANEL, SAMPLES)
    y, info = odeint(rhs, [p.q0, 0.0, *p.a_hat0], t, rtol=RTOL, atol=ATOL, full_output=True, mxstep=50_000)
    if info["message"] != "Integration successful." or not np.all(np.isfinite(y)):
        raise ValueError(f"the run failed: {info['message']}")
    q, qd, a_hat = y[:, 0], y[:, 1], y[:, 2:]
    refs = np.array([ref(tk) for tk in t])
    e = refs[:, 0] - q
    s = refs[:, 1] - qd + Lambda * e
    a_tilde = a_hat - p.a
    V = 0.5 * a1 * s * s + 0.5 * np.sum(a_tilde * a_tilde / (p.Gamma * gamma_scale), axis=1)
    k = max(1, int(round(0.1 * t.size)))
    ex = excitation(p, rich)
    return AdaptiveResponse(t, e, a_hat, V, float(np.abs(e[-k:]).max()), float(np.linalg.norm(a_tilde[0])),
                            float(np.linalg.norm(a_tilde[-1])), ex.lambda_min_rate, ex.rank, rich, p)


def _sig2(x: float) -> float:
    return float(f"{x:.2g}")


def grid_values(p: Pendulum) -> dict[str, tuple]:
    """The slider values: factors on the variant's Gamma, K_D near the variant's, Lambda in 1/s, the references."""
    return {"gamma_scale": GAMMA_FACTORS, "K_D": tuple(_sig2(p.K_D * f) for f in K_D_FACTORS),
            "Lambda": LAMBDAS, "rich": (False, True)}


class Grid:
    """Every run of the sliders' grid, computed once (``simulate``): a move is a look-up."""

    def __init__(self, p: Pendulum):
        self.pendulum = p
        self.values = grid_values(p)
        self.runs = {key: simulate(p, *key) for key in itertools.product(*self.values.values())}
        span = max(float(np.abs(r.e).max()) for r in self.runs.values()) * 1.1
        top = 10 ** math.ceil(math.log10(max(float(r.V.max()) for r in self.runs.values())))
        for r in self.runs.values():
            r.limits = (span, top * 1e-8, top)

    def compute(self, gamma_scale: float, K_D: float, Lambda: float, rich: bool) -> AdaptiveResponse:
        key = (gamma_scale, K_D, Lambda, bool(rich))
        if key not in self.runs:
            raise ValueError(f"no precomputed run for Γ factor {gamma_scale}, K_D {K_D}, Λ {Lambda}: "
                             f"the sliders take {self.values}")
        return self.runs[key]


def _build(fig, r: AdaptiveResponse) -> dict:
    ax_e, ax_a, ax_V = fig.subplots(3, 1, sharex=True)
    (e_line,) = ax_e.plot([], [], color="#1f4e79", lw=1.8, label="$e(t) = q_d - q$")
    ax_e.axhline(0.0, color="0.5", lw=0.8)
    colors = ("#b03a2e", "#117a65", "#7d3c98")
    a_lines = []
    for l in range(r.pendulum.a.size):
        (line,) = ax_a.plot([], [], color=colors[l], lw=1.8, label=f"$\\hat a_{l + 1}/a_{l + 1}$")
        a_lines.append(line)
    ax_a.axhline(1.0, color="k", ls=":", lw=1.2, label="true $a$")
    (V_line,) = ax_V.plot([], [], color="#1f4e79", lw=1.8, label="$V(t)$")
    for artist in (e_line, *a_lines, V_line):
        artist.set_animated(True)
    ax_e.set_ylabel("e [rad]")
    ax_a.set_ylabel("estimate / true")
    ax_V.set_ylabel("V [J]")
    ax_V.set_xlabel("t [s]")
    ax_V.set_yscale("log")
    for ax in (ax_e, ax_a, ax_V):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
        ax.set_xlim(0.0, T_PANEL)
    ax_a.set_ylim(-1.0, 3.0)
    fig.tight_layout()
    return dict(axes=(ax_e, ax_a, ax_V), e=e_line, a=a_lines, V=V_line)


def _update(h: dict, r: AdaptiveResponse) -> None:
    h["e"].set_data(r.t, r.e)
    for l, line in enumerate(h["a"]):
        line.set_data(r.t, r.a_hat[:, l] / r.pendulum.a[l])
    V = np.maximum(r.V, 1e-300)
    h["V"].set_data(r.t, V)
    ax_e, _ax_a, ax_V = h["axes"]
    span, bottom, top = r.limits or (max(0.05, float(np.abs(r.e).max()) * 1.15), float(V.max()) * 1e-8,
                                     float(V.max()) * 2)
    ax_e.set_ylim(-span, span)
    ax_V.set_ylim(bottom, top)


draw = persistent_draw(_build, _update)


def readout(r: AdaptiveResponse) -> str:
    p = r.pendulum.a.size
    verdict = ("persistently exciting: &#x0101; &rarr; a" if r.rank == p
               else f"not exciting (rank W = {r.rank} &lt; {p}): only Y<sub>d</sub>(&#x0101; &minus; a) &rarr; 0")
    return (f"reference: <b>{'sum of sinusoids' if r.rich else 'set point'}</b>, {verdict}, "
            f"&lambda;<sub>min</sub>(W)/T = {r.excitation_rate:.3g}; final tracking error "
            f"<b>{r.e_final:.2e} rad</b>; &Vert;&#x0101; &minus; a&Vert; from {r.a_error_initial:.3f} to "
            f"<b>{r.a_error_final:.3f}</b>")


def picture_alt(r: AdaptiveResponse) -> str:
    return (f"Three plots against time over {T_PANEL:g} s for the pendulum under the Slotine-Li law with the "
            f"{'sum of sinusoids' if r.rich else 'set point'} reference: the tracking error e(t), falling to "
            f"{r.e_final:.2e} rad; each estimate divided by its true value, ending with a distance "
            f"{r.a_error_final:.3f} from a; and V(t), non-increasing on a log scale.")


def build_panel(data: dict | None = None) -> Panel:
    """The panel for a pendulum variant's data (default: ex10 seed 21), at that variant's gains; every run
    of its grid is computed here (a few seconds), so that a move only looks one up."""
    if data is None:
        from helpers.exercises import generate

        data = generate("ex10", SEED).data
    p = Pendulum.from_data(data)
    grid = Grid(p)
    v = grid.values
    style, layout = {"description_width": "initial"}, widgets.Layout(width="330px")
    lam = min(v["Lambda"], key=lambda x: abs(x - p.Lambda))
    controls = {
        "gamma_scale": widgets.SelectionSlider(options=[(f"{x:g}", x) for x in v["gamma_scale"]], value=1.0,
                                               description="Γ factor", style=style, layout=layout),
        "K_D": widgets.SelectionSlider(options=[(f"{x:g}", x) for x in v["K_D"]], value=v["K_D"][2],
                                       description="K_D [N m s/rad]", style=style, layout=layout),
        "Lambda": widgets.SelectionSlider(options=[(f"{x:g}", x) for x in v["Lambda"]], value=lam,
                                          description="Λ [1/s]", style=style, layout=layout),
        "rich": widgets.ToggleButtons(options=[("set point", False), ("sum of sinusoids", True)], value=True,
                                      description="reference"),
    }
    panel = Panel(controls, grid.compute, draw, readout, figsize=(6.0, 5.2), alt=picture_alt)
    panel.grid = grid
    return panel


def worked_instance(seed: int):
    """(params, solution, variant) of ex10 ``seed``: the draws as ``variant.run`` makes them, solved by the
    family, and the verified variant of ``generate``."""
    from helpers.exercises import adaptive as F
    from helpers.exercises import generate
    from helpers.exercises.variant import MAX_DRAWS

    rng = np.random.default_rng(seed)
    for _ in range(MAX_DRAWS):
        params = F.draw(rng)
        if F.reject(params) is None:
            break
    return params, F.solve(params), generate("ex10", seed)
