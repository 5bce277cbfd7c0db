"""Fast numeric evaluation of a symbolic matrix: common subexpressions written out as C or as flat Python.

sympy derives once; ``lambdify`` gives a numpy function that costs about 10 us a call for the 3R's
M(q), mostly numpy's array building. The same entries, after common-subexpression elimination
(``sympy.cse``), can be written as

* C (``sympy.ccode``), compiled once with the system C compiler into a shared library and called
  through ``ctypes``: ``int f(const double *x_0, ..., double *out)``, one flat input array per
  argument group (e.g. q, then the parameters), the entries row by row into ``out``; it returns 1
  when an input is not finite;
* flat Python with ``math`` (``lambdify(modules="math")``), the fallback when no compiler is found.

Both are exposed by ``fast_matrix_function`` with the same call: ``f(*groups) -> np.ndarray``.
``RobotModel.M_function`` (in ``lagrange``) uses it as an additional fast path beside ``M_num``.
"""
from __future__ import annotations

import ctypes
import hashlib
import math
import os
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Sequence

import numpy as np
import sympy as sp

CACHE_ENV = "HELPERS_CODEGEN_CACHE"  # folder for the compiled libraries (default: a temp folder)
COMPILER_ENV = "CC"


def _groups(args: Sequence[Sequence[sp.Symbol]]) -> list[tuple[sp.Symbol, ...]]:
    groups = [tuple(g) for g in args]
    seen = [s for g in groups for s in g]
    if len(set(seen)) != len(seen):
        raise ValueError("a symbol appears twice among the argument groups")
    return groups


def c_source(expr: sp.Matrix, args: Sequence[Sequence[sp.Symbol]], name: str = "f") -> str:
    """C source of ``int name(const double *x_0, ..., double *out)``: cse, then one ``ccode`` line per term."""
    expr = sp.Matrix(expr)
    groups = _groups(args)
    # each argument becomes a symbol printed as the C array element x_k[i]
    to_array = {s: sp.Symbol(f"x_{k}[{i}]", real=True) for k, g in enumerate(groups) for i, s in enumerate(g)}
    free = set().union(*(e.free_symbols for e in expr)) - set(to_array)
    if free:
        raise ValueError(f"symbols {sorted(map(str, free))} are not among the arguments")
    replacements, reduced = sp.cse([e.xreplace(to_array) for e in expr], symbols=sp.numbered_symbols("w"))
    inputs = ", ".join(f"const double *x_{k}" for k in range(len(groups)))
    lines = ["#include <math.h>", f"int {name}({inputs}, double *out) {{"]
    for k, g in enumerate(groups):
        if g:
            lines.append(f"  for (int i = 0; i < {len(g)}; ++i) if (!isfinite(x_{k}[i])) return 1;")
    lines += [f"  const double {w} = {sp.ccode(value)};" for w, value in replacements]
    lines += [f"  out[{i}] = {sp.ccode(value)};" for i, value in enumerate(reduced)]
    lines += ["  return 0;", "}", ""]
    return "\n".join(lines)


def compiler() -> str | None:
    """The C compiler to use ($CC, else cc or gcc on the PATH), or None."""
    for candidate in (os.environ.get(COMPILER_ENV), "cc", "gcc"):
        if candidate and shutil.which(candidate):
            return shutil.which(candidate)
    return None


def _cache_dir() -> Path:
    folder = Path(os.environ.get(CACHE_ENV) or Path(tempfile.gettempdir()) / "helpers-codegen")
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def compile_shared_library(source: str) -> Path:
    """Compile C source to a shared library once (cached by the hash of the source); its path."""
    cc = compiler()
    if cc is None:
        raise RuntimeError("no C compiler found (set $CC)")
    digest = hashlib.sha256(source.encode()).hexdigest()[:20]
    folder = _cache_dir()
    library = folder / f"m_{digest}.so"
    if library.exists():
        return library
    c_file = folder / f"m_{digest}_{os.getpid()}.c"
    c_file.write_text(source)
    partial = folder / f"m_{digest}_{os.getpid()}.so"
    result = subprocess.run([cc, "-O2", "-shared", "-fPIC", "-o", str(partial), str(c_file), "-lm"],
                            capture_output=True, text=True)
    c_file.unlink(missing_ok=True)
    if result.returncode != 0:
        raise RuntimeError(f"C compilation failed: {result.stderr.strip()[:2000]}")
    os.replace(partial, library)  # atomic: a concurrent build of the same source is harmless
    return library


