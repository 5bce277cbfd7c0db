"""Family ex15 (image-based visual servoing): 50 verified variants, determinism, rejections, typical mistakes
recomputed from their messages' formulas, answers re-solved from the data alone, and wrong solutions that fail."""
import dataclasses
import json
import math
import os
import subprocess
import sys
from collections import Counter

import numpy as np
import pytest

from helpers.exercises import visual_servoing as F
from helpers.exercises.variant import Family, UnverifiedVariant, run
from helpers.grading.check import check
from practice_variants import generate_timed
from grading_truth import TRUTH_SEEDS, assert_one_grading_truth

SEEDS = range(50)
CAMERA_ANSWERS = {"features", "L_point", "rank", "v_c", "v_c_est"}
ARM_ANSWERS = {"features", "L_point", "rank", "qd", "v_c"}


@pytest.fixture(scope="module")
def variants():
    return generate_timed("ex15", SEEDS)


def L_here(x, y, Z):
    """The point's interaction matrix as printed in Chaumette-Hutchinson (2006), eq. (11)."""
    return np.array([[-1 / Z, 0, x / Z, x * y, -(1 + x * x), y], [0, -1 / Z, y / Z, 1 + y * y, -x * y, -x]])


def stack_here(s, Z):
    return np.vstack([L_here(s[2 * i], s[2 * i + 1], Z[i]) for i in range(len(Z))])


def normalized(pixels, d):
    i = d["intrinsics"]
    uv = np.array(pixels, dtype=float)
    return np.column_stack([(uv[:, 0] - i["u0"]) / i["f_x"], (uv[:, 1] - i["v0"]) / i["f_y"]]).reshape(-1)


def arm_here(d, q):
    """The camera pose of the statement's formulas: p(q), R(q) = [[c, s, 0], [s, -c, 0], [0, 0, -1]]."""
    l, h = np.array(d["arm"]["lengths"]), d["arm"]["height"]
    phi = np.cumsum(q)
    p = np.array([l @ np.cos(phi), l @ np.sin(phi), h])
    c, s = math.cos(phi[-1]), math.sin(phi[-1])
    return np.array([[c, s, 0], [s, -c, 0], [0, 0, -1.0]]), p


def arm_features(d, q):
    R, p = arm_here(d, q)
    P = (np.array(d["points_world"]) - p) @ R
    return (P[:, :2] / P[:, 2:]).reshape(-1), P[:, 2]


def test_fifty_seeds_give_fifty_verified_variants(variants):
    for seed, v in variants.items():
        assert (v.family, v.seed) == ("ex15", seed) and v.verified
        names = {a.name for a in v.answers}
        assert names == (ARM_ANSWERS if v.data["setup"] == "camera on a planar arm" else CAMERA_ANSWERS)
        assert len(v.checks) in (5, 6)
        json.loads(v.dumps())


def test_the_draws_cover_the_family(variants):
    datas = [v.data for v in variants.values()]
    assert len({json.dumps(d, sort_keys=True) for d in datas}) >= 40
    kinds = Counter((d["setup"], d["points"]) for d in datas)
    assert set(kinds) == {("free camera", 3), ("free camera", 4), ("camera on a planar arm", 1),
                          ("camera on a planar arm", 2)}, kinds
    assert {d["goal_depth_estimate"] for d in datas if d["setup"] == "free camera"} == {"L(s, Z_d)", "L(s_d, Z_d)"}
    assert {d["arm"]["joints"] for d in datas if "arm" in d} == {2, 3}
    ranks = {next(a.value for a in v.answers if a.name == "rank") for v in variants.values()}
    assert {2.0, 3.0, 4.0, 6.0} <= ranks


