"""Issue 16 (perf5): table of a ``benchmarks/lander_ab.py`` result file.

Per variant: CPU s of every repeat, the ratio of its fastest repeat to the fastest repeat of
the rigid variant (``RIGID``, default ``rigid_flex_settings``: the rigid model at the flexible
solver settings, equal-settings ratio), steps / Newton iterations / Jacobians of the first
repeat, and the largest relative change of the four headline peaks against (a) the stored
reference path (``benchmarks/reference_paths.json``, entry ``REF``) and (b) the variant
``BASE`` (default: the first variant of the file), with the peak that moved most.

    python benchmarks/perf5_summary.py AB.json [BASE] [RIGID] [REF] > TABLE.md

Not a bench_* module."""
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REF_DEFAULT = "rlv_all_legs_flexible_0.5s_ffrfconv"


def peak_change(a: dict, b: dict, skip: tuple = ()) -> tuple:
    ch = {k: abs(a[k] - b[k]) / abs(b[k]) for k in b if k not in skip}
    k = max(ch, key=ch.get)
    return ch[k], k


def cell(d: float, k: str) -> str:
    return f"{d:.2e} ({k.replace('peak_', '').replace('max_', '')}){' **>1%**' if d > 0.01 else ''}"


def table(ab: dict, base: str | None = None, rigid: str = "rigid_flex_settings", ref: str = REF_DEFAULT) -> str:
    var = ab["variants"]
    base = base or next(iter(var))
    refs = json.load(open(os.path.join(ROOT, "benchmarks", "reference_paths.json")))
    ref_peaks = refs[ref]["peaks"]
    t_end = {v["variant"].get("t_end", 0.5) for v in var.values()}
    rows = [f"exudyn fast module: {ab['exudyn_fast']}, {ab['repeats']} repeats, {ab['order']}, t_end {sorted(t_end)} s; "
            f"peaks: headline (accel, strut force, stroke, ground force); ratio = min CPU / min CPU of '{rigid}'",
            "",
            f"| variant | CPU s (repeats) | / rigid | steps / Newton / Jac | vs reference path `{ref}` | vs `{base}` "
            f"| vs `{base}` without the ground-force spike | energy err |",
            "|---|---|---|---|---|---|---|---|"]
    rig = var[rigid]["cpu_s_min"] if rigid in var else None
    for name, v in var.items():
        r0 = v["runs"][0]
        cpu = " / ".join(f"{c:.2f}" for c in v["cpu_s"])
        ratio = f"{v['cpu_s_min'] / rig:.2f}x" if rig else "-"
        if v["variant"].get("model", "flexible") == "rigid":
            rows.append(f"| {name} | {cpu} | {ratio} | {r0['steps']} / {r0['newton']} / {r0['jac']} | - | - | - "
                        f"| {r0['energy_error']:.4f} |")
            continue
        b0 = var[base]["runs"][0]["headline"]
        rows.append(f"| {name} | {cpu} | {ratio} | {r0['steps']} / {r0['newton']} / {r0['jac']} | "
                    f"{cell(*peak_change(r0['headline'], ref_peaks))} | {cell(*peak_change(r0['headline'], b0))} "
                    f"| {cell(*peak_change(r0['headline'], b0, ('peak_ground_force_n',)))} | {r0['energy_error']:.4f} |")
    return "\n".join(rows)


def main():
    if len(sys.argv) < 2 or not os.path.isfile(sys.argv[1]):
        print("usage: perf5_summary.py AB.json [BASE] [RIGID] [REF] (AB.json: benchmarks/lander_ab.py output)", file=sys.stderr)
        sys.exit(2)
    ab = json.load(open(sys.argv[1]))
    args = sys.argv[2:] + [None] * 3
    print(table(ab, args[0], args[1] or "rigid_flex_settings", args[2] or REF_DEFAULT))


if __name__ == "__main__":
    main()
