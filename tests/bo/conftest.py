import json

import numpy as np
import pytest


@pytest.fixture
def save_from_before(tmp_path):
    """``save_from_before(opt, *names)``: the path of ``opt``'s save as made before the options ``names`` existed."""
    def write(opt, *names):
        opt.save(tmp_path / "new.npz")
        data = dict(np.load(tmp_path / "new.npz"))
        meta = json.loads(str(data["meta"]))
        for name in names:
            del meta["params"][name]
        data["meta"] = np.array(json.dumps(meta))
        np.savez(tmp_path / "old.npz", **data)
        return tmp_path / "old.npz"
    return write
