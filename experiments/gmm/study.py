#!/usr/bin/python3
"""The quality-indicator study (results/gmm/).

1. `mcvo sweep experiments/gmm/gmm.yaml`: per lighting two sequences (seed 1 = train, seed 2 =
   held out), VO on the full rig and on the front stereo pair, each run scored against the exact
   ground truth and against the dataset's mocap.tum with nearest and with interpolating
   association.
2. `mcvo gmm` (K=4) with the paper's initialisation and with kmeans++ on the training
   sequence's per-frame table, scoring the held-out one: gmm.csv.
3. The association difference on the mocap reference (nearest minus interp): assoc.csv.
Writes OUT/README.md: what was run, the binary that ran it (from the sweep's sweep.json, as
`mcvo --version` names it), both tables; every figure in it is computed, none typed by hand.

  /usr/bin/python3 experiments/gmm/study.py --mcvo build/experiments/mcvo --out results/gmm --jobs 2
"""
import argparse
import csv
import datetime
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
GMM_KEYS = ["n_train", "n_test", "iterations", "converged", "train_mean_loglik", "test_mean_loglik", "bic",
            "train_outliers", "test_outliers"]
ASSOC_METRICS = ["ate_trans_rmse_m", "ate_rot_rmse_deg", "rpe_trans_rmse_m", "rpe_rot_rmse_deg", "matched"]


def fnum(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return None


def fmt(v):
    if v is None or v == "":
        return ""
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, (int, float)):
        return f"{v:.4g}"
    return str(v)


def write_csv(path, header, rows):
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    os.replace(path + ".tmp", path)


