"""The benchmark suite's smoke mode: every benchmark runs, accuracy figures stay in bounds.
Speed figures are reported, never asserted."""
import json
import subprocess
import sys


def test_benchmark_smoke(tmp_path, repo):
    r = subprocess.run([sys.executable, "-m", "benchmarks", "--smoke", "--out", str(tmp_path)],
                       cwd=repo, capture_output=True, text=True, timeout=900)
    doc = json.loads((tmp_path / "benchmarks.json").read_text())
    assert r.returncode == 0, (doc["failures"], r.stderr[-3000:])
    assert {"machine", "versions", "figures"} <= set(doc)
    names = {f["name"] for f in doc["figures"]}
    assert "rig_scipy_over_exudyn_wall_ratio" in names
    for f in doc["figures"]:
        assert {"name", "value", "unit", "definition", "target"} <= set(f), f
    assert (tmp_path / "benchmarks.md").read_text().startswith("# flexland benchmarks")
