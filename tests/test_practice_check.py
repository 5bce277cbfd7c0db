"""The Python checker of typed answers (helpers.grading.check): verdicts, messages, hostile input.

Expected values come from ``math`` directly, not from the checker's own evaluation.
"""
from __future__ import annotations

import math
import time

import numpy as np
import pytest
import sympy as sp

from helpers.grading.check import MAX_DEPTH, MAX_LENGTH, check, fmt, parse, ReadError
from helpers.grading.answer import expression_answer, number_answer, vector_answer

q2, q3 = sp.symbols("q2 q3")
m3, d_c3, I_c3z = sp.symbols("m3 d_c3 I_c3z", positive=True)


@pytest.fixture(scope="module")
def inertia():
    """M33 of the exam's 3R: I_c3z + m3 d_c3^2, plus a c3 term so that the shorthand matters."""
    expr = I_c3z + m3 * d_c3 ** 2 + 2 * m3 * d_c3 * sp.cos(q3)
    return expression_answer("M33", "M_{33}", expr, np.random.default_rng(5), variables=[I_c3z, d_c3, m3, q3])


@pytest.fixture(scope="module")
def sine_sum():
    return expression_answer("y", "y", sp.sin(q2) + 2 * sp.sin(q2 + q3), np.random.default_rng(6))


@pytest.mark.parametrize("typed", [
    "I_c3z + m3*d_c3^2 + 2*m3*d_c3*cos(q3)",
    "I_c3z + m3*d_c3**2 + 2*m3*d_c3*c3",
    "m3*(d_c3^2 + 2*d_c3*c3) + I_c3z",
    "  I_c3z+m3*d_c3*d_c3+2*c3*d_c3*m3 ",
    "I_c3z + m3*d_c3^2 + 2*m3*d_c3*sin(q3 + pi/2)",
])
def test_equivalent_forms_are_correct(inertia, typed):
    assert check(inertia, typed).message == "correct"


def test_shorthand_of_a_sum(sine_sum):
    assert check(sine_sum, "s2 + 2*s23").correct
    assert check(sine_sum, "sin(q2) + 2*sin(q3 + q2)").correct
    assert not check(sine_sum, "s2 + 2*s3").correct


@pytest.mark.parametrize("typed", [
    "I_c3z + m3*d_c3^2 + 3*m3*d_c3*c3",      # a coefficient changed
    "I_c3z + m3*d_c3^2",                      # a term dropped
    "I_c3z + m3*d_c3 + 2*m3*d_c3*c3",         # a power dropped
])
def test_wrong_forms_name_the_point_and_both_values(inertia, typed):
    fb = check(inertia, typed)
    assert fb.verdict == "not correct"
    p = inertia.points[0]
    expected = p["I_c3z"] + p["m3"] * p["d_c3"] ** 2 + 2 * p["m3"] * p["d_c3"] * math.cos(p["q3"])
    assert f"the correct value is {fmt(expected)}" in fb.message
    assert f"q3 = {fmt(p['q3'])}" in fb.message and fb.message.startswith("not correct: at I_c3z = ")


def test_wrong_value_is_the_typed_expression_at_that_point(inertia):
    p = inertia.points[0]
    got = p["I_c3z"] + p["m3"] * p["d_c3"] ** 2
    assert f"your answer is {fmt(got)} and" in check(inertia, "I_c3z + m3*d_c3^2").message


def test_unknown_symbol_lists_the_allowed_ones(inertia):
    fb = check(inertia, "I_c3z + m2*d_c3^2")
    assert fb.verdict == "unknown symbol"
    assert fb.message.startswith("unknown symbol m2: the answer may use I_c3z, d_c3, m3, q3, the shorthands c3, s3, pi")


