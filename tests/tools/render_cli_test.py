#!/usr/bin/env python3
"""ctest checks of `vkd render` on small renders (stdlib only).

Modes:
  leak      cases/half, all light, exact normalization, path-traced reference: the error near
            occluding walls (stages.csv rmse_mask, the leak region) drops by at least half from
            none to VONOVA.
  analytic  cases/half with --light direct: the reference is the closed form (point light, exact
            visibility); RMSE does not increase from one stage to the next.
  auto      --stages auto gives the same PFM bytes as the full stages, and reports skips.
  threads   the same images (PFM bytes) with --threads 1 and --threads 2, for mc-cv and exact.
  errors    bad options exit 2 and write nothing.
  seeds     tools/render_seeds.py over 3 runs: the table's shape, its mean RMSE equals the mean of
            the runs' stages.csv, the noise is positive, and none's bias (the leak) is several times
            VONOVANA's.
  estimate  `vkd estimate --normalize mc|mc-cv`: E_stderr is reported, none and VO (F_t, no
            visibility) equal the exact run, the other stages lie within 5 stderr of it.
Usage: render_cli_test.py MODE VKD SOURCE_DIR WORK_DIR"""
import csv
import os
import shutil
import subprocess
import sys

STAGES = ["none", "VO", "VONO", "VONOVA", "VONOVANA"]


def run(vkd, args, expect=0):
    p = subprocess.run([vkd, "render"] + args, capture_output=True, text=True)
    if p.returncode != expect:
        sys.exit(f"FAIL: vkd render {' '.join(args)} exited {p.returncode} (expected {expect}):\n{p.stderr}")
    return p


def table(out):
    with open(os.path.join(out, "stages.csv")) as f:
        return {r["stage"]: r for r in csv.DictReader(f)}


def same_bytes(a, b, stages):
    for s in stages:
        with open(os.path.join(a, s + ".pfm"), "rb") as f, open(os.path.join(b, s + ".pfm"), "rb") as g:
            if f.read() != g.read():
                sys.exit(f"FAIL: {s}.pfm differs between {a} and {b}")


