"""``hardpoint wear`` end to end on the presets: files, tables, --compare, modes, errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from hardpoint.cli import COMMANDS, main
from hardpoint.io.corner_file import dump, load_preset
from hardpoint.kinematics.sweep import sweep
from hardpoint.pipeline.wear import WEAR_FILES as OUTPUTS
from hardpoint.tyre.model import TyreModel
from hardpoint.tyre.wear import CSV_COLUMNS, SUMMARY_FIGURES, wear_of_sweep

TRAVEL = "-120:120:41"


def test_registered() -> None:
    assert "wear" in COMMANDS


def test_wear_preset_writes_files_and_table(tmp_path: Path, capsys) -> None:
    out = tmp_path / "w"
    assert main(["wear", "--preset", "lunar-rover", "--travel", TRAVEL, "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    for name in OUTPUTS:
        assert (out / name).is_file(), name
    assert not (out / "wear_compare.csv").exists()
    assert not [p for p in out.iterdir() if p.name.startswith(".")]   # no temp files left

    corner = load_preset("lunar-rover")
    tyre = TyreModel.from_corner(corner)
    expected = wear_of_sweep(sweep(corner, np.linspace(-120, 120, 41)), tyre)

    table = pd.read_csv(out / "wear.csv")
    assert list(table.columns) == list(CSV_COLUMNS)
    assert len(table) == 41
    assert np.allclose(table["wear_nmm"], expected.wear_nmm, rtol=1e-9)
    assert np.allclose(table["wear_toe_nmm"] + table["wear_camber_nmm"], table["wear_nmm"],
                       rtol=1e-9)

    doc = json.loads((out / "wear.json").read_text())
    assert doc["corner"] == "lunar-rover" and doc["mode"] == "parts"
    for figure, _ in SUMMARY_FIGURES:
        assert doc[figure] == pytest.approx(getattr(expected.summary, figure), rel=1e-12)
    assert doc["tyre"]["tread_stiffness_n_per_m2"] == pytest.approx(50166.458, rel=1e-7)
    assert ("tread stiffness c_py = k_r/(2a) (isotropic mesh, k_y = k_r) = 50166.5 N/m^2"
            in doc["assumptions"])
    for png in ("wear_camber.png", "wear_toe.png", "wear_stroke.png"):
        assert (out / png).read_bytes()[:4] == b"\x89PNG"

    assert "lunar-rover: wear work, parts mode" in printed
    assert "comprehensive wear work (mean over the stroke)" in printed
    assert f"{expected.summary.comprehensive_nmm:.6g}" in printed
    assert "isotropic mesh" in printed
    assert "wrote" in printed


def test_compare_with_preset_and_with_file(tmp_path: Path, capsys) -> None:
    other_file = dump(load_preset("lunar-rover-published-opt"), tmp_path / "opt.toml")
    docs = []
    for other in ("lunar-rover-published-opt", str(other_file)):
        out = tmp_path / f"cmp{len(docs)}"
        rc = main(["wear", "--preset", "lunar-rover", "--compare", other, "--travel", TRAVEL,
                   "--out", str(out)])
        assert rc == 0
        printed = capsys.readouterr().out
        assert "negative = less wear after" in printed and "% (less)" in printed
        doc = json.loads((out / "wear.json").read_text())
        cmp_doc = doc["compare"]
        assert cmp_doc["before"] == "lunar-rover"
        assert cmp_doc["after"] == "lunar-rover-published-opt"
        row = cmp_doc["figures"]["comprehensive_nmm"]
        assert row["before_nmm"] == pytest.approx(doc["comprehensive_nmm"])
        assert row["after_nmm"] == pytest.approx(cmp_doc["other"]["comprehensive_nmm"])
        assert row["change_pct"] == pytest.approx(
            100.0 * (row["after_nmm"] / row["before_nmm"] - 1.0))
        assert f"{row['change_pct']:+.2f}" in printed
        table = pd.read_csv(out / "wear_compare.csv")
        assert list(table["figure"]) == [f for f, _ in SUMMARY_FIGURES]
        docs.append(doc)
    assert docs[0]["compare"]["figures"] == docs[1]["compare"]["figures"]


@pytest.mark.parametrize("mode", ["signed", "spin"])
def test_modes(tmp_path: Path, mode: str, capsys) -> None:
    out = tmp_path / mode
    assert main(["wear", "--preset", "lunar-rover", "--camber-mode", mode, "--travel", TRAVEL,
                 "--out", str(out)]) == 0
    assert f"{mode} mode" in capsys.readouterr().out
    doc = json.loads((out / "wear.json").read_text())
    assert doc["mode"] == mode
    corner = load_preset("lunar-rover")
    expected = wear_of_sweep(sweep(corner, np.linspace(-120, 120, 41)),
                             TyreModel.from_corner(corner), camber_mode=mode)
    assert doc["comprehensive_nmm"] == pytest.approx(expected.summary.comprehensive_nmm)


def test_corner_file_argument(tmp_path: Path) -> None:
    path = dump(load_preset("lunar-rover"), tmp_path / "rover.toml")
    assert main(["wear", str(path), "--travel", "-60:60:13", "--out", str(tmp_path / "o")]) == 0
    assert len(pd.read_csv(tmp_path / "o" / "wear.csv")) == 13


def test_errors(tmp_path: Path, capsys) -> None:
    out = str(tmp_path / "e")
    assert main(["wear", "--preset", "lunar-rover", "--compare", str(tmp_path / "none.toml"),
                 "--out", out]) == 2
    err = capsys.readouterr().err
    assert "hardpoint wear: error:" in err and "none.toml" in err
    assert main(["wear", "--out", out]) == 2
    assert "FILE" in capsys.readouterr().err
    assert main(["wear", "--preset", "lunar-rover", "--travel", "5:1:3", "--out", out]) == 2
    assert "--travel" in capsys.readouterr().err
    bad = tmp_path / "bad.toml"
    bad.write_text(dump_text_with(tmp_path, "friction_coefficient = 0.6",
                                  "friction_coefficient = 0.0"))
    assert main(["wear", str(bad), "--out", out]) == 2
    assert "tyre.friction_coefficient = 0.0" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["wear", "--preset", "lunar-rover", "--camber-mode", "exact"])


def dump_text_with(tmp_path: Path, old: str, new: str) -> str:
    text = dump(load_preset("lunar-rover"), tmp_path / "base.toml").read_text()
    assert old in text
    return text.replace(old, new)
