#!/usr/bin/python3
"""One picture of a `vkd render` output folder: the reference and each stage (tonemapped, top row)
with its false-colour difference against the reference (bottom row; red: too bright, blue: too
dark, on the fixed scale of the diff PNGs), and each stage's RMSE from stages.csv in the title.

Usage: tools/render_montage.py OUT_DIR PICTURE.png [--title TEXT]
Needs Debian's python3-matplotlib (run with /usr/bin/python3)."""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("png")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    with open(os.path.join(a.dir, "stages.csv")) as f:
        rows = list(csv.DictReader(f))
    names = ["reference"] + [r["stage"] for r in rows]
    fig, ax = plt.subplots(2, len(names), figsize=(2.2 * len(names), 4.4), squeeze=False)
    for i, n in enumerate(names):
        ax[0, i].imshow(mpimg.imread(os.path.join(a.dir, n + ".png")), cmap="gray", vmin=0, vmax=1,
                        interpolation="nearest")
        title = n
        if n != "reference":
            r = rows[i - 1]
            title += f"\nRMSE {float(r['rmse']):.3f}, near walls {float(r['rmse_mask']):.3f}"
            ax[1, i].imshow(mpimg.imread(os.path.join(a.dir, n + "-diff.png")), interpolation="nearest")
        ax[0, i].set_title(title, fontsize=8)
        for k in (0, 1):
            ax[k, i].axis("off")
    if a.title:
        fig.suptitle(a.title, fontsize=9)
    plt.tight_layout()
    tmp = a.png + ".tmp.png"
    plt.savefig(tmp, dpi=70)
    os.replace(tmp, a.png)


if __name__ == "__main__":
    main()