def md_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(fmt(c) for c in r) + " |" for r in rows]
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mcvo", required=True, help="path of the mcvo binary")
    ap.add_argument("--steps", default="", help="binary for render/run/eval/gmm steps (default: --mcvo; tests use a stand-in)")
    ap.add_argument("--out", default="results/gmm")
    ap.add_argument("--work", default="", help="datasets and runs (default: <mcvo dir>/work/gmm)")
    ap.add_argument("--jobs", default="2")
    ap.add_argument("--sweep", default=os.path.join(HERE, "gmm.yaml"))
    ap.add_argument("--set", action="append", default=[], help="override a key of the sweep file")
    a = ap.parse_args()
    mcvo = os.path.abspath(a.mcvo)
    work = a.work or os.path.join(os.path.dirname(mcvo), "work", "gmm")
    sweep_out = os.path.join(a.out, "sweep")
    os.makedirs(a.out, exist_ok=True)

    steps = os.path.abspath(a.steps) if a.steps else mcvo
    cmd = [mcvo, "sweep", a.sweep, "--out", sweep_out, "--work", work, "--jobs", a.jobs, "--mcvo", steps]
    for s in a.set:
        cmd += ["--set", s]
    print("study:", " ".join(cmd), flush=True)
    rc = subprocess.call(cmd)
    if rc not in (0, 1):  # 1 = some jobs failed: study what finished
        return rc
    with open(os.path.join(sweep_out, "summary.csv"), newline="") as f:
        rows = list(csv.DictReader(f))

    # --- GMM: train on seed 1, score seed 2, per lighting and camera set ---
    gmm_dir = os.path.join(a.out, "models")
    os.makedirs(gmm_dir, exist_ok=True)
    runs = {}
    for r in rows:
        if r["eval"] == "gt" and r["status"] == "ok":
            runs[(r["lighting"], r["camera_set"], r["seed"])] = r["run_id"]
    seeds = sorted({r["seed"] for r in rows}, key=lambda s: fnum(s) or 0)
    gmm_rows = []
    if len(seeds) >= 2:
        train_seed, test_seed = seeds[0], seeds[1]
        for lighting in dict.fromkeys(r["lighting"] for r in rows):
            for camset in dict.fromkeys(r["camera_set"] for r in rows):
                tr, te = runs.get((lighting, camset, train_seed)), runs.get((lighting, camset, test_seed))
                if not tr or not te:
                    gmm_rows.append([lighting, camset, "", "missing run"] + [""] * len(GMM_KEYS))
                    continue
                for init in ("paper", "kmeans++"):
                    js = os.path.join(gmm_dir, f"{lighting}_{camset}_{init}.json")
                    g = [steps, "gmm", os.path.join(work, "runs", tr, "perframe_gt.csv"), "--k", "4", "--init", init,
                         "--test", os.path.join(work, "runs", te, "perframe_gt.csv"), "--json", js,
                         "--force"]  # the study's own model files, rewritten on every rerun
                    print("study:", " ".join(g), flush=True)
                    res = subprocess.run(g, capture_output=True, text=True)
                    if res.returncode != 0:
                        gmm_rows.append([lighting, camset, init, "failed: " + res.stderr.strip()[-120:]] +
                                        [""] * len(GMM_KEYS))
                        continue
                    with open(js) as f:
                        j = json.load(f)
                    gmm_rows.append([lighting, camset, init, "ok"] + [j.get(k, "") for k in GMM_KEYS])
    gmm_header = ["lighting", "camera_set", "init", "status"] + GMM_KEYS
    write_csv(os.path.join(a.out, "gmm.csv"), gmm_header, [[fmt(c) for c in r] for r in gmm_rows])

    # --- association: the same run against mocap.tum, nearest vs interp ---
    by = {}
    for r in rows:
        by[(r["run_id"], r["eval"])] = r
    assoc_rows = []
    for r in rows:
        if r["eval"] != "gt":
            continue
        n, i = by.get((r["run_id"], "mocap-nearest")), by.get((r["run_id"], "mocap-interp"))
        if not n or not i:
            continue
        line = [r["run_id"], r["lighting"], r["camera_set"], r["seed"], r["ate_trans_rmse_m"]]
        for m in ASSOC_METRICS:
            vn, vi = fnum(n[m]), fnum(i[m])
            line += [n[m], i[m], fmt(vn - vi) if vn is not None and vi is not None else ""]
        assoc_rows.append(line)
    assoc_header = ["run_id", "lighting", "camera_set", "seed", "ate_gt_m"]
    for m in ASSOC_METRICS:
        assoc_header += [m + "_nearest", m + "_interp", m + "_diff"]
    write_csv(os.path.join(a.out, "assoc.csv"), assoc_header, assoc_rows)

    binary = {}
    try:
        with open(os.path.join(sweep_out, "sweep.json")) as f:
            binary = json.load(f).get("binary", {}) or {}
    except (OSError, ValueError):
        pass
    src = binary.get("commit", "unknown")
    if binary.get("dirty"):
        src += "-dirty." + binary.get("diff_hash", "")
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    with open(os.path.join(a.out, "README.md.tmp"), "w") as f:
        f.write("# Indicator study: does the VO's number of observations predict its error?\n\n"
                f"Made by `/usr/bin/python3 experiments/gmm/study.py --mcvo MCVO --out {a.out}` on {now} with the "
                f"binary `{src}` ({binary.get('build_type', '?')}, {binary.get('compiler', '?')}, baseline ISA "
                f"{binary.get('baseline_isa', '?')}; recorded in every run.json, job.json and eval JSON of the sweep). "
                f"Runs in `{sweep_out}/` (its README.md, summary.csv, aggregate.csv).\n\n"
                "After the SVO evaluation that fitted a Gaussian mixture to the VO's own indicators joined with "
                "motion-capture errors: per lighting, the VO runs on two sequences of the sweep "
                f"(`{os.path.relpath(a.sweep)}`), the first seed to train on and the second held out (each seed is "
                "another city and other noise), with the full rig and with the front stereo pair. A GMM with K = 4 "
                "over (number of observations, position error, rotation error) per frame is fitted by EM on the "
                "training seed with the paper's initialisation and with k-means++, and the held-out seed is "
                "scored. Then the same runs against the dataset's mocap.tum with nearest and with interpolating "
                "association.\n\n")
        f.write(f"## GMM, K = 4: train on seed {seeds[0] if seeds else '?'}, score seed "
                f"{seeds[1] if len(seeds) > 1 else '?'} (gmm.csv)\n\n")
        f.write(md_table(gmm_header, gmm_rows))
        short = ["run_id", "ate_gt_m", "ate_trans_rmse_m_nearest", "ate_trans_rmse_m_interp", "ate_trans_rmse_m_diff",
                 "rpe_trans_rmse_m_nearest", "rpe_trans_rmse_m_interp", "rpe_trans_rmse_m_diff"]
        idx = [assoc_header.index(c) for c in short]
        f.write("\n## Association against mocap.tum: nearest minus interp (assoc.csv)\n\n")
        f.write(md_table(short, [[r[k] for k in idx] for r in assoc_rows]))
    os.replace(os.path.join(a.out, "README.md.tmp"), os.path.join(a.out, "README.md"))
    print("study: wrote", os.path.join(a.out, "README.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
