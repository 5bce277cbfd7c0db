"""The ex15 notebook's slider panel: the gain, the depth estimate and an initial rotation about the optical axis
-> the points' image paths and the convergence of |e|.

The scene is a free-camera variant's data: the points back-projected from the current pixels and depths
(the camera frame at t = 0), the desired features s_d and the goal's depths Z_d. The closed loop is integrated
on the points' camera coordinates, Pdot = -v - omega x P (eq. (5) of ``robots.camera``), with the law
v_c = -lambda Lhat^+ (s - s_d) of ``control.visual_servoing``, Lhat = L(s, k Z(t)) (the true depths, scaled by
the factor k), L(s, k Z_d) (the goal's depths, scaled) or the constant L(s_d, k Z_d) (the goal's matrix). A fixed-step RK4 in the scaled time tau = lambda t
(32 steps to tau = 8): the path in the image does not depend on lambda, which only stretches the time axis, so a
move of the lambda slider recomputes nothing (``_path`` is cached on the other three values). ``compute`` runs
numpy only, well under the 30 ms rule.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import ipywidgets as widgets
import numpy as np

from helpers.robots import camera as cam
from helpers.ui.panel import Panel, persistent_draw, stepped

SEED = 1515
TAU = 8.0                # lambda t_final
STEPS = 32
LAM_RANGE = (0.5, 3.0, 0.1)   # the variants draw lambda in [0.5, 2]; t_f = 8/lambda stays within 5, 10, 20 s
FACTOR_RANGE = (0.3, 3.0, 0.1)
ANGLE_RANGE = (-180.0, 180.0, 5.0)    # deg
DEPTHS = ("true Z(t)", "goal Z_d", "goal matrix")   # L(s, k Z), L(s, k Z_d), L(s_d, k Z_d)
MIN_DEPTH = 0.02         # [m] a point closer than this to the camera's plane: the run is stopped


@dataclass(frozen=True)
class Scene:
    """The statement's scene: the points in the camera frame at t = 0, the goal features and depths, the camera."""

    P0: tuple[tuple[float, float, float], ...]
    s_d: tuple[float, ...]
    Z_d: tuple[float, ...]
    intrinsics: tuple[float, float, float, float]

    @classmethod
    def from_data(cls, data: dict) -> "Scene":
        if data.get("setup") != "free camera":
            raise ValueError(f"the panel needs a free-camera variant, got {data.get('setup')!r}")
        i = data["intrinsics"]
        K = cam.Intrinsics(i["f_x"], i["f_y"], i["u0"], i["v0"])
        xy = cam.to_normalized(np.ravel(data["current"]["pixels"]), K).reshape(-1, 2)
        Z = np.array(data["current"]["depths"], dtype=float)
        P0 = np.column_stack([xy * Z[:, None], Z])
        s_d = cam.to_normalized(np.ravel(data["goal"]["pixels"]), K)
        return cls(tuple(map(tuple, P0.tolist())), tuple(s_d.tolist()), tuple(data["goal"]["depths"]),
                   (K.f_x, K.f_y, K.u0, K.v0))

    @property
    def K(self) -> cam.Intrinsics:
        return cam.Intrinsics(*self.intrinsics)


@dataclass
class Response:
    t: np.ndarray            # [s]
    uv: np.ndarray           # (T, N, 2) pixels
    ratio: np.ndarray        # |e(t)| / |e(0)|
    deviation: float         # max |e(t) - e(0) e^{-lambda t}| / |e(0)|_inf
    straight: float          # max distance from the straight segments / longest segment
    final: float             # |e(t_f)| / |e(0)|
    left_image: bool
    lam: float
    depths: str
    factor: float
    angle: float
    scene: Scene


def _rotated(P0: np.ndarray, angle_deg: float) -> np.ndarray:
    """The points seen by the camera rotated by ``angle`` about its optical axis: P' = Rz(angle)^T P."""
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)
    return P0 @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def interaction_fast(x: np.ndarray, y: np.ndarray, Z: np.ndarray) -> np.ndarray:
    """Eq. (1) of ``control.visual_servoing`` for arrays of points, in one numpy call (the inner loop of the
    panel; ``vs.interaction_matrix`` checks its input on every call, too slow here); the tests compare the two."""
    iz, o = 1.0 / Z, np.zeros_like(Z)
    L = np.array([[-iz, o, x * iz, x * y, -(1 + x * x), y], [o, -iz, y * iz, 1 + y * y, -x * y, -x]])
    return L.transpose(2, 0, 1).reshape(-1, 6)


