"""lubrough-validate's parts: each name of cli.PARTS reaches one runner, its own (a part whose
name another branch also matches, such as resusp-large beside resusp-gradient, once went to the
wrong one). The runners are replaced by recorders: nothing runs."""

import pytest

from lubrough.campaigns import cli
from lubrough.campaigns.common import Campaign

MODULES = ("convention", "forcing", "friction", "hardest", "packing", "paper_inertia", "paper_shear", "resusp",
           "resusp_large", "resusp_setting", "shear", "stress", "yade", "yade_authors")

#: the runner each part must reach (module, function); the others: exactly one runner
OWN = {"resusp-large": ("resusp_large", "run_large"), "resusp-gradient": ("resusp", "run_resusp"),
       "resusp-vorticity": ("resusp", "run_resusp"), "friction-sweep": ("friction", "run_sweep"),
       "hardest-case": ("hardest", "run_hardest"), "convention-grid": ("convention", "run_grid"),
       "packing-phi": ("packing", "run_packing")}


@pytest.fixture
def calls(monkeypatch):
    seen = []
    for name in MODULES:
        mod = getattr(cli, name)
        for attr in dir(mod):
            if attr.startswith("run") and callable(getattr(mod, attr)):
                monkeypatch.setattr(mod, attr, lambda *a, _m=name, _f=attr, **k: seen.append((_m, _f)))
    return seen


@pytest.mark.parametrize("part", cli.PARTS)
def test_every_part_reaches_its_runner(part, calls, tmp_path):
    cli.run_part(tmp_path, Campaign(quick=True), part)
    runners = [c for c in calls if c[1] != "run_points"]
    assert len(runners) == 1, (part, calls)
    if part in OWN:
        assert runners[0] == OWN[part]


def test_an_unknown_part_is_an_error(tmp_path):
    with pytest.raises(ValueError, match="unknown part"):
        cli.run_part(tmp_path, Campaign(quick=True), "resusp-nowhere-else")
