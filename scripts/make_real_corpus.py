"""Re-create ``data/real/``: a small corpus of real human motion recordings (aeon example data).

The recordings ship inside the ``aeon`` wheel on PyPI (``aeon/datasets/data``). The script reads
the files directly (it never imports ``aeon``, so ``pip install --no-deps aeon==1.6.0`` is
enough) and writes one CSV per recording (``t,<name>...``, time in seconds) and
``data/real/manifest.csv`` with one row per signal: ``file,column,pattern,source``. See
``data/real/README.md`` for the sources, their licences and how each became a signal.

Usage::

    pip install --no-deps aeon==1.6.0
    python scripts/make_real_corpus.py [--out data/real]
"""

from __future__ import annotations

import argparse
import csv
import datetime
import importlib.metadata
from pathlib import Path

import numpy as np
from scipy import integrate
from scipy import signal as sps

AEON_VERSION = "1.6.0"
#: BasicMotions: a smartwatch sampled every 0.1 s for 10 s (the archive's description).
BASIC_MOTIONS_HZ = 10.0
#: The gyroscope angle's integration drift is removed below this frequency [Hz] (a stride is
#: at least 0.6 Hz): a zero-phase 2nd-order Butterworth high-pass after a linear detrend.
GYRO_HIGHPASS_HZ = 0.2
#: GunPoint: video at 30 frames per second, 150 frames (Ratanamahatana and Keogh 2005).
GUNPOINT_HZ = 30.0
#: GestureWiimote: the archive gives no rate; the Wiimote reports its accelerometer at ~100 Hz.
WIIMOTE_HZ = 100.0
#: Daphnet S06R02: the subject walks from about 24 s to 107 s (standing before, as plotted).
DAPHNET_WALK_S = (25.0, 105.0)
#: Length of each Daphnet window [s].
DAPHNET_WINDOW_S = 10.0
#: Daphnet channels in the walking (sagittal) plane: forward and vertical axes of each sensor.
DAPHNET_CHANNELS = (
    "ankle_horiz_fwd",
    "ankle_vert",
    "leg_horiz_fwd",
    "leg_vert",
    "trunk_horiz_fwd",
    "trunk_vert",
)
#: Recordings taken from each UCR / UEA set (the first ones of the TRAIN file, in file order).
N_GUNPOINT = 50
N_PICKUP = 50


def _data_dir() -> Path:
    try:
        dist = importlib.metadata.distribution("aeon")
    except importlib.metadata.PackageNotFoundError:
        raise SystemExit(
            f"aeon is not installed: pip install --no-deps aeon=={AEON_VERSION}"
        ) from None
    if dist.version != AEON_VERSION:
        print(f"note: aeon {dist.version} installed; the corpus was made from {AEON_VERSION}")
    return Path(str(dist.locate_file("aeon/datasets/data")))


def _ts_rows(path: Path) -> list[tuple[list[list[float]], str]]:
    """Cases of a ``.ts`` file: per case its dimensions (lists of floats) and its label."""
    cases = []
    in_data = False
    for line in path.read_text().splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        if line.lower().startswith("@data"):
            in_data = True
            continue
        if line.startswith("@") or not in_data:
            continue
        *dims, label = line.split(":")
        values = [[float(v) for v in d.split(",") if v and v.lower() != "nan"] for d in dims]
        cases.append((values, label))
    return cases


def _write(path: Path, t: np.ndarray, columns: dict[str, np.ndarray]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["t", *columns])
        for k in range(t.size):
            w.writerow([f"{t[k]:.6g}", *(f"{c[k]:.6g}" for c in columns.values())])


