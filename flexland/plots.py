"""matplotlib figures of results (Agg backend, files only)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from flexland.metrics import G0  # noqa: E402

# channel -> (axis label, scale from SI to the plotted unit)
DISPLAY = {
    "accel": ("vertical acceleration [g]", 1.0 / G0),
    "strut_force": ("strut force [kN]", 1e-3),
    "stroke": ("buffer stroke [mm]", 1e3),
    "ground_force": ("footpad ground force [kN]", 1e-3),
}


def plot_channels(results: dict, path: str | Path, channels=("accel", "strut_force", "stroke",
                  "ground_force"), title: str = "", t_max_s: float | None = None) -> Path:
    """Overlay ``results`` ({label: Result}) channel by channel, one panel each."""
    fig, axes = plt.subplots(len(channels), 1, figsize=(7.5, 2.1 * len(channels)), sharex=True)
    for ax, ch in zip(axes, channels):
        label, scale = DISPLAY.get(ch.split("_")[0] if ch not in DISPLAY else ch, (ch, 1.0))
        for name, res in results.items():
            if ch in res.channels:
                ax.plot(res.time_s * 1e3, res.channels[ch] * scale, label=name, lw=1.2)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="best")
    axes[-1].set_xlabel("time after touchdown [ms]")
    if t_max_s:
        axes[-1].set_xlim(0, t_max_s * 1e3)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return Path(path)
