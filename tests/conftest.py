import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(autouse=True, scope="session")
def _cache_dir(tmp_path_factory):
    # keep CB caches of a test session out of the work tree unless the caller chose a dir
    os.environ.setdefault("FLEXLAND_CACHE_DIR", str(tmp_path_factory.mktemp("cb_cache")))
    yield
