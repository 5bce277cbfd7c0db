"""Check a typed answer against an ``Answer``, in Python, with the feedback the practice pages give.

The student's text is never run as code. It is read by ``ast.parse(mode="eval")`` and only a
whitelist of node types is accepted: numbers, names from the allowed set, ``+ - * / ** ^``, unary
``-``/``+`` and calls of one-argument functions (``sin``, ``cos``, ``sqrt``, ``exp`` ...). Each node
maps to a sympy expression. ``^`` is a power (as in the book), like ``**``.

Allowed names, for an expression answer: the answer's ``variables``; the book's shorthands for the
joint angles among them (``c2`` = cos(q2), ``s23`` = sin(q2 + q3), ``c12`` = cos(q1 + q2), one digit
per joint); ``pi``. A number or vector answer takes numbers, ``pi`` and the functions only.

The verdict of an expression answer: the typed expression is evaluated at each stored sample point
of the answer and compared with the stored value, |x - v| <= atol + rtol |v| (the same rule as a
number). The first point where it differs is named, with the two values there. The same rule and
texts run in the page (assets/static/r2-practice.js), so a notebook and a page agree:

    correct
    not correct: at q2 = 0.5, q3 = -1.2 your answer is 1.25 and the correct value is 2.5
    cannot read this: <reason> at character N
    unknown symbol x: the answer may use ...
"""
from __future__ import annotations

import ast
import keyword
import math
import re
from dataclasses import dataclass
from typing import Mapping, Sequence

import sympy as sp

from helpers.practice.variant import Answer

#: Longest answer read, in characters, and deepest nesting of brackets and operators.
MAX_LENGTH = 2000
MAX_DEPTH = 30

FUNCTIONS = {"sin": sp.sin, "cos": sp.cos, "tan": sp.tan, "asin": sp.asin, "acos": sp.acos,
             "atan": sp.atan, "sqrt": sp.sqrt, "exp": sp.exp, "log": sp.log, "abs": sp.Abs}
CONSTANTS = {"pi": sp.pi}
SHORTHAND = re.compile(r"^([cs])([1-9]+)$")
#: The characters a formula may hold (anything else is named with its position before parsing).
ALLOWED_CHARS = re.compile(r"[A-Za-z0-9_ .+\-*/^(),]")
#: The tokens of a formula, to find two operands side by side ("2 m1", "c2 s3") before parsing.
TOKEN = re.compile(r"(?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)"
                   r"|(?P<op>\*\*|[-+*/^(),])|(?P<space>\s+)")

VERDICTS = ("correct", "not correct", "cannot read", "unknown symbol")


@dataclass(frozen=True)
class Feedback:
    verdict: str                   # one of VERDICTS
    message: str                   # the text shown to the student

    @property
    def correct(self) -> bool:
        return self.verdict == "correct"


class ReadError(ValueError):
    """The text is not a formula this checker reads; ``feedback`` says why and where."""

    def __init__(self, feedback: Feedback):
        super().__init__(feedback.message)
        self.feedback = feedback


def fmt(x: float) -> str:
    """A value as the feedback shows it: 6 significant digits, no trailing zeros (as the page's JS)."""
    if x == 0:
        return "0"
    if not math.isfinite(x):
        return "undefined"
    exponent = math.floor(math.log10(abs(x)))
    if -4 <= exponent < 6:
        text = f"{x:.{max(0, 5 - exponent)}f}"
        if "." in text:
            text = text.rstrip("0").rstrip(".")
        return "0" if text in ("-0", "") else text
    mantissa = f"{x / 10 ** exponent:.5f}".rstrip("0").rstrip(".")
    return f"{mantissa}e{exponent}"


def cannot_read(reason: str, position: int | None = None) -> ReadError:
    where = f" at character {position}" if position is not None else ""
    return ReadError(Feedback("cannot read", f"cannot read this: {reason}{where}"))


