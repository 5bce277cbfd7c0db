"""Check a typed answer against an ``Answer``, in Python, with the feedback the practice pages give.

The same rules and texts run in the page (assets/static/r2-practice.js), so a notebook and a page
agree; tests/browser/test_practice.py compares the two on every field.

**Reading.** The student's text is never run as code. A small tokenizer and a precedence-climbing
parser read it the way math.js's parser (the page's reference, ``expression/parse.js``) does, and only
a whitelist comes out: numbers, allowed names, ``+ - * / ^`` (``**`` is ``^``), unary ``-``/``+``,
and calls of one-argument functions (``sin``, ``cos``, ``sqrt``, ``exp`` ...). The precedences, from
loosest to tightest, are math.js's:

    a + b, a - b   <   a * b, a / b   <   implicit product (2q2, q2 qd1, 2(a+b), (a)(b))
                   <   "rule 2" (1/2x is (1/2)·x: a number over a number followed by a name)
                   <   unary -a       <   a ^ b (right-assoc, b may be -c)   <   f(x), (..)

so ``a/2x`` is a/(2·x), ``2x^2`` is 2·x², ``-q2^2`` is −(q2²). A number right after a number or an
operator result (``2 3``, ``x^2 3``) is no product (math.js refuses it too). A name that is a variable
followed by ``(`` is a product with the bracket, and a power after that bracket is the bracket's:
``m3(d_c3 - q3)^2`` = m3·(d_c3 − q3)²; a name that is neither a function nor a variable is an
unknown symbol, called or not.

**Names.** An answer may use its ``variables``, typed as stored or in the spellings ``m_2`` for
``m2``, ``dc3`` for ``d_c3`` (underscores do not matter), and ``dq1``, ``q1dot`` for ``qd1`` (q̇₁);
the book's shorthands for the joint angles (``c2`` = cos q2, ``s23`` = sin(q2 + q3)); ``pi``.
A number or vector answer takes numbers, ``pi`` and the functions only.

**Vectors and matrices.** Entries in ``( )`` or ``[ ]`` or bare, separated by commas, semicolons or
spaces (with spaces, ``1 -2`` is two entries and ``1 - 2`` one, as in Matlab); a matrix row by row,
``[[a, b], [c, d]]`` or ``a b; c d``. A trailing unit that is the answer's (``-4.5 N``) is accepted.

**Tolerance.** A plain number (a decimal or an integer, with or without an exponent) is judged entry
by entry, each on its own digits: it is correct when it lies within 1.1 units of its ``DIGITS`` = 4th
significant digit from the true value, or within 1.1 units of its own last digit when more digits are
typed (a more precise answer must be right to its last digit). The 1.1 is SARP.moodle's margin: a
decimal exactly one unit off (2.501 for 2.5) is accepted, and no decision hangs on a floating-point
rounding. Trailing zeros of an integer are not significant (``27300`` has 3 digits, ``2.500`` 4). So
``0.435`` for 0.43501 is right (it is 0.4350), while for τ = (−0.435369, 27.279608) ``-0.4354, 27.28``
is right and ``-0.435, 27.3`` gets "give at least 4 significant digits (entries 1, 2)": no entry
borrows the digits of a larger one. An entry that is exactly 0 is correct within the answer's
``atol``, its zero tolerance, set by the family from the scale of the quantities it is computed from
(``answer.zero_tolerance``). This is the tolerance the Moodle bank writes for each value
(``helpers.publish.moodle``), so a number given to 4 digits gets the same verdict there. A formula
typed for a number (``pi/6``) is judged by the stored ``rtol``/``atol``, and a decimal with >= 3
significant digits inside a formula may be off by one unit of its last digit: the slack at a point
is the sum over those decimals of how much one unit changes the value. A plain number with fewer
than 4 digits that rounds right gets "give at least 4 significant digits".

**Mistakes.** An answer that is not correct is compared, under the same tolerance, with the answer's
stored ``mistakes`` and then with the generic ones (sign flipped, a matrix transposed or typed column
by column, degrees for radians, one wrong entry of a vector), and the first that matches names it. A
vector answer stored without a shape but typed as a square matrix (k rows of k entries) is read as
that k×k matrix row by row, so its transpose is named as well (``matrix_shape``).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace
from decimal import ROUND_HALF_UP, Decimal
from typing import Mapping, Sequence

import sympy as sp

from helpers.grading.answer import DIGITS, Answer, tolerance

#: Longest answer read, in characters, and deepest nesting of brackets and operators.
MAX_LENGTH = 2000
MAX_DEPTH = 30
#: Significant digits a decimal inside a formula needs to widen its slack (a plain number needs DIGITS).
MIN_DIGITS = 3

FUNCTIONS = {"sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "asin": sp.asin, "acos": sp.acos,
             "atan": sp.atan, "sqrt": sp.sqrt, "exp": sp.exp, "log": sp.log, "abs": sp.Abs}
CONSTANTS = {"pi": sp.pi}
SHORTHAND = re.compile(r"^([cs])([1-9]+)$")
#: math.js reads these words as operators (``a mod b``, ``x to cm``, ``not a``): refused as such.
MATHJS_WORDS = ("mod", "to", "in", "and", "or", "xor", "not")
#: The characters a formula may hold (anything else is named with its position before parsing).
ALLOWED_CHARS = re.compile(r"[A-Za-z0-9_ .+\-*/^(),]")
#: The tokens of a formula (math.js's: a number, a name, an operator), "**" read as "^".
TOKEN = re.compile(r"(?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)"
                   r"|(?P<op>\*\*|[-+*/^(),])|(?P<space>\s+)")
NUMBER = re.compile(r"^[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?$")

VERDICTS = ("correct", "not correct", "cannot read", "unknown symbol")
#: Units a student may type after a value; the answer's own is accepted, another is named.
UNITS = ("N m s", "N m/rad", "N m", "N s", "kg m^2", "kg m", "kg", "rad/s^2", "rad/s", "rad", "m/s^2",
         "m/s", "m", "N", "J", "W", "1/rad", "s", "deg")


@dataclass(frozen=True)
class Feedback:
    verdict: str                   # one of VERDICTS
    message: str                   # the text shown to the student
    mistake: str = ""              # the name of the mistake it matched ("sign", "digits", a stored one ...)

    @property
    def correct(self) -> bool:
        return self.verdict == "correct"


class ReadError(ValueError):
    """The text is not a formula this checker reads; ``feedback`` says why and where."""

    def __init__(self, feedback: Feedback):
        super().__init__(feedback.message)
        self.feedback = feedback


def _to_fixed(x: float, decimals: int) -> str:
    """JavaScript's ``x.toFixed(decimals)``: the exact binary value rounded half away from zero."""
    return str(Decimal(x).quantize(Decimal(1).scaleb(-decimals), rounding=ROUND_HALF_UP))


