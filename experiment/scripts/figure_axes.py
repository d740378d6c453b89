"""What the experiment figures share (the scripts beside this file import it): the numeric x
axis, chosen from the values: log only where positive values span at least a factor of LOG_SPAN,
else linear; ticks are plain numbers ("5", "10", "0.25"), never "6x10^0"; the strategies' short
labels; and a figure written whole or not at all."""
import os

import matplotlib.ticker

# The strategies' short names, as the report prints them.
SHORT_LABEL = {"levy+apf": "L+P", "levy": "L", "fixed": "FL", "brownian": "BW", "crw": "CRW", "ballistic": "BA"}


def save_figure(fig, path, dpi):
    """Writes fig to path atomically (a temporary file of the same type, then a rename)."""
    tmp = path + ".tmp" + os.path.splitext(path)[1]
    fig.savefig(tmp, dpi=dpi)
    os.replace(tmp, path)

LOG_SPAN = 10.0  # max / min from which a log axis reads better than a linear one
MAX_VALUE_TICKS = 10  # more values than this: matplotlib's own tick positions (plain labels)


def scale_for(values, log_allowed=True):
    """'log' where every value is positive and max >= LOG_SPAN * min, else 'linear'."""
    values = list(values)
    if log_allowed and values and min(values) > 0 and max(values) >= LOG_SPAN * min(values):
        return "log"
    return "linear"


def number_text(v):
    """A tick label: an integer value without a decimal point, others as %g (no exponent up
    to 1e6)."""
    if float(v).is_integer() and abs(v) < 1e15:
        return str(int(v))
    return f"{v:.6g}"


def set_numeric_axis(ax, values, scale):
    """Sets ax's x scale and ticks: the values themselves where they are few and far enough
    apart to read, else matplotlib's positions; every label a plain number, no minor labels."""
    plain = sorted(set(values))
    ax.set_xscale(scale)
    plain_labels = matplotlib.ticker.FuncFormatter(lambda v, _pos: number_text(v))
    ax.xaxis.set_major_formatter(plain_labels)
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    if scale == "log":
        ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    if not plain:
        return
    if scale == "log":
        span = plain[-1] / plain[0]
        readable = len(plain) <= MAX_VALUE_TICKS
        pad = span ** 0.04
        ax.set_xlim(plain[0] / pad, plain[-1] * pad)
    else:
        span = plain[-1] - plain[0]
        gaps = [b - a for a, b in zip(plain, plain[1:])]
        readable = span > 0 and len(plain) <= MAX_VALUE_TICKS and min(gaps) >= 0.04 * span
        pad = 0.06 * span if span > 0 else 0.5
        ax.set_xlim(plain[0] - pad, plain[-1] + pad)
    if readable:
        ax.xaxis.set_major_locator(matplotlib.ticker.FixedLocator(plain))


def plain_y(ax):
    """Plain numbers on a linear y axis too: no offset ("+1e3") and no scientific notation."""
    ax.ticklabel_format(axis="y", style="plain", useOffset=False)