def main():
    mode, vkd, src, work = sys.argv[1:5]
    half = os.path.join(src, "cases", "half", "case.json")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    small = ["--resolution", "16", "12"]
    if mode == "leak":
        out = os.path.join(work, "leak")
        run(vkd, [half, "--out", out, "--normalize", "exact", "--stages", "none,VONOVA", "--photons", "20000",
                  "--reference-samples", "256"] + small)
        t = table(out)
        none, va = float(t["none"]["rmse_mask"]), float(t["VONOVA"]["rmse_mask"])
        print(f"leak region RMSE: none {none:.5g}, VONOVA {va:.5g} (ratio {va / none:.3f}); "
              f"mask pixels {t['none']['mask_pixels']}")
        if int(t["none"]["mask_pixels"]) < 10:
            sys.exit("FAIL: the leak mask is nearly empty: the test would prove nothing")
        if not va <= 0.5 * none:
            sys.exit("FAIL: the leak region's error did not drop by half from none to VONOVA")
        # the leak is an overestimate: none's mean signed error near walls is positive and large
        if not float(t["none"]["mean_signed_error_mask"]) > 2 * abs(float(t["VONOVA"]["mean_signed_error_mask"])):
            sys.exit("FAIL: none does not overestimate near the wall as a leak does")
    elif mode == "analytic":
        out = os.path.join(work, "analytic")
        run(vkd, [half, "--out", out, "--normalize", "exact", "--light", "direct", "--reference", "analytic",
                  "--photons", "40000"] + small)
        t = table(out)
        r = [float(t[s]["rmse"]) for s in STAGES]
        print("RMSE per stage against the closed form:", dict(zip(STAGES, r)))
        for a, b, sa, sb in zip(r, r[1:], STAGES, STAGES[1:]):
            if not b <= a * (1 + 1e-12):
                sys.exit(f"FAIL: RMSE increased from {sa} ({a}) to {sb} ({b})")
        if not r[-1] < 0.7 * r[0]:
            sys.exit("FAIL: the stages do not reduce the error on the analytic case")
    elif mode == "auto":
        for light in ("direct", "all"):
            full, auto = os.path.join(work, "full-" + light), os.path.join(work, "auto-" + light)
            common = [half, "--normalize", "exact", "--light", light, "--photons", "4000", "--reference", "none",
                      "--resolution", "12", "9"]
            run(vkd, common + ["--out", full])
            run(vkd, common + ["--out", auto, "--stages", "auto"])
            same_bytes(full, auto, STAGES)
            t = table(auto)
            skips = {s: (t[s]["skipped_empty_box"], t[s]["skipped_vo_free_view"], t[s]["ancestor_factors_reused"],
                         t[s]["ancestor_factors"]) for s in STAGES}
            print(light, "auto == full, skips (empty box, VO free view, NA reused / total):", skips)
            if light == "direct" and int(t["VONOVANA"]["ancestor_factors_reused"]) == 0:
                sys.exit("FAIL: no ancestor factor was reused on the direct-light half case (the skip never ran)")
    elif mode == "threads":
        for norm in ("mc-cv", "exact"):
            outs = []
            for th in ("1", "2"):
                out = os.path.join(work, f"{norm}-t{th}")
                run(vkd, [half, "--out", out, "--normalize", norm, "--photons", "4000", "--reference-samples", "16",
                          "--iterations", "2", "--threads", th, "--resolution", "10", "8"])
                outs.append(out)
            same_bytes(outs[0], outs[1], STAGES + ["reference"])
            print(norm, ": identical images with 1 and 2 threads")
        # a different seed changes the image (the check above can fail)
        out = os.path.join(work, "seed1")
        run(vkd, [half, "--out", out, "--normalize", "mc-cv", "--photons", "4000", "--reference-samples", "16",
                  "--iterations", "2", "--seed", "1", "--resolution", "10", "8"])
        with open(os.path.join(out, "none.pfm"), "rb") as f, open(os.path.join(work, "mc-cv-t1", "none.pfm"), "rb") as g:
            if f.read() == g.read():
                sys.exit("FAIL: seed 1 gives the same image as seed 0")
    elif mode == "seeds":
        out = os.path.join(work, "seeds")
        p = subprocess.run([sys.executable, os.path.join(src, "tools", "render_seeds.py"), vkd, half, out, "3",
                            "--normalize", "exact", "--photons", "20000", "--stages", "none,VONOVANA"] + small,
                           capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"FAIL: render_seeds.py exited {p.returncode}:\n{p.stderr}")
        print(p.stdout)
        with open(os.path.join(out, "seeds.csv")) as f:
            t = {r["stage"]: r for r in csv.DictReader(f)}
        if sorted(t) != ["VONOVANA", "none"]:
            sys.exit(f"FAIL: seeds.csv stages {sorted(t)}")
        for s in t:
            runs = [float(table(os.path.join(out, f"seed-{r}"))[s]["rmse"]) for r in range(3)]
            if abs(float(t[s]["rmse"]) - sum(runs) / 3) > 1e-5 * max(runs):
                sys.exit(f"FAIL: {s}: mean RMSE {t[s]['rmse']} is not the mean of {runs}")
            if not float(t[s]["noise"]) > 0:
                sys.exit(f"FAIL: {s}: no noise across seeds")
        if not float(t["none"]["bias_only"]) > 3 * float(t["VONOVANA"]["bias_only"]):
            sys.exit("FAIL: the leak bias of none is not several times VONOVANA's")
    elif mode == "errors":
        out = os.path.join(work, "bad")
        for bad in (["--stages", "VX"], ["--normalize", "nope"], ["--photons", "0"], ["--light", "x"],
                    ["--reference", "analytic"], ["--resolution", "0", "4"], ["--coplanar-ancestors", "maybe"]):
            p = run(vkd, [half, "--out", out] + bad, expect=2)
            if os.path.exists(out):
                sys.exit(f"FAIL: {bad} wrote {out}")
            print("exit 2:", bad, "->", p.stderr.strip().splitlines()[-1])
        # a render case needs no queries (render does not use them): the same images without them
        import json
        with open(half) as f:
            j = json.load(f)
        j.pop("queries", None)
        j["scene"]["file"] = os.path.join(os.path.dirname(half), j["scene"]["file"]) if "file" in j["scene"] else None
        if j["scene"]["file"] is None:
            del j["scene"]["file"]
        noq = os.path.join(work, "noqueries.json")
        with open(noq, "w") as f:
            json.dump(j, f)
        a, b = os.path.join(work, "with"), os.path.join(work, "without")
        args = ["--stages", "none,VO", "--photons", "2000", "--reference", "none"] + small
        run(vkd, [half, "--out", a] + args)
        run(vkd, [noq, "--out", b] + args)
        same_bytes(a, b, ["none", "VO"])
        print("a case without queries renders the same images")
    elif mode == "estimate":
        import json
        case = os.path.join(src, "cases", "occlusion", "case.json")
        ph = os.path.join(work, "photons.csv")
        with open(ph, "w") as f:
            f.write("px,py,pz,ax,ay,az,power,tri\n")
            for i in range(9):
                for j in range(9):
                    f.write(f"{-0.4 + 0.1 * i},{-0.4 + 0.1 * j},0,{0.1 * i - 0.3},0.1,3,{1 + 0.1 * j},0\n")

        def est(norm):
            p = subprocess.run([vkd, "estimate", case, "--photons", ph, "--normalize", norm], capture_output=True, text=True)
            if p.returncode != 0:
                sys.exit(f"FAIL: vkd estimate --normalize {norm}: {p.stderr}")
            return json.loads(p.stdout)["queries"]
        ex = est("exact")
        stochastic = 0
        for norm in ("mc", "mc-cv"):
            mc = est(norm)
            for q, (a, b) in enumerate(zip(ex, mc)):
                for s in STAGES:
                    ea, eb = a["stages"][s]["E"], b["stages"][s]["E"]
                    se = b["stages"][s]["E_stderr"]
                    if s in ("none", "VO"):
                        if ea != eb or se != 0:
                            sys.exit(f"FAIL: {norm} query {q} {s}: {eb} (se {se}) != exact {ea}")
                    elif se > 0:
                        stochastic += 1
                        if abs(ea - eb) > 5 * se:
                            sys.exit(f"FAIL: {norm} query {q} {s}: {eb} +- {se} vs exact {ea}")
                    elif abs(ea - eb) > 1e-9 * max(abs(ea), 1e-300):
                        sys.exit(f"FAIL: {norm} query {q} {s}: {eb} with zero stderr vs exact {ea}")
                    print(norm, q, s, "exact", ea, norm, eb, "+-", se)
        if stochastic == 0:
            sys.exit("FAIL: no stochastic estimate: the occlusion case should make some")
    else:
        sys.exit("unknown mode " + mode)
    print("PASS", mode)


if __name__ == "__main__":
    main()