def fmt(x: float, digits: int = 6) -> str:
    """A value as the feedback shows it: ``digits`` significant digits, no trailing zeros (as the JS)."""
    if x == 0:
        return "0"
    if not math.isfinite(x):
        return "undefined"
    exponent = math.floor(math.log10(abs(x)))
    if -4 <= exponent < 6:
        text = _to_fixed(x, max(0, digits - 1 - exponent))
        if "." in text:
            text = text.rstrip("0").rstrip(".")
        return "0" if text in ("-0", "") else text
    mantissa = _to_fixed(x / 10.0 ** exponent, digits - 1).rstrip("0").rstrip(".")
    return f"{mantissa}e{exponent}"


def fmt_pair(x: float, v: float) -> tuple[str, str]:
    """``x`` and ``v`` printed with the fewest digits (6 or more) that tell them apart."""
    for digits in range(6, 18):
        a, b = fmt(x, digits), fmt(v, digits)
        if a != b:
            return a, b
    return fmt(x, 17), fmt(v, 17)


def cannot_read(reason: str, position: int | None = None, mistake: str = "") -> ReadError:
    where = f" at character {position}" if position is not None else ""
    return ReadError(Feedback("cannot read", f"cannot read this: {reason}{where}", mistake))


# ---------------------------------------------------------------------------------------------------
# Symbols
# ---------------------------------------------------------------------------------------------------
def shorthand_joints(name: str, variables: Sequence[str]) -> tuple[str, list[str]] | None:
    """``c23`` -> ("c", ["q2", "q3"]) when every q_i is a variable and the name is not."""
    m = SHORTHAND.match(name)
    if not m or name in variables:
        return None
    joints = [f"q{d}" for d in m.group(2)]
    if not all(q in variables for q in joints) or len(set(joints)) != len(joints):
        return None
    return m.group(1), joints


def shorthand_value(name: str, variables: Sequence[str]) -> sp.Expr | None:
    """``c23`` -> cos(q2 + q3), ``s1`` -> sin(q1), when every q_i is a variable and the name is not."""
    found = shorthand_joints(name, variables)
    if found is None:
        return None
    angle = sp.Add(*(sp.Symbol(q) for q in found[1]))
    return sp.cos(angle) if found[0] == "c" else sp.sin(angle)


def shorthand_examples(variables: Sequence[str]) -> list[str]:
    joints = sorted(v[1:] for v in variables if re.fullmatch(r"q[1-9]", v))
    names = [f"c{j}" for j in joints] + [f"s{j}" for j in joints]
    names += [f"{k}{a}{b}" for k in "cs" for i, a in enumerate(joints) for b in joints[i + 1:]]
    return [n for n in names if n not in variables]


def spelling_key(name: str) -> str:
    """The key under which spellings of one name agree: no underscores, ``dq1``/``q1dot`` -> ``qd1``."""
    key = name.replace("_", "")
    m = re.fullmatch(r"dq(\d+)", key) or re.fullmatch(r"q(\d+)dot", key)
    return f"qd{m.group(1)}" if m else key


def resolve(name: str, variables: Sequence[str]) -> str | None:
    """The variable, ``pi`` or shorthand that ``name`` spells, else None."""
    if name in variables or name == "pi" or shorthand_joints(name, variables):
        return name
    key = spelling_key(name)
    same = [v for v in variables if spelling_key(v) == key]
    if len(same) == 1:
        return same[0]
    if not same and shorthand_joints(key, variables):
        return key
    return None


def spellings(variable: str) -> list[str]:
    """Other accepted spellings of a variable, for the field's hint."""
    out = []
    if "_" in variable:
        out.append(variable.replace("_", ""))
    m = re.fullmatch(r"([A-Za-z]+)(\d+)", variable)
    if m and not variable.startswith("qd"):
        out.append(f"{m.group(1)}_{m.group(2)}")
    m = re.fullmatch(r"qd(\d+)", variable)
    if m:
        out += [f"dq{m.group(1)}", f"q{m.group(1)}dot"]
    return out


