"""The ex8 notebook's slider panel: K_d, D_d and k_e along the wall's normal -> the contact response.

Under the law with force measurement the closed loop along the normal is exactly
m_d edd + d_d ed + k_d e = F_n, and in contact (``control.impedance``, eq. (7))
m_d ydd + d_d yd + (k_d + k_e) y = 0 for y = p_n - x_ss,n. From rest on the wall's surface the end
effector never leaves the wall (|y| never exceeds |y(0)|), so the closed form ``contact_response`` is
the whole response: ``compute`` runs only numpy (no sympy, no integration), well under the 30 ms rule.

The panel is built from a variant's ``data`` (its M_d, K_d, D_d, p_d and wall), by default ex8 seed 7,
the notebook's instance.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import ipywidgets as widgets
import numpy as np

from helpers.control import impedance as imp
from helpers.ui.panel import Panel, persistent_draw, stepped

SEED = 7
K_D_RANGE = (100.0, 3000.0, 50.0)     # N/m: min, max, step
D_D_RANGE = (10.0, 1500.0, 1.0)       # N s/m
K_E_RANGE = (500.0, 30000.0, 500.0)   # N/m
SAMPLES = 400


@dataclass(frozen=True)
class Contact:
    """The data of the contact along the normal: apparent mass, reference, wall surface and side."""

    m_d: float
    x_d: float
    x_e: float
    side: int
    axis_name: str
    horizon: float = 0.0     # [s] the time axis of the panel (0: from the first values, see ``horizon``)

    @classmethod
    def from_data(cls, data: dict) -> "Contact":
        wall, ctrl = data["wall"], data["controller"]
        n = 0 if wall["normal_axis"] == "x0" else 1
        return cls(float(ctrl["M_d"][n]), float(ctrl["p_d"][n]), float(wall["x_e"]), int(wall["side"]), wall["normal_axis"])


@dataclass
class Response:
    t: np.ndarray
    p_n: np.ndarray          # the normal coordinate of the end effector [m]
    F_n: np.ndarray          # the wall's force along the normal [N]
    x_ss: float
    F_ss: float
    zeta: float
    omega: float
    d_crit: float
    overshoot: float         # [m] beyond x_ss, along the approach
    contact: Contact
    k_d: float
    d_d: float
    k_e: float


def horizon(m_d: float, K_d: float, D_d: float, k_e: float) -> float:
    """10 time constants of the slower mode of the contact loop, on a 1-2-5 ladder [s]."""
    omega, zeta = imp.natural_frequency(m_d, K_d, k_e), imp.damping_ratio(m_d, D_d, K_d, k_e)
    slow = omega * (zeta - math.sqrt(zeta * zeta - 1)) if zeta > 1 else zeta * omega
    return stepped(min(10.0 / slow, 200.0 / omega))


def compute(contact: Contact, K_d: float, D_d: float, k_e: float) -> Response:
    """The response from rest on the surface over the contact's horizon (numpy only).

    The horizon stays that of the panel's first values (``Contact.horizon``), so that the time axis,
    and with it the kept picture, does not change while a slider moves (``Panel.render_png``)."""
    wall = imp.Wall(0, contact.side, contact.x_e, k_e)
    x, F = imp.steady_state((contact.x_d, 0.0), np.diag([K_d, 1.0]), wall)
    omega, zeta = imp.natural_frequency(contact.m_d, K_d, k_e), imp.damping_ratio(contact.m_d, D_d, K_d, k_e)
    t = np.linspace(0.0, contact.horizon or horizon(contact.m_d, K_d, D_d, k_e), SAMPLES)
    y0 = contact.x_e - x[0]
    p_n = x[0] + imp.contact_response(t, y0, contact.m_d, D_d, K_d, k_e)
    F_n = -k_e * np.maximum(contact.side * (p_n - contact.x_e), 0.0) * contact.side
    overshoot = float(max(0.0, -(np.sign(y0) * (p_n - x[0])).min()))
    return Response(t, p_n, F_n, float(x[0]), float(F[0]), zeta, omega, imp.critical_damping(contact.m_d, K_d, k_e),
                    overshoot, contact, K_d, D_d, k_e)


def _build(fig, r: Response) -> dict:
    ax, ax_F = fig.subplots(2, 1, sharex=True)
    (p_line,) = ax.plot([], [], color="#1f4e79", lw=2, label="$p_n(t)$")
    surface = ax.axhline(r.contact.x_e, color="#566573", lw=1.5, label="wall surface $x_e$")
    reference = ax.axhline(r.contact.x_d, color="#c0392b", ls=":", lw=1.5, label="reference $x_d$")
    rest = ax.axhline(r.x_ss, color="#117a65", ls="--", lw=1.2, label="rest $x_{ss}$")
    (F_line,) = ax_F.plot([], [], color="#b03a2e", lw=2, label="$F_n(t)$")
    F_rest = ax_F.axhline(r.F_ss, color="#117a65", ls="--", lw=1.2, label="$F_{ss}$")
    for artist in (p_line, rest, F_line, F_rest):
        artist.set_animated(True)
    ax.set_ylabel(f"${r.contact.axis_name[0]}$ [m]")
    ax_F.set_ylabel("$F_n$ [N]")
    ax_F.set_xlabel("t [s]")
    ax.legend(fontsize=7, loc="best")
    ax_F.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    ax_F.grid(alpha=0.3)
    fig.tight_layout()
    return dict(axes=(ax, ax_F), p=p_line, rest=rest, F=F_line, F_rest=F_rest, surface=surface, reference=reference)


def _update(a: dict, r: Response) -> None:
    a["p"].set_data(r.t, r.p_n)
    a["rest"].set_ydata([r.x_ss] * 2)
    a["F"].set_data(r.t, r.F_n)
    a["F_rest"].set_ydata([r.F_ss] * 2)
    ax, ax_F = a["axes"]
    ax.set_xlim(0.0, float(r.t[-1]))  # the contact's fixed horizon
    span = abs(r.contact.x_d - r.contact.x_e)
    lo, hi = sorted((r.contact.x_e, r.contact.x_d))
    ax.set_ylim(lo - 0.15 * span, hi + 0.15 * span)
    peak = float(np.abs(r.F_n).max())
    F_lim = stepped(max(abs(r.F_ss), peak) * 1.15 + 1e-9)
    ax_F.set_ylim((-F_lim, 0.05 * F_lim) if r.F_ss <= 0 else (-0.05 * F_lim, F_lim))


draw = persistent_draw(_build, _update)


def readout(r: Response) -> str:
    kind = ("critically damped" if abs(r.zeta - 1) < 5e-3 else "underdamped" if r.zeta < 1 else "overdamped")
    return (f"contact loop: &omega;<sub>n</sub> = {r.omega:.2f} rad/s, &zeta; = <b>{r.zeta:.3f}</b> ({kind}); "
            f"critical d<sub>d</sub> = {r.d_crit:.1f} N s/m; rest x<sub>ss</sub> = <b>{r.x_ss:.4f} m</b>, "
            f"F<sub>ss</sub> = <b>{r.F_ss:.2f} N</b>; overshoot {1000 * r.overshoot:.2f} mm")


def picture_alt(r: Response) -> str:
    return (f"Top: the end effector's coordinate along {r.contact.axis_name} against time, from the wall's surface "
            f"{r.contact.x_e:g} m towards the rest position {r.x_ss:.4f} m, with the reference {r.contact.x_d:g} m "
            f"dotted; bottom: the wall's force, settling at {r.F_ss:.2f} N. Damping ratio {r.zeta:.3f}, "
            f"overshoot {1000 * r.overshoot:.2f} mm.")


def _slider(description: str, value: float, bounds: tuple[float, float, float]) -> widgets.FloatSlider:
    lo, hi, step = bounds
    value = min(max(round(value / step) * step, lo), hi)
    return widgets.FloatSlider(value=value, min=lo, max=hi, step=step, description=description,
                               readout_format=".0f", style={"description_width": "initial"},
                               layout=widgets.Layout(width="330px"))


def build_panel(data: dict | None = None) -> Panel:
    """The panel for a variant's data (default: ex8 seed 7), its sliders at that variant's normal gains."""
    if data is None:
        from helpers.exercises import generate

        data = generate("ex8", SEED).data
    contact = Contact.from_data(data)
    n = 0 if data["wall"]["normal_axis"] == "x0" else 1
    ctrl = data["controller"]
    contact = replace(contact, horizon=horizon(contact.m_d, ctrl["K_d"][n], ctrl["D_d"][n], data["wall"]["k_e"]))
    controls = {"K_d": _slider("K_d (normal) [N/m]", ctrl["K_d"][n], K_D_RANGE),
                "D_d": _slider("D_d (normal) [N s/m]", ctrl["D_d"][n], D_D_RANGE),
                "k_e": _slider("k_e (wall) [N/m]", data["wall"]["k_e"], K_E_RANGE)}
    return Panel(controls, lambda K_d, D_d, k_e: compute(contact, K_d, D_d, k_e), draw, readout,
                 figsize=(6.0, 4.2), alt=picture_alt)


def worked_instance(seed: int = SEED):
    """(params, solution, variant) of ex8 ``seed``: the draws as ``variant.run`` makes them (redrawn while
    rejected), solved by the family, and the verified variant of ``generate`` (which the tests compare)."""
    from helpers.exercises import impedance as F
    from helpers.exercises import generate
    from helpers.exercises.variant import MAX_DRAWS

    rng = np.random.default_rng(seed)
    for _ in range(MAX_DRAWS):
        params = F.draw(rng)
        if F.reject(params) is None:
            break
    return params, F.solve(params), generate("ex8", seed)