@lru_cache(maxsize=512)
def _path(scene: Scene, depths: str, factor: float, angle: float) -> tuple[np.ndarray, np.ndarray]:
    """(s(tau), e(tau)) on the RK4 grid of tau = lambda t in [0, TAU], for lambda = 1."""
    P = _rotated(np.array(scene.P0), angle)
    s_d, Z_d = np.array(scene.s_d), np.array(scene.Z_d)
    goal = depths == DEPTHS[1]
    L_goal = interaction_fast(s_d[0::2], s_d[1::2], factor * Z_d) if depths == DEPTHS[2] else None

    def rhs(P):
        Z = P[:, 2]
        if not (Z > MIN_DEPTH).all():
            raise ValueError(f"a point reached the camera's plane (Z <= {MIN_DEPTH:g} m): the run is stopped; "
                             "try a smaller rotation or another depth estimate")
        x, y = P[:, 0] / Z, P[:, 1] / Z
        L_hat = L_goal if L_goal is not None else interaction_fast(x, y, factor * (Z_d if goal else Z))
        e = np.column_stack([x, y]).reshape(-1) - s_d
        try:  # Lhat^+ e for a 2N x 6 Lhat of rank 6: the normal equations
            v_c = -np.linalg.solve(L_hat.T @ L_hat, L_hat.T @ e)
        except np.linalg.LinAlgError:
            raise ValueError("the estimate L̂ is singular here: the law is undefined") from None
        w = v_c[3:]
        # Pdot = -v - omega x P, the rows of P times [omega]_x^T
        return -v_c[:3] - P @ np.array([[0.0, w[2], -w[1]], [-w[2], 0.0, w[0]], [w[1], -w[0], 0.0]])

    h = TAU / STEPS
    states = [P]
    for _ in range(STEPS):
        k1 = rhs(P)
        k2 = rhs(P + 0.5 * h * k1)
        k3 = rhs(P + 0.5 * h * k2)
        k4 = rhs(P + h * k3)
        P = P + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if not np.isfinite(P).all() or np.abs(P).max() > 1e3:
            raise ValueError("the camera runs away (a point beyond 1 km): the loop diverges with this estimate")
        states.append(P)
    X = np.array(states)
    if not (X[:, :, 2] > MIN_DEPTH).all():
        raise ValueError(f"a point reached the camera's plane (Z <= {MIN_DEPTH:g} m): the run is stopped")
    s = (X[:, :, :2] / X[:, :, 2:]).reshape(len(X), -1)
    return s, s - s_d


def compute(scene: Scene, lam: float, depths: str, factor: float, angle: float) -> Response:
    if not lam > 0:
        raise ValueError(f"lambda must be > 0, got {lam}")
    if depths not in DEPTHS:
        raise ValueError(f"depths must be one of {DEPTHS}, got {depths!r}")
    if not factor > 0:
        raise ValueError(f"the depth factor must be > 0, got {factor}")
    s, e = _path(scene, depths, float(factor), float(angle))
    tau = np.linspace(0.0, TAU, STEPS + 1)
    K = scene.K
    xy = s.reshape(len(s), -1, 2)
    uv = np.stack([K.u0 + K.f_x * xy[..., 0], K.v0 + K.f_y * xy[..., 1]], axis=-1)
    norms = np.linalg.norm(e, axis=1)
    deviation = float(np.abs(e - np.exp(-tau)[:, None] * e[0]).max() / np.abs(e[0]).max())
    start, goal = s[0].reshape(-1, 2), np.array(scene.s_d).reshape(-1, 2)
    d = goal - start
    rel = s.reshape(len(s), -1, 2) - start
    length = np.linalg.norm(d, axis=1)
    cross = np.abs(rel[:, :, 0] * d[:, 1] - rel[:, :, 1] * d[:, 0]) / np.maximum(length, 1e-12)
    w, h = 2 * K.u0, 2 * K.v0
    left = bool((uv[..., 0] < 0).any() or (uv[..., 0] > w).any() or (uv[..., 1] < 0).any() or (uv[..., 1] > h).any())
    return Response(tau / lam, uv, norms / norms[0], deviation, float(cross.max() / length.max()),
                    float(norms[-1] / norms[0]), left, lam, depths, factor, angle, scene)


def _build(fig, r: Response) -> dict:
    ax, ax_e = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.35, 1.0]})
    K = r.scene.K
    w, h = 2 * K.u0, 2 * K.v0
    ax.plot([0, w, w, 0, 0], [0, 0, h, h, 0], color="#566573", lw=1.2)
    goal = np.array(r.scene.s_d).reshape(-1, 2)
    goal_px = np.column_stack([K.u0 + K.f_x * goal[:, 0], K.v0 + K.f_y * goal[:, 1]])
    ax.plot(goal_px[:, 0], goal_px[:, 1], "x", color="#c0392b", mew=2.2, ms=9, ls="none", label="desired")
    N = goal.shape[0]
    colors = ["#1f4e79", "#117a65", "#b9770e", "#6c3483"]
    paths = [ax.plot([], [], color=colors[i % 4], lw=1.8)[0] for i in range(N)]
    segments = [ax.plot([], [], color="0.55", ls=":", lw=1)[0] for _ in range(N)]
    (starts,) = ax.plot([], [], "o", mfc="white", mec="#1f4e79", mew=2, ms=7, ls="none", label="start")
    ax.set(xlim=(-0.15 * w, 1.15 * w), ylim=(1.15 * h, -0.15 * h), xlabel="u [px]", ylabel="v [px]", aspect="equal")
    ax.grid(alpha=0.25)
    ax.legend(loc="upper right", fontsize=7)
    (ratio,) = ax_e.semilogy([], [], color="#1f4e79", lw=2, label="|e(t)| / |e(0)|")
    (expo,) = ax_e.semilogy([], [], color="k", ls="--", lw=1, label="exp(−λt)")
    ax_e.set(xlabel="t [s]", ylim=(1e-4, 5.0))
    ax_e.grid(alpha=0.3, which="both")
    ax_e.legend(fontsize=7, loc="lower left")
    for artist in (*paths, *segments, starts, ratio, expo):
        artist.set_animated(True)
    fig.tight_layout()
    return dict(axes=(ax, ax_e), paths=paths, segments=segments, starts=starts, ratio=ratio, expo=expo, goal=goal_px)