def allowed_text(variables: Sequence[str]) -> str:
    """The list of what an answer may use, for the "unknown symbol" message (same text as the page)."""
    parts = []
    if variables:
        parts.append(", ".join(variables))
    short = shorthand_examples(variables)
    if short:
        parts.append("the shorthands " + ", ".join(short))
    parts.append("pi")
    parts.append("the functions " + ", ".join(FUNCTIONS))
    if not variables:
        parts.insert(0, "numbers")
    return ", ".join(parts[:-1]) + " and " + parts[-1]


def unknown_symbol(name: str, variables: Sequence[str]) -> ReadError:
    return ReadError(Feedback("unknown symbol",
                              f"unknown symbol {name}: the answer may use {allowed_text(variables)}"))


# ---------------------------------------------------------------------------------------------------
# Reading a formula: precheck, tokens, parser (math.js's precedences), tree
# ---------------------------------------------------------------------------------------------------
def precheck(text: str, offset: int = 0) -> None:
    """The checks of the raw text, before any parser sees it (same rules and positions as the page)."""
    if len(text) > MAX_LENGTH:
        raise cannot_read(f"the answer is longer than {MAX_LENGTH} characters")
    opened: list[int] = []   # positions of the brackets still open
    for i, ch in enumerate(text):
        pos = offset + i + 1
        if not ALLOWED_CHARS.fullmatch(ch):
            raise cannot_read(f"'{ch}' is not part of a formula", pos)
        if ch == "." and (not ((i > 0 and text[i - 1].isdigit()) or (i + 1 < len(text) and text[i + 1].isdigit()))
                          or text[i + 1:i + 2] in ("*", "/", "^")):
            raise cannot_read("'.' is only a decimal point", pos)
        if ch == "(":
            opened.append(pos)
            if len(opened) > MAX_DEPTH:
                raise cannot_read(f"more than {MAX_DEPTH} nested brackets", pos)
        elif ch == ")":
            if not opened:
                raise cannot_read("')' closes no bracket", pos)
            opened.pop()
    if opened:
        raise cannot_read("a bracket is not closed", opened[0])
    if re.search(r"\d,\d", text):
        m = re.search(r"\d,\d", text)
        raise cannot_read("use a decimal point (0.5, not 0,5)", offset + m.start() + 2, "decimal_comma")
    previous, covered = None, 0
    for m in TOKEN.finditer(text):
        if m.start() != covered:            # a '.' that belongs to no number (q2.5 is q2 and .5, q2. is not)
            raise cannot_read("'.' is only a decimal point", offset + covered + 1)
        covered = m.end()
        kind = m.lastgroup
        if kind == "space":
            continue
        if kind == "number" and "e" in m.group().lower() and text[m.end():m.end() + 1] == ".":
            raise cannot_read("'.' is only a decimal point", offset + m.end() + 1)
        if kind == "name" and m.group() in MATHJS_WORDS:
            raise cannot_read(f"'{m.group()}' is not part of a formula", offset + m.start() + 1)
        if kind == "number" and re.match(r"[eE][+-]", text[m.end():m.end() + 2]):
            raise cannot_read("a digit is missing after the exponent", offset + m.end() + 1)
        if previous is not None and previous[0] == "name" and previous[1] in FUNCTIONS and m.group() != "(":
            raise cannot_read(f"{previous[1]} needs its argument in brackets", offset + m.start() + 1)
        previous = (kind, m.group())
    if covered != len(text):
        raise cannot_read("'.' is only a decimal point", offset + covered + 1)


def tokens(text: str) -> list[tuple[str, str, int]]:
    """(kind, text, 0-based start) of each token, ``**`` as ``^``, and an end token."""
    out = []
    for m in TOKEN.finditer(text):
        if m.lastgroup == "space":
            continue
        tok = "^" if m.group() == "**" else m.group()
        out.append((m.lastgroup, tok, m.start()))
    out.append(("end", "", len(text)))
    return out


def literal_digits(literal: str) -> tuple[int, int]:
    """A plain number as typed: its significant digits and the exponent of its last one (``0.4354`` ->
    (4, -4), ``2.50e3`` -> (3, 1), ``27300`` -> (3, 2): an integer's trailing zeros are not significant)."""
    mantissa, _, exponent = literal.lower().lstrip("+-").partition("e")
    whole, _, decimals = mantissa.partition(".")
    digits = (whole + decimals).lstrip("0")
    place = int(exponent or 0) - len(decimals)
    if "." not in mantissa and digits:
        stripped = digits.rstrip("0")
        place += len(digits) - len(stripped)
        digits = stripped
    return len(digits), place


def significant(literal: str) -> tuple[int, float]:
    """The significant digits of a number as typed and the value of one unit of its last digit."""
    mantissa, _, exponent = literal.lower().lstrip("+-").partition("e")
    whole, _, decimals = mantissa.partition(".")
    digits = (whole + decimals).lstrip("0")
    return len(digits), 10.0 ** (int(exponent or 0) - len(decimals))


class _Syntax(Exception):
    def __init__(self, index: int, end: bool = False):
        self.index, self.end = index, end


