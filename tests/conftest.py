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


def coarse_part_overrides(spec, case, out_dir: Path, factor: float = 2.0) -> dict:
    """Overrides pointing the spec's part keys at copies of the case's part files with a mesh
    ``factor`` times coarser (same section and material), so a test session reduces them in
    seconds. Parts without ``mesh_size_m`` are left as they are."""
    import tomllib

    from flexland.systems.spec import get_dotted

    out = {}
    for key in spec.part_keys:
        value = get_dotted(case, key)
        if not value:
            continue
        src = Path(value) if Path(value).is_absolute() else Path(case.source_dir) / value
        text = src.read_text()
        size = tomllib.loads(text).get("mesh_size_m")
        if size is None:
            continue
        lines = [f"mesh_size_m = {size * factor!r}" if ln.split("=")[0].strip() == "mesh_size_m"
                 else ln for ln in text.splitlines()]
        dst = out_dir / f"{key.replace('.', '_')}_{src.name}"
        dst.write_text("\n".join(lines) + "\n")
        out[key] = str(dst)
    return out
