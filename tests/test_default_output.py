"""-o defaults to results/<input name> for the commands that write a folder."""

import json

from railsim.cli import main
from tests.conftest import ROOT


def test_without_o_the_results_go_to_results_and_the_input_name(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["track", str(ROOT / "tracks" / "tangent_fra5.yaml")]) == 0
    assert "results in results/tangent_fra5/" in capsys.readouterr().out
    assert json.loads((tmp_path / "results" / "tangent_fra5" / "summary.json").read_text())["length_m"] > 0
