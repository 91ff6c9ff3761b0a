"""Results on disk without pickle: npz (``allow_pickle=False``) plus JSON metadata, written atomically.

A result file holds named arrays and one JSON document (``__meta__``, stored as a 0-d unicode array,
so it loads with ``allow_pickle=False``). Writes go to a temporary file in the same folder and are
renamed into place, so a kill at any moment leaves either the old file or the new one.
"""
from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import os
import subprocess
import tempfile
from pathlib import Path

import numpy as np

META_KEY = "__meta__"


class ResultFileError(ValueError):
    """A result file that cannot be read: corrupt, truncated or not ours. The message names it."""


def _atomic_write(path: Path, write, durable: bool = True) -> Path:
    """Write via a temporary file and ``os.replace``: a killed process leaves the old or the new file.

    ``durable`` also flushes to disk before the rename (survives a power cut, costs milliseconds).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; results are ordinary files
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            if durable:
                f.flush()
                os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def save_bytes(path: "str | Path", data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (see ``_atomic_write``), e.g. a rendered figure."""
    return _atomic_write(path, lambda f: f.write(data))


def save_npz(path: "str | Path", meta: dict, durable: bool = True, **arrays) -> Path:
    """Write ``arrays`` and the JSON-able ``meta`` to ``path`` atomically (see ``_atomic_write``).

    Compressed (``np.savez_compressed``), with ``meta`` as its UTF-8 bytes (a uint8 array): as a numpy
    string it took four bytes a character, and metadata was most of what ``data/`` held.
    """
    for key, value in arrays.items():
        if np.asarray(value).dtype == object:
            raise ValueError(f"array {key!r} has dtype object; results must be plain numeric or string arrays")
    text = json.dumps(meta, sort_keys=True).encode("utf-8")
    payload = {META_KEY: np.frombuffer(text, dtype=np.uint8), **{k: np.asarray(v) for k, v in arrays.items()}}
    return _atomic_write(path, lambda f: np.savez_compressed(f, **payload), durable)


def _meta_text(entry: np.ndarray) -> str:
    """The JSON of a file's metadata entry: UTF-8 bytes, or a numpy string in files written before."""
    return entry.tobytes().decode("utf-8") if entry.dtype == np.uint8 else str(entry)


def load_npz(path: "str | Path") -> tuple[dict, dict[str, np.ndarray]]:
    """Read a file written by :func:`save_npz`.

    Returns:
        (meta, arrays).

    Raises:
        ResultFileError: the file is missing, truncated, corrupt or has no metadata; names the file.
    """
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except FileNotFoundError:
        raise ResultFileError(f"result file {path} does not exist") from None
    except Exception as err:  # zipfile.BadZipFile, ValueError, EOFError, OSError...
        raise ResultFileError(f"result file {path} is corrupt or truncated ({type(err).__name__}: {err})") from None
    if META_KEY not in arrays:
        raise ResultFileError(f"result file {path} has no {META_KEY} entry: not written by hexlib.storage")
    try:
        meta = json.loads(_meta_text(arrays.pop(META_KEY)))
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise ResultFileError(f"result file {path} has unreadable metadata: {err}") from None
    return meta, arrays


def save_json(path: "str | Path", doc: dict) -> Path:
    """Write ``doc`` as indented JSON, atomically."""
    text = json.dumps(doc, indent=2, sort_keys=False, default=json_default) + "\n"
    return _atomic_write(path, lambda f: f.write(text.encode()))


def load_json(path: "str | Path") -> dict:
    """Read a JSON document; a clear error naming the file if it is not one."""
    path = Path(path)
    try:
        return json.loads(path.read_text())
    except FileNotFoundError:
        raise ResultFileError(f"file {path} does not exist") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise ResultFileError(f"file {path} is not valid JSON ({err})") from None