def test_answers_from_the_data_alone(variants):
    """Re-solve every number asked from the stored data with the textbook formulas and numpy, no library call."""
    for v in variants.values():
        d, ans = v.data, {a.name: np.array(a.value, dtype=float) for a in v.answers}
        k, lam = d["asked_point"] - 1, d["gain"]
        if d["setup"] == "free camera":
            s, s_d = normalized(d["current"]["pixels"], d), normalized(d["goal"]["pixels"], d)
            Z, Z_d = np.array(d["current"]["depths"]), np.array(d["goal"]["depths"])
            L = stack_here(s, Z)
            L_hat = stack_here(s, Z_d) if d["goal_depth_estimate"] == "L(s, Z_d)" else stack_here(s_d, Z_d)
            m = len(d["rank_of_points"])
            assert ans["rank"] == np.linalg.matrix_rank(L[:2 * m])
            assert np.allclose(ans["v_c"], -lam * np.linalg.pinv(L) @ (s - s_d), rtol=1e-9, atol=1e-12)
            assert np.allclose(ans["v_c_est"], -lam * np.linalg.pinv(L_hat) @ (s - s_d), rtol=1e-9, atol=1e-12)
        else:
            s, Z = arm_features(d, d["q"])
            s_d, _ = arm_features(d, d["q_d"])
            L = stack_here(s, Z)
            # cJ by central differences of the statement's pose formulas: the body twist of T^-1 dT
            q, h = np.array(d["q"]), 1e-6
            R, p = arm_here(d, q)
            cols = []
            for i in range(len(q)):
                (Rp, pp), (Rm, pm) = arm_here(d, q + h * np.eye(len(q))[i]), arm_here(d, q - h * np.eye(len(q))[i])
                W = R.T @ (Rp - Rm) / (2 * h)
                cols.append(np.concatenate([R.T @ (pp - pm) / (2 * h), [W[2, 1], W[0, 2], W[1, 0]]]))
            cJ = np.array(cols).T
            LJ = L @ cJ
            qd = -lam * np.linalg.pinv(LJ) @ (s - s_d)
            assert ans["rank"] == np.linalg.matrix_rank(LJ)
            assert np.allclose(ans["qd"], qd, rtol=1e-6, atol=1e-9)
            assert np.allclose(ans["v_c"], cJ @ qd, rtol=1e-6, atol=1e-9)
        assert np.allclose(ans["features"], s[2 * k:2 * k + 2], rtol=1e-10, atol=1e-11)
        assert np.allclose(ans["L_point"], L[2 * k:2 * k + 2].reshape(-1), rtol=1e-10, atol=1e-11)


def test_every_mistake_recomputed_from_its_message_formula(variants):
    for v in variants.values():
        d = v.data
        k, lam = d["asked_point"] - 1, d["gain"]
        found = {(a.name, m.name): np.array(m.value if isinstance(m.value, tuple) else [m.value])
                 for a in v.answers for m in a.mistakes}
        assert sum(len(a.mistakes) for a in v.answers) >= 3
        i = d["intrinsics"]
        if d["setup"] == "free camera":
            s, s_d = normalized(d["current"]["pixels"], d), normalized(d["goal"]["pixels"], d)
            Z, Z_d = np.array(d["current"]["depths"]), np.array(d["goal"]["depths"])
            e = s - s_d
            est = "current_goal_Z" if d["goal_depth_estimate"] == "L(s, Z_d)" else "desired"
        else:
            s, Z = arm_features(d, d["q"])
            s_d, _ = arm_features(d, d["q_d"])
            Z_d, e = Z, s - s_d
        uv = np.column_stack([i["u0"] + i["f_x"] * s[0::2], i["v0"] + i["f_y"] * s[1::2]]).reshape(-1)
        uv_d = np.column_stack([i["u0"] + i["f_x"] * s_d[0::2], i["v0"] + i["f_y"] * s_d[1::2]]).reshape(-1)

        def stack(feats, depths, point=L_here):
            return np.vstack([point(feats[2 * j], feats[2 * j + 1], depths[j]) for j in range(len(depths))])

        def flip_v(x, y, z):
            return np.array([[1 / z, 0, -x / z, x * y, -(1 + x * x), y], [0, 1 / z, -y / z, 1 + y * y, -x * y, -x]])

        def flip_y(x, y, z):
            return np.array([[-1 / z, 0, x / z, x * y, -(1 + x * x), y], [0, 1 / z, -y / z, -(1 + y * y), x * y, x]])

        ones = np.ones(len(Z))
        rows = slice(2 * k, 2 * k + 2)
        expected_L = {"translation_sign": stack(s, Z, flip_v)[rows], "row_sign": stack(s, Z, flip_y)[rows],
                      "unit_depths": stack(s, ones)[rows], "pixels": stack(uv, Z)[rows]}
        for name, value in expected_L.items():
            if ("L_point", name) in found:
                assert np.allclose(found["L_point", name], value.reshape(-1), atol=1e-11), (v.seed, name)
        if d["setup"] == "free camera":
            u, vv = d["current"]["pixels"][k]
            feats = {"principal_point": [u / i["f_x"], vv / i["f_y"]],
                     "focal_swapped": [(u - i["u0"]) / i["f_y"], (vv - i["v0"]) / i["f_x"]],
                     "metric": s[rows] * Z[k]}
            for name, value in feats.items():
                if ("features", name) in found:
                    assert np.allclose(found["features", name], value, atol=1e-11)
            for answer, variant_name in (("v_c", "current"), ("v_c_est", est)):
                def hat(point=L_here, z=Z, z_d=Z_d, feats=s, feats_d=s_d):
                    return {"current": stack(feats, z, point), "desired": stack(feats_d, z_d, point),
                            "current_goal_Z": stack(feats, z_d, point)}[variant_name]
                L_hat = hat()
                expected = {"translation_sign": -lam * np.linalg.pinv(hat(flip_v)) @ e,
                            "row_sign": -lam * np.linalg.pinv(hat(flip_y)) @ e,
                            "unit_depths": -lam * np.linalg.pinv(hat(z=ones, z_d=ones)) @ e,
                            "transpose": -lam * L_hat.T @ e, "law_sign": lam * np.linalg.pinv(L_hat) @ e,
                            "pixels": -lam * np.linalg.pinv(hat(feats=uv, feats_d=uv_d)) @ (uv - uv_d)}
                if answer == "v_c_est":
                    other = stack(s_d, Z_d) if variant_name == "current_goal_Z" else stack(s, Z_d)
                    expected["true_depths"] = -lam * np.linalg.pinv(stack(s, Z)) @ e
                    expected["other_estimate"] = -lam * np.linalg.pinv(other) @ e
                for name, value in expected.items():
                    if (answer, name) in found:
                        assert np.allclose(found[answer, name], value, rtol=1e-8, atol=1e-11), (v.seed, answer, name)
            m = len(d["rank_of_points"])
            for name, value in (("rows", 2 * m), ("full", 6)):
                if ("rank", name) in found:
                    assert found["rank", name][0] == value
        else:
            q = np.array(d["q"])
            R, _ = arm_here(d, q)
            arm = F.cam.CameraArm(d["arm"]["lengths"], d["arm"]["height"])
            cJ, wJ = arm.camera_jacobian(q), arm.world_jacobian(q)
            assert np.allclose(cJ, np.vstack([R.T @ wJ[:3], R.T @ wJ[3:]]))
            L = stack(s, Z)
            qd = -lam * np.linalg.pinv(L @ cJ) @ e
            expected = {"world_jacobian": -lam * np.linalg.pinv(L @ wJ) @ e,
                        "translation_sign": -lam * np.linalg.pinv(stack(s, Z, flip_v) @ cJ) @ e,
                        "unit_depths": -lam * np.linalg.pinv(stack(s, ones) @ cJ) @ e,
                        "law_sign": lam * np.linalg.pinv(L @ cJ) @ e,
                        "pixels": -lam * np.linalg.pinv(stack(uv, Z) @ cJ) @ (uv - uv_d)}
            for name, value in expected.items():
                if ("qd", name) in found:
                    assert np.allclose(found["qd", name], value, rtol=1e-8, atol=1e-11), (v.seed, name)
            for name, value in (("world_frame", wJ @ qd), ("world_jacobian", cJ @ expected["world_jacobian"])):
                if ("v_c", name) in found:
                    assert np.allclose(found["v_c", name], value, rtol=1e-8, atol=1e-11)
            N, n = d["points"], d["arm"]["joints"]
            for name, value in (("rows", 2 * N), ("columns", n), ("L_alone", np.linalg.matrix_rank(L))):
                if ("rank", name) in found:
                    assert found["rank", name][0] == value
    names = Counter(m.name for v in variants.values() for a in v.answers for m in a.mistakes)
    for expected in ("translation_sign", "unit_depths", "law_sign", "pixels", "transpose", "world_jacobian",
                     "true_depths", "principal_point"):
        assert names[expected] >= 10, (expected, names)