class CompiledMatrix:
    """f(*groups) -> matrix, by the compiled C function; inputs copied into fixed buffers."""

    kind = "C"

    def __init__(self, expr: sp.Matrix, args: Sequence[Sequence[sp.Symbol]]):
        expr = sp.Matrix(expr)
        self.shape = expr.shape
        self.sizes = [len(g) for g in _groups(args)]
        self.library_path = compile_shared_library(c_source(expr, args))
        self._library = ctypes.CDLL(str(self.library_path))
        self._f = self._library.f
        self._f.restype = ctypes.c_int  # arguments: prebuilt c_void_p objects (faster than argtypes)
        self._buffers()

    @classmethod
    def from_library(cls, library: Path, name: str, shape: tuple[int, int], sizes: Sequence[int]) -> "CompiledMatrix":
        """Function ``name`` of a compiled ``library`` with the same C signature (``int name(const
        double *x_0, ..., double *out)``), its output of ``shape``, its argument groups of ``sizes``."""
        f = object.__new__(cls)
        f.shape, f.sizes, f.library_path = tuple(shape), list(sizes), library
        f._library = ctypes.CDLL(str(library))
        f._f = getattr(f._library, name)
        f._f.restype = ctypes.c_int
        f._buffers()
        return f

    def _buffers(self):
        self._inputs = [np.zeros(max(n, 1)) for n in self.sizes]
        self._out = np.zeros(self.shape)
        self._pointers = [ctypes.c_void_p(a.ctypes.data) for a in (*self._inputs, self._out)]

    def copy(self) -> "CompiledMatrix":
        """The same compiled function with buffers of its own (for bound arguments)."""
        other = object.__new__(CompiledMatrix)
        other.__dict__.update(self.__dict__)
        other._buffers()
        return other

    def load(self, k: int, values) -> None:
        """Copy the argument group k into its buffer (checked: length)."""
        n = self.sizes[k]
        try:
            self._inputs[k][:n] = values
        except (ValueError, TypeError) as exc:
            raise ValueError(f"argument {k} must be {n} numbers, got {values!r}") from exc

    def evaluate_loaded(self) -> np.ndarray:
        """Run the C function on the buffers (a fresh copy of the result)."""
        if self._f(*self._pointers):
            raise ValueError(f"inputs must be finite, got {[list(a) for a in self._inputs]}")
        return self._out.copy()

    def __call__(self, *groups) -> np.ndarray:
        if len(groups) != len(self.sizes):
            raise ValueError(f"expected {len(self.sizes)} argument groups, got {len(groups)}")
        for k, values in enumerate(groups):
            self.load(k, values)
        return self.evaluate_loaded()

    def bind_rest(self, *rest, copy: bool = True):
        """x -> f(x, *rest): the later argument groups fixed (in buffers of its own); the fast call.

        With ``copy=False`` the call returns its own output buffer (a row or column as a flat array),
        which the next call overwrites: for a caller that copies the result at once (scipy's ``odeint``).
        """
        if len(rest) != len(self.sizes) - 1:
            raise ValueError(f"expected {len(self.sizes) - 1} fixed argument groups, got {len(rest)}")
        f = self.copy()
        for k, values in enumerate(rest, start=1):
            f.load(k, values)
        x, n, out, call, pointers = f._inputs[0], f.sizes[0], f._out, f._f, f._pointers
        if not copy:
            flat = out.reshape(-1) if 1 in out.shape else out  # a view of the buffer

            def evaluate_into_buffer(values) -> np.ndarray:
                x[:] = values
                if call(*pointers):
                    raise ValueError(f"inputs must be finite, got {list(x)} and {[list(a) for a in f._inputs[1:]]}")
                return flat

            return evaluate_into_buffer

        def evaluate(values) -> np.ndarray:
            try:
                x[:] = values
            except (ValueError, TypeError) as exc:
                raise ValueError(f"argument 0 must be {n} numbers, got {values!r}") from exc
            if call(*pointers):
                raise ValueError(f"inputs must be finite, got {list(x)} and {[list(a) for a in f._inputs[1:]]}")
            return out.copy()

        return evaluate


class FlatMathMatrix:
    """f(*groups) -> matrix, by flat Python with ``math`` after cse (no compiler needed)."""

    kind = "math"

    def __init__(self, expr: sp.Matrix, args: Sequence[Sequence[sp.Symbol]]):
        expr = sp.Matrix(expr)
        self.shape = expr.shape
        groups = _groups(args)
        self.sizes = [len(g) for g in groups]
        self._f = sp.lambdify(groups, list(expr), modules="math", cse=True)

    def __call__(self, *groups) -> np.ndarray:
        if len(groups) != len(self.sizes):
            raise ValueError(f"expected {len(self.sizes)} argument groups, got {len(groups)}")
        values = []
        for k, g in enumerate(groups):
            try:
                g = [float(x) for x in np.ravel(g)]
            except (ValueError, TypeError) as exc:
                raise ValueError(f"argument {k} must be {self.sizes[k]} numbers, got {g!r}") from exc
            if len(g) != self.sizes[k]:
                raise ValueError(f"argument {k} must be {self.sizes[k]} numbers, got {len(g)}")
            if not all(math.isfinite(x) for x in g):
                raise ValueError(f"inputs must be finite, got {g}")
            values.append(g)
        return np.array(self._f(*values), dtype=float).reshape(self.shape)


def fast_matrix_function(expr: sp.Matrix, args: Sequence[Sequence[sp.Symbol]], prefer: str = "C"):
    """The compiled C function when a compiler works (``prefer="C"``), else the flat ``math`` one."""
    if prefer not in ("C", "math"):
        raise ValueError(f"prefer must be 'C' or 'math', got {prefer!r}")
    if prefer == "C":
        try:
            return CompiledMatrix(expr, args)
        except (RuntimeError, OSError):
            pass
    return FlatMathMatrix(expr, args)