class _Parser:
    """math.js's parse, for the whitelisted subset: nodes are tuples, with the math.js node type
    each would have ("const", "op", "paren", "sym", "call") as their first entry's kind."""

    def __init__(self, toks):
        self.toks, self.i = toks, 0

    @property
    def tok(self):
        return self.toks[self.i]

    def next(self):
        self.i += 1

    def fail(self):
        kind, _, start = self.tok
        raise _Syntax(start, kind == "end")

    def parse(self):
        node = self.expression()
        if self.tok[0] != "end":
            self.fail()
        return node

    def expression(self):
        node = self.mul_div()
        while self.tok[1] in ("+", "-") and self.tok[0] == "op":
            op = self.tok[1]
            self.next()
            node = ("op", op, node, self.mul_div())
        return node

    def mul_div(self):
        node = self.implicit()
        while self.tok[1] in ("*", "/") and self.tok[0] == "op":
            op = self.tok[1]
            self.next()
            node = ("op", op, node, self.implicit())
        return node

    def implicit(self):
        node = last = self.rule2()
        while True:
            kind, tok, _ = self.tok
            if kind == "name" or tok == "(" or (kind == "number" and last[0] not in ("const", "op")):
                last = self.rule2()
                node = ("op", "*", node, last)
            else:
                return node

    def rule2(self):
        node = last = self.unary()
        while self.tok[1] == "/" and self.tok[0] == "op" and (
                last[0] == "const" or (last[0] == "op" and last[1] in ("neg", "plus") and last[2][0] == "const")):
            if self.toks[self.i + 1][0] == "number" and (
                    self.toks[self.i + 2][0] == "name" or self.toks[self.i + 2][1] == "("):
                self.next()
                last = self.unary()
                node = ("op", "/", node, last)
            else:
                break
        return node

    def unary(self):
        if self.tok[0] == "op" and self.tok[1] in ("-", "+"):
            op = "neg" if self.tok[1] == "-" else "plus"
            self.next()
            return ("op", op, self.unary())
        return self.power()

    def power(self):
        node = self.primary()
        if self.tok[1] == "^":
            self.next()
            node = ("op", "^", node, self.unary())
        return node

    def primary(self):
        kind, tok, start = self.tok
        if kind == "number":
            self.next()
            return ("const", tok, start)
        if kind == "name":
            self.next()
            node = ("sym", tok, start)
            if self.tok[1] == "(":
                self.next()
                args = []
                if self.tok[1] != ")":
                    args.append(self.expression())
                    while self.tok[1] == ",":
                        self.next()
                        args.append(self.expression())
                if self.tok[1] != ")":
                    self.fail()
                self.next()
                node = ("call", tok, start, args)
            return node
        if tok == "(":
            self.next()
            inner = self.expression()
            if self.tok[1] != ")":
                self.fail()
            self.next()
            return ("paren", inner)
        self.fail()


# The checked tree, the same in the page: ("num", value, unit of the last digit or 0 when exact),
# ("var", name), ("pi",), ("short", "c"|"s", joints), ("neg", a), ("bin", op, a, b), ("fn", name, a).
def _tree(node, variables, depth=0):
    if depth > 4 * MAX_DEPTH:
        raise cannot_read("the formula is nested too deeply")
    kind = node[0]
    if kind == "const":
        value = float(node[1])
        if not math.isfinite(value) or value > 1e300:
            raise cannot_read("this number is too large")
        digits, unit = significant(node[1])
        return ("num", value, unit if ("." in node[1] and digits >= MIN_DIGITS) else 0.0)
    if kind == "paren":
        return _tree(node[1], variables, depth + 1)
    if kind == "sym":
        return _symbol(node[1], variables)
    if kind == "op":
        if node[1] == "neg":
            return ("neg", _tree(node[2], variables, depth + 1))
        if node[1] == "plus":
            return _tree(node[2], variables, depth + 1)
        base = node[2]
        if node[1] == "^" and base[0] == "call" and base[1] not in FUNCTIONS:
            # m3(x)^2: the power is the bracket's, m3 * x^2
            head, arg = _call_product(base, variables, depth)
            return ("bin", "*", head, ("bin", "^", arg, _tree(node[3], variables, depth + 1)))
        return ("bin", node[1], _tree(base, variables, depth + 1), _tree(node[3], variables, depth + 1))
    # a call
    name, args = node[1], node[3]
    if name in FUNCTIONS:
        if len(args) != 1:
            raise cannot_read(f"{name} takes one argument")
        return ("fn", name, _tree(args[0], variables, depth + 1))
    head, arg = _call_product(node, variables, depth)
    return ("bin", "*", head, arg)


def _call_product(node, variables, depth):
    name, args = node[1], node[3]
    head = _symbol(name, variables)
    if not args:
        raise cannot_read("empty brackets")
    if len(args) != 1:
        raise cannot_read("a ',' separates the entries of a vector only")
    return head, _tree(args[0], variables, depth + 1)


def _symbol(name, variables):
    if name in FUNCTIONS:
        raise cannot_read(f"{name} needs its argument in brackets")
    target = resolve(name, variables)
    if target is None:
        raise unknown_symbol(name, variables)
    if target == "pi":
        return ("pi",)
    if target in variables:
        return ("var", target)
    fn, joints = shorthand_joints(target, variables)
    return ("short", fn, tuple(joints))