def test_right_answers_pass_and_mistakes_are_named(variants):
    for v in variants.values():
        for a in v.answers:
            assert check(a, ", ".join(f"{x:.8g}" for x in np.ravel(a.value))).correct
            for m in a.mistakes:
                typed = ", ".join(f"{x:.10e}" for x in np.ravel(m.value))
                assert not check(a, typed).correct, (v.seed, a.name, m.name)


def test_a_wrong_answer_fails_its_check(variants):
    v = next(v for v in variants.values() if v.data["setup"] == "free camera")
    a = next(a for a in v.answers if a.name == "v_c")
    wrong = np.array(a.value) * 1.01
    assert not check(a, ", ".join(f"{x:.6f}" for x in wrong)).correct


def test_same_seed_gives_identical_bytes_in_this_and_another_process(variants):
    first = variants[4].dumps()
    code = "from helpers.exercises import generate; import sys; sys.stdout.write(generate('ex15', 4).dumps())"
    env = dict(os.environ, PYTHONHASHSEED="777")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True).stdout
    assert out == first


def test_rejected_draws_are_counted_and_explained(variants):
    """Over the 50 seeds' draw sequences every rejection has one of the documented reasons (the counts are
    printed; when this was written: points outside the image, ill-conditioned L and runs indistinguishable from the
    exponential were the most frequent)."""
    kinds = {"outside": "outside the image", "ill-conditioned": "ill-conditioned", "reachable": "not reachable",
             "same velocity": "same camera velocity", "run fails": "run fails", "stalls": "stalls",
             "leaves": "leaves the image", "exponential": "indistinguishable from the exponential"}
    counts = Counter()
    for seed in SEEDS:
        rng = np.random.default_rng(seed)
        while (reason := F.reject(F.draw(rng))) is not None:
            kind = [k for k, text in kinds.items() if text in reason]
            assert len(kind) == 1, reason
            counts[kind[0]] += 1
    print("\nex15 rejections over 50 seeds:", dict(counts))
    assert 0 < sum(counts.values()) < 100


