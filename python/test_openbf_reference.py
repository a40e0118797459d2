"""openBF's stored runs: the reader, and two of its models as our FMUs against them
(docs/model-card-network.md §7n). The FMUs `target/fmu/cca.fmu` and `ibif.fmu` are packed
by scripts/test (`fmu-build --network tests/openbf/boileau2015/{cca,ibif}/...`)."""

import importlib.util
import os

import pytest
import yaml

from openbf_reference import read

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REFERENCE = os.path.join(ROOT, "tests", "openbf", "reference")
NETWORKS = {
    "circle_of_willis": "alastruey2007/circle_of_willis.yaml",
    "cca": "boileau2015/cca/cca.yaml",
    "ibif": "boileau2015/ibif/ibif.yaml",
    "adan56": "boileau2015/adan56/adan56.yaml",
}


def comparison():
    path = os.path.join(ROOT, "examples", "openbf_comparison.py")
    spec = importlib.util.spec_from_file_location("openbf_comparison", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("model", sorted(NETWORKS))
def test_every_stored_run_reads_with_its_network_files_vessels(model):
    ref = read(os.path.join(REFERENCE, f"ref_{model}.jls"))
    with open(os.path.join(ROOT, "tests", "openbf", NETWORKS[model])) as f:
        labels = {v["label"] for v in yaml.safe_load(f)["network"]}
    assert set(ref) == labels
    for fields in ref.values():
        assert {"P", "Q"} <= set(fields)
        for m in fields.values():
            assert m.shape == (100, 6)
    # a physiological pressure [Pa] at every cell: 20 to 250 mmHg
    for fields in ref.values():
        p = fields["P"][:, 1:]
        assert 20 * 133.322 < p.min() and p.max() < 250 * 133.322


def test_a_cut_or_foreign_file_is_refused_not_misread(tmp_path):
    with open(os.path.join(REFERENCE, "ref_cca.jls"), "rb") as f:
        data = f.read()
    cut = tmp_path / "cut.jls"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="past the end|after the last matrix"):
        read(cut)
    foreign = tmp_path / "foreign.jls"
    foreign.write_bytes(b"PK\x03\x04" + data[4:])
    with pytest.raises(ValueError, match="7JL"):
        read(foreign)


@pytest.mark.parametrize("model", ["cca", "ibif"])
def test_the_carotid_and_the_iliac_bifurcation_are_openbfs_within_3_percent(model):
    fmu = os.path.join(ROOT, "target", "fmu", f"{model}.fmu")
    assert os.path.exists(fmu), f"pack it: cargo run --release -p fmu-build -- --network tests/openbf/{NETWORKS[model]}"
    rows = comparison().compare(model)
    # issue 28 §3's goal for the shape (measured: at most 0.60 % and 1.50 %); the means
    # are set by the same resistances (measured: within 0.17 % and 0.05 %)
    worst = max(rows, key=lambda r: r["shape"])
    assert worst["shape"] < 0.03, worst
    worst = max(rows, key=lambda r: abs(r["mean"]))
    assert abs(worst["mean"]) < 0.005, worst
