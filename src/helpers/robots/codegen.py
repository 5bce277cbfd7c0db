"""Fast numeric evaluation of a symbolic matrix: common subexpressions written out as C or as flat Python.

sympy derives once; ``lambdify`` gives a numpy function that costs about 10 us a call for the 3R's
M(q), mostly numpy's array building. The same entries, after common-subexpression elimination
(``sympy.cse``), can be written as

* C (``sympy.ccode``): ``int f(const double *x_0, ..., double *out)``, one flat input array per
  argument group (e.g. q, then the parameters), the entries row by row into ``out``; it returns 1
  when an input is not finite. ``compile_function`` compiles it once with the system C compiler,
  wrapped as a CPython extension: a builtin ``f(*groups) -> array``;
* flat Python with ``math`` (``lambdify(modules="math")``), the fallback when no compiler is found.

Both are exposed by ``fast_matrix_function`` with the same call: ``f(*groups) -> np.ndarray``.
``RobotModel.M_function`` (in ``lagrange``) uses it as an additional fast path beside ``M_num``.
"""
from __future__ import annotations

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
# -O1, not -O2: on straight-line code after cse the calls cost the same within a few per cent (the Puma
# 560's M, c, g: 1.00, 1.00, 0.50 us against 0.97, 0.99, 0.47, CPU time of 100,000 calls), and they
# compile in three quarters of the time (M: 0.39 against 0.51 s of CPU), which is a 6R's first M_num.
OPTIMIZE = "-O1"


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


def compile_shared_library(units: Sequence[tuple[str, Sequence[str]]], stem: str) -> Path:
    """Compile C sources to the shared library ``stem``.so once (a cached file of that name is kept:
    ``stem`` carries the hash of what it is built from); its path.

    ``units`` are (text, compiler flags) pairs, e.g. an extension module's compute code and its wrapper
    with Python's include folders: they are compiled at the same time, one compiler each, then linked
    (the wrapper's headers cost about as long to read as a 6R's M takes to compile)."""
    cc = compiler()
    if cc is None:
        raise RuntimeError("no C compiler found (set $CC)")
    digest = stem
    folder = _cache_dir()
    library = folder / f"{digest}.so"
    if library.exists():
        return library
    tag = f"{digest}_{os.getpid()}"
    c_files = [folder / f"{tag}_{k}.c" for k in range(len(units))]
    objects = [c.with_suffix(".o") for c in c_files]
    partial = folder / f"{tag}.so"
    try:
        for c_file, (text, _) in zip(c_files, units):
            c_file.write_text(text)
        running = [subprocess.Popen([cc, OPTIMIZE, "-fPIC", "-c", *flags, "-o", str(o), str(c)], stderr=subprocess.PIPE, text=True)
                   for c, o, (_, flags) in zip(c_files, objects, units)]
        errors = [job.communicate()[1] for job in running]
        if any(job.returncode for job in running):
            raise RuntimeError(f"C compilation failed: {' '.join(errors).strip()[:2000]}")
        result = subprocess.run([cc, "-shared", "-o", str(partial), *map(str, objects), "-lm"], capture_output=True, text=True)
        if result.returncode != 0:
            raise RuntimeError(f"C compilation failed: {result.stderr.strip()[:2000]}")
    finally:
        for f in (*c_files, *objects):
            f.unlink(missing_ok=True)
    os.replace(partial, library)  # atomic: a concurrent build of the same source is harmless
    return library


# A compiled function as a Python function of its own: the C above wrapped in a CPython extension.
# ctypes costs about 1.2 us a call with its copies in and out (more than the 3R's whole M); a builtin
# reads its arguments in place and writes its result straight into a new array, for about 0.1 us.
_EXTENSION = r"""
#define PY_SSIZE_T_CLEAN
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <Python.h>
#include <numpy/arrayobject.h>

/* x's n numbers: a float64 array of shape (n,) in place, else a list or tuple of Python numbers
   copied into buffer. 0 when read; -1 (no exception set) for any other form or length. */
static int read_numbers(PyObject *x, Py_ssize_t n, double *buffer, const double **numbers) {
  if (PyArray_CheckExact(x)) {
    PyArrayObject *a = (PyArrayObject *)x;
    if (PyArray_TYPE(a) != NPY_DOUBLE || PyArray_NDIM(a) != 1 || PyArray_DIM(a, 0) != n || !PyArray_ISCARRAY_RO(a))
      return -1;
    *numbers = (const double *)PyArray_DATA(a);
    return 0;
  }
  if (!PyList_CheckExact(x) && !PyTuple_CheckExact(x)) return -1;
  if (PySequence_Fast_GET_SIZE(x) != n) return -1;
  PyObject **items = PySequence_Fast_ITEMS(x);
  for (Py_ssize_t i = 0; i < n; ++i) {
    PyObject *item = items[i];
    if (PyFloat_Check(item)) buffer[i] = PyFloat_AS_DOUBLE(item);
    else if (PyLong_Check(item) && !PyBool_Check(item)) {
      buffer[i] = PyLong_AsDouble(item);
      if (buffer[i] == -1.0 && PyErr_Occurred()) { PyErr_Clear(); return -1; }
    } else return -1;
  }
  *numbers = buffer;
  return 0;
}

static PyObject *call(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
  static const Py_ssize_t sizes[] = {@SIZES@};
  double buffer[@TOTAL@ + 1];
  const double *x[@GROUPS@];
  npy_intp dims[] = {@DIMS@};
  if (nargs != @GROUPS@) return PyErr_Format(PyExc_TypeError, "@NAME@ takes %d arguments, got %zd", @GROUPS@, nargs);
  for (Py_ssize_t k = 0, offset = 0; k < @GROUPS@; offset += sizes[k], ++k)
    if (read_numbers(args[k], sizes[k], buffer + offset, &x[k]))
      return PyErr_Format(PyExc_TypeError, "argument %zd of @NAME@ must be %zd numbers (a float array or a list)", k, sizes[k]);
  PyObject *out = PyArray_SimpleNew(@NDIM@, dims, NPY_DOUBLE);
  if (out == NULL) return NULL;
  if (@NAME@(@ARGUMENTS@, (double *)PyArray_DATA((PyArrayObject *)out))) {
    Py_DECREF(out);
    PyErr_SetString(PyExc_ValueError, "inputs of @NAME@ must be finite");
    return NULL;
  }
  return out;
}

static PyMethodDef methods[] = {{"@NAME@", (PyCFunction)(void (*)(void))call, METH_FASTCALL, "@NAME@(*groups) -> array"}, {NULL, NULL, 0, NULL}};
static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "@MODULE@", NULL, -1, methods};
PyMODINIT_FUNC PyInit_@MODULE@(void) { import_array(); return PyModule_Create(&module); }
"""


