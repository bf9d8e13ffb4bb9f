#!/usr/bin/env python3
"""Writes the seed corpora tests/fuzz/corpus/<target>/ from the project's own files (scenarios,
sweeps, results tables) and small excerpts of ../shared/reference/. Run from the repository root:
/usr/bin/python3 tests/fuzz/make_corpus.py. The seeds are committed; rerunning rewrites them."""
import hashlib
import os
import pathlib
import shutil

ROOT = pathlib.Path(__file__).resolve().parents[2]
REF = ROOT.parent / "shared" / "reference"
OUT = ROOT / "tests" / "fuzz" / "corpus"


def head(path, n):
    with open(path, "rb") as f:
        return b"".join(f.readline() for _ in range(n))


def put(target, name, data):
    d = OUT / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data)


def reset(target):
    shutil.rmtree(OUT / target, ignore_errors=True)


def sensor_yaml(index, dist="none", coeffs="[0, 0, 0, 0]", extra=""):
    tx = "0" if index == 0 else "-0.5"
    return (f"%YAML:1.0\nsensor_type: camera\ncomment: fuzz camera\nT_BS:\n  cols: 4\n  rows: 4\n"
            f"  data: [0, 0, 1, 0,\n         -1, 0, 0, {tx},\n         0, -1, 0, 1.6,\n         0, 0, 0, 1]\n"
            f"rate_hz: 20\nresolution: [64, 48]\ncamera_model: pinhole\nintrinsics: [32, 32, 32, 24]\n"
            f"distortion_model: {dist}\ndistortion_coefficients: {coeffs}\nname: cam{index}\n"
            f"stereo_partner: {1 - index}\nvignetting_cos4: 0.5\nresponse_gamma: 1\n{extra}").encode()