_FLOAT_FUNCTIONS = {"sin": math.sin, "cos": math.cos, "tan": math.tan, "asin": math.asin,
                    "acos": math.acos, "atan": math.atan, "sqrt": math.sqrt, "exp": math.exp,
                    "log": math.log, "abs": abs}


# Floating point as in the page (IEEE 754, JavaScript's Math): an overflow is an infinity and a domain
# error NaN, never an exception, so that a page and Python reach the same value at every step.
def _div(a: float, b: float) -> float:
    if b == 0:
        return math.nan if a == 0 or a != a else math.copysign(math.inf, a) * math.copysign(1.0, b)
    return a / b


def _pow(a: float, b: float) -> float:
    if b != b or (a < 0 and not float(b).is_integer()) or (math.isinf(b) and abs(a) == 1):
        return math.nan
    try:
        return math.pow(a, b)
    except (OverflowError, ValueError):     # too large, or 0 to a negative power: an infinity
        odd = float(b).is_integer() and not math.isinf(b) and int(b) % 2 == 1
        return math.copysign(math.inf, a) if odd else math.inf


def _apply(name: str, x: float) -> float:
    try:
        return float(_FLOAT_FUNCTIONS[name](x))
    except OverflowError:                   # exp of a large number
        return math.inf
    except ValueError:                      # log 0 is -inf; sqrt(-1), asin(2), sin(inf) are NaN
        return -math.inf if name == "log" and x == 0 else math.nan


def _value(node, env, bump):
    kind = node[0]
    if kind == "num":
        return node[1] + bump.get(id(node), 0.0)
    if kind == "var":
        return float(env[node[1]])
    if kind == "pi":
        return math.pi
    if kind == "short":
        angle = sum(float(env[q]) for q in node[2])
        return math.cos(angle) if node[1] == "c" else math.sin(angle)
    if kind == "neg":
        return -_value(node[1], env, bump)
    if kind == "fn":
        return _apply(node[1], _value(node[2], env, bump))
    a, b = _value(node[2], env, bump), _value(node[3], env, bump)
    op = node[1]
    return a + b if op == "+" else a - b if op == "-" else a * b if op == "*" else _div(a, b) if op == "/" else _pow(a, b)


def _decimals(node, out):
    if node[0] == "num" and node[2] > 0:
        out.append(node)
    for child in node[1:]:
        if isinstance(child, tuple) and child and isinstance(child[0], str):
            _decimals(child, out)
    return out


def _sympy(node):
    kind = node[0]
    if kind == "num":
        return sp.Integer(int(node[1])) if float(node[1]).is_integer() and node[2] == 0 else sp.Float(node[1])
    if kind == "var":
        return sp.Symbol(node[1])
    if kind == "pi":
        return sp.pi
    if kind == "short":
        angle = sp.Add(*(sp.Symbol(q) for q in node[2]))
        return sp.cos(angle) if node[1] == "c" else sp.sin(angle)
    if kind == "neg":
        return -_sympy(node[1])
    if kind == "fn":
        return FUNCTIONS[node[1]](_sympy(node[2]))
    a, b = _sympy(node[2]), _sympy(node[3])
    return {"+": lambda: sp.Add(a, b), "-": lambda: sp.Add(a, -b), "*": lambda: sp.Mul(a, b),
            "/": lambda: sp.Mul(a, sp.Pow(b, -1)), "^": lambda: sp.Pow(a, b, evaluate=False)}[node[1]]()


class Formula:
    """A typed formula that passed the whitelist: its value at a point, its slack, its sympy form."""

    def __init__(self, tree, variables: tuple[str, ...], text: str):
        self.tree, self.variables, self.text = tree, variables, text
        self.decimals = _decimals(tree, [])
        stripped = text.strip()
        #: a plain number (signed, a decimal or an integer): its digits and the exponent of its last
        #: digit (``literal_digits``), else None (a formula)
        self.literal = literal_digits(stripped) if NUMBER.match(stripped) else None

    def value(self, point: Mapping[str, float] | None = None, bump: Mapping[int, float] | None = None) -> float:
        """The value in floating point (NaN where it has no finite real value; never raises)."""
        try:
            x = _value(self.tree, dict(point or {}), bump or {})
        except (OverflowError, ZeroDivisionError, ValueError, TypeError):
            return math.nan
        return x if isinstance(x, float) and math.isfinite(x) else math.nan

    def slack(self, point: Mapping[str, float] | None = None) -> float:
        """How much the value moves when each decimal of >= 3 significant digits moves one unit."""
        x, total = self.value(point), 0.0
        for node in self.decimals:
            moved = self.value(point, {id(node): node[2]})
            if math.isfinite(moved) and math.isfinite(x):
                total += abs(moved - x)
        return total

    def sympy(self) -> sp.Expr:
        """The sympy expression (powers left unevaluated, so that 9^9^9 stays a formula)."""
        return _sympy(self.tree)


