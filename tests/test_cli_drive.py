"""``hardpoint drive`` end to end."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pandas as pd
import pytest

from hardpoint.cli import COMMANDS, main
from hardpoint.drive.simulation import METRICS

REQUIRED = ("contact_loss_fraction", "liftoffs_per_km", "dlc", "travel_rms_mm", "travel_max_mm",
            "mean_tyre_load_n", "wear_per_km_j", "weighted_wear_nmm")
FIGURES = ("profile.png", "psd.png", "history.png", "histograms.png", "wear.png")


@pytest.mark.slow
def test_drive_writes_json_csv_and_figures(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    assert "drive" in COMMANDS
    args = ["drive", "--preset", "lunar-rover", "--terrain", "d", "--speed-kmh", "8",
            "--distance-km", "0.2", "--seed", "3", "--out", str(tmp_path)]
    assert main(args) == 0
    data = json.loads((tmp_path / "drive.json").read_text())
    for key in REQUIRED:
        assert math.isfinite(data[key]), key
    assert set(METRICS) <= set(data)
    assert data["corner"] == "lunar-rover"
    s = data["settings"]
    assert s["speeds_kmh"] == [8.0] and s["distance_km"] == 0.2 and s["seeds"] == [3]
    assert s["terrain"]["terrain_class"] == "D"
    assert s["quarter_car"]["corner_load_n"] == pytest.approx(810.0)
    assert data["terrain"]["craters_crossed"] >= 0
    assert sum(data["histograms"]["travel_mm"]["share"]) == pytest.approx(1.0)
    table = pd.read_csv(tmp_path / "drive.csv")
    assert {"distance_m", "travel_mm", "tyre_load_n", "camber_deg", "toe_deg"} <= set(table)
    assert table["distance_m"].iloc[-1] == pytest.approx(200.0, abs=0.5)
    assert table["distance_m"].diff().iloc[1:].between(0.05, 0.15).all()
    for name in FIGURES:
        assert (tmp_path / name).stat().st_size > 5_000, name
    out = capsys.readouterr().out
    assert "contact_loss_fraction" in out and "wrote" in out
    # the same seed gives the same drive
    again = tmp_path / "again"
    assert main([*args[:-1], str(again)]) == 0
    assert json.loads((again / "drive.json").read_text())["dlc"] == data["dlc"]


@pytest.mark.slow
def test_drive_compare_on_the_same_terrain(tmp_path: Path, capsys) -> None:
    assert main(["drive", "--preset", "lunar-rover", "--distance-km", "0.1", "--no-craters",
                 "--compare", "lunar-rover-published-opt", "--tyre-damping", "200",
                 "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    data = json.loads((tmp_path / "drive.json").read_text())
    # one table, a column per corner and the change, as in drive.json; dlc explained
    a, b = data["weighted_wear_nmm"], data["compare"]["weighted_wear_nmm"]
    line = next(x for x in printed.splitlines() if x.strip().startswith("weighted_wear_nmm"))
    assert f"{100 * (b - a) / a:+.1f} % ({'less' if b < a else 'more'})" in line
    assert "dlc: dynamic load coefficient" in printed
    cmp = data["compare"]
    assert cmp["corner"] == "lunar-rover-published-opt"
    for key in REQUIRED:
        assert math.isfinite(cmp[key]), key
    a, b = data["weighted_wear_nmm"], cmp["weighted_wear_nmm"]
    assert cmp["change_percent"]["weighted_wear_nmm"] == pytest.approx(100 * (b - a) / a)
    assert data["settings"]["terrain"]["craters"] is None
    assert data["terrain"]["craters_crossed"] == 0
    assert data["settings"]["quarter_car"]["tyre_damping_n_s_per_m"] == 200.0


@pytest.mark.parametrize(("args", "needle"), [
    (["--terrain", "Z"], "--terrain = 'Z'"),
    (["--terrain-preset", "moon"], "--terrain-preset = 'moon'"),
    (["--rocks", "boulders"], "--rocks = 'boulders'"),
    (["--speed-kmh", "0"], "--speed-kmh = 0.0"),
    (["--distance-km", "-1"], "--distance-km = -1.0"),
    (["--tyre-damping", "-3"], "--tyre-damping = -3.0"),
    (["--compare", "no-such-corner"], "--compare = 'no-such-corner'"),
])
def test_drive_bad_arguments_exit_2_with_the_key(args: list[str], needle: str,
                                                 capsys: pytest.CaptureFixture[str],
                                                 tmp_path: Path) -> None:
    code = main(["drive", "--preset", "lunar-rover", "--out", str(tmp_path),
                 "--distance-km", "0.01", *args])
    assert code == 2
    err = capsys.readouterr().err
    assert "hardpoint drive: error: command line:" in err
    assert needle in err


def test_drive_needs_a_corner(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["drive", "--distance-km", "0.01"]) == 2
    assert "FILE" in capsys.readouterr().err


def test_default_drive_states_its_terrain_assumptions_and_warnings(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["drive", "--preset", "lunar-rover", "--distance-km", "0.3",
                 "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    data = json.loads((tmp_path / "drive.json").read_text())
    assert data["settings"]["terrain_preset"]["name"] == "mare"
    t = data["terrain"]
    assert t["effective_class"] in "ABCDEFGH"
    assert f"effective ISO class {t['effective_class']}" in out
    assert t["craters_per_km"] == pytest.approx(t["craters_crossed"] / 0.3)
    assert "craters/km" in out and "tyre damping 500 N s/m assumed" in out
    assert any("constant forward speed" in a for a in data["settings"]["assumptions"])
    assert data["settings"]["quarter_car"]["tyre_damping_n_s_per_m"] == 500.0
    for w in data["warnings"]:
        assert f"warning (lunar-rover): {w}" in out


def test_worst_case_terrain_runs_and_warns(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["drive", "--preset", "lunar-rover", "--terrain-preset", "worst-case",
                 "--distance-km", "0.3", "--out", str(tmp_path)]) == 0
    data = json.loads((tmp_path / "drive.json").read_text())
    assert data["settings"]["terrain"]["rocks"]["name"] == "haworth"
    assert data["warnings"], "the worst case must warn"
    assert any("bottoms" in w for w in data["warnings"])
    assert "warning (lunar-rover)" in capsys.readouterr().out


def test_low_damping_and_unseated_spring_warn(tmp_path: Path) -> None:
    # no tyre damping: the body mode of the lunar corner has about 1 % damping
    assert main(["drive", "--preset", "lunar-rover", "--terrain-preset", "worst-case",
                 "--tyre-damping", "0", "--distance-km", "0.3", "--out", str(tmp_path)]) == 0
    warnings = json.loads((tmp_path / "drive.json").read_text())["warnings"]
    assert any("damping ratio" in w for w in warnings)
    assert any("unseated" in w for w in warnings)
    assert any("swept range" in w for w in warnings)


def test_terrain_overrides_modify_the_preset() -> None:
    from hardpoint.drive import terrain
    from hardpoint.io.corner_file import load_preset
    from hardpoint.pipeline import DriveOptions
    from hardpoint.pipeline.drive import terrain_spec

    corner = load_preset("lunar-rover")
    mare = terrain.preset("mare", wheel_width_m=0.25)
    assert terrain_spec(DriveOptions(), corner) == mare
    spec = terrain_spec(DriveOptions(terrain_class="E", rock_population="haworth",
                                     craters=False), corner)
    assert spec.name == "mare (modified)" and spec.terrain_class == "E"
    assert spec.rocks == terrain.ROCK_POPULATIONS["haworth"] and spec.craters is None
    assert terrain_spec(DriveOptions(rocks=False), corner).rocks is None


def test_a_fleet_of_seeds_is_the_same_on_a_local_cluster(tmp_path, capsys) -> None:
    from hardpoint.cli import main

    common = ["drive", "--preset", "lunar-rover", "--distance-km", "0.1", "--seeds", "1-2,5",
              "--compare", "lunar-rover-published-opt"]
    assert main([*common, "--out", str(tmp_path / "here")]) == 0
    assert main([*common, "--workers", "2", "--out", str(tmp_path / "there")]) == 0
    out = capsys.readouterr().out
    assert "fleet: 3 seeds, LocalCluster of 2 workers" in out
    here = (tmp_path / "here" / "drive_wear.json").read_bytes()
    assert here == (tmp_path / "there" / "drive_wear.json").read_bytes()
    doc = json.loads(here)
    assert doc["settings"]["seeds"] == [1, 2, 5] and len(doc["designs"]) == 2
    assert main(["drive", "--preset", "lunar-rover", "--workers", "2",
                 "--out", str(tmp_path / "x")]) == 2
    assert "--workers/--scheduler = 2: only used with --seeds" in capsys.readouterr().err
    assert main([*common[:5], "--seeds", "3-1", "--out", str(tmp_path / "y")]) == 2
    assert "--seeds = '3-1'" in capsys.readouterr().err