def json_default(value):
    """``json.dumps``'s ``default`` for numpy scalars and arrays (as Python numbers and lists)."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


def git_commit(root: "Path | str | None" = None) -> str:
    """The repository's HEAD commit, with ``-dirty`` if the code differs from it; "unknown" outside git.

    Only the code counts — ``hexlib/`` and ``environment.lock`` — not results, notebooks or docs: a run
    that rewrites ``data/`` (``reproduce --fresh``) is still computed by the committed code.

    Args:
        root: the repository (default: the one this hexlib lies in).
    """
    root = Path(root) if root is not None else Path(__file__).resolve().parents[1]
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True,
                              check=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--", "hexlib",
                                "environment.lock"], cwd=root, capture_output=True, text=True, timeout=10).stdout.strip()
        return head + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


#: Parts of hexlib that never change a result's numbers: benchmarks, the command line and its readable
#: units, the pipeline that runs the notebooks, the report, its site and the claims-file reader, progress bars,
#: timing, plots, video, the notebook's explorer, and the experiment registry (it names experiments, their
#: notebooks and figures; what a task computes is in its config). Editing them keeps results current.
NOT_IN_FINGERPRINT = frozenset({"bench", "__main__.py", "cli.py", "readout.py", "reproduce.py", "report", "site.py",
                                "claims_file.py", "progress.py", "timing.py", "plots.py", "render.py", "explorer.py",
                                "registry.py"})
DATA_SUFFIXES = (".xml", ".json")
#: Data files that are part of the code a module runs: the micro robot's MJCF and the scene robot's table of
#: constants (``robot/assets``). Maze layouts are inputs (:data:`INPUT_FOLDERS`): a maze task's configuration
#: carries its layout's digest instead.
MODEL_SUFFIXES = (".xml", ".json")
INPUT_FOLDERS = frozenset({"mazes"})


def code_fingerprint(package: "Path | str | None" = None) -> str:
    """A hash of all the code that computes results: hexlib's source, model and data files, and ``environment.lock``.

    Python files count by their syntax tree without docstrings, so comments, docstrings and layout do
    not; the modules in :data:`NOT_IN_FINGERPRINT` compute no results and are left out. Results are keyed
    on the narrower :func:`module_fingerprint` of the module that computes them.

    Args:
        package: the hexlib package folder to hash (default: this one); ``environment.lock`` is looked
            for beside it.

    Returns:
        16 hex digits of a SHA-256 over the files' paths and contents.
    """
    package = _package(package)
    files = sorted(p for p in package.rglob("*") if p.suffix in (".py",) + DATA_SUFFIXES and _counts(package, p))
    return _digest(package, files)


def module_fingerprint(module: str, package: "Path | str | None" = None) -> str:
    """A hash of the code a module runs: the module, every hexlib module it imports (transitively, lazy
    imports inside functions included) with their packages' ``__init__``, the model files in those
    packages' data folders (the MJCF) and ``environment.lock``.

    An experiment's results carry the fingerprint of the module its tasks live in, so editing the maze
    planner recomputes notebook 07 alone, while editing :mod:`hexlib.bo` recomputes everything that
    optimises with it. Docstrings, comments and the modules of :data:`NOT_IN_FINGERPRINT` count for
    nothing, as in :func:`code_fingerprint`.

    Args:
        module: dotted name, e.g. ``"hexlib.experiments.maze"``.
        package: the hexlib package folder (default: this one).

    Returns:
        16 hex digits.

    Raises:
        ValueError: ``module`` is not a module of that package.
    """
    package = _package(package)
    return _module_fingerprint(module, package, _tree_key(package))


@functools.lru_cache(maxsize=256)
def _module_fingerprint(module: str, package: Path, _key) -> str:
    if _module_file(module, package) is None:
        raise ValueError(f"module must be a module of {package}; got {module!r}")
    modules = _closure(module, package)
    files = {f for m in modules for f in [_module_file(m, package)] if f is not None and _counts(package, f)}
    for folder in {f.parent for f in files}:  # model files in a package's data folders (robot/assets)
        files |= {p for sub in folder.iterdir()
                  if sub.is_dir() and not (sub / "__init__.py").exists() and sub.name not in INPUT_FOLDERS
                  for p in sub.rglob("*") if p.suffix in MODEL_SUFFIXES and _counts(package, p)}
    return _digest(package, sorted(files))


def _package(package) -> Path:
    return Path(__file__).resolve().parent if package is None else Path(package).resolve()


def _tree_key(package: Path) -> tuple:
    """Changes whenever a file of the package changes (the cache key of a fingerprint)."""
    return tuple(sorted((str(p), p.stat().st_mtime_ns, p.stat().st_size) for p in package.rglob("*")
                        if p.suffix in (".py",) + DATA_SUFFIXES))


def _counts(package: Path, path: Path) -> bool:
    return not ({"__pycache__"} | NOT_IN_FINGERPRINT) & set(path.relative_to(package).parts)


def _digest(package: Path, files: list[Path]) -> str:
    lock = package.parent / "environment.lock"
    digest = hashlib.sha256()
    for path in files + ([lock] if lock.exists() else []):
        digest.update(path.relative_to(package.parent).as_posix().encode() + b"\0" + _content(path, _stamp(path)) + b"\0")
    return digest.hexdigest()[:16]


def _stamp(path: Path) -> tuple:
    st = path.stat()
    return (st.st_mtime_ns, st.st_size)


@functools.lru_cache(maxsize=1024)
def _content(path: Path, _stamp: tuple) -> bytes:
    """What a file contributes to a fingerprint: Python by its syntax tree without docstrings, else its bytes."""
    return _code_of(path.read_text()) if path.suffix == ".py" else path.read_bytes()


def _module_file(module: str, package: Path) -> Path | None:
    """The source file of a dotted hexlib module name (a package's ``__init__.py``), or None."""
    parts = module.split(".")
    if parts[0] != package.name:
        return None
    base = package.joinpath(*parts[1:])
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


def _closure(module: str, package: Path) -> set[str]:
    """``module`` and every hexlib module it imports, transitively, with the packages on the way."""
    seen, todo = set(), [module]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        parts = name.split(".")
        todo += [".".join(parts[:k]) for k in range(1, len(parts))]  # importing a.b.c runs a and a.b
        path = _module_file(name, package)
        if path is None:
            continue
        todo += _imports(path, _stamp(path), name)
    return {m for m in seen if _module_file(m, package) is not None}


@functools.lru_cache(maxsize=1024)
def _imports(path: Path, _stamp: tuple, name: str) -> tuple[str, ...]:
    """Every module name the file of module ``name`` imports (relative imports resolved; may name attributes)."""
    import ast

    parts = name.split(".")
    is_pkg = path.name == "__init__.py"
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = parts if is_pkg else parts[:-1]
                base = ".".join(anchor[:len(anchor) - node.level + 1] + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            out.append(base)
            out += [f"{base}.{a.name}" for a in node.names]  # "from hexlib.bo import gp" imports a module
    return tuple(out)


def _code_of(source: str) -> bytes:
    """A module's syntax tree without its docstrings: comments, docstrings and layout change no result."""
    import ast

    tree = ast.parse(source)
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)) and body
                and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)):
            node.body = body[1:] or [ast.Pass()]
    return ast.dump(tree, include_attributes=False).encode()


