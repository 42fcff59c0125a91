#!/usr/bin/env python3
"""Writes figures.ipynb from the cells below (the notebook is generated so that its source stays
reviewable as Python; run this after editing a cell). Usage: notebooks_export/make_notebook.py"""
import json
import os

CELLS = [
("markdown", """# g2dp experiment figures

Reads the committed experiment rows (`experiments/results/<name>.csv.gz`, or the folder in
`$G2DP_RESULTS_DIR`) and draws the paper's figures with 95 % bootstrap intervals over scenarios
(paired for deltas, 2000 resamples, seeded): per-metric deltas with whiskers, the occupancy-weight
curve, the scale x window heatmap, the footprint-aggregation bars, the refinement dependency and
the main table's score deltas per suite and mode.
A figure whose experiment has no rows yet says so instead. Exported by `notebooks_export/export.sh`."""),
("code", """import glob, os, re
import numpy as np
import pandas as pd
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

RESULTS = os.environ.get("G2DP_RESULTS_DIR", "../experiments/results")
FIGURES = os.environ.get("G2DP_FIGURES_DIR", "figures")
os.makedirs(FIGURES, exist_ok=True)
METRICS = ["score", "no_at_fault_collisions", "drivable_area_compliance", "ttc_within_bound",
           "progress_along_route", "comfort"]

def rows(name):
    path = os.path.join(RESULTS, name + ".csv.gz")
    if not os.path.exists(path):
        # the file's name only: the exported page must not carry this machine's paths
        print(f"{name}: no rows yet, {name}.csv.gz is missing "
              f"(run g2dp experiment run experiments/ablations/{name}.yaml)")
        return None
    df = pd.read_csv(path)
    for m in METRICS:  # failed runs count as 0, as the suite score does
        df.loc[df["status"] != "ok", m] = 0.0
    return df

def bootstrap(values, resamples=2000, seed=20261218):
    values = np.asarray(values, dtype=float)
    rng = np.random.default_rng(seed)
    means = values[rng.integers(0, len(values), (resamples, len(values)))].mean(axis=1)
    return values.mean(), np.quantile(means, 0.025), np.quantile(means, 0.975)

def paired(df, baseline, variant, metric, suite, mode):
    sel = df[(df.suite == suite) & (df["mode"] == mode)]
    a = sel[sel.variant == baseline].set_index(["scenario_id", "seed"])[metric]
    b = sel[sel.variant == variant].set_index(["scenario_id", "seed"])[metric]
    shared = a.index.intersection(b.index)
    return bootstrap(100.0 * (b[shared] - a[shared]))

def experiment_order(name):
    # The variant labels and the baseline of experiments/ablations/<name>.yaml (flow-style
    # variant entries), or ([], None) when the file is not there.
    path = os.path.join("..", "experiments", "ablations", name + ".yaml")
    if not os.path.exists(path):
        return [], None
    text = open(path).read()
    labels = [l.strip() for l in re.findall(r"[{]label: ([^,}]+)", text)]
    baseline = re.search(r"^baseline: (.+)$", text, re.M)
    return labels, baseline.group(1).strip() if baseline else None

SUITE_ORDER = ["val", "hard", "hard_large", "interplan", "ngsim", "tafbw", "tune"]

def suite_modes(df):
    # The (suite, mode) pairs of the rows: suites in SUITE_ORDER (others after), NR before R.
    pairs = {(s, m) for s, m in zip(df.suite, df["mode"])}
    rank = lambda s: SUITE_ORDER.index(s) if s in SUITE_ORDER else len(SUITE_ORDER)
    return sorted(pairs, key=lambda p: (rank(p[0]), p[0], p[1] != "nr"))

def save(fig, name):
    fig.tight_layout()
    fig.savefig(os.path.join(FIGURES, name + ".png"), dpi=110)
    plt.show()
    plt.close(fig)
"""),
("markdown", "## Guidance modality: per-metric deltas to None (paired 95 % intervals)"),
("code", """df = rows("guidance_modality")
if df is not None:
    suite, mode = df.suite.iloc[0], df["mode"].iloc[0]
    variants = [v for v in df.variant.unique() if v != "None"]
    fig, ax = plt.subplots(figsize=(8, 3.6))
    width = 0.8 / max(1, len(variants))
    for i, v in enumerate(variants):
        stats = [paired(df, "None", v, m, suite, mode) for m in METRICS]
        x = np.arange(len(METRICS)) + (i - (len(variants) - 1) / 2) * width
        est = np.array([s[0] for s in stats])
        err = np.array([[s[0] - s[1] for s in stats], [s[2] - s[0] for s in stats]])
        ax.bar(x, est, width, yerr=err, capsize=3, label=v)
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xticks(np.arange(len(METRICS)), [m.replace("_", " ") for m in METRICS], rotation=20, ha="right")
    ax.set_ylabel("delta to None (x100)")
    ax.set_title(f"guidance modality, {suite} {mode.upper()}")
    ax.legend()
    save(fig, "guidance_modality_deltas")
"""),
("markdown", "## Occupancy weight gamma"),
("code", """df = rows("occupancy_gamma")
if df is not None:
    suite = df.suite.iloc[0]
    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    for mode in df["mode"].unique():  # one curve per mode, its None as a dashed line
        sel = df[df["mode"] == mode]
        points = []
        for v in sel.variant.unique():
            if v.startswith("gamma "):
                points.append((float(v.split()[1]), *bootstrap(100.0 * sel[sel.variant == v].score)))
        points.sort()
        g, est, lo, hi = map(np.array, zip(*points))
        line, = ax.plot(g, est, "o-", label=f"grid {mode.upper()}")
        ax.fill_between(g, lo, hi, alpha=0.2, color=line.get_color())
        base = bootstrap(100.0 * sel[sel.variant == "None"].score)
        ax.axhline(base[0], color=line.get_color(), ls="--", lw=1, label=f"None {mode.upper()}")
    ax.set_xlabel("gamma (occupancy weight)")
    ax.set_ylabel("score (x100)")
    ax.set_title(suite)
    ax.legend(fontsize=8)
    save(fig, "occupancy_gamma")
"""),
("markdown", "## Guidance scale x window"),
("code", """df = rows("scale_window")
if df is not None:
    cells = {}
    for v in df.variant.unique():
        if v.startswith("scale "):
            parts = v.split(" window ")
            cells[(float(parts[0].split()[1]), parts[1])] = 100.0 * df[df.variant == v].score.mean()
    scales = sorted({s for s, _ in cells})
    windows = sorted({w for _, w in cells})
    grid = np.array([[cells.get((s, w), np.nan) for w in windows] for s in scales])
    fig, ax = plt.subplots(figsize=(6, 3.8))
    im = ax.imshow(grid, cmap="viridis", aspect="auto")
    ax.set_xticks(range(len(windows)), windows)
    ax.set_yticks(range(len(scales)), [str(s) for s in scales])
    ax.set_xlabel("window (solver steps)")
    ax.set_ylabel("scale lambda")
    for i in range(len(scales)):
        for j in range(len(windows)):
            ax.text(j, i, f"{grid[i, j]:.1f}", ha="center", va="center", color="w", fontsize=8)
    fig.colorbar(im, ax=ax, label="score (x100)")
    save(fig, "scale_window")
"""),
("markdown", "## Footprint aggregation"),
("code", """df = rows("footprint_aggregation")
if df is not None:
    labels = list(df.variant.unique())
    modes = list(df["mode"].unique())
    width = 0.8 / len(modes)
    fig, ax = plt.subplots(figsize=(6.5, 3.6))
    lows = []
    for k, mode in enumerate(modes):  # grouped bars, one per mode
        sel = df[df["mode"] == mode]
        stats = [bootstrap(100.0 * sel[sel.variant == v].score) for v in labels]
        est = np.array([s[0] for s in stats])
        err = np.array([[s[0] - s[1] for s in stats], [s[2] - s[0] for s in stats]])
        ax.bar(np.arange(len(labels)) + (k - (len(modes) - 1) / 2) * width, est, width, yerr=err,
               capsize=3, label=mode.upper())
        lows.append(est.min())
    ax.set_xticks(range(len(labels)), labels, rotation=20)
    ax.set_ylabel("score (x100)")
    ax.set_ylim(max(0, min(lows) - 15), 100)
    ax.legend(fontsize=8)
    save(fig, "footprint_aggregation")
"""),
("markdown", "## Refinement dependency: with minus without refinement"),
("code", """df = rows("refinement_dependency")
if df is not None:
    fig, ax = plt.subplots(figsize=(6, 3.4))
    groups = [(s, m) for s in df.suite.unique() for m in df[df.suite == s]["mode"].unique()]
    x = 0
    ticks = []
    for suite, mode in groups:
        for planner in ["None", "Grid"]:
            for refiner in ["pdm", "ipopt"]:
                v = f"{planner} + {refiner}"
                if v not in set(df.variant):
                    continue
                e, lo, hi = paired(df, planner, v, "score", suite, mode)
                ax.errorbar(x, e, yerr=[[e - lo], [hi - e]], fmt="o", capsize=3,
                            color="C0" if planner == "None" else "C1")
                ticks.append((x, f"{planner}+{refiner}\\n{suite} {mode.upper()}"))
                x += 1
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xticks([t[0] for t in ticks], [t[1] for t in ticks], fontsize=7)
    ax.set_ylabel("with - without (x100)")
    save(fig, "refinement_dependency")
"""),
("markdown", """## Main table: score delta to the baseline per suite and mode

Each cell is a variant's paired score delta to the baseline (G2DP unguided) on one suite and mode;
`*` marks a delta whose 95 % interval excludes 0, "failed" a variant whose every run there failed."""),
("code", """df = rows("main_table")
if df is not None:
    labels, baseline = experiment_order("main_table")
    present = list(df.variant.unique())
    labels = [v for v in labels if v in present] + [v for v in present if v not in labels]
    baseline = baseline if baseline in present else labels[0]
    variants = [v for v in labels if v != baseline]
    columns = suite_modes(df)
    delta = np.full((len(variants), len(columns)), np.nan)
    marks = [["" for _ in columns] for _ in variants]
    for i, v in enumerate(variants):
        for j, (suite, mode) in enumerate(columns):
            sel = df[(df.suite == suite) & (df["mode"] == mode)]
            if not ((sel.variant == v).any() and (sel.variant == baseline).any()):
                continue
            if (sel[sel.variant == v].status != "ok").all():  # e.g. log replay without a log
                marks[i][j] = "failed"
                continue
            e, lo, hi = paired(df, baseline, v, "score", suite, mode)
            delta[i, j] = e
            marks[i][j] = f"{e:+.1f}" + ("*" if lo > 0 or hi < 0 else "")
    limit = 10.0  # the colours saturate here, so that the baselines' large deltas do not wash
                  # out the learned planners'; the cells' text gives every value
    fig, ax = plt.subplots(figsize=(1.0 * len(columns) + 3.5, 0.36 * len(variants) + 1.6))
    im = ax.imshow(delta, cmap="RdBu", vmin=-limit, vmax=limit, aspect="auto")
    ax.set_xticks(range(len(columns)), [f"{s} {m.upper()}" for s, m in columns], rotation=30,
                  ha="right")
    ax.set_yticks(range(len(variants)), variants)
    for i in range(len(variants)):
        for j in range(len(columns)):
            dark = np.isfinite(delta[i, j]) and abs(delta[i, j]) > 0.6 * limit
            ax.text(j, i, marks[i][j] or "-", ha="center", va="center", fontsize=7,
                    color="w" if dark else "k")
    fig.colorbar(im, ax=ax, extend="both", label=f"score delta to {baseline} (x100)")
    save(fig, "main_table_deltas")
"""),
]


def main():
    nb = {"cells": [], "metadata": {"kernelspec": {"display_name": "Python 3", "language": "python",
                                                    "name": "python3"},
                                     "language_info": {"name": "python"}},
          "nbformat": 4, "nbformat_minor": 5}
    for i, (kind, source) in enumerate(CELLS):
        cell = {"cell_type": kind, "id": f"cell-{i}", "metadata": {},
                "source": source.splitlines(keepends=True)}
        if kind == "code":
            cell.update({"execution_count": None, "outputs": []})
        nb["cells"].append(cell)
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "figures.ipynb")
    with open(path, "w") as f:
        json.dump(nb, f, indent=1)
        f.write("\n")
    print("wrote", path)


if __name__ == "__main__":
    main()
