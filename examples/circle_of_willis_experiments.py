"""The circle of Willis's experiments (issue 28 §5; docs/model-card-network.md §7l), each
run with the autoregulated beds (networks/circle_of_willis_autoregulated.yaml) and with
the published Windkessel outlets (networks/circle_of_willis.yaml), through the network
engine (`examples/circle_of_willis`, Rust), from the steady state of the mean aortic
inflow:

- the anatomy: intact; the left ICA occluded; a missing left A1; a missing left P1
  (the fetal PCA); a missing left PCoA (each vessel removed);
- a step of the aortic inflow of +20 % and -20 % (the network is driven by its published
  inflow, so the step is the inflow's; the mean arterial pressure follows).

It prints a table (the six territories' mean flows, the communicating arteries' flows;
for the steps, CBF's largest change in the first 10 beats, its change at the end, and the
share of the first taken back) and draws docs/figures/circle_of_willis_experiments.png.

    .venv/bin/python examples/circle_of_willis_experiments.py [--quick]

(--quick: 40 beats after the steps instead of 150; --plot: the figure again from the
last run's target/network/circle_of_willis_experiments.npy; --occlusions: only the left
ICA occluded in each variant, the territories' flows as shares of the intact circle's.)
"""

import csv
import pathlib
import subprocess
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
OUT = ROOT / "target" / "network"
EFFERENT = ["L-ACA-A2", "R-ACA-A2", "L-MCA", "R-MCA", "L-PCA-P2", "R-PCA-P2"]
COMMUNICATING = ["ACoA", "L-PCoA", "R-PCoA"]
ANATOMY = {"intact": [], "left ICA occluded": ["L-int-carotidI"], "no left A1": ["L-ACAA1"],
           "no left P1 (fetal PCA)": ["L-PCAP1"], "no left PCoA": ["L-PCoA"]}
# the left ICA occluded in each variant: which one least supports the territories
# (Alastruey et al. 2008 name the contralateral A1's absence; 2007 the ACoA as the
# critical collateral)
OCCLUDED = {"complete": ["L-int-carotidI"],
            "no right A1 (contralateral)": ["L-int-carotidI", "R-ACAA1"],
            "no left A1 (ipsilateral)": ["L-int-carotidI", "L-ACAA1"],
            "no ACoA": ["L-int-carotidI", "ACoA"]}
BEDS = {"autoregulated beds": ["--autoregulated"], "Windkessels": []}
SETTLE = 12  # beats from the steady state before reading or stepping


def run(args):
    """The Rust example with `args`; its stdout."""
    cmd = ["cargo", "run", "--quiet", "--release", "--example", "circle_of_willis", "--"] + args
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(args)}: {r.stderr}")
    return r.stdout


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def anatomy(bed_flags, removed):
    """The last beat's mean flows [mL/s] of the efferent and communicating arteries."""
    run([str(SETTLE), "--steady", *bed_flags] + ([f"--remove={','.join(removed)}"] if removed else []))
    file = "circle_of_willis_autoregulated" if bed_flags else "circle_of_willis"
    name = file + (f"_without_{'+'.join(removed)}" if removed else "")
    return {r["artery"]: float(r["mean_flow_mL_s"]) for r in read(OUT / f"{name}_means.csv")}


def step(bed_flags, scale, beats):
    """Per-beat MAP [mmHg] and the six territories' CBF [mL/s] through a step of the
    inflow by `scale` at beat SETTLE + 1."""
    run([str(SETTLE + beats), "--steady", *bed_flags, f"--inflow-step={scale}@{SETTLE + 1}"])
    file = "circle_of_willis_autoregulated" if bed_flags else "circle_of_willis"
    rows = read(OUT / f"{file}_step_cycles.csv")
    maps = np.array([float(r["MAP_mmHg"]) for r in rows])
    cbf = np.array([sum(float(r[f"{e}_mL_s"]) for e in EFFERENT) for r in rows])
    return maps, cbf


def restoration(cbf):
    """CBF's change against the beat before the step: its extreme over the first 10
    beats after it, at the end, and the share of the extreme taken back by the end."""
    change = cbf[SETTLE:] / cbf[SETTLE - 1] - 1.0
    peak = change[np.argmax(np.abs(change[:10]))]
    return peak, change[-1], 1.0 - change[-1] / peak


def occlusions():
    """The left ICA occluded in each variant of OCCLUDED: the territories' flows against
    the intact circle's, as a table."""
    print("| left ICA occluded, variant | outlets | " + " | ".join(EFFERENT)
          + " | six | " + " | ".join(COMMUNICATING) + " [mL/s] |")
    print("|---" * (3 + len(EFFERENT) + len(COMMUNICATING)) + "|")
    for bed, flags in BEDS.items():
        intact = anatomy(flags, [])
        for label, removed in OCCLUDED.items():
            q = anatomy(flags, removed)
            share = sum(q[a] for a in EFFERENT) / sum(intact[a] for a in EFFERENT)
            print(f"| {label} | {bed} | "
                  + " | ".join(f"{100 * q[a] / intact[a]:.1f} %" for a in EFFERENT)
                  + f" | {100 * share:.1f} % | " + " | ".join(f"{q[a]:+.3f}" for a in COMMUNICATING)
                  + " |", flush=True)