@pytest.mark.parametrize("typed, reason, position", [
    ("m3 +", "the formula ends too early", 5),
    ("2 3", "this is not a formula here", 3),
    ("m3*(d_c3", "a bracket is not closed", 4),
    ("(m3 + (d_c3)", "a bracket is not closed", 1),
    ("m3)", "')' closes no bracket", 3),
    ("m3 # 2", "'#' is not part of a formula", 4),
    ("sin q3", "sin needs its argument in brackets", 5),
    ("1,", None, None),
])
def test_cannot_read_names_the_position(inertia, typed, reason, position):
    fb = check(inertia, typed)
    assert fb.verdict == "cannot read"
    assert fb.message.startswith("cannot read this: ")
    if reason:
        assert fb.message == f"cannot read this: {reason} at character {position}"


def test_number_and_vector_tolerance():
    a = number_answer("x", "x", 2.0, rtol=1e-3, atol=1e-4)
    assert check(a, "2.001").correct and check(a, "4/2").correct and check(a, "sqrt(4)").correct
    assert not check(a, "2.0019").correct                   # 5 digits: right to its own last digit only
    assert check(a, "2.0031").message == "not correct: outside the tolerance of the answer"
    v = vector_answer("p", "p", [1.0, -0.5, math.pi])
    assert check(v, "1, -0.5, pi").correct and check(v, "[1, -1/2, 3.14159]").correct
    assert check(v, "(1, -0.5, 3.1416)").correct
    assert check(v, "1, -0.5").message == "not correct: the answer has 3 entries, you gave 2"
    assert check(v, "1, 0.5, pi").message == "not correct: entry 2 is wrong; the others are right"
    assert check(v, "1, , pi").message == "cannot read this: entry 2 is empty at character 3"
    assert check(v, "1, q2, pi").verdict == "unknown symbol"


HOSTILE = [
    'constructor.constructor("alert(1)")()',
    'import("x")',
    "__import__('os').system('ls')",
    "__proto__",
    "().__class__.__bases__[0].__subclasses__()",
    "lambda: 1",
    "[x for x in ()]",
    "q3.real",
    "globals()",
    "exec('1')",
    "eval",
    "open",
    "9^9^9^9^9^9",
    "10**10**10**10",
    "(" * 200 + "1" + ")" * 200,
    "-" * 10_000 + "1",
    "1+" * 5_000 + "1",
    "x" * 100_000,
    "sin(" * 25 + "q3" + ")" * 25,
    "\x00",
    "1\n+2",
    "ｍ3",
    "1e999999",
    "9" * 300,
]


@pytest.mark.parametrize("typed", HOSTILE, ids=range(len(HOSTILE)))
def test_hostile_input_gives_a_clean_verdict_fast(inertia, typed):
    start = time.perf_counter()
    fb = check(inertia, typed)
    assert time.perf_counter() - start < 0.5
    assert fb.verdict in ("cannot read", "unknown symbol", "not correct")
    assert not fb.correct


def test_limits_are_reported():
    with pytest.raises(ReadError, match=f"longer than {MAX_LENGTH}"):
        parse("1" * (MAX_LENGTH + 1))
    with pytest.raises(ReadError, match=f"more than {MAX_DEPTH} nested"):
        parse("(" * (MAX_DEPTH + 1) + "1" + ")" * (MAX_DEPTH + 1))


def test_parse_maps_to_sympy():
    f = parse("m3*d_c3^2 + c23", ["m3", "d_c3", "q2", "q3"])
    expected = sp.Symbol("m3") * sp.Symbol("d_c3") ** 2 + sp.cos(q2 + q3)
    assert sp.simplify(f.sympy().doit() - expected) == 0
    assert f.value({"m3": 2, "d_c3": 0.5, "q2": 0.1, "q3": 0.2}) == pytest.approx(0.5 + math.cos(0.3), abs=1e-15)


@pytest.mark.parametrize("x, text", [(0, "0"), (1, "1"), (0.5, "0.5"), (-2.771581496796, "-2.77158"),
                                     (1234567, "1.23457e6"), (1.23456789e-7, "1.23457e-7"),
                                     (0.000123456, "0.000123456"), (100, "100"), (0.1 + 0.2, "0.3")])
def test_fmt(x, text):
    assert fmt(x) == text


