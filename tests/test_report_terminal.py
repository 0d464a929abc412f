"""What the terminal tells: presets in any case with "did you mean", plain progress lines
when the output is not a terminal."""

from __future__ import annotations

import io
import time

import pytest

from hardpoint.cli import main
from hardpoint.cli.progress import Heartbeat, Reporter
from hardpoint.errors import InputError
from hardpoint.io.corner_file import is_preset, load_preset, resolve_preset


@pytest.mark.parametrize("name", ["LUNAR-ROVER", "Lunar-Rover", " lunar-rover "])
def test_presets_match_without_regard_to_case(name: str) -> None:
    assert resolve_preset(name) == "lunar-rover"
    assert is_preset(name)
    assert load_preset(name).points.tolist() == load_preset("lunar-rover").points.tolist()


def test_a_misspelt_preset_gets_did_you_mean() -> None:
    with pytest.raises(InputError, match="did you mean 'lunar-rover'"):
        resolve_preset("lunar-rovr")
    with pytest.raises(InputError, match="did you mean 'lunar-rover-published-opt'"):
        resolve_preset("LUNAR-ROVER-PUBLISHED-OP")
    with pytest.raises(InputError, match="unknown preset \\(available"):
        resolve_preset("mars")


@pytest.mark.parametrize("argv", [
    ["sweep", "--preset", "lunar-rovr"],
    ["wear", "--preset", "lunar-rovr"],
    ["sensitivity", "--preset", "lunar-rovr"],
    ["study", "--preset", "lunar-rovr"],
])
def test_every_command_suggests_the_preset(argv: list[str], tmp_path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*argv, "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "did you mean 'lunar-rover'?" in err[0], err


def test_study_file_preset_in_any_case(tmp_path) -> None:
    from hardpoint.io.study_file import load

    path = tmp_path / "s.toml"
    path.write_text('[corner]\npreset = "Lunar-Rover"\n')
    assert load(path).corner_preset == "lunar-rover"
    path.write_text('[corner]\npreset = "lunar-rovr"\n')
    with pytest.raises(InputError, match="did you mean 'lunar-rover'"):
        load(path)


def test_plain_progress_prints_at_least_every_interval() -> None:
    stream = io.StringIO()
    with Reporter("NSGA-II", 10, terminal=False, stream=stream, interval_s=0.05) as bar:
        for k in range(1, 11):
            bar.update(k, f"step {k}")
            time.sleep(0.03)
    lines = stream.getvalue().splitlines()
    # 0.3 s of work at one line per 0.05 s, plus the final line
    assert len(lines) >= 4, lines
    assert all(line.startswith("NSGA-II: ") for line in lines)
    assert lines[-1].endswith("10/10, about 0 s left; step 10")
    assert "left" in lines[0]


def test_a_progress_learns_its_total_while_it_runs() -> None:
    # hardpoint tolerance knows how many built corners it solves only once the run starts
    stream = io.StringIO()
    with Reporter("samples", None, terminal=False, stream=stream, interval_s=0.02) as bar:
        time.sleep(0.05)
        bar.update(5, total=20)
        time.sleep(0.05)
        bar.update(20, total=20)
    lines = stream.getvalue().splitlines()
    assert lines[-1].startswith("samples: ") and "20/20" in lines[-1]
    assert any("5/20" in line for line in lines), lines
    # and a count learnt late leaves the heartbeat bookkeeping as it found it
    beat_out = io.StringIO()
    beat = Heartbeat("study", stream=beat_out, interval_s=0.02).start()
    time.sleep(0.07)
    beat.stop()
    assert beat_out.getvalue().startswith("study: ")


def test_a_heartbeat_is_quiet_while_a_counted_progress_prints() -> None:
    beat_out, bar_out = io.StringIO(), io.StringIO()
    beat = Heartbeat("study 5/8: NSGA-II", stream=beat_out, interval_s=0.02).start()
    time.sleep(0.1)
    before = len(beat_out.getvalue().splitlines())
    with Reporter("NSGA-II", 2, terminal=False, stream=bar_out, interval_s=0.02) as bar:
        time.sleep(0.1)
        bar.update(2)
    during = len(beat_out.getvalue().splitlines())
    beat.stop()
    assert before >= 2 and beat_out.getvalue().startswith("study 5/8: NSGA-II: ")
    assert during - before <= 1  # at most a line racing the start of the bar
    assert len(bar_out.getvalue().splitlines()) >= 2


def test_no_progress_when_disabled() -> None:
    stream = io.StringIO()
    with Reporter("x", 3, enabled=False, stream=stream, interval_s=0.01) as bar:
        bar.update(3)
        time.sleep(0.05)
    assert stream.getvalue() == ""