def parse(text: str, variables: Sequence[str] = (), offset: int = 0) -> Formula:
    """``text`` read through the whitelist, as a ``Formula`` (``ReadError`` naming why and where).

    ``variables``: the names an answer may use besides pi and the shorthands of the joint angles.
    ``offset``: where ``text`` starts in what the student typed (for the positions in messages).
    """
    if not isinstance(text, str):
        raise cannot_read(f"expected text, got {type(text).__name__}")
    if not text.strip():
        raise cannot_read("the answer is empty")
    precheck(text, offset)
    try:
        node = _Parser(tokens(text)).parse()
    except _Syntax as e:
        if e.end:
            raise cannot_read("the formula ends too early", offset + len(text.rstrip()) + 1) from None
        raise cannot_read("this is not a formula here", offset + e.index + 1) from None
    except RecursionError:
        raise cannot_read("the formula is nested too deeply") from None
    variables = tuple(variables)
    try:
        tree = _tree(node, variables)
    except RecursionError:
        raise cannot_read("the formula is nested too deeply") from None
    return Formula(tree, variables, text)


# ---------------------------------------------------------------------------------------------------
# Vectors, matrices, units
# ---------------------------------------------------------------------------------------------------
def _unit_pattern(unit: str) -> str:
    return r"\s*\*?\s*".join(re.escape(part) for part in unit.split(" "))


def strip_unit(text: str, unit: str) -> str:
    """``text`` without a trailing unit that is ``unit`` (``-4.5 N``, ``0.2 rad/s``); a value with
    another unit gets the message naming the expected one."""
    for candidate in sorted(set(UNITS) | ({unit} if unit else set()), key=len, reverse=True):
        m = re.search(r"(?<=[\d\s)\]])\s*" + _unit_pattern(candidate) + r"\s*$", text)
        if not m or not re.search(r"[\d)\]]\s*$", text[:m.start()] or " "):
            continue
        if candidate == unit:
            return text[:m.start()]
        if unit == "rad" and candidate == "deg":
            raise ReadError(Feedback("not correct", "not correct: the answer is in rad, not in degrees: "
                                                    "give it in radians", "degrees"))
        expected = f"in {unit}" if unit else "without a unit"
        raise ReadError(Feedback("not correct", f"not correct: this is in {candidate}; the answer is {expected}",
                                 "unit"))
    return text


def _split_top(text: str, sep: str, start: int) -> list[tuple[str, int]]:
    parts, depth, begin = [], 0, 0
    for i, ch in enumerate(text):
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
        elif ch == sep and depth == 0:
            parts.append((text[begin:i], start + begin))
            begin = i + 1
    parts.append((text[begin:], start + begin))
    return parts


def _split_spaces(text: str, start: int) -> list[tuple[str, int]]:
    """Entries separated by spaces (Matlab's rule: ``1 -2`` is two entries, ``1 - 2`` one)."""
    out, begin, depth, i = [], 0, 0, 0
    while i < len(text):
        ch = text[i]
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
        elif ch.isspace() and depth == 0:
            j = i
            while j < len(text) and text[j].isspace():
                j += 1
            before, after = text[:i].rstrip(), text[j:]
            ends = bool(before) and (before[-1].isalnum() or before[-1] in "._)]") and not re.search(
                r"(?:^|[^A-Za-z0-9_])(?:" + "|".join(FUNCTIONS) + r")$", before)
            starts = bool(after) and (after[0].isalnum() or after[0] in ".([" or (
                after[0] in "+-" and len(after) > 1 and not after[1].isspace()))
            if ends and starts and before[begin:].strip():
                out.append((text[begin:i], start + begin))
                begin = j
            i = j
            continue
        i += 1
    out.append((text[begin:], start + begin))
    return out


def _unwrap(text: str, start: int) -> tuple[str, int] | None:
    """``text`` without one pair of brackets around all of it (with its offset), or None."""
    lead = len(text) - len(text.lstrip())
    body = text.strip()
    if len(body) < 2 or (body[0], body[-1]) not in (("[", "]"), ("(", ")")):
        return None
    depth = 0
    for i, ch in enumerate(body):
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
            if depth == 0 and i < len(body) - 1:
                return None
    return body[1:-1], start + lead + 1


def _row_brackets(text: str) -> list[tuple[str, int]] | None:
    """``[a, b], [c, d]`` as its rows (text inside each pair of brackets), or None."""
    parts = _split_top(text, ",", 0)
    if len(parts) == 1:
        parts = _split_top(text, ";", 0)
    rows = [_unwrap(p, o) for p, o in parts]
    if all(r is not None and p.strip().startswith("[") for r, (p, _) in zip(rows, parts)):
        return rows
    return None


def split_rows(text: str) -> list[list[tuple[str, int]]]:
    """The rows of a typed vector or matrix, each a list of (entry text, offset): ``[[a, b], [c, d]]``,
    ``a b; c d``, ``(a, b, c)``, ``[a b c]``, ``a; b; c``, ``a, b, c``."""
    inner, start = text, 0
    unwrapped = _unwrap(text, 0)
    if unwrapped is not None:
        body = unwrapped[0]
        if (text.strip()[0] == "[" or "," in _top_level(body) or ";" in _top_level(body)
                or len(_split_spaces(body, 0)) > 1):
            inner, start = unwrapped
    rows = _row_brackets(inner) if inner.strip().startswith("[") else None
    if rows is not None:
        rows = [(r, o + start) for r, o in rows]
    else:
        rows = _split_top(inner, ";", start)
    out = []
    for row, offset in rows:
        if "," in _top_level(row):
            out.append(_split_top(row, ",", offset))
        elif row.strip():
            out.append(_split_spaces(row, offset))
        else:
            out.append([(row, offset)])
    return out


