"""The animations of the exam pages, as the book shows them: the accessible player of helpers.ui.animation,
with a text alternative that states what the frames show (numbers read from the simulated run here)."""
import re
from html import unescape

import matplotlib
import numpy as np

matplotlib.use("Agg")

from helpers.control.fault_sim import Fault  # noqa: E402
from helpers.control.pointing_sim import linear_target, simulate_pointing  # noqa: E402
from helpers.exams.june2024 import ex4  # noqa: E402
from helpers.exams.june2024.ex2 import BETA, EXAM_RANGES, K, P_T_SECOND, PD_T, Q0, exam_task  # noqa: E402
from helpers.exams.june2024.ex2_figures import pointing_animation_html  # noqa: E402
from helpers.exams.june2024.ex3_figures import animate_arm_html  # noqa: E402
from helpers.panels.ex3_elastic_pd import compute as ex3_compute  # noqa: E402


def parts(player: str):
    """(alt of the frame image, aria-label of the frame slider, number of frames) of a player's HTML."""
    (alt,) = re.findall(r'<img id="_anim_img\w+" alt="([^"]*)"', player)
    (slider,) = re.findall(r'type="range" aria-label="([^"]*)"', player)
    return unescape(alt), unescape(slider), player.count("data:image/png;base64")


def assert_offline(player: str):
    assert "://" not in re.sub(r"data:image/png;base64,[^\"']*", "", player)
    assert "<i class" not in player


def test_ex2_pointing_animation():
    task = exam_task()
    p_t, pd_t = linear_target(P_T_SECOND, PD_T)
    sim = simulate_pointing(task, EXAM_RANGES, Q0, p_t, pd_t, K, BETA, 2.0, n_samples=21)
    player = pointing_animation_html([sim, sim], task.arm, ["unwrapped $e_r(0) = -3.8$", "wrapped"], frames=3).data
    alt, slider, frames = parts(player)
    assert_offline(player)
    assert frames == 3 and slider == "Frame of the pointing animation"
    assert "planar 4R arm" in alt and "t = 0 to 2 s" in alt and "panel 1: unwrapped e_r(0) = -3.8" in alt
    assert "$" not in alt


def test_ex3_arm_animation():
    run = ex3_compute(K_P=60.0, K_D=10.0, K=300.0, theta_d1=0.5, theta_d2=-0.5).trajectory
    player = animate_arm_html(run, [1.0, 1.0], frames=3).data
    alt, slider, frames = parts(player)
    assert_offline(player)
    assert frames == 3 and slider == "Frame of the arm animation"
    assert "theta_d = (0.50, -0.50) rad" in alt and "q = (0.00, 0.00) rad" in alt
    assert f"to q = ({run.q[-1, 0]:.2f}, {run.q[-1, 1]:.2f}) rad" in alt


def test_ex4_fault_animation():
    sim = ex4.simulate_fault(Fault("step", 2.0, 0.0))
    r = ex4.residual_of(sim, 10.0)
    player = ex4.animate_fault_html(sim, r, frames=3).data
    alt, slider, frames = parts(player)
    assert_offline(player)
    assert frames == 3 and slider == "Frame of the fault animation"
    # at t = 1 s a 2 N step seen through k1 = 10 1/s: r1 = 2 (1 - e^-10) = 2.00 N
    assert f"reaching {2 * (1 - np.exp(-10.0)):.2f} N of 2.00 N at t = 1 s" in alt
    assert "PR robot" in alt

