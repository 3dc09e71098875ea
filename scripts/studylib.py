"""What every report script shares: the mean and 95 % interval over seeds of a list (Student
t; aggregate.csv has the same intervals per cell, this is for paired differences, which it
cannot have), number formatting, and writing a report.

The scripts import it by name: Python puts a script's own folder first on its path.
"""
import math
import os

# Two-sided 97.5 % Student t quantiles, df = 1..30 (the same table as src/study/stats.rs).
T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
        2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
        2.060, 2.056, 2.052, 2.048, 2.045, 2.042]


def spread(xs):
    xs = [x for x in xs if math.isfinite(x)]
    n = len(xs)
    if n == 0:
        return float("nan"), float("nan"), 0
    m = sum(xs) / n
    if n == 1:
        return m, 0.0, 1
    s = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1))
    t = T975[n - 2] if n - 1 <= 30 else 1.96
    return m, t * s / math.sqrt(n), n


def paired(a, b):
    """`spread` of `a[s] − b[s]` over the seeds `s` both dicts hold."""
    return spread([a[s] - b[s] for s in a if s in b])


def fmt(m, h, digits=3):
    if not math.isfinite(m):
        return "—"
    return f"{m:.{digits}g} ± {h:.2g}"


def completed(done):
    """The completed fraction of a `{seed: completed}` dict (0 when empty)."""
    return sum(done.values()) / max(1, len(done))


def with_fraction(text, frac, digits=2):
    """`text` with the completed fraction in brackets when it is below 1."""
    return text + (f" [{frac:.{digits}f}]" if frac < 1 else "")


def write_report(out, lines, doc=None):
    """Writes `lines` to OUT/report.md (and to `doc`, a results page, if given) and prints them."""
    text = "\n".join(lines) + "\n"
    open(os.path.join(out, "report.md"), "w").write(text)
    if doc:
        os.makedirs(os.path.dirname(doc) or ".", exist_ok=True)
        open(doc, "w").write(text)
    print(text)


def aggregate(out, *keys):
    """OUT/aggregate.csv as a dict from the values of `keys` (strings, as written) to rows."""
    import csv
    rows = csv.DictReader(open(os.path.join(out, "aggregate.csv")))
    return {tuple(r[k] for k in keys): r for r in rows}


def num(s):
    """A CSV cell as a number (NaN when empty or not a number)."""
    try:
        return float(s)
    except (TypeError, ValueError):
        return float("nan")


def interval(row, metric):
    """A cell's (mean, 95 % CI half-width, completed fraction), as the study computed them."""
    if row is None:
        return float("nan"), float("nan"), 0.0
    return (num(row.get(f"{metric}_mean")), num(row.get(f"{metric}_ci95")),
            num(row.get("completed_fraction")))


def interval_text(row, metric, scale=1.0, digits=3):
    """`mean ± half-width` of a cell's metric (times `scale`), `—` when it has none."""
    m, h, _ = interval(row, metric)
    m, h = m * scale, h * scale
    if not math.isfinite(m):
        return "—"
    return f"{m:.{digits}g} ± {h:.2g}" if math.isfinite(h) else f"{m:.{digits}g}"