# ---------------------------------------------------------------------------------------------------
# Issue 18: input as people type it, tolerance that follows the digits, mistakes named
# ---------------------------------------------------------------------------------------------------
from helpers.grading.check import fmt_pair, resolve, spellings  # noqa: E402
from helpers.publish.pages import answer_field, answer_hint, page_answer_json  # noqa: E402
from helpers.grading.mistakes import with_mistakes  # noqa: E402

POINT = {"m3": 1.7, "d_c3": 0.35, "q2": 0.8, "q3": -0.6, "qd1": 1.3, "m2": 2.2}


@pytest.mark.parametrize("typed, expected", [
    # math.js's precedences, each value written out by hand with math
    ("2q2", 2 * 0.8),
    ("q2 qd1", 0.8 * 1.3),
    ("m3(d_c3 - q3)^2", 1.7 * (0.35 + 0.6) ** 2),           # a variable before ( is a product; ^ is the bracket's
    ("m3 (d_c3 - q3)^2 + (m2 + m3)q2^2", 1.7 * 0.95 ** 2 + 3.9 * 0.64),
    ("1/2q2", 0.5 * 0.8),                                  # rule 2: number / number name
    ("q3/2q2", -0.6 / (2 * 0.8)),                          # implicit product binds tighter than /
    ("2q2^2", 2 * 0.64),
    ("-q2^2", -0.64),
    ("2^-1 q2", 0.5 * 0.8),
    ("(q2)(q3)", 0.8 * -0.6),
    ("sin(q2)(q3)", math.sin(0.8) * -0.6),
    ("q2 2", 1.6),
    ("2 pi", 2 * math.pi),
    ("m_3 dc3", 1.7 * 0.35),                               # spellings
    ("dq1 + q1dot - qd1", 1.3),
    ("c_2 + s23", math.cos(0.8) + math.sin(0.2)),
])
def test_implicit_products_and_spellings_read_as_math_js(typed, expected):
    f = parse(typed, ["m2", "m3", "d_c3", "q2", "q3", "qd1"])
    assert f.value(POINT) == pytest.approx(expected, rel=1e-13)


@pytest.mark.parametrize("typed, reason", [
    ("2 3", "this is not a formula here at character 3"),      # math.js refuses a number after a number
    ("q2^2 3", "this is not a formula here at character 6"),   # ... and after an operator
    ("q2 mod 2", "'mod' is not part of a formula at character 4"),
    ("2e-q2", "a digit is missing after the exponent at character 2"),
    ("2.*q2", "'.' is only a decimal point at character 2"),
    ("0,5 q2", "use a decimal point (0.5, not 0,5) at character 2"),
    ("sin^2(q2)", "sin needs its argument in brackets at character 4"),
    ("m3()", "empty brackets"),
])
def test_refused_forms_say_why(typed, reason):
    a = expression_answer("x", "x", q2, np.random.default_rng(1), variables=[q2, m3])
    assert check(a, typed).message == f"cannot read this: {reason}"


def test_an_unknown_name_stays_unknown_called_or_not():
    a = expression_answer("x", "x", q2, np.random.default_rng(1), variables=[q2, m3])
    assert check(a, "foo(q2)").verdict == "unknown symbol"
    assert check(a, "x q2").message.startswith("unknown symbol x:")
    assert resolve("d_c3", ["d_c3", "dc3"]) == "d_c3" and resolve("d__c3", ["d_c3", "dc3"]) is None  # ambiguous


@pytest.fixture(scope="module")
def vec4():
    return vector_answer("qd", r"\dot q", [0.1659, 0.3372, -1.0973, 0.4254], "rad/s")


@pytest.mark.parametrize("typed", [
    "0.1659, 0.3372, -1.0973, 0.4254", "[0.1659 0.3372 -1.0973 0.4254]", "(0.1659 0.3372 -1.0973 0.4254)",
    "0.1659; 0.3372; -1.0973; 0.4254", "[0.1659; 0.3372; -1.0973; 0.4254]", "0.1659 0.3372 -1.0973 0.4254 rad/s",
    "(0.1659, 0.3372, -1.0973, 0.4254) rad/s", "0.1659, 0.3372, -1.0973, 0.4253", "0.166 0.3372 -1.097 0.4254",
])
def test_vector_forms(vec4, typed):
    assert check(vec4, typed).message == "correct"