def _top_level(text: str) -> str:
    """``text`` with everything inside brackets removed (to see its top-level separators)."""
    depth, out = 0, []
    for ch in text:
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
        elif depth == 0:
            out.append(ch)
    return "".join(out)


# ---------------------------------------------------------------------------------------------------
# Verdicts
# ---------------------------------------------------------------------------------------------------
def within(x: float, v: float, rtol: float, atol: float, slack: float = 0.0) -> bool:
    return math.isfinite(x) and abs(x - v) <= atol + rtol * abs(v) + slack


def rounded_to(v: float, unit: float) -> float:
    return math.floor(v / unit + 0.5) * unit


def digits_match(x: float, v: float, unit: float, units: float = 1.0) -> bool:
    """``x`` is ``v`` rounded to the place of ``unit``, within ``units`` units of that place."""
    return math.isfinite(x) and abs(x - rounded_to(v, unit)) <= unit * (units + 1e-9)


def entry_status(f: Formula, x: float, v: float, answer: Answer) -> str:
    """"ok", "short" (rounds right with fewer than ``DIGITS`` digits) or "wrong", for one typed number
    against the value ``v`` (the answer's, or a mistake's): a plain number by its own digits
    (``answer.tolerance``), a formula by the stored tolerance and its slack."""
    if f.literal is not None:
        digits, place = f.literal
        if math.isfinite(x) and abs(x - v) <= tolerance(v, answer.atol, place):
            return "ok"
        if digits < DIGITS and v != 0 and digits_match(x, v, float(f"1e{place}"), 0.0):
            return "short"
        return "wrong"
    return "ok" if within(x, v, answer.rtol, answer.atol, f.slack()) else "wrong"


def describe_point(point: Mapping[str, float]) -> str:
    return ", ".join(f"{k} = {fmt(v)}" for k, v in point.items())


def _matches(formulas, values, target, answer) -> bool:
    return len(values) == len(target) and all(
        entry_status(f, x, t, answer) == "ok" for f, x, t in zip(formulas, values, target))


def matrix_shape(answer: Answer, rows) -> tuple[int, int] | None:
    """The (rows, columns) the answer's value is read in: its ``shape``, or, for a vector with none
    that was typed as a square matrix (k rows of k entries, k >= 2, k² entries in all), (k, k), its
    value read row by row. None otherwise (a plain vector has no transpose)."""
    if answer.shape and len(answer.shape) == 2:
        return answer.shape[0], answer.shape[1]
    k = len(rows)
    if k > 1 and all(len(row) == k for row in rows) and k * k == len(answer.value):
        return k, k
    return None


def _vector_mistakes(answer: Answer, formulas, values, rows) -> Feedback | None:
    expected = [float(x) for x in answer.value]
    for m in answer.mistakes:
        target = [float(x) for x in (m.value if isinstance(m.value, (list, tuple)) else [m.value])]
        if _matches(formulas, values, target, answer):
            return Feedback("not correct", f"not correct: {m.message}", m.name)
    shape = matrix_shape(answer, rows)
    if shape:
        r, c = shape
        transposed = [expected[i * c + j] for j in range(c) for i in range(r)]
        if transposed != expected and _matches(formulas, values, transposed, answer):
            text = ("this is the transpose of the matrix" if len(rows) > 1
                    else "this is the matrix column by column: type it row by row")
            return Feedback("not correct", f"not correct: {text}", "transposed")
    if any(x != 0 for x in expected) and _matches(formulas, values, [-x for x in expected], answer):
        return Feedback("not correct", "not correct: the sign is flipped", "sign")
    if answer.unit == "rad" and any(x != 0 for x in expected) and _matches(
            formulas, values, [math.degrees(x) for x in expected], answer):
        return Feedback("not correct", "not correct: this is in degrees; the answer is in rad", "degrees")
    return None


def _check_vector(answer: Answer, text: str) -> Feedback:
    text = strip_unit(text, answer.unit)
    rows = split_rows(text)
    expected = [float(x) for x in answer.value]
    formulas, values = [], []
    number = 0
    for row in rows:
        for entry, off in row:
            number += 1
            if not entry.strip():
                raise cannot_read(f"entry {number} is empty", off + 1)
            f = parse(entry, (), off)
            formulas.append(f)
            values.append(f.value())
    if len(values) != len(expected):
        if re.search(r"\d,\d", text):
            return Feedback("cannot read", "cannot read this: use a decimal point (0.5, not 0,5): "
                                           f"the answer has {len(expected)} entries, you gave {len(values)}",
                            "decimal_comma")
        return Feedback("not correct", f"not correct: the answer has {len(expected)} entries, "
                                       f"you gave {len(values)}")
    if answer.shape and len(rows) > 1:
        r, c = answer.shape
        shape = (len(rows), len(rows[0]))
        if any(len(row) != len(rows[0]) for row in rows):
            return Feedback("cannot read", "cannot read this: the rows have different lengths")
        if shape != (r, c) and shape != (c, r):
            return Feedback("not correct", f"not correct: the answer is a {r}×{c} matrix, you gave {shape[0]}×{shape[1]}")
    status = [entry_status(f, x, v, answer) for f, x, v in zip(formulas, values, expected)]
    if all(s == "ok" for s in status):
        return Feedback("correct", "correct")
    mistake = _vector_mistakes(answer, formulas, values, rows)
    if mistake:
        return mistake
    if re.search(r"\d,\d", text):
        return Feedback("not correct", "not correct: use a decimal point (0.5, not 0,5)", "decimal_comma")
    wrong = [i for i, s in enumerate(status, start=1) if s == "wrong"]
    short = [str(i) for i, s in enumerate(status, start=1) if s == "short"]
    digits = ""
    if short:
        which = "entry " + short[0] if len(short) == 1 else "entries " + ", ".join(short)
        digits = f"give at least {DIGITS} significant digits ({which})"
    if not wrong:
        return Feedback("not correct", f"not correct: {digits}", "digits")
    if len(wrong) == 1 and len(expected) > 1 and not short:
        others = "the others are right" if len(expected) > 2 else "the other is right"
        return Feedback("not correct", f"not correct: entry {wrong[0]} is wrong; {others}", "one_entry")
    said = f"entry {wrong[0]} is wrong" if len(wrong) == 1 else "entries " + ", ".join(map(str, wrong)) + " are wrong"
    return Feedback("not correct", f"not correct: {said}" + (f"; {digits}" if digits else ""))


