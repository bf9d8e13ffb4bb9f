#!/usr/bin/python3
"""Plots of a sweep's aggregate.csv: one PNG per metric, one line (numeric x) or one bar colour
(categorical x) per value of the group column, with error bars of the 95 % Student-t interval over
the group's runs where aggregate.csv has one (<metric>_ci95; none for a single run, which the
legend says as "n=1"). Called by `mcvo sweep`; runnable by hand:

  /usr/bin/python3 experiments/report/plot_sweep.py --csv results/sweep/aggregate.csv \
      --x num_cameras --group lighting --metrics success_rate,endpoint_drift_pct --out /tmp/plots
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {
    "success_rate": "success rate (fraction of frames tracked)",
    "endpoint_drift_pct": "endpoint drift (% of distance)",
    "kitti_t_err_pct": "t_err (%)",
    "kitti_r_err_deg_per_m": "r_err (deg/m)",
    "ate_trans_rmse_m": "ATE RMSE (m)",
    "ate_rot_rmse_deg": "ATE rotation RMSE (deg)",
    "realtime_factor": "real-time factor",
    "resets": "resets",
    "num_cameras": "cameras",
    "track_ms_mean": "tracking time per frame (ms)",
}


def number(s):
    try:
        v = float(s)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None


def nan_if_none(v):
    return math.nan if v is None else v


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", required=True)
    ap.add_argument("--x", required=True)
    ap.add_argument("--group", required=True)
    ap.add_argument("--metrics", required=True, help="comma-separated columns")
    ap.add_argument("--filter", action="append", default=[], help="column=value rows to keep")
    ap.add_argument("--title", default="")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()

    with open(a.csv, newline="") as f:
        rows = list(csv.DictReader(f))
    for flt in a.filter:
        key, _, value = flt.partition("=")
        if rows and key in rows[0]:
            rows = [r for r in rows if r[key] == value]
    if not rows:
        print("plot_sweep: no rows to plot", file=sys.stderr)
        return 0
    for col in (a.x, a.group):
        if col not in rows[0]:
            print(f"plot_sweep: no column '{col}' in {a.csv}", file=sys.stderr)
            return 2
    os.makedirs(a.out, exist_ok=True)
    groups = list(dict.fromkeys(r[a.group] for r in rows))
    xs = list(dict.fromkeys(r[a.x] for r in rows))
    numeric_x = all(number(x) is not None for x in xs)
    if numeric_x:
        xs.sort(key=number)

    for metric in [m for m in a.metrics.split(",") if m]:
        if metric not in rows[0]:
            print(f"plot_sweep: skipping unknown column '{metric}'", file=sys.stderr)
            continue
        fig, ax = plt.subplots(figsize=(6, 3.6), dpi=100)
        width = 0.8 / max(1, len(groups))
        ci_col, n_col = metric + "_ci95", metric + "_n"
        has_ci = ci_col in rows[0]
        max_n = 0
        for gi, g in enumerate(groups):
            pts = {r[a.x]: number(r[metric]) for r in rows if r[a.group] == g}
            # Half-widths; NaN where there is none (n = 1), which draws no bar rather than a false one.
            err = {r[a.x]: nan_if_none(number(r.get(ci_col))) for r in rows if r[a.group] == g}
            for r in rows:
                if r[a.group] == g and n_col in r:
                    max_n = max(max_n, int(number(r[n_col]) or 0))
            label = g or "(scenario)"
            if numeric_x:
                keep = [x for x in xs if pts.get(x) is not None]
                px = [number(x) for x in keep]
                py = [pts[x] for x in keep]
                ye = [err[x] for x in keep]
                # matplotlib's errorbar fails when no half-width is finite (every cell n = 1).
                if has_ci and any(math.isfinite(e) for e in ye):
                    ax.errorbar(px, py, yerr=ye, marker="o", capsize=3, label=label)
                else:
                    ax.plot(px, py, marker="o", label=label)
            else:
                px = [i + (gi - (len(groups) - 1) / 2) * width for i, x in enumerate(xs)]
                py = [pts.get(x) if pts.get(x) is not None else 0.0 for x in xs]
                ye = [err.get(x, math.nan) if pts.get(x) is not None else math.nan for x in xs]
                if has_ci and any(math.isfinite(e) for e in ye):
                    ax.bar(px, py, width=width, yerr=ye, capsize=3, label=label)
                else:
                    ax.bar(px, py, width=width, label=label)
        if numeric_x:
            ax.set_xticks([number(x) for x in xs])
        else:
            ax.set_xticks(range(len(xs)))
            ax.set_xticklabels(xs, rotation=15)
        if metric == "success_rate":
            ax.set_ylim(0, 1.05)
        ax.set_xlabel(LABELS.get(a.x, a.x))
        ax.set_ylabel(LABELS.get(metric, metric))
        ax.grid(True, alpha=0.3)
        note = ""
        if has_ci:
            note = ", bars: 95 % t-interval" if max_n >= 2 else ", n=1: no interval"
        ax.legend(title=a.group + note, fontsize=8, title_fontsize=8)
        if a.title:
            ax.set_title(a.title, fontsize=10)
        fig.tight_layout()
        path = os.path.join(a.out, metric + ".png")
        fig.savefig(path + ".tmp.png")
        os.replace(path + ".tmp.png", path)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