@pytest.mark.parametrize("typed, message", [
    ("0,1659, 0,3372, -1,0973, 0,4254", "cannot read this: use a decimal point (0.5, not 0,5): the answer has 4 entries, you gave 8"),
    ("0.1659 0.3372 - 1.0973 0.4254", "not correct: the answer has 4 entries, you gave 3"),   # "a - b" is one entry
    ("0.1659 0.3372 1.0973 0.4254", "not correct: entry 3 is wrong; the others are right"),
    ("-0.1659 -0.3372 1.0973 -0.4254", "not correct: the sign is flipped"),
    ("0.17, 0.34, -1.1, 0.43", "not correct: give at least 4 significant digits (entries 1, 2, 3, 4)"),
    ("0.166 0.337 -1.10 0.425", "not correct: give at least 4 significant digits (entries 2, 3, 4)"),  # 0.166 is 0.1660
    ("0.1659 0.3372 -1.0973 0.4254 m/s", "not correct: this is in m/s; the answer is in rad/s"),
    ("0.1659 0.3372 -1.0973 0.4254 N", "not correct: this is in N; the answer is in rad/s"),
    ("0.1659 0.3372 -1.0950 0.4254", "not correct: entry 3 is wrong; the others are right"),
])
def test_vector_messages(vec4, typed, message):
    assert check(vec4, typed).message == message


def test_each_entry_counts_its_own_digits():
    """Issue 29: digits were counted against the largest entry, so -0.5 and even -0.3 beside 27.3 were
    right for tau = (-0.435369, 27.279608). Each entry is now judged on its own: within 1.1 units of its
    own 4th significant digit (1.1e-4 for -0.435369, 1.1e-2 for 27.279608)."""
    t = vector_answer("tau", "tau", [-0.435369, 27.279608], "N m")
    assert check(t, "-0.5, 27.3").message == ("not correct: entry 1 is wrong; give at least 4 significant digits "
                                              "(entry 2)")
    assert check(t, "-0.3, 27.2").message == "not correct: entries 1, 2 are wrong"
    assert check(t, "-0.4354, 27.28").correct and check(t, "-0.4353, 27.27").correct   # one unit off each
    assert check(t, "-0.4355, 27.28").message == "not correct: entry 1 is wrong; the other is right"  # 1.31 units
    assert check(t, "-0.435, 27.3").message == "not correct: give at least 4 significant digits (entries 1, 2)"
    e = vector_answer("e", "e", [-0.02431, 0.43374])
    assert check(e, "-0.02431 0.4337").correct
    assert check(e, "-0.024, 0.434").message == "not correct: give at least 4 significant digits (entries 1, 2)"
    assert check(e, "-0.02451, 0.4337").message == "not correct: entry 1 is wrong; the other is right"
    z = vector_answer("a", "a", [0.0, 27.28])           # a 0 entry: 0 at the size of the other, 1.1e-2
    assert check(z, "0.01, 27.28").correct and not check(z, "0.02, 27.28").correct


@pytest.mark.parametrize("typed, message", [
    ("-4.5 N", "correct"), ("-4.5N", "correct"), ("-4.50", "correct"), ("-4.5 * 1", "correct"),
    ("-4.499", "correct"), ("-4.501", "correct"),                    # one unit of the 4th digit
    ("-4.502", "not correct: outside the tolerance of the answer"),  # two units
    ("-4.49", "not correct: outside the tolerance of the answer"),   # ten units of the 4th digit
    ("-4.52", "not correct: outside the tolerance of the answer"),
    ("-4.6", "not correct: outside the tolerance of the answer"),   # 2 digits that do not round right
    ("-4,5", "cannot read this: use a decimal point (0.5, not 0,5) at character 3"),
    ("4.5", "not correct: the sign is flipped"),
    ("-4.5 m", "not correct: this is in m; the answer is in N"),
    ("-4.5 N m", "not correct: this is in N m; the answer is in N"),
    ("\u22124.5 N", "correct"), ("\u22129 \u00d7 0.5", "correct"), ("\u22129\u00b70.5", "correct"),  # − × ·
    ("\u22124,5", "cannot read this: use a decimal point (0.5, not 0,5) at character 3"),  # positions kept
])
def test_number_forms_and_units(typed, message):
    assert check(number_answer("f", "f", -4.5, "N"), typed).message == message