def provenance(**extra) -> dict:
    """Versions of hexlib, MuJoCo, numpy, scipy and scikit-learn, the git commit, the machine, plus ``extra``."""
    import mujoco
    import scipy
    import sklearn

    import hexlib

    return {"hexlib": hexlib.__version__, "mujoco": mujoco.__version__, "numpy": np.__version__,
            "scipy": scipy.__version__, "scikit-learn": sklearn.__version__, "git_commit": git_commit(),
            "machine": machine(), **extra}


@functools.lru_cache(maxsize=1)
def machine() -> dict:
    """What computed a result: CPU model and cores, the BLAS library with its version and kernel, and numpy's
    SIMD baseline and the dispatched features this CPU has.

    Trials are bit-identical on every x86-64 CPU (:mod:`hexlib.libm`); the optimisers' GP fits go through
    LAPACK and OpenBLAS's kernels, so their last bits depend on these.
    """
    import platform

    from threadpoolctl import threadpool_info

    cpu = platform.processor() or platform.machine()
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    blas = [{k: lib.get(k) for k in ("internal_api", "version", "architecture", "threading_layer")}
            for lib in threadpool_info() if lib.get("user_api") == "blas"]
    try:
        from numpy._core._multiarray_umath import __cpu_baseline__, __cpu_dispatch__, __cpu_features__
    except ImportError:  # numpy < 2
        from numpy.core._multiarray_umath import __cpu_baseline__, __cpu_dispatch__, __cpu_features__
    return {"cpu": cpu, "cores": os.cpu_count(), "architecture": platform.machine(), "blas": blas,
            "numpy_simd_baseline": list(__cpu_baseline__),
            "numpy_simd_dispatched": [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]}