def _python_headers() -> list[str]:
    """-I flags for Python's and numpy's C headers."""
    import sysconfig

    return [f"-I{sysconfig.get_paths()['include']}", f"-I{np.get_include()}"]


def compile_function(source: str, name: str, sizes: Sequence[int], shape: tuple[int, ...]):
    """``name(*groups) -> array of shape``: the C function ``int name(const double *x_0, ..., double
    *out)`` of ``source`` (one group of ``sizes[k]`` numbers per argument, 1 returned for a non-finite
    input) compiled with a CPython wrapper into an extension module, once (cached by the hash of the
    source, Python's and numpy's versions). An argument is a float64 array of its size, read in place,
    or a list or tuple of numbers; any other form or length raises TypeError, a non-finite entry
    ValueError: the callers check and name their inputs on that path (``helpers.robots.checks``).
    RuntimeError without a C compiler or the Python headers."""
    import importlib.machinery
    import importlib.util
    import sys

    fill = {"SIZES": ", ".join(str(n) for n in sizes), "TOTAL": str(sum(sizes)), "GROUPS": str(len(sizes)),
            "DIMS": ", ".join(str(n) for n in shape), "NDIM": str(len(shape)), "NAME": name,
            "ARGUMENTS": ", ".join(f"x[{k}]" for k in range(len(sizes)))}
    wrapper = _EXTENSION
    for key, value in fill.items():
        wrapper = wrapper.replace(f"@{key}@", value)
    versions = f"/* Python {sys.version.split()[0]}, numpy {np.__version__}, {OPTIMIZE} */\n"
    declaration = f"int {name}({', '.join(['const double *'] * len(sizes))}, double *);\n"
    module = "r2_" + hashlib.sha256((versions + source + wrapper).encode()).hexdigest()[:20]
    path = compile_shared_library([(source, ()), (versions + declaration + wrapper.replace("@MODULE@", module), _python_headers())],
                                  module)
    if module not in sys.modules:
        loader = importlib.machinery.ExtensionFileLoader(module, str(path))
        spec = importlib.util.spec_from_file_location(module, str(path), loader=loader)
        sys.modules[module] = importlib.util.module_from_spec(spec)
        loader.exec_module(sys.modules[module])
    return getattr(sys.modules[module], name)


class CompiledMatrix:
    """f(*groups) -> matrix, by the compiled C function (a builtin of its own: ``compile_function``)."""

    kind = "C"

    def __init__(self, expr: sp.Matrix, args: Sequence[Sequence[sp.Symbol]]):
        expr = sp.Matrix(expr)
        self.shape = expr.shape
        self.sizes = [len(g) for g in _groups(args)]
        self._f = compile_function(c_source(expr, args), "f", self.sizes, self.shape)

    def checked(self, groups) -> list[np.ndarray]:
        """Each argument group as a float array of its size, finite; else a ValueError that names it."""
        if len(groups) != len(self.sizes):
            raise ValueError(f"expected {len(self.sizes)} argument groups, got {len(groups)}")
        arrays = []
        for k, (values, n) in enumerate(zip(groups, self.sizes)):
            try:
                x = np.ascontiguousarray(np.asarray(values, dtype=float).reshape(-1))
            except (ValueError, TypeError):
                x = None
            if x is None or x.shape != (n,):
                raise ValueError(f"argument {k} must be {n} numbers, got {values!r}")
            if not np.isfinite(x).all():
                raise ValueError(f"inputs must be finite, got {list(x)} in argument {k}")
            arrays.append(x)
        return arrays

    def __call__(self, *groups) -> np.ndarray:
        try:
            return self._f(*groups)
        except (TypeError, ValueError):  # another form of input, or a wrong one: checked, converted
            return self._f(*self.checked(groups))

    def bind_rest(self, *rest, flat: bool = False):
        """x -> f(x, *rest): the later argument groups fixed (checked once); the fast call. With
        ``flat=True`` a vector comes back of shape (n,), as scipy's ``odeint`` wants it."""
        rest = self.checked([np.zeros(self.sizes[0]), *rest])[1:]
        f = self._f
        if flat and 1 in self.shape:
            def evaluate(x) -> np.ndarray:
                try:
                    return f(x, *rest).reshape(-1)
                except (TypeError, ValueError):
                    return f(*self.checked([x, *rest])).reshape(-1)
        else:
            def evaluate(x) -> np.ndarray:
                try:
                    return f(x, *rest)
                except (TypeError, ValueError):
                    return f(*self.checked([x, *rest]))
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