def test_four_digits_of_a_number_and_fewer():
    a = number_answer("x", "x", 0.43374)
    assert check(a, "0.4337").correct and check(a, "0.4338").correct and check(a, "0.43374").correct
    assert check(a, "0.43375").correct and not check(a, "0.43377").correct   # 5 digits: its own last digit
    assert check(a, "0.4336").message == "not correct: outside the tolerance of the answer"   # 1.4 units
    assert check(a, "0.434").message == "not correct: give at least 4 significant digits"
    assert check(a, "0.43").message == "not correct: give at least 4 significant digits"
    assert check(a, "0.4").message == "not correct: give at least 4 significant digits"
    assert check(number_answer("y", "y", 0.43501), "0.435").correct      # 0.435 is 0.4350: right to 4 digits
    assert check(number_answer("K", "K", 27279.6), "27280").correct      # an integer's trailing 0s: not digits
    assert check(number_answer("K", "K", 27279.6), "27300").message == "not correct: give at least 4 significant digits"
    assert check(a, "0.5").message == "not correct: outside the tolerance of the answer"


def test_exact_integers_and_counts():
    """An exact integer value typed as an integer is right; a non-integer value rounded to one asks for digits."""
    count = number_answer("n", "n", 7.0, rtol=0.0, atol=0.01)
    assert check(count, "7").correct and check(count, "7.0").correct
    assert check(count, "6").message == "not correct: outside the tolerance of the answer"
    assert check(number_answer("z", "z", 0.0), "0").correct
    assert check(number_answer("z", "z", 2.0), "2").correct
    small = number_answer("s", "s", 0.0004)
    assert check(small, "0").message == "not correct: give at least 4 significant digits"


def test_degrees_for_radians():
    a = number_answer("a", "a", math.pi / 6, "rad")
    assert check(a, "30").message == "not correct: this is in degrees; the answer is in rad"
    assert check(a, "30.0").mistake == "degrees"
    assert check(a, "30 deg").mistake == "degrees"
    assert check(a, "0.5236 rad").correct and check(a, "pi/6").correct
    v = vector_answer("q", "q", [math.pi / 6, -math.pi / 4], "rad")
    assert check(v, "30, -45").message == "not correct: this is in degrees; the answer is in rad"
    assert check(number_answer("l", "l", 0.5, "m"), "28.6479").mistake == ""  # not an angle


@pytest.fixture(scope="module")
def jac():
    J = np.array([[1.53, 1.38, 0.2], [-0.68, 0.5, 1.1]])
    return with_mistakes(vector_answer("J", "J", J, matrix=True), ("J_sign", "this is -J", -J))


@pytest.mark.parametrize("typed, message", [
    ("[[1.53, 1.38, 0.2], [-0.68, 0.5, 1.1]]", "correct"),
    ("[1.53, 1.38, 0.2], [-0.68, 0.5, 1.1]", "correct"),
    ("1.53 1.38 0.2; -0.68 0.5 1.1", "correct"),
    ("[1.53, 1.38, 0.2; -0.68, 0.5, 1.1]", "correct"),
    ("1.53, 1.38, 0.2, -0.68, 0.5, 1.1", "correct"),
    ("1.53, -0.68, 1.38, 0.5, 0.2, 1.1", "not correct: this is the matrix column by column: type it row by row"),
    ("[[1.53, -0.68], [1.38, 0.5], [0.2, 1.1]]", "not correct: this is the transpose of the matrix"),
    ("-1.53 -1.38 -0.2; 0.68 -0.5 -1.1", "not correct: this is -J"),          # stored before generic
    ("1.53 1.38 0.2 -0.68; 0.5 1.1", "cannot read this: the rows have different lengths"),
])
def test_matrix_forms(jac, typed, message):
    assert check(jac, typed).message == message


