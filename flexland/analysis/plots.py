"""matplotlib figures of results (Agg backend, files only)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402



def _label_scale(results: dict, ch: str):
    """(axis label, SI -> plotted scale) from the channel's declaration (unit as fallback)."""
    for res in results.values():
        spec = getattr(res, "specs", {}).get(ch)
        if spec is not None and spec.display:
            label, scale = spec.display
            if spec.count:  # family member: "strut force 2 [kN]"
                name, _, unit = label.partition(" [")
                label = f"{name} {spec.members().index(ch) + 1} [{unit}"
            return label, scale
        if ch in res.units:
            return f"{ch} [{res.units[ch]}]", 1.0
    return ch, 1.0


def plot_channels(results: dict, path: str | Path, channels=(), title: str = "",
                  t_max_s: float | None = None,
                  zoom_s: float | None = None) -> Path:
    """Overlay ``results`` ({label: Result}) channel by channel, one panel row each; with
    ``zoom_s`` a left column shows the impact window 0..zoom_s beside the whole run."""
    channels = list(channels) or list(next(iter(results.values())).channels)[:4]
    ncol = 2 if zoom_s else 1
    fig, axes = plt.subplots(len(channels), ncol, figsize=(7.5 * (1 + 0.6 * (ncol - 1)),
                             2.1 * len(channels)), sharex="col", squeeze=False)
    for row, ch in zip(axes, channels):
        label, scale = _label_scale(results, ch)
        for ax in row:
            for name, res in results.items():
                if ch in res.channels:
                    ax.plot(res.time_s * 1e3, res.channels[ch] * scale, label=name, lw=1.1)
            ax.grid(alpha=0.3)
        row[0].set_ylabel(label, fontsize=8)
    axes[0][-1].legend(fontsize=8, loc="best")
    for ax in axes[-1]:
        ax.set_xlabel("time after touchdown [ms]")
    if zoom_s:
        axes[-1][0].set_xlim(0, zoom_s * 1e3)
        axes[0][0].set_title(f"impact window (first {zoom_s * 1e3:.0f} ms)", fontsize=9)
        axes[0][1].set_title("whole run", fontsize=9)
    if t_max_s:
        axes[-1][-1].set_xlim(0, t_max_s * 1e3)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return Path(path)
