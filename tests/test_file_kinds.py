"""Every command against every kind of shipped file: the wrong kind gets exit 2 and one line naming the file, what
the command expects and which command takes it, before anything runs. The matrix comes from the code's own
tables (railsim.config.files.COMMAND_KINDS, KIND_WORDS), so a new command or kind is covered without a new test."""

import pytest

from railsim.cli import main
from railsim.config.files import COMMAND_KINDS, KIND_WORDS, TAKEN_BY, file_kind, load_tree
from tests.conftest import ROOT

# the arguments a command needs besides its file and -o, so that argparse lets it reach the kind check
EXTRA = {"fit": ["--data", "data.csv"], "stability": ["--speeds", "20..30 m/s"], "modes": ["--speed", "30 m/s"]}


def shipped_by_kind() -> dict:
    """One shipped file of each kind (the first in name order)."""
    found: dict = {}
    for folder in ("examples", "vehicles", "tracks"):
        for path in sorted((ROOT / folder).rglob("*.yaml")):
            kind = file_kind(load_tree(path))
            if kind is not None:
                found.setdefault(kind, path)
    return found


FILES = shipped_by_kind()
PAIRS = [(command, kind) for command in COMMAND_KINDS for kind in FILES if kind not in COMMAND_KINDS[command]]


def test_every_kind_is_shipped_and_every_command_takes_one():
    assert set(FILES) == set(KIND_WORDS)  # an example of every kind ships
    assert all(set(kinds) <= set(KIND_WORDS) for kinds in COMMAND_KINDS.values())
    assert set(TAKEN_BY.values()) <= set(COMMAND_KINDS)


@pytest.mark.parametrize("command, kind", PAIRS, ids=[f"{c}-{k}" for c, k in PAIRS])
def test_the_wrong_kind_of_file_is_one_line_and_exit_2(command, kind, tmp_path, capsys):
    out = tmp_path / "out"
    assert main([command, str(FILES[kind]), "-o", str(out), *EXTRA.get(command, [])]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert err.startswith(f"railsim {command}: {FILES[kind]}:") and f": railsim {command} expects " in err
    assert KIND_WORDS[kind] in err
    if kind in TAKEN_BY:
        assert f"(railsim {TAKEN_BY[kind]} takes it)" in err
    assert not out.exists() or not any(out.iterdir())  # nothing written