SQUARE = np.array([[1.53, 1.38, 0.2], [-0.68, 0.5, 1.1], [0.31, -2.4, 0.77]])


def typed_rows(matrix) -> str:
    return "; ".join(" ".join(repr(float(x)) for x in row) for row in np.atleast_2d(matrix))


@pytest.mark.parametrize("stored", ["matrix", "vector"])
@pytest.mark.parametrize("k", [2, 3])
def test_a_square_matrix_typed_transposed_is_named(stored, k):
    """A k×k matrix typed transposed (numpy's .T, row by row) is named, whether the answer stores its
    shape or is a plain vector of k² entries typed as k rows: not "entries 2, 3 are wrong"."""
    M = SQUARE[:k, :k]
    a = vector_answer("K", "K", M, matrix=True) if stored == "matrix" else vector_answer("K", "K", M.reshape(-1))
    assert check(a, typed_rows(M)).correct
    fb = check(a, typed_rows(M.T))
    assert (fb.verdict, fb.message, fb.mistake) == ("not correct", "not correct: this is the transpose of the matrix",
                                                    "transposed")
    flat = ", ".join(repr(float(x)) for x in M.T.reshape(-1))          # column by column, on one line
    expected = ("this is the matrix column by column: type it row by row" if stored == "matrix"
                else "entries " + ", ".join(str(i + 1) for i in range(k * k) if M.T.reshape(-1)[i] != M.reshape(-1)[i])
                + " are wrong")
    assert check(a, flat).message == "not correct: " + expected
    S = M + M.T                                                          # a symmetric one has no transpose to name
    sym = vector_answer("S", "S", S, matrix=True) if stored == "matrix" else vector_answer("S", "S", S.reshape(-1))
    assert check(sym, typed_rows(S.T)).correct


def test_stored_mistakes_of_each_kind():
    n = with_mistakes(number_answer("x", "x", 1.25), ("half", "this is half of it", 0.625))
    assert check(n, "0.625") == check(n, "0.6250")
    assert check(n, "0.625").message == "not correct: this is half of it" and check(n, "0.625").mistake == "half"
    assert check(n, "0.6251").mistake == "half"                    # within 1.1 units of its 4th digit
    assert check(n, "0.626").mistake == ""                         # 3 digits, one unit off: not the mistake
    e = expression_answer("T", "T", m3 * d_c3 ** 2 * q2, np.random.default_rng(3), variables=[m3, d_c3, q2])
    e = with_mistakes(e, ("no_sq", "the square of d_c3 is missing", m3 * d_c3 * q2))
    fb = check(e, "m3 d_c3 q2")
    assert (fb.verdict, fb.message, fb.mistake) == ("not correct", "not correct: the square of d_c3 is missing", "no_sq")
    assert check(e, "-m3 d_c3^2 q2").message == "not correct: the sign is flipped"


def test_decimals_inside_a_formula_set_its_tolerance():
    """The issue's r1(t): coefficients typed to four decimals are accepted, to two they are not."""
    t = sp.Symbol("t")
    a = expression_answer("r1", "r_1", -sp.Rational(45, 7) * (t - sp.Rational(7, 100))
                          + sp.Rational(2922, 10000) * (1 - sp.exp(-22 * (t - sp.Rational(7, 100)))),
                          np.random.default_rng(4), variables=[t])
    assert check(a, "-6.4286*(t-0.07) + 0.2922*(1-exp(-22*(t-0.07)))").correct
    assert check(a, "-6.43(t - 0.07) + 0.292(1 - exp(-22(t - 0.07)))").correct
    fb = check(a, "-6.4*(t-0.07) + 0.29*(1-exp(-22*(t-0.07)))")
    assert fb.verdict == "not correct"
    mine, right = fb.message.split(" your answer is ")[1].split(" and the correct value is ")
    assert mine != right


@pytest.mark.parametrize("x, v", [(-1.40852, -1.4085), (1.0000001, 1.0), (2.5, 2.5000000001), (-3e-7, -3.0000001e-7)])
def test_two_values_never_print_alike(x, v):
    a, b = fmt_pair(x, v)
    assert a != b and float(a) == pytest.approx(x, rel=1e-9) and float(b) == pytest.approx(v, rel=1e-9)