def _check_number(answer: Answer, text: str) -> Feedback:
    text = strip_unit(text, answer.unit)
    f = parse(text)
    x, v = f.value(), float(answer.value)
    status = entry_status(f, x, v, answer)
    if status == "ok":
        return Feedback("correct", "correct")
    for m in answer.mistakes:
        if m.value is not None and entry_status(f, x, float(m.value), answer) == "ok":
            return Feedback("not correct", f"not correct: {m.message}", m.name)
    if v != 0 and entry_status(f, x, -v, answer) == "ok":
        return Feedback("not correct", "not correct: the sign is flipped", "sign")
    if answer.unit == "rad" and v != 0 and entry_status(f, x, math.degrees(v), answer) == "ok":
        return Feedback("not correct", "not correct: this is in degrees; the answer is in rad", "degrees")
    if status == "short":
        return Feedback("not correct", f"not correct: give at least {DIGITS} significant digits", "digits")
    return Feedback("not correct", "not correct: outside the tolerance of the answer")


def _check_expression(answer: Answer, text: str) -> Feedback:
    f = parse(text, answer.variables)
    got = [f.value(p) for p in answer.points]
    slack = [f.slack(p) for p in answer.points]

    def agrees(targets):
        return all(within(x, t, answer.rtol, answer.atol, s) for x, t, s in zip(got, targets, slack))

    for k, (point, v) in enumerate(zip(answer.points, answer.values)):
        if not within(got[k], v, answer.rtol, answer.atol, slack[k]):
            break
    else:
        return Feedback("correct", "correct")
    for m in answer.mistakes:
        if m.values and len(m.values) == len(got) and agrees(m.values):
            return Feedback("not correct", f"not correct: {m.message}", m.name)
    if any(v != 0 for v in answer.values) and agrees([-v for v in answer.values]):
        return Feedback("not correct", "not correct: the sign is flipped", "sign")
    x = got[k]
    if math.isfinite(x):
        a, b = fmt_pair(x, v)
        said = f"is {a} and the correct value is {b}"
    else:
        said = f"has no finite value and the correct value is {fmt(v)}"
    return Feedback("not correct", f"not correct: at {describe_point(point)} your answer {said}")


def typed_forms(answer: Answer, entries: Sequence[float]) -> list[str]:
    """The texts a student would type for the number or vector ``entries``: each in full (``repr``),
    and each rounded to ``DIGITS`` and to ``DIGITS - 1`` significant digits of its own."""
    full = ", ".join(repr(float(x)) for x in entries)
    return [full] + [", ".join(f"{float(x):.{d - 1}e}" for x in entries) for d in (DIGITS, DIGITS - 1)]


def reads_as_right(answer: Answer, entries: Sequence[float]) -> bool:
    """``entries`` (a number or vector answer's, e.g. a typical mistake's) typed in full or to 4 or 3 digits
    gets "correct": then a student who made that mistake cannot be told from one who did not."""
    bare = replace(answer, mistakes=())
    return any(check(bare, text).verdict == "correct" for text in typed_forms(answer, entries))


#: Characters a phone's keyboard or a copy from the page gives, read as what they mean (one for one, so
#: that every position in a message stays the typed one): the minus sign, the multiplication signs.
TYPOGRAPHIC = str.maketrans({"\u2212": "-", "\u00d7": "*", "\u22c5": "*", "\u00b7": "*"})


def typographic(text: str) -> str:
    """``text`` with a typographic minus (−) and multiplication signs (× ⋅ ·) as ``-`` and ``*``."""
    return text.translate(TYPOGRAPHIC)


def check(answer: Answer, text: str) -> Feedback:
    """The feedback on ``text`` typed as ``answer`` (never raises on what a student types)."""
    try:
        if not isinstance(text, str):
            raise cannot_read(f"expected text, got {type(text).__name__}")
        if len(text) > MAX_LENGTH:
            raise cannot_read(f"the answer is longer than {MAX_LENGTH} characters")
        text = typographic(text)
        if answer.kind == "number":
            return _check_number(answer, text)
        if answer.kind == "vector":
            return _check_vector(answer, text)
        return _check_expression(answer, text)
    except ReadError as e:
        return e.feedback
