"""Calcium washout and re-addition through the FMU (issue 10, model-card-active §7a):
the inner diameter of the default vessel at 60 and 100 mmHg (ΔP = 1 mmHg) over cycles of
20 s calcium-free and 40 s with calcium, and the diameter 40 s after washouts of 1 to
20 s. Prints the recovery per cycle; with `--out DIR` writes `washout.png` there.

    .venv/bin/python examples/washout.py [--fmu path/to/SelfRegulatedVessel.fmu] [--out DIR]
"""

import argparse
import pathlib

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

MMHG = 133.322  # Pa
FMU = pathlib.Path(__file__).resolve().parents[1] / "target" / "fmu" / "SelfRegulatedVessel.fmu"
H = 0.05  # communication step [s]


class Vessel:
    """One FMU instance at constant port pressures; the calcium-free input switches."""

    def __init__(self, fmu, unzipped, p_in_mmhg, dp_mmhg=1.0):
        md = read_model_description(str(fmu))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                               modelIdentifier=md.coSimulation.modelIdentifier,
                               instanceName="washout")
        s = self.slave
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setReal([self.vr["p_in"], self.vr["p_out"]],
                  [p_in_mmhg * MMHG, (p_in_mmhg - dp_mmhg) * MMHG])
        s.exitInitializationMode()
        self.t = 0.0
        self.trace = [(0.0, self.diameter())]

    def diameter(self):
        """Mean inner diameter [µm]."""
        return self.slave.getReal([self.vr["d_inner_mean"]])[0] * 1e6

    def hold(self, calcium_free, seconds):
        """Run `seconds` with calcium removed or present; returns the diameter at the end."""
        self.slave.setBoolean([self.vr["calcium_free"]], [calcium_free])
        for _ in range(round(seconds / H)):
            self.slave.doStep(self.t, H)
            self.t += H
            self.trace.append((self.t, self.diameter()))
        return self.trace[-1][1]

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()


def cycles(fmu, unzipped, p_in, n=3, off=20.0, on=40.0):
    """Control diameter, the diameter 40 s after each re-addition, and the time trace."""
    v = Vessel(fmu, unzipped, p_in)
    control = v.diameter()
    after = []
    for _ in range(n):
        v.hold(True, off)
        after.append(v.hold(False, on))
    trace = v.trace
    v.close()
    return control, after, trace


def durations(fmu, unzipped, p_in, washouts=(1, 2, 3, 4, 5, 6, 8, 12, 20)):
    """(washout [s], diameter 40 s after re-addition [µm]) for each washout length."""
    rows = []
    for w in washouts:
        v = Vessel(fmu, unzipped, p_in)
        v.hold(True, w)
        rows.append((w, v.hold(False, 40.0)))
        v.close()
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", type=pathlib.Path, default=FMU)
    ap.add_argument("--out", type=pathlib.Path, help="write washout.png into this folder")
    args = ap.parse_args()
    unzipped = extract(str(args.fmu))
    results = {}
    for p in (60, 100):
        control, after, trace = cycles(args.fmu, unzipped, p)
        scan = durations(args.fmu, unzipped, p)
        results[p] = (control, trace, scan)
        rel = ", ".join(f"{d / control - 1:+.1e}" for d in after)
        print(f"{p} mmHg: control {control:.2f} µm; 40 s after each re-addition: {rel}")
        for w, d in scan:
            note = "" if abs(d / control - 1) < 0.01 else "   not recovered (model-card-active §7a)"
            print(f"   {w:>4} s calcium-free -> {d:.2f} µm{note}")
    if args.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4))
        for p, (control, trace, scan) in results.items():
            t, d = zip(*trace)
            ax.plot(t, d, label=f"{p} mmHg")
            bx.plot([w for w, _ in scan], [dd / control for _, dd in scan], "o-", label=f"{p} mmHg")
        for k in range(3):
            ax.axvspan(60 * k, 60 * k + 20, color="0.9", lw=0)
        ax.set(xlabel="time [s] (grey: calcium-free)", ylabel="inner diameter [µm]",
               title="20 s washout, 40 s calcium, 3 cycles")
        bx.axhline(1.0, color="0.6", lw=0.8)
        bx.set(xlabel="washout length [s]", ylabel="diameter 40 s after / control",
               title="recovery against washout length")
        ax.legend()
        bx.legend()
        fig.tight_layout()
        args.out.mkdir(parents=True, exist_ok=True)
        fig.savefig(args.out / "washout.png", dpi=120)
        print(f"wrote {args.out / 'washout.png'}")


if __name__ == "__main__":
    main()