def test_the_page_holds_no_formula_and_hints_every_spelling():
    from helpers.exercises.variant import Variant
    expr = m3 * d_c3 ** 2 + sp.Symbol("qd1") * q2
    a = expression_answer("T", "T", expr, np.random.default_rng(7), variables=[m3, d_c3, q2, sp.Symbol("qd1")])
    assert "expression" not in page_answer_json(a)
    v = Variant("ex1", 1, "t", {}, "", "", (a,), ())
    html_text = answer_field(v, a)
    assert a.expression not in html_text and "d_c3^2" not in html_text
    hint = answer_hint(a)
    for name in a.variables:
        for other in spellings(name):
            assert other in hint
            typed = a.expression.replace(name, other) if name != "q2" else a.expression
            assert check(a, typed).correct, (name, other)
    assert {"dq1", "q1dot", "dc3", "m_3"} <= set(s for n in a.variables for s in spellings(n))


# ---------------------------------------------------------------------------------------------------
# The same rules in the page: the page's checker under Node (math.js's parser) against this one
# ---------------------------------------------------------------------------------------------------
import json  # noqa: E402
import random  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
from pathlib import Path  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
MATHJS = ROOT / "assets" / "node_modules" / "mathjs"
NODE = shutil.which("node")


def random_formulas(seed: int, n: int) -> list[str]:
    """Formulas as students might type them: implicit products, spellings, calls, powers, spaces."""
    names = ["q2", "q3", "qd1", "dq1", "q1dot", "m_3", "m3", "dc3", "d_c3", "m2", "c2", "s23", "pi", "x"]
    numbers = ["2", "0.5", "1.234", "3", "12.5", ".25", "2e-1", "1e999"]
    r = random.Random(seed)

    def gen(d):
        if d <= 0 or r.random() < 0.3:
            return r.choice(names + numbers)
        k = r.choice(["bin", "bin", "imp", "neg", "fn", "call", "paren", "pow"])
        if k == "bin":
            return gen(d - 1) + r.choice(["+", "-", "*", "/", " + ", " - ", " / ", "**"]) + gen(d - 1)
        if k == "imp":
            return gen(d - 1) + r.choice([" ", ""]) + r.choice(names + ["(" + gen(d - 1) + ")"])
        if k == "neg":
            return "-" + gen(d - 1)
        if k == "fn":
            return r.choice(["sin", "cos", "exp", "sqrt", "abs", "log"]) + "(" + gen(d - 1) + ")"
        if k == "call":
            return r.choice(["m3", "q2", "dc3", "m_2"]) + "(" + gen(d - 1) + ")" + r.choice(["", "^2", "^-1"])
        if k == "pow":
            return gen(d - 1) + "^" + r.choice(["2", "-1", "(1/2)", "q2"])
        return "(" + gen(d - 1) + ")"
    return [gen(4) for _ in range(n)]


def random_texts(seed: int, n: int) -> list[str]:
    """Fragments glued at random: mostly unreadable, to compare the reasons and positions."""
    atoms = ["q2", "qd1", "m_3", "dc3", "2", "0.5", "1.23", "-", "+", "*", "/", "^", "**", "(", ")", " ",
             ",", ";", "[", "]", "sin", "pi", "e", "1e-3", "3,5", "N", "rad/s", "deg", "c2", "x", ".", "mod"]
    r = random.Random(seed)
    return ["".join(r.choice(atoms) for _ in range(r.randint(1, 9))) for _ in range(n)]


