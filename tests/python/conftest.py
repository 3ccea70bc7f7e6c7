"""The ejtune module under test: the build tree's (CMake puts build/python on PYTHONPATH) or an
installed one (the install test puts the prefix's package directory there)."""
import os
import pathlib

import pytest

SOURCE = pathlib.Path(os.environ.get("EJTUNE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
DATA = pathlib.Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="session")
def ejtune():
    import ejtune as module
    return module


@pytest.fixture(scope="session")
def seed_arm(ejtune):
    return ejtune.load_arm(str(SOURCE / "arms" / "seed-3r.yaml"))
