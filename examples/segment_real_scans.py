#!/usr/bin/python3
"""Segments the real scans and plots each one's roughness histogram with the
threshold sherd chose (the Otsu split of log10 e_kr, clamped).

    PYTHONPATH=build/python /usr/bin/python3 examples/segment_real_scans.py [OUTDIR]

The scans are ../shared/data/real/*.obj (SHERD_REAL_DATA names another
folder); writes OUTDIR/NAME.roughness.png (default: roughness_plots/) and
prints a line per scan. Needs matplotlib (Debian: python3-matplotlib).
"""
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sherd  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def plot(name, result, path):
    threshold = result.thresholds["roughness_threshold"]
    used = result.segment >= 0
    roughness = result.roughness[used]
    floor = result.params["roughness_floor"]
    values = np.log10(np.maximum(roughness, floor))
    fracture = result.fracture[used] != 0
    fig, ax = plt.subplots(figsize=(7, 4))
    bins = np.linspace(values.min(), values.max(), 80)
    ax.hist([values[~fracture], values[fracture]], bins=bins, stacked=True, color=["#4a7fb5", "#d9542b"],
            label=["vertices of original faces", "vertices of fracture faces"])
    ax.axvline(np.log10(threshold["value"]), color="black", linestyle="--",
               label=f"threshold {threshold['value']:.3g} ({'auto' if threshold['automatic'] else 'given'}, "
                     f"separability {threshold['separability']:.2f}{', weak' if threshold['weak'] else ''})")
    ax.set_xlabel("log10 roughness e_kr")
    ax.set_ylabel("vertices")
    ax.set_title(f"{name}: {result.face_count} faces, {sum(f['type'] == 'fracture' for f in result.faces)} fracture")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    data = os.environ.get("SHERD_REAL_DATA", os.path.join(HERE, "..", "..", "shared", "data", "real"))
    outdir = sys.argv[1] if len(sys.argv) > 1 else "roughness_plots"
    scans = sorted(glob.glob(os.path.join(data, "*.obj")))
    if not scans:
        sys.exit(f"no .obj scans in {data}: set SHERD_REAL_DATA to the folder of the real scans")
    os.makedirs(outdir, exist_ok=True)
    for scan in scans:
        name = os.path.splitext(os.path.basename(scan))[0]
        V, F = sherd.read(scan)
        result = sherd.segment(V, F)
        path = os.path.join(outdir, f"{name}.roughness.png")
        plot(name, result, path)
        warnings = "".join(f"; warning: {w}" for w in result.warnings)
        print(f"{name}: {len(V)} vertices, {result.face_count} faces, threshold "
              f"{result.thresholds['roughness_threshold']['value']:.3g}, {result.timings['total']:.2f} s "
              f"-> {path}{warnings}")


if __name__ == "__main__":
    main()
