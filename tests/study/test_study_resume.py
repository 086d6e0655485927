"""A study killed with SIGKILL mid-run resumes with the same command and loses nothing."""
import json
import os
import signal
import subprocess
import time

from study_helpers import CASE, FLEXLAND, REPO, read_rows

N = 36


def _cmd(out, workers):
    return [*FLEXLAND, "sweep", str(CASE), "--lhs", str(N), "--seed", "5",
            "--vary", "drop.touchdown_velocity_m_s=1.5:2.5",
            "--vary", "carriage.mass_kg=1100:1500",
            "--set", "simulation.end_time_s=0.4", "--workers", str(workers), "--out", str(out)]


def _journal_lines(out):
    try:
        return (out / "journal.jsonl").read_bytes().count(b"\n")
    except FileNotFoundError:
        return 0


def test_sigkill_then_resume_equals_uninterrupted(tmp_path):
    killed = tmp_path / "killed"
    proc = subprocess.Popen(_cmd(killed, 1), cwd=REPO, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, start_new_session=True)
    deadline = time.monotonic() + 120
    while _journal_lines(killed) < 5 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.005)
    os.killpg(proc.pid, signal.SIGKILL)          # the CLI and its pool workers, no cleanup
    proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL, "the study finished before it could be killed"
    n_before = _journal_lines(killed)
    assert 5 <= n_before < N
    assert not (killed / "summary.csv").exists()  # final files only come at the end

    r = subprocess.run(_cmd(killed, 2), cwd=REPO, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    resumed = int(r.stdout.split(" resumed")[0].rsplit(" ", 1)[-1])
    assert resumed >= n_before - 1 and resumed >= 4    # a line cut by the kill may be dropped
    assert "ETA" in r.stderr or "<" in r.stderr           # tqdm progress with remaining time
    lines = (killed / "journal.jsonl").read_text().splitlines()
    samples = [json.loads(x)["sample"] for x in lines]
    assert sorted(samples) == list(range(N))              # none lost, none run twice

    ref = tmp_path / "ref"
    r2 = subprocess.run(_cmd(ref, 0), cwd=REPO, capture_output=True, text=True, timeout=300)
    assert r2.returncode == 0, r2.stderr[-2000:]
    a, b = read_rows(killed / "summary.csv"), read_rows(ref / "summary.csv")
    assert len(a) == N and a == b and all(row["status"] == "ok" for row in a)


def test_ctrl_c_writes_partial_results_then_resumes(tmp_path):
    out = tmp_path / "int"
    proc = subprocess.Popen(_cmd(out, 2), cwd=REPO, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while _journal_lines(out) < 3 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.005)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130 and "interrupted" in err
    status = [r["status"] for r in read_rows(out / "summary.csv")]
    assert len(status) == N and "pending" in status and status.count("ok") >= 3
    r = subprocess.run(_cmd(out, 2), cwd=REPO, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert [x["status"] for x in read_rows(out / "summary.csv")] == ["ok"] * N