def accepted_draw(seed: int, kind):
    rng = np.random.default_rng(seed)
    for _ in range(400):
        params = F.draw(rng)
        if isinstance(params, kind) and F.reject(params) is None:
            return params
    raise AssertionError(f"no accepted draw for seed {seed}")


def test_degenerate_draws_are_rejected_with_a_reason():
    base = accepted_draw(0, F.CameraParams)
    outside = dataclasses.replace(base, pixels=((1.0, 1.0),) + base.pixels[1:])
    assert "outside the image" in F.reject(outside)
    u0, v0 = base.intrinsics[2:]
    line = tuple((u0 + 40.0 * i, v0 + 30.0 * i) for i in range(-1, base.N - 1))
    collinear = dataclasses.replace(base, pixels=line, depths=tuple(1.0 + 0.1 * i for i in range(base.N)))
    assert "ill-conditioned" in F.reject(collinear)
    with pytest.raises(ValueError, match="params"):
        run(Family.of(F), 0, params=outside)
    arm = accepted_draw(1, F.ArmParams)
    stretched = dataclasses.replace(arm, q=(arm.q[0], 0.0) + arm.q[2:], q_d=(arm.q_d[0], 0.0) + arm.q_d[2:])
    reason = F.reject(stretched)
    assert reason is not None


def test_a_wrong_solution_fails_its_checks():
    params = accepted_draw(2, F.CameraParams)
    sol = F.solve(params)
    flipped = F.vs.mistake_translation_sign(sol.step.s, sol.step.Z, sol.step.s_d, sol.step.Z_d, params.lam)
    wrong = dataclasses.replace(sol, step=flipped, L_point=flipped.L_hat[2 * params.point:2 * params.point + 2])
    failed = {c.name for c in F.verify(params, wrong) if not c.passed}
    assert {"L vs finite differences", "v_c vs least squares on L_fd"} <= failed
    assert any(name.startswith(("exponential decrease", "|e| non-increasing")) for name in failed)
    bad = dataclasses.replace(Family.of(F), solve=lambda p: wrong)
    with pytest.raises(UnverifiedVariant):
        run(bad, 0, params=params)
    arm = accepted_draw(1, F.ArmParams)
    sol = F.solve(arm)
    world = F.vs.mistake_world_jacobian(arm.arm, arm.q, arm.q_d, np.array(arm.points), arm.lam)
    failed = {c.name for c in F.verify(arm, dataclasses.replace(sol, step=world)) if not c.passed}
    assert "q̇ vs least squares on ∂s/∂q" in failed


def test_statement_gives_the_data_and_not_the_results(variants):
    for v in list(variants.values())[:12]:
        text = v.statement
        assert "4 significant digits" in text and "Moore-Penrose" in text
        assert "expressed in the camera frame" in text and "\\boldsymbol s - \\boldsymbol s_d" in text
        assert f"\\lambda = {v.data['gain']:g}" in text
        if v.data["setup"] == "free camera":
            for u, vv in v.data["goal"]["pixels"]:
                assert f"({u:.2f}, {vv:.2f})" in text
            estimate = {"L(s, Z_d)": "\\boldsymbol L(\\boldsymbol s, \\boldsymbol Z_d)",
                        "L(s_d, Z_d)": "\\boldsymbol L(\\boldsymbol s_d, \\boldsymbol Z_d)"}[v.data["goal_depth_estimate"]]
            assert f"when the depths are taken at the goal: $\\hat{{\\boldsymbol L}} = {estimate}$" in text
        else:
            for X, Y, _ in v.data["points_world"]:
                assert f"{X:.3f}" in text and f"{Y:.3f}" in text
        v_c = next(a.value for a in v.answers if a.name == "v_c")
        assert f"{v_c[0]:.4f}" not in text


def test_figure_draws_the_image(variants):
    from matplotlib.figure import Figure

    for v in (variants[0], next(v for v in variants.values() if v.data["setup"] != variants[0].data["setup"])):
        fig = Figure()
        v.draw_figure(fig)
        assert fig.axes and v.draw_figure.alt == v.data["figure_alt"] and "image" in v.data["figure_alt"]


def test_page_grade_and_moodle_accept_the_same_answers(variants):
    """Issue 29 on the first 20 seeds: one grading truth for every typed number (tests/grading_truth.py)."""
    assert_one_grading_truth([variants[seed] for seed in list(SEEDS)[:TRUTH_SEEDS]])
