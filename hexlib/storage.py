"""Results on disk without pickle: npz (``allow_pickle=False``) plus JSON metadata, written atomically.

A result file holds named arrays and one JSON document (``__meta__``, stored as a 0-d unicode array,
so it loads with ``allow_pickle=False``). Writes go to a temporary file in the same folder and are
renamed into place, so a kill at any moment leaves either the old file or the new one.
"""
from __future__ import annotations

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
    """Write ``arrays`` and the JSON-able ``meta`` to ``path`` atomically (see ``_atomic_write``)."""
    for key, value in arrays.items():
        if np.asarray(value).dtype == object:
            raise ValueError(f"array {key!r} has dtype object; results must be plain numeric or string arrays")
    payload = {META_KEY: np.array(json.dumps(meta, sort_keys=True)), **{k: np.asarray(v) for k, v in arrays.items()}}
    return _atomic_write(path, lambda f: np.savez(f, **payload), durable)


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
        meta = json.loads(str(arrays.pop(META_KEY)))
    except json.JSONDecodeError as err:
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
#: units, the pipeline that runs the notebooks, the report and its site, progress bars, timing, plots, video
#: and the notebook's explorer. Editing them keeps results current.
NOT_IN_FINGERPRINT = frozenset({"bench", "__main__.py", "cli.py", "readout.py", "reproduce.py", "report.py", "site.py",
                                "progress.py", "timing.py", "plots.py", "render.py", "explorer.py"})


def code_fingerprint(package: "Path | str | None" = None) -> str:
    """A hash of the code that computes results: hexlib's source, model and data files, and ``environment.lock``.

    A result file written by other code (another simulator model, optimiser, maze layout or set of pinned
    packages) carries another fingerprint and is recomputed rather than reused. Python files count by
    their syntax tree without docstrings, so comments, docstrings and layout do not; the modules in
    :data:`NOT_IN_FINGERPRINT` compute no results and are left out.

    Args:
        package: the hexlib package folder to hash (default: this one); ``environment.lock`` is looked
            for beside it.

    Returns:
        16 hex digits of a SHA-256 over the files' paths and contents.
    """
    if package is None:
        return _own_fingerprint()
    return _fingerprint(Path(package).resolve())


@functools.lru_cache(maxsize=1)
def _own_fingerprint() -> str:
    return _fingerprint(Path(__file__).resolve().parent)


def _fingerprint(package: Path) -> str:
    files = sorted(p for p in package.rglob("*") if p.suffix in (".py", ".xml", ".json")
                   and not ({"__pycache__"} | NOT_IN_FINGERPRINT) & set(p.relative_to(package).parts))
    lock = package.parent / "environment.lock"
    digest = hashlib.sha256()
    for path in files + ([lock] if lock.exists() else []):
        content = _code_of(path.read_text()) if path.suffix == ".py" else path.read_bytes()
        digest.update(path.relative_to(package.parent).as_posix().encode() + b"\0" + content + b"\0")
    return digest.hexdigest()[:16]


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
    """Versions of hexlib, MuJoCo, numpy, scipy and scikit-learn, the git commit, plus ``extra``."""
    import mujoco
    import scipy
    import sklearn

    import hexlib

    return {"hexlib": hexlib.__version__, "mujoco": mujoco.__version__, "numpy": np.__version__,
            "scipy": scipy.__version__, "scikit-learn": sklearn.__version__, "git_commit": git_commit(), **extra}