def main():
    if "--occlusions" in sys.argv[1:]:
        return occlusions()
    beats = 40 if "--quick" in sys.argv[1:] else 150
    saved = OUT / "circle_of_willis_experiments.npy"
    if "--plot" in sys.argv[1:]:
        table, steps, beats = np.load(saved, allow_pickle=True)
        figure(table, steps, beats)
        return
    table = {}
    for bed, flags in BEDS.items():
        for label, removed in ANATOMY.items():
            table[(bed, label)] = anatomy(flags, removed)
            q = table[(bed, label)]
            print(f"{bed:18s} {label:24s} " + " ".join(f"{q[a]:6.3f}" for a in EFFERENT + COMMUNICATING),
                  flush=True)
    print("\n| anatomy | outlets | " + " | ".join(EFFERENT) + " | six [mL/min] | " + " | ".join(COMMUNICATING) + " |")
    print("|---" * (3 + len(EFFERENT) + len(COMMUNICATING)) + "|")
    for (bed, label), q in table.items():
        six = 60 * sum(q[a] for a in EFFERENT)
        print(f"| {label} | {bed} | " + " | ".join(f"{q[a]:.3f}" for a in EFFERENT) + f" | {six:.0f} | "
              + " | ".join(f"{q[a]:+.3f}" for a in COMMUNICATING) + " |")
    steps = {}
    for bed, flags in BEDS.items():
        for scale in (1.2, 0.8):
            steps[(bed, scale)] = step(flags, scale, beats)
            maps, cbf = steps[(bed, scale)]
            peak, last, back = restoration(cbf)
            print(f"{bed}, inflow x{scale}: MAP {maps[SETTLE - 1]:.1f} -> {maps[SETTLE + 9]:.1f} (10 beats) -> "
                  f"{maps[-1]:.1f} mmHg; CBF {100 * peak:+.1f} % at most in the first 10 beats, "
                  f"{100 * last:+.1f} % after {beats} beats: {100 * back:.0f} % of it taken back", flush=True)
    np.save(saved, np.array([table, steps, beats], dtype=object), allow_pickle=True)
    figure(table, steps, beats)


def figure(table, steps, beats):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch
    fig, ax = plt.subplots(1, 2, figsize=(13, 4.8))
    variants = [k for k in ANATOMY if k != "intact"]
    x = np.arange(len(EFFERENT))
    width = 0.8 / (2 * len(variants))
    for k, label in enumerate(variants):
        for j, (bed, hatch) in enumerate((("autoregulated beds", None), ("Windkessels", "//"))):
            q, intact = table[(bed, label)], table[(bed, "intact")]
            change = [100 * (q[a] / intact[a] - 1) for a in EFFERENT]
            ax[0].bar(x + (2 * k + j) * width, change, width, color=f"C{k}", hatch=hatch, edgecolor="k", lw=0.3)
    ax[0].set_xticks(x + 0.4 - width / 2)
    ax[0].set_xticklabels(EFFERENT)
    ax[0].axhline(0, color="k", lw=0.5)
    ax[0].set_ylabel("territory's mean flow against the intact circle [%]")
    ax[0].set_title("Anatomy: the 12th beat from the steady state of the mean inflow")
    handles = [Patch(color=f"C{k}", label=v) for k, v in enumerate(variants)]
    handles += [Patch(facecolor="w", edgecolor="k", label="autoregulated beds"),
                Patch(facecolor="w", edgecolor="k", hatch="//", label="Windkessels")]
    ax[0].legend(handles=handles, fontsize=7)
    for (bed, scale), (maps, cbf) in steps.items():
        t = np.arange(len(cbf)) - SETTLE + 0.5
        keep = t > -3
        ax[1].plot(t[keep], 100 * (cbf[keep] / cbf[SETTLE - 1] - 1), "-" if bed.startswith("auto") else "--",
                   label=f"{bed}, inflow x{scale}")
    ax[1].axhline(0, color="k", lw=0.5)
    ax[1].set_xlabel("time after the step [s]")
    ax[1].set_ylabel("six territories' CBF against the beat before [%]")
    ax[1].set_title(f"A step of the aortic inflow, beat means ({beats} beats)")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    path = ROOT / "docs" / "figures" / "circle_of_willis_experiments.png"
    fig.savefig(path, dpi=110)
    print("wrote", path.relative_to(ROOT))


if __name__ == "__main__":
    main()
