"""What a figure function returns, and the one place figures are saved."""
import os
from dataclasses import dataclass, field

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


@dataclass
class Figure:
    name: str           # file stem, also the anchor on the page
    title: str
    caption: str = ""
    file: str = ""      # PNG file name in the report directory, empty when not available
    reason: str = ""    # why it is not available

    @property
    def available(self):
        return bool(self.file)


@dataclass
class Fit:
    quantity: str
    value: float
    uncertainty: str    # "± 0.01", "[0.9, 1.2] (95%)", or "—"
    unit: str
    source: str         # the input file(s)
    note: str = ""


@dataclass
class Section:
    title: str
    figures: list = field(default_factory=list)


def missing(name, title, reason):
    return Figure(name=name, title=title, reason=reason)


def new(panels=1, width=6.4, height=4.4):
    fig, axes = plt.subplots(1, panels, figsize=(width * panels if panels > 1 else width, height), squeeze=False)
    return fig, list(axes[0])


def grid(rows, cols, width=5.0, height=4.2):
    """A rows x cols figure; returns the figure and the axes as a list of rows."""
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False)
    return fig, [list(r) for r in axes]


def save(fig, outdir, name, title, caption):
    """Writes NAME.png into outdir (through a temporary file) and closes the figure."""
    fig.tight_layout()
    final = os.path.join(outdir, name + ".png")
    tmp = os.path.join(outdir, "." + name + ".tmp.png")
    fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    os.replace(tmp, final)
    return Figure(name=name, title=title, caption=caption, file=name + ".png")


def uncertainty(stderr):
    import math
    return "—" if stderr is None or not math.isfinite(stderr) else f"± {stderr:.3g}"