# ---------------------------------------------------------------------------------------------------
# Symbols
# ---------------------------------------------------------------------------------------------------
def shorthand_value(name: str, variables: Sequence[str]) -> sp.Expr | None:
    """``c23`` -> cos(q2 + q3), ``s1`` -> sin(q1), when every q_i is a variable and the name is not."""
    m = SHORTHAND.match(name)
    if not m or name in variables:
        return None
    joints = [f"q{d}" for d in m.group(2)]
    if not all(q in variables for q in joints) or len(set(joints)) != len(joints):
        return None
    angle = sp.Add(*(sp.Symbol(q) for q in joints))
    return sp.cos(angle) if m.group(1) == "c" else sp.sin(angle)


def shorthand_examples(variables: Sequence[str]) -> list[str]:
    joints = sorted(v[1:] for v in variables if re.fullmatch(r"q[1-9]", v))
    names = [f"c{j}" for j in joints] + [f"s{j}" for j in joints]
    names += [f"{k}{a}{b}" for k in "cs" for i, a in enumerate(joints) for b in joints[i + 1:]]
    return [n for n in names if n not in variables]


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
# Reading a formula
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
        if ch == "." and not ((i > 0 and text[i - 1].isdigit()) or (i + 1 < len(text) and text[i + 1].isdigit())):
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
    previous = None
    for m in TOKEN.finditer(text):
        kind = m.lastgroup
        if kind == "space":
            continue
        if previous is not None:
            pkind, ptext = previous
            ends_operand = pkind in ("number", "name") or ptext == ")"
            starts_operand = kind in ("number", "name") or m.group() == "("
            if ends_operand and starts_operand and not (pkind == "name" and m.group() == "("):
                if pkind == "name" and ptext in FUNCTIONS:
                    raise cannot_read(f"{ptext} needs its argument in brackets", offset + m.start() + 1)
                raise cannot_read("a '*' is missing", offset + m.start() + 1)
        previous = (kind, m.group())


def _to_python(text: str) -> tuple[str, list[int]]:
    """``^`` -> ``**``, and for each character of the result its position in ``text`` (1-based)."""
    out, where = [], []
    for i, ch in enumerate(text):
        if ch == "^":
            out.append("**")
            where += [i + 1, i + 1]
        else:
            out.append(ch)
            where.append(i + 1)
    return "".join(out), where


class Formula:
    """A typed formula that passed the whitelist: its numeric value at a point, and its sympy form."""

    def __init__(self, tree: ast.expr, variables: tuple[str, ...], text: str):
        self.tree, self.variables, self.text = tree, variables, text

    def value(self, point: Mapping[str, float] | None = None) -> float:
        """The value in floating point (NaN where it has no finite real value; never raises)."""
        env = dict(point or {})
        try:
            x = _value(self.tree, env, self.variables)
        except (OverflowError, ZeroDivisionError, ValueError, TypeError):
            return math.nan
        return x if isinstance(x, float) and math.isfinite(x) else math.nan

    def sympy(self) -> sp.Expr:
        """The sympy expression (powers left unevaluated, so that 9^9^9 stays a formula)."""
        return _sympy(self.tree, self.variables)


def _pow(a: float, b: float) -> float:
    if a < 0 and not float(b).is_integer():
        return math.nan
    return math.pow(a, b)


_FLOAT_OPS = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b, ast.Mult: lambda a, b: a * b,
              ast.Div: lambda a, b: a / b, ast.Pow: _pow}
_FLOAT_FUNCTIONS = {"sin": math.sin, "cos": math.cos, "tan": math.tan, "asin": math.asin,
                    "acos": math.acos, "atan": math.atan, "sqrt": math.sqrt, "exp": math.exp,
                    "log": math.log, "abs": abs}