@pytest.mark.skipif(NODE is None or not MATHJS.is_dir(), reason="node or assets/node_modules/mathjs missing (make vendor)")
def test_the_page_gives_the_same_feedback():
    """Every verdict, message and mistake name of the page's checker equals this one's, on formulas
    typed in every form (implicit products as math.js reads them) and on thousands of broken texts."""
    rng = np.random.default_rng(2)
    T = m3 * (d_c3 - q3) ** 2 + (sp.Symbol("m2") + m3) * q2 ** 2 + q2 * sp.Symbol("qd1")
    answers = [
        with_mistakes(expression_answer("T", "T", T, rng, variables=[sp.Symbol("m2"), m3, d_c3, q2, q3, sp.Symbol("qd1")]),
                      ("sq", "the square is missing", T - m3 * (d_c3 - q3) ** 2 + m3 * (d_c3 - q3))),
        vector_answer("v", "v", [0.1659, 0.3372, -1.0973, 0.4254], "rad/s"),
        vector_answer("J", "J", np.array([[1.5, 1.0, 0.2], [2.0, -0.5, 1.1]]), matrix=True),
        number_answer("F", "F", -4.5, "N"),
        number_answer("a", "a", math.pi / 6, "rad"),
        vector_answer("K", "K", SQUARE, matrix=True),
    ]
    cases = [(answers[0], t) for t in random_formulas(1, 1500)]
    cases += [(answers[i % len(answers)], t) for i, t in enumerate(random_texts(2, 2500))]
    cases += [(answers[0], "m3(d_c3 - q3)^2 + (m_2 + m3)q2^2 + q2 dq1"), (answers[3], "4.5 N"),
              (answers[0], "m3(d_c3 - q3) + (m2 + m3)q2^2 + q2 qd1"), (answers[0], "-(m3(dc3 - q3)^2 + (m2 + m3)q2^2 + q2 qd1)"),
              (answers[1], "[0.166 0.337 -1.10 0.425] rad/s"), (answers[2], "1.5 1 0.2; 2 -0.5 1.1"),
              (answers[2], "1.5, 2, 1, -0.5, 0.2, 1.1"), (answers[3], "-4.50 N"), (answers[4], "30"),
              (answers[3], "\u22124.50 N"), (answers[1], "[0.166 0.337 \u22121.10 0.425]"),
              (answers[0], "m3\u00b7(d_c3 \u2212 q3)^2 + (m2 + m3)\u00d7q2^2 + q2\u22c5qd1"), (answers[4], "\u03c0/6")]
    square = np.array(answers[1].value).reshape(2, 2)                 # the 4-vector typed as a 2×2, transposed
    cases += [(answers[1], typed_rows(square.T)), (answers[1], typed_rows(square)), (answers[1], "[[0.1659, -1.0973], [0.3372, 0.4254]]"),
              (answers[5], typed_rows(SQUARE.T)), (answers[5], typed_rows(SQUARE)), (answers[5], typed_rows(-SQUARE)),
              (answers[5], ", ".join(repr(float(x)) for x in SQUARE.T.reshape(-1))), (answers[5], typed_rows(SQUARE[:2].T))]
    request = [{"answer": page_answer_json(a), "text": t} for a, t in cases]
    out = subprocess.run([NODE, str(ROOT / "tests" / "practice_check_node.js"), str(ROOT / "assets" / "static" / "r2-practice.js"),
                          str(MATHJS)], input=json.dumps(request), capture_output=True, text=True, timeout=120, check=True)
    page = json.loads(out.stdout)
    python = [check(a, t) for a, t in cases]
    differ = [(t, f, p) for (a, t), f, p in zip(cases, python, page)
              if (f.verdict, f.message, f.mistake) != (p["verdict"], p["message"], p["mistake"])]
    assert not differ, "\n".join(f"{t!r}: Python {f.message!r}, page {p['message']!r}" for t, f, p in differ[:10])
    assert {f.mistake for f in python} >= {"sign", "transposed", "degrees", "decimal_comma", "unit", "sq"}
    assert [f.message for f in python[-8:]] == ["not correct: this is the transpose of the matrix", "correct",
                                                "not correct: this is the transpose of the matrix",
                                                "not correct: this is the transpose of the matrix", "correct",
                                                "not correct: the sign is flipped",
                                                "not correct: this is the matrix column by column: type it row by row",
                                                "not correct: the answer has 9 entries, you gave 6"]
    verdicts = {f.verdict for f in python}
    assert verdicts == {"correct", "not correct", "cannot read", "unknown symbol"}  # every path was exercised
