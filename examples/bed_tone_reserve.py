"""The cerebral bed's dilatory reserve by generation, against the tone the cats' dilations
need (issue 27 §3; docs/model-card-network.md §7m).

At each MAP, each generation's steady diameter in the bed FMU (every mechanism on, the
whole-body loop's venous pressure) against its passive diameter at the same mean
transmural pressure ((p_in + p_out)/2 − ICP): the vessel FMU's Ca²⁺-free wall of the same
preset (`presets/fitted/golding_1998_rat_mca.ssv`), scaled to the generation (its load-free
radius in the bed file over the vessel's: the wall's relative curves do not depend on
its size). The tone is 1 − d/d_passive; "in vitro" is the preset's own tone at that
pressure, without flow or signals.

Then the tone at MAP 100 that each dilation of `data/pial_calibre_responses.csv` needs if
the vessel is passive at the low pressure (as the bed's are, below): d_passive(P_low) /
d_passive(P_100) / (1 + dilation), with the bed's own transmural pressures. Nothing is
fitted here.

    .venv/bin/python examples/bed_tone_reserve.py
"""

import csv
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "python"))
import yaml  # noqa: E402
from calibrate import SteadyVessel, read_ssv_typed  # noqa: E402
from calibrate_bed import BED, BED_FMU, bed_state  # noqa: E402
from cerebral_bed import ROOT  # noqa: E402

PRESET = ROOT / "presets" / "fitted" / "golding_1998_rat_mca.ssv"
GENERATIONS = ("pial", "precortical", "penetrating")
MAPS = (35.0, 40.0, 60.0, 92.177, 100.0, 160.0)
# each dilation datum (dataset, size class) and the generations it speaks for: Auer 1987's
# "large" and "small" pial arteries, the 1979 haemorrhage's > 50 and < 50 µm at MAP 100
DILATIONS = {
    ("auer_1987_cat", "large arteries"): ["pial"],
    ("auer_1987_cat", "small arteries"): ["precortical", "penetrating"],
    ("stroke_1979_cat_haemorrhage", ">50 um"): ["pial", "precortical"],
    ("stroke_1979_cat_haemorrhage", "<50 um at MAP 100"): ["penetrating"],
}


def dilations():
    """(dataset, size class, MAP range, its middle [mmHg], dilation [fraction],
    generations) of the data."""
    with open(ROOT / "data" / "pial_calibre_responses.csv") as f:
        for r in csv.DictReader(f):
            gens = DILATIONS.get((r["dataset"], r["size_class"]))
            value = r["diameter_change_percent"]
            if gens and value and float(value) > 0:
                lo, hi = r["map_low_mmHg"], r["map_high_mmHg"]
                span = lo if lo == hi else f"{lo}-{hi}"
                p = 0.5 * (float(lo) + float(hi))
                yield r["dataset"], r["size_class"], span, p, float(value) / 100, gens


def bed_states(values=None, maps=MAPS):
    """At each MAP: the ICP and each generation's mean transmural pressure and diameter,
    with the bed FMU's parameters `values`."""
    out = {}
    for m, at in bed_state(BED_FMU, maps, GENERATIONS, values).items():
        out[m] = {g: (0.5 * (p_in + p_out) - icp, d) for g, ((p_in, p_out, icp, _), d) in at.items()}
        out[m]["icp"] = at[GENERATIONS[0]][0][2]
    return out


class Preset:
    """The bed's preset in vitro (the vessel FMU, no flow, no signals), scaled to each
    generation: its load-free radius in the bed file over the vessel's (the wall's
    relative curves do not depend on its size)."""

    def __init__(self):
        self.vessel, self.values = SteadyVessel(), read_ssv_typed(PRESET)
        base = self.vessel.default("r_outer_lf")
        self.scale = {s["label"]: float(s["Rlf"]) / base for s in yaml.safe_load(BED.read_text())["network"]}

    def diameter(self, g, p_tm, passive):
        """Generation `g`'s inner diameter [µm] in vitro at `p_tm` [mmHg]; Ca²⁺-free if `passive`."""
        return self.scale[g] * self.vessel.steady(self.values, p_tm, passive=passive)["d_um"]

    def tone(self, g, p_tm, d):
        """The tone 1 − d/d_passive of generation `g` at diameter `d` [µm] and `p_tm`
        [mmHg], and the preset's own tone in vitro there."""
        d_p = self.diameter(g, p_tm, True)
        return 1 - d / d_p, 1 - self.diameter(g, p_tm, False) / d_p


def main():
    preset = Preset()
    states = bed_states()
    print("MAP [mmHg] | ICP | " + " | ".join(f"{g}: P_tm, d [µm], tone (in vitro)" for g in GENERATIONS))
    for m, s in states.items():
        cells = []
        for g in GENERATIONS:
            p_tm, d = s[g]
            bed, vitro = preset.tone(g, p_tm, d)
            cells.append(f"{p_tm:.1f}, {d:.1f}, {bed:+.3f} ({vitro:.3f})")
        print(f"{m:g} | {s['icp']:.1f} | " + " | ".join(cells))
    print("\nthe tone at MAP 100 each dilation needs (passive at the low MAP):")
    print("data | size class | MAP | dilation | generation | d_p(low)/d_p(100) | tone needed | the bed's")
    for study, size, span, m, dil, gens in dilations():
        low = min(states, key=lambda x: abs(x - m))
        for g in gens:
            ratio = preset.diameter(g, states[low][g][0], True) / preset.diameter(g, states[100.0][g][0], True)
            tone_now = preset.tone(g, *states[100.0][g])[0]
            print(f"{study} | {size} | {span} (bed at {low:g}) | +{dil:.0%} | {g} | {ratio:.3f} | {1 - ratio / (1 + dil):.2f} | {tone_now:.3f}")
    print("\nwhat takes the tone: at MAP 100, each generation's tone with signals switched off")
    for label, values in (("every mechanism", {}), ("no CO2 signal", {"co2": False}),
                          ("no metabolic signal", {"metabolic": False}),
                          ("neither", {"co2": False, "metabolic": False})):
        s = bed_states(values, (100.0,))[100.0]
        print(f"{label}: " + ", ".join(f"{g} {preset.tone(g, *s[g])[0]:.3f}" for g in GENERATIONS))


if __name__ == "__main__":
    main()
