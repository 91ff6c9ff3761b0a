"""The package front door: ``import hexlib.bo`` is the optimisers alone."""

import subprocess
import sys


def _modules_after(statement: str) -> set[str]:
    code = f"import sys; {statement}; print(' '.join(sorted(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    return set(out.split())


def test_import_hexlib_bo_loads_neither_mujoco_nor_the_simulator():
    loaded = _modules_after("import hexlib.bo")
    assert "mujoco" not in loaded
    assert not {"hexlib.sim", "hexlib.robot", "hexlib.cpg", "hexlib.profiles"} & loaded
    assert "hexlib.bo.optimizer" in loaded


def test_hexlib_still_offers_its_names_and_sets_the_gl_backend_before_mujoco():
    code = ("import os; os.environ.pop('MUJOCO_GL', None); import hexlib; "
            "assert os.environ['MUJOCO_GL'] == 'egl' and 'mujoco' not in sys.modules; "
            "assert hexlib.__version__ and callable(hexlib.resolve_budget) and 'mujoco' not in sys.modules; "
            "assert callable(hexlib.evaluate) and 'mujoco' in sys.modules; "
            "from hexlib import Trial, param_bounds; assert hexlib.sim.Trial is Trial")
    loaded = _modules_after(code)
    assert "hexlib.sim" in loaded