def main():
    # Scenarios: every scenario of experiments/, and two with --set lines after "%%".
    reset("fuzz_scenario")
    for p in sorted((ROOT / "experiments" / "scenarios").glob("*.yaml")):
        put("fuzz_scenario", p.name, p.read_bytes())
    put("fuzz_scenario", "set_lines.yaml",
        (ROOT / "experiments/scenarios/default.yaml").read_bytes() +
        b"%%\nrig.preset=ring-3\nduration_s=2\nlighting=nir\n")
    put("fuzz_scenario", "empty_with_set.yaml", b"%%\nseed=7\ntrajectory.preset=slalom\nrig.width=320\n")

    # Sweeps: experiments/sweeps, the paper's sweep files, and a variant list with overrides.
    reset("fuzz_sweep")
    for p in sorted((ROOT / "experiments" / "sweeps").glob("*.yaml")) + \
            sorted((ROOT / "experiments" / "paper").glob("*.yaml")) + [ROOT / "experiments/gmm/gmm.yaml"]:
        put("fuzz_sweep", p.parent.name + "_" + p.name, p.read_bytes())
    put("fuzz_sweep", "variants.yaml",
        b"name: fz\nscenario: scenario.yaml\nset: [duration_s=1]\nscenarios:\n  - {name: a, set: [seed=2]}\n"
        b"  - {name: b, file: scenario.yaml}\nlighting: [day, nir]\nseed: [1, 2]\ncameras: [2, {name: st, cameras: [0, 1]}]\n"
        b"evals:\n  - {name: gt, align: se3}\n  - {name: mocap, gt: mocap.tum, align: sim3, assoc: interp}\n"
        b"%%\nname=fz2\nplot.x=lighting\n")

    # Dataset YAML files: first byte 0/1 = cam0/cam1 sensor.yaml, 2 = body.yaml, 3 = scenario.yaml.
    reset("fuzz_dataset_yaml")
    put("fuzz_dataset_yaml", "cam0_sensor", b"\x00" + sensor_yaml(0))
    put("fuzz_dataset_yaml", "cam1_sensor", b"\x01" + sensor_yaml(1))
    put("fuzz_dataset_yaml", "cam0_equidistant", b"\x00" + sensor_yaml(0, "equidistant", "[0.01, 0, 0, 0]",
                                                                       "max_theta_rad: 1.5\n"))
    put("fuzz_dataset_yaml", "cam1_radtan", b"\x01" + sensor_yaml(1, "radial-tangential", "[0, 0, 0, 0, 0]"))
    put("fuzz_dataset_yaml", "body",
        b"\x02comment: body\nilluminators:\n  - position: [1, 0, 1]\n    axis: [1, 0, 0]\n    intensity_w_sr: 10\n"
        b"    cos_inner: 0.9\n    cos_outer: 0.8\n  - position: [1, 0.5, 1]\n    axis: [1, 0.1, 0]\n"
        b"    intensity_w_sr: 5\n    cos_inner: -1\n    cos_outer: -1\n")
    put("fuzz_dataset_yaml", "body_none", b"\x02illuminators: []\n")
    put("fuzz_dataset_yaml", "scenario", b"\x03" + (ROOT / "experiments/scenarios/nir.yaml").read_bytes())

    # Dataset CSV tables: 0/1 = cam0/cam1 data.csv, 2/3 = cam0/cam1 exposures.csv.
    reset("fuzz_csv_tables")
    data = b"#timestamp [ns],filename\n1000,1000.png\n2000,2000.png\n3000,3000.png\n"
    exp = b"#timestamp [ns],exposure [s]\n1000,0.01\n2000,0.02\n3000,0.005\n"
    put("fuzz_csv_tables", "cam0_data", b"\x00" + data)
    put("fuzz_csv_tables", "cam1_data_crlf", b"\x01" + data.replace(b"\n", b"\r\n"))
    put("fuzz_csv_tables", "cam0_exposures", b"\x02" + exp)
    put("fuzz_csv_tables", "cam1_exposures_sci", b"\x03#t,e\n1000, 1e-3\n2000 ,2.5E-2\n3000,0.005\n")

    # KITTI: 0 = calib.txt, 1 = times.txt, 2 = poses.txt (three frames).
    reset("fuzz_kitti")
    k06 = REF / "kitti06_stereo_0-50"
    put("fuzz_kitti", "calib_kitti06", b"\x00" + (k06 / "calib.txt").read_bytes())
    put("fuzz_kitti", "calib_labelled",
        b"\x00" + b"".join(b"P%d: %s\n" % (i, l) for i, l in enumerate((k06 / "calib.txt").read_bytes().splitlines()[:4])))
    put("fuzz_kitti", "times", b"\x01" + b"0.000000e+00\n1.036018e-01\n2.072030e-01\n")
    put("fuzz_kitti", "poses_kitti06", b"\x02" + head(k06 / "poses.txt", 3))

    # Trajectories: mode byte (0 tum, 1 kitti, 2 euroc, 3 detect; +4 keep first of duplicates),
    # excerpts of the reference files; KITTI with "%%" and a times file.
    reset("fuzz_trajectory")
    tr = REF / "trajectories"
    put("fuzz_trajectory", "tum_fr2_gt", b"\x04" + head(tr / "fr2_desk_groundtruth.txt", 40))
    put("fuzz_trajectory", "tum_fr2_orb", b"\x00" + head(tr / "fr2_desk_ORB.txt", 40))
    put("fuzz_trajectory", "tum_v102", b"\x00" + head(tr / "V102.txt", 40))
    put("fuzz_trajectory", "kitti_00_gt", b"\x01" + head(tr / "KITTI_00_gt.txt", 30))
    put("fuzz_trajectory", "kitti_00_orb_times", b"\x01" + head(tr / "KITTI_00_ORB.txt", 5) +
        b"%%\n0.0\n0.103\n0.207\n0.31\n0.414\n")
    put("fuzz_trajectory", "euroc_v102", b"\x02" + head(tr / "V102_groundtruth.csv", 40))
    put("fuzz_trajectory", "detect_euroc", b"\x03" + head(tr / "V102_groundtruth.csv", 10))
    put("fuzz_trajectory", "detect_kitti", b"\x03" + head(tr / "KITTI_00_SPTAM.txt", 10))
    put("fuzz_trajectory", "detect_tum", b"\x07" + head(tr / "fr2_desk_groundtruth.txt", 10))

    # GMM tables: per-frame tables of results/ (excerpts).
    reset("fuzz_gmm_table")
    for p in sorted((ROOT / "results" / "gmm" / "plots").glob("*/gmm_points.csv"))[:3]:
        put("fuzz_gmm_table", p.parent.name + "_points.csv", head(p, 40))
    put("fuzz_gmm_table", "kitti_frames.csv", head(ROOT / "results/kitti/frames.csv", 40))
    put("fuzz_gmm_table", "small.csv",
        b"# num_observations,pos_err_m,rot_err_deg,note\n# per-frame errors\n" +
        b"".join(b"%d,%g,%g,%s\n" % (100 * i, 0.01 * i * i, 0.1 * (i % 5), b"true" if i % 2 else b"nan")
                 for i in range(1, 30)))

    total = sum(f.stat().st_size for f in OUT.rglob("*") if f.is_file())
    print(f"corpus: {sum(1 for f in OUT.rglob('*') if f.is_file())} files, {total} bytes")


if __name__ == "__main__":
    main()