def _value(node, env, variables) -> float:
    if isinstance(node, ast.Constant):
        return float(node.value)
    if isinstance(node, ast.Name):
        name = node.id
        if name in variables:
            return float(env[name])
        if name == "pi":
            return math.pi
        m = SHORTHAND.match(name)
        angle = sum(float(env[f"q{d}"]) for d in m.group(2))
        return math.cos(angle) if m.group(1) == "c" else math.sin(angle)
    if isinstance(node, ast.BinOp):
        return _FLOAT_OPS[type(node.op)](_value(node.left, env, variables), _value(node.right, env, variables))
    if isinstance(node, ast.UnaryOp):
        inner = _value(node.operand, env, variables)
        return -inner if isinstance(node.op, ast.USub) else inner
    return float(_FLOAT_FUNCTIONS[node.func.id](_value(node.args[0], env, variables)))


_SYMPY_OPS = {ast.Add: lambda a, b: sp.Add(a, b), ast.Sub: lambda a, b: sp.Add(a, -b),
              ast.Mult: lambda a, b: sp.Mul(a, b), ast.Div: lambda a, b: sp.Mul(a, sp.Pow(b, -1)),
              ast.Pow: lambda a, b: sp.Pow(a, b, evaluate=False)}


def _sympy(node, variables) -> sp.Expr:
    if isinstance(node, ast.Constant):
        return sp.Integer(node.value) if isinstance(node.value, int) else sp.Float(node.value)
    if isinstance(node, ast.Name):
        if node.id in variables:
            return sp.Symbol(node.id)
        if node.id in CONSTANTS:
            return CONSTANTS[node.id]
        return shorthand_value(node.id, variables)
    if isinstance(node, ast.BinOp):
        return _SYMPY_OPS[type(node.op)](_sympy(node.left, variables), _sympy(node.right, variables))
    if isinstance(node, ast.UnaryOp):
        inner = _sympy(node.operand, variables)
        return -inner if isinstance(node.op, ast.USub) else inner
    return FUNCTIONS[node.func.id](_sympy(node.args[0], variables))


_BINARY_NODES = (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow)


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
    # Python's keywords (import, lambda, True ...) are only unknown names here, as in the page: each is
    # replaced by a name of the same length (positions unchanged) that maps back for the message.
    renamed: dict[str, str] = {}

    def rename(m):
        word = m.group()
        if not (keyword.iskeyword(word) or keyword.issoftkeyword(word)):
            return word
        alias = "_" + word[1:] if len(word) > 1 else word
        while alias in variables or (keyword.iskeyword(alias) and alias != word):
            alias = "_" + alias[1:]
        renamed[alias] = word
        return alias

    text_py = re.sub(r"[A-Za-z_][A-Za-z0-9_]*", rename, text)
    lead = len(text_py) - len(text_py.lstrip())
    source, where = _to_python(text_py[lead:])
    where = [w + lead for w in where]
    try:
        tree = ast.parse(source, mode="eval")
    except SyntaxError as e:
        if not e.offset or e.offset > len(source):
            raise cannot_read("the formula ends too early", offset + len(text.rstrip()) + 1) from None
        pos = where[min(e.offset - 1, len(where) - 1)] if where else 1
        raise cannot_read("this is not a formula here", offset + pos) from None
    except (RecursionError, MemoryError, ValueError):
        raise cannot_read("the formula is nested too deeply") from None
    variables = tuple(variables)

    def pos(node) -> int:
        col = getattr(node, "col_offset", 0)
        return offset + (where[min(col, len(where) - 1)] if where else 1)

    def validate(node, depth: int = 0) -> None:
        if depth > 4 * MAX_DEPTH:
            raise cannot_read("the formula is nested too deeply", pos(node))
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise cannot_read("only numbers are allowed", pos(node))
            if isinstance(node.value, int) and abs(node.value) > 10 ** 15:
                raise cannot_read("this number is too large", pos(node))
        elif isinstance(node, ast.Name):
            name = node.id
            if name in variables or name in CONSTANTS or shorthand_value(name, variables) is not None:
                return
            if name in FUNCTIONS:
                raise cannot_read(f"{name} needs its argument in brackets", pos(node))
            raise unknown_symbol(renamed.get(name, name), variables)
        elif isinstance(node, ast.BinOp) and isinstance(node.op, _BINARY_NODES):
            validate(node.left, depth + 1)
            validate(node.right, depth + 1)
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            validate(node.operand, depth + 1)
        elif isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name):
                raise cannot_read("only a function name can be called", pos(node))
            name = node.func.id
            if name not in FUNCTIONS:
                if name in variables or name in CONSTANTS or shorthand_value(name, variables) is not None:
                    raise cannot_read(f"{name} is not a function: write * after it", pos(node))
                raise unknown_symbol(renamed.get(name, name), variables)
            if node.keywords or len(node.args) != 1:
                raise cannot_read(f"{name} takes one argument", pos(node))
            validate(node.args[0], depth + 1)
        elif isinstance(node, ast.Tuple) and not node.elts:
            raise cannot_read("empty brackets", pos(node))
        elif isinstance(node, ast.Tuple):
            raise cannot_read("a ',' separates the entries of a vector only", pos(node))
        else:
            raise cannot_read("this is not part of a formula", pos(node))

    validate(tree.body)
    return Formula(tree.body, variables, text)


