"""Shared by the plot scripts: every output file is written atomically (a temporary file in the
same directory, then renamed), so a killed or failed plot never leaves half a file; and the two
rules every tool applies to phase_diagram runs: which summaries count, and an ensemble's mean
with its standard error."""
import math
import os


def usable_run(summary):
    """A phase_diagram summary.json record that has a rate (not failed, not refused for its stroke)."""
    return (summary.get("status") not in (None, "failed", "stroke_too_wide") and
            summary.get("initial_rise_rate") is not None)


def mean_se(values):
    """(mean, standard error s / sqrt(n)); the error is nan for one value."""
    n = len(values)
    m = sum(values) / n
    if n < 2:
        return m, float("nan")
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1) / n)


def _temporary(path):
    return os.path.join(os.path.dirname(path) or ".", "." + os.path.basename(path) + ".tmp-%d" % os.getpid())


def save_atomically(fig, path, dpi, palette=False):
    """fig.savefig(path) atomically, then closes fig. palette=True reduces the PNG to 64 colours
    when Pillow is there (a quarter of the size, no visible change on scatter plots of discs)."""
    import matplotlib.pyplot as plt

    tmp = _temporary(path)
    try:
        fig.savefig(tmp, dpi=dpi, format="png")
        if palette:
            try:
                from PIL import Image

                with Image.open(tmp) as image:
                    small = image.convert("RGB").quantize(colors=64, method=Image.Quantize.MEDIANCUT)
                small.save(tmp, format="png", optimize=True)
            except ImportError:
                pass
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
        plt.close(fig)


def write_text_atomically(path, text):
    tmp = _temporary(path)
    try:
        with open(tmp, "w", newline="") as f:
            f.write(text)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def path_travelled(xs, unit):
    """The horizontal path travelled up to each sample, sum |x_k+1 - x_k|, in units of `unit`."""
    path, travelled = [], 0.0
    for k, x in enumerate(xs):
        travelled += abs(x - xs[k - 1]) / unit if k else 0.0
        path.append(travelled)
    return path