def _update(a: dict, r: Response) -> None:
    for i, (line, seg) in enumerate(zip(a["paths"], a["segments"])):
        line.set_data(r.uv[:, i, 0], r.uv[:, i, 1])
        seg.set_data([r.uv[0, i, 0], a["goal"][i, 0]], [r.uv[0, i, 1], a["goal"][i, 1]])
    a["starts"].set_data(r.uv[0, :, 0], r.uv[0, :, 1])
    a["ratio"].set_data(r.t, np.maximum(r.ratio, 1e-12))
    a["expo"].set_data(r.t, np.exp(-r.lam * r.t))
    # t_f = 8 / lambda on a 1-2-5 ladder: the kept picture of the axes serves many moves of the gain
    a["axes"][1].set_xlim(0.0, stepped(float(r.t[-1])))


draw = persistent_draw(_build, _update)


def estimate_text(r: Response) -> str:
    k = "" if abs(r.factor - 1) < 1e-12 else f"{r.factor:g} "
    return {DEPTHS[0]: f"L(s, {k}Z(t))", DEPTHS[1]: f"L(s, {k}Z_d)", DEPTHS[2]: f"L(s_d, {k}Z_d)"}[r.depths]


def readout(r: Response) -> str:
    kind = ("exponential (e(t) = e(0) e<sup>−λt</sup>)" if r.deviation < 1e-4 else
            "close to exponential" if r.deviation < 1e-2 else "not exponential")
    warn = " &#9888; a point leaves the image" if r.left_image else ""
    return (f"L&#770; = {estimate_text(r)}, initial rotation {r.angle:+.0f}&deg; about z<sub>c</sub>: "
            f"|e(t<sub>f</sub>)|/|e(0)| = <b>{r.final:.1e}</b> at t<sub>f</sub> = {r.t[-1]:.2f} s; "
            f"max |e − e(0)e<sup>−λt</sup>|/|e(0)| = <b>{r.deviation:.3f}</b> ({kind}); image paths off the straight "
            f"segments by {r.straight:.3f} of the longest{warn}")


def picture_alt(r: Response) -> str:
    return (f"Left: the camera image with the {r.uv.shape[1]} points' paths from their start (circles) to the desired "
            f"positions (crosses), with the estimate {estimate_text(r)} and an initial rotation of {r.angle:+.0f} degrees "
            f"about the optical axis; right: |e(t)|/|e(0)| on a log scale against exp(-lambda t), lambda = {r.lam:g}, "
            f"ending at {r.final:.1e}; deviation from the exponential {r.deviation:.3f}.")


def _slider(description: str, value: float, bounds, fmt: str) -> widgets.FloatSlider:
    lo, hi, step = bounds
    value = min(max(lo + round((value - lo) / step) * step, lo), hi)
    return widgets.FloatSlider(value=round(value, 10), min=lo, max=hi, step=step, description=description,
                               readout_format=fmt, style={"description_width": "initial"},
                               layout=widgets.Layout(width="330px"))


def build_panel(data: dict | None = None) -> Panel:
    """The panel for a free-camera variant's data (default: ex15 seed 1515), at its gain and true depths."""
    if data is None:
        from helpers.exercises import generate

        data = generate("ex15", SEED).data
    scene = Scene.from_data(data)
    controls = {"lam": _slider("λ [1/s]", data["gain"], LAM_RANGE, ".1f"),
                "depths": widgets.Dropdown(options=list(DEPTHS), value=DEPTHS[0], description="depths in L̂"),
                "factor": _slider("depth factor k", 1.0, FACTOR_RANGE, ".1f"),
                "angle": _slider("initial rotation about z_c [deg]", 0.0, ANGLE_RANGE, ".0f")}
    return Panel(controls, lambda lam, depths, factor, angle: compute(scene, lam, depths, factor, angle), draw, readout,
                 figsize=(7.0, 3.6), alt=picture_alt)


def worked_instance(seed: int = SEED):
    """(params, solution, variant) of ex15 ``seed``: the draw as ``variant.run`` takes it, solved by the family,
    and the verified variant of ``generate`` (which the tests compare)."""
    from helpers.exercises import generate
    from helpers.exercises import visual_servoing as F
    from helpers.exercises.variant import MAX_DRAWS

    rng = np.random.default_rng(seed)
    for _ in range(MAX_DRAWS):
        params = F.draw(rng)
        if F.reject(params) is None:
            break
    return params, F.solve(params), generate("ex15", seed)