def split_entries(text: str) -> list[tuple[str, int]]:
    """The comma-separated entries of a vector (optionally in [..] or (..)), each with its offset."""
    stripped = text.strip()
    start = len(text) - len(text.lstrip())
    if len(stripped) >= 2 and (stripped[0], stripped[-1]) in (("[", "]"), ("(", ")")):
        inner_ok = stripped[0] == "[" or "," in _top_level(stripped[1:-1])
        if inner_ok:
            stripped, start = stripped[1:-1], start + 1
    entries, depth, begin = [], 0, 0
    for i, ch in enumerate(stripped):
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
        elif ch == "," and depth == 0:
            entries.append((stripped[begin:i], start + begin))
            begin = i + 1
    entries.append((stripped[begin:], start + begin))
    return entries


def _top_level(text: str) -> str:
    """``text`` with everything inside brackets removed (to see its top-level commas)."""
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
def within(x: float, v: float, rtol: float, atol: float) -> bool:
    return math.isfinite(x) and abs(x - v) <= atol + rtol * abs(v)


def describe_point(point: Mapping[str, float]) -> str:
    return ", ".join(f"{k} = {fmt(v)}" for k, v in point.items())


def check(answer: Answer, text: str) -> Feedback:
    """The feedback on ``text`` typed as ``answer`` (never raises on what a student types)."""
    try:
        if isinstance(text, str) and len(text) > MAX_LENGTH:
            raise cannot_read(f"the answer is longer than {MAX_LENGTH} characters")
        if answer.kind == "number":
            value = parse(text).value()
            if within(value, float(answer.value), answer.rtol, answer.atol):
                return Feedback("correct", "correct")
            return Feedback("not correct", "not correct: outside the tolerance of the answer")
        if answer.kind == "vector":
            entries = split_entries(text) if isinstance(text, str) else [(text, 0)]
            expected = tuple(answer.value)
            values = []
            for i, (entry, off) in enumerate(entries, start=1):
                if not entry.strip():
                    raise cannot_read(f"entry {i} is empty", off + 1)
                values.append(parse(entry, (), off).value())
            if len(values) != len(expected):
                return Feedback("not correct", f"not correct: the answer has {len(expected)} entries, "
                                               f"you gave {len(values)}")
            for i, (x, v) in enumerate(zip(values, expected), start=1):
                if not within(x, v, answer.rtol, answer.atol):
                    return Feedback("not correct", f"not correct: entry {i} is outside the tolerance of the answer")
            return Feedback("correct", "correct")
        expr = parse(text, answer.variables)
        for point, v in zip(answer.points, answer.values):
            x = expr.value(point)
            if not within(x, v, answer.rtol, answer.atol):
                got = "has no finite value" if not math.isfinite(x) else f"is {fmt(x)}"
                return Feedback("not correct", f"not correct: at {describe_point(point)} your answer {got} "
                                               f"and the correct value is {fmt(v)}")
        return Feedback("correct", "correct")
    except ReadError as e:
        return e.feedback