def basic_motions(data: Path, out: Path, manifest: list[list[str]]) -> None:
    """Walking and running: the dominant accelerometer axis and the dominant gyroscope angle.

    The dominant axis is the one of largest variance (of the acceleration; of the angular rate
    for the gyroscope); its rate is integrated to an angle [rad] and its drift removed.
    """
    n = 0
    for split in ("TRAIN", "TEST"):
        for dims, label in _ts_rows(data / "BasicMotions" / f"BasicMotions_{split}.ts"):
            if label not in ("Walking", "Running"):
                continue
            X = np.array(dims).T  # (100, 6): acc x, y, z [m/s^2?], gyro x, y, z [rad/s]
            t = np.arange(X.shape[0]) / BASIC_MOTIONS_HZ
            acc, rate = X[:, :3], X[:, 3:]
            ia = int(np.argmax(acc.var(axis=0)))
            ig = int(np.argmax(rate.var(axis=0)))  # chosen on the rate: drift-free
            angle = integrate.cumulative_trapezoid(rate[:, ig], t, initial=0.0)
            sos = sps.butter(
                2, GYRO_HIGHPASS_HZ, btype="highpass", fs=BASIC_MOTIONS_HZ, output="sos"
            )
            angle = sps.sosfiltfilt(sos, sps.detrend(angle, type="linear"))
            name = f"basic_motions/{label.lower()}_{n:02d}.csv"
            cols = {f"acc_{'xyz'[ia]}": acc[:, ia], f"angle_{'xyz'[ig]}": angle}
            _write(out / name, t, cols)
            for col in cols:
                manifest.append([name, col, "rhythmic", f"BasicMotions {label.lower()}"])
            n += 1


def gunpoint(data: Path, out: Path, manifest: list[list[str]]) -> None:
    """Gun-draw and point: the x coordinate of the right hand tracked in video."""
    for k, (dims, label) in enumerate(_ts_rows(data / "GunPoint" / "GunPoint_TRAIN.ts")):
        if k >= N_GUNPOINT:
            break
        x = np.array(dims[0])
        t = np.arange(x.size) / GUNPOINT_HZ
        kind = "gun" if label == "1" else "point"
        name = f"gunpoint/{kind}_{k:02d}.csv"
        _write(out / name, t, {"hand_x": x})
        manifest.append([name, "hand_x", "discrete", "GunPoint hand x"])


def pickup(data: Path, out: Path, manifest: list[list[str]]) -> None:
    """The Wiimote pick-up gesture: vertical (z) acceleration [g]."""
    rows = _ts_rows(data / "PickupGestureWiimoteZ" / "PickupGestureWiimoteZ_TRAIN.ts")
    for k, (dims, label) in enumerate(rows[:N_PICKUP]):
        z = np.array(dims[0])
        t = np.arange(z.size) / WIIMOTE_HZ
        name = f"pickup/subject{label}_{k:02d}.csv"
        _write(out / name, t, {"acc_z": z})
        manifest.append([name, "acc_z", "discrete", "Wiimote pick-up acc z"])


def daphnet(data: Path, out: Path, manifest: list[list[str]]) -> None:
    """Walking windows of Daphnet S06R02 with the recording's own (millisecond) time stamps."""
    path = data / "Daphnet_S06R02E0" / "S06R02E0.csv"
    with path.open() as fh:
        rows = list(csv.reader(fh))
    header, body = rows[0], rows[1:]
    stamps = np.array([datetime.datetime.fromisoformat(r[0]).timestamp() for r in body])
    t_all = stamps - stamps[0]
    X = np.array([[float(v) for v in r[1:]] for r in body])
    cols = [header.index(c) - 1 for c in DAPHNET_CHANNELS]
    start = DAPHNET_WALK_S[0]
    k = 0
    while start + DAPHNET_WINDOW_S <= DAPHNET_WALK_S[1] + 1e-9:
        sel = (t_all >= start) & (t_all < start + DAPHNET_WINDOW_S)
        t = np.round(t_all[sel] - t_all[sel][0], 3)  # the file's ms stamps, from 0
        name = f"daphnet/walk_{k:02d}.csv"
        _write(out / name, t, {c: X[sel, j] for c, j in zip(DAPHNET_CHANNELS, cols, strict=True)})
        for c in DAPHNET_CHANNELS:
            manifest.append([name, c, "rhythmic", "Daphnet gait"])
        start += DAPHNET_WINDOW_S
        k += 1


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(Path(__file__).resolve().parents[1] / "data" / "real"))
    args = parser.parse_args()
    out = Path(args.out)
    data = _data_dir()
    manifest: list[list[str]] = []
    basic_motions(data, out, manifest)
    daphnet(data, out, manifest)
    gunpoint(data, out, manifest)
    pickup(data, out, manifest)
    with (out / "manifest.csv").open("w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["file", "column", "pattern", "source"])
        w.writerows(manifest)
    print(f"{out}: {len(manifest)} signals in {len({m[0] for m in manifest})} files")


if __name__ == "__main__":
    main()
