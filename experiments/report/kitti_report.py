#!/usr/bin/python3
"""results/kitti: the VO on the real KITTI 06 stereo pairs, run, scored and written up by one command.

  /usr/bin/python3 experiments/report/kitti_report.py --mcvo build/experiments/mcvo \\
      --data ../shared/reference/kitti06_stereo_0-50 --out results/kitti

Runs `mcvo run` on the dataset, `mcvo eval` with SE(3) and with first-pose alignment, copies the
run's small files and both eval JSONs into OUT and writes OUT/README.md. Every figure in the README
is read from those files, and the binary is the one named in run.json and the eval JSONs (the
identity it was built with, `mcvo --version`): nothing in it is typed by hand.
"""
import argparse
import datetime
import json
import os
import shlex
import shutil
import subprocess
import sys
import tempfile

# The files of a run that are small enough to commit (the KITTI-format poses included if written).
RUN_FILES = ["trajectory.tum", "frames.csv", "run.json"]
OPTIONAL_RUN_FILES = ["poses.txt", "poses_kitti.txt"]
OWN_FILES = set(RUN_FILES + OPTIONAL_RUN_FILES + ["README.md", "eval_se3.json", "eval_first.json"])


def fmt(v, digits=3, unit=""):
    if v is None:
        return "n/a"
    if isinstance(v, bool):
        return "yes" if v else "no"
    return f"{v:.{digits}g}{unit}"


def run(cmd, log):
    log.write("$ " + " ".join(shlex.quote(c) for c in cmd) + "\n")
    log.flush()
    return subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode


def shown(cmd, mcvo, work):
    """The command as the README shows it: `mcvo` for the binary, RUN for the scratch run folder."""
    out = []
    for c in cmd:
        c = "mcvo" if c == mcvo else c.replace(work, "RUN")
        out.append(c)
    return " ".join(shlex.quote(c) if c not in ("mcvo",) else c for c in out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mcvo", required=True, help="the mcvo executable")
    ap.add_argument("--data", required=True, help="KITTI-layout folder (calib.txt, image_0/1, poses)")
    ap.add_argument("--out", required=True, help="results folder (README.md and the small files)")
    a = ap.parse_args()

    mcvo = os.path.abspath(a.mcvo)
    if os.path.isdir(a.out) and os.listdir(a.out):
        foreign = sorted(set(os.listdir(a.out)) - OWN_FILES)
        if foreign or "README.md" not in os.listdir(a.out):
            print(f"kitti_report: {a.out} holds files this script did not write ({', '.join(foreign) or 'no README.md'}); "
                  "choose another --out", file=sys.stderr)
            return 2
    with tempfile.TemporaryDirectory(prefix="kitti_report_") as tmp:
        work = os.path.join(tmp, "run")
        log_path = os.path.join(tmp, "log.txt")
        cmds = [
            [mcvo, "run", a.data, "--out", work],
            [mcvo, "eval", "--gt", a.data, "--est", os.path.join(work, "trajectory.tum"), "--frames",
             os.path.join(work, "frames.csv"), "--align", "se3", "--json", os.path.join(tmp, "eval_se3.json")],
            [mcvo, "eval", "--gt", a.data, "--est", os.path.join(work, "trajectory.tum"), "--frames",
             os.path.join(work, "frames.csv"), "--align", "first", "--json", os.path.join(tmp, "eval_first.json")],
        ]
        with open(log_path, "w") as log:
            for c in cmds:
                rc = run(c, log)
                if rc != 0:
                    print(open(log_path).read(), file=sys.stderr)
                    print(f"kitti_report: step failed (exit {rc}): {' '.join(c)}", file=sys.stderr)
                    return 1
        runj = json.load(open(os.path.join(work, "run.json")))
        se3 = json.load(open(os.path.join(tmp, "eval_se3.json")))
        first = json.load(open(os.path.join(tmp, "eval_first.json")))
        binary = runj.get("binary", {})
        for name, j in (("eval_se3.json", se3), ("eval_first.json", first)):
            if j.get("binary") != binary:
                print(f"kitti_report: {name} names another binary than run.json", file=sys.stderr)
                return 1

        os.makedirs(a.out, exist_ok=True)
        for f in RUN_FILES + OPTIONAL_RUN_FILES:
            src = os.path.join(work, f)
            if os.path.exists(src):
                shutil.copyfile(src, os.path.join(a.out, f + ".tmp"))
                os.replace(os.path.join(a.out, f + ".tmp"), os.path.join(a.out, f))
        for f in ("eval_se3.json", "eval_first.json"):
            shutil.copyfile(os.path.join(tmp, f), os.path.join(a.out, f + ".tmp"))
            os.replace(os.path.join(a.out, f + ".tmp"), os.path.join(a.out, f))

        counts = runj.get("counts", {})
        cams = runj.get("cameras", [])
        path_m = se3.get("path_length_m")
        now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
        src = binary.get("commit", "unknown")
        if binary.get("dirty"):
            src += "-dirty." + binary.get("diff_hash", "")
        simd = runj.get("simd", {})

        def rot(j):
            det = j.get("alignment", {}).get("rotation_determined", True)
            v = j.get("ate_rot_rmse_deg")
            if v is None or not det:
                return "not determined (see note)"
            return fmt(v, 3, " deg")

        degenerate = any(j.get("alignment", {}).get("degenerate") or j.get("align_degenerate") for j in (se3, first))
        lines = [
            f"# The VO on real images: KITTI `{os.path.basename(os.path.normpath(a.data))}`, "
            f"{counts.get('frames', '?')} frames",
            "",
            f"Written by `/usr/bin/python3 experiments/report/kitti_report.py --mcvo MCVO --data {a.data} --out {a.out}` "
            f"on {now} with the binary `{src}` ({binary.get('build_type', '?')}, {binary.get('compiler', '?')}, "
            f"baseline ISA {binary.get('baseline_isa', '?')}; `mcvo --version`, recorded under \"binary\" in run.json and "
            f"both eval JSONs), CPU {simd.get('cpu', '?')}. Every figure below is read from the files in this folder.",
            "",
            f"{counts.get('frames', '?')} frames of `{a.data}` read by the dataset reader's KITTI layout "
            f"(`calib.txt` P0/P1 -> two pinhole cameras), cameras {cams}, default VO options. Commands:",
            "",
        ]
        lines += ["    " + shown(c, mcvo, work).replace(tmp + "/", "") for c in cmds]
        lines += [
            "",
            "| figure | SE(3)-aligned | first pose aligned |",
            "|---|---:|---:|",
            f"| frames tracked | {counts.get('good', 0) + counts.get('bad', 0)} of {counts.get('frames', '?')} "
            f"({counts.get('lost', '?')} lost, {counts.get('resets', '?')} resets) | |",
            f"| keyframes | {counts.get('keyframes', '?')} | |",
            f"| path length (ground truth) | {fmt(path_m, 3, ' m')} | |",
            f"| ATE translation rmse | {fmt(se3.get('ate_trans_rmse_m'), 3, ' m')} | {fmt(first.get('ate_trans_rmse_m'), 3, ' m')} |",
            f"| ATE rotation rmse | {rot(se3)} | {rot(first)} |",
            f"| end-point drift | {fmt(se3.get('endpoint_drift_pct'), 3, ' %')} | {fmt(first.get('endpoint_drift_pct'), 3, ' %')} |",
            f"| RPE per frame, translation | {fmt(se3.get('rpe_trans_rmse_m'), 3, ' m')} | {fmt(first.get('rpe_trans_rmse_m'), 3, ' m')} |",
            f"| RPE per frame, rotation | {fmt(se3.get('rpe_rot_rmse_deg'), 3, ' deg')} | {fmt(first.get('rpe_rot_rmse_deg'), 3, ' deg')} |",
            f"| KITTI-style t_err{' (percent fallback: the path is shorter than 100 m)' if se3.get('kitti_percent_fallback') else ''} "
            f"| {fmt(se3.get('kitti_t_err_pct'), 3, ' %')} | {fmt(first.get('kitti_t_err_pct'), 3, ' %')} |",
            f"| real-time factor (run.json) | {fmt(runj.get('realtime_factor'), 3)} | |",
            "",
        ]
        if degenerate:
            sources = sorted({j.get("alignment", {}).get("roll_source", "") for j in (se3, first)} - {""})
            lines += [
                "Note: the evaluation flags the alignment as degenerate: the positions lie close to a line, so the "
                "rotation about it is not fixed by them, and it was taken from "
                f"{' / '.join(sources) or 'elsewhere'} (`alignment` in the eval JSONs). A rotation error is printed "
                "only where the evaluation says the rotation was determined.",
                "",
            ]
        for w in (se3.get("warnings") or []):
            lines.append(f"Warning from `mcvo eval`: {w}")
            lines.append("")
        lines += [
            f"One run on {counts.get('frames', '?')} frames: an anecdote, not a statistic (the VO in synchronous "
            "mode repeats it exactly for a given binary and CPU).",
            "",
            "Files: " + ", ".join(f"`{f}`" for f in sorted(os.listdir(a.out)) if f != "README.md") + ".",
            "",
        ]
        with open(os.path.join(a.out, "README.md.tmp"), "w") as f:
            f.write("\n".join(lines))
        os.replace(os.path.join(a.out, "README.md.tmp"), os.path.join(a.out, "README.md"))
    print(f"kitti_report: wrote {a.out}/README.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
