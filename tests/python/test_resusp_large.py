"""Which N = 10^4 resuspension points the part continues to a longer strain
(lubrough.campaigns.resusp_large.continuations): those whose run has finished with a profile still
developing, once, and only where a longer strain is planned."""

from lubrough.campaigns import resusp_large as rl


def test_only_a_developing_finished_point_is_continued(tmp_path, monkeypatch):
    # vorticity Sh 0.5 finished developing, Sh 1 finished steady; the gradient scene has no longer
    # strain planned, so even a developing point of it is not continued
    finished = {("vorticity", 32.0): {0.5: {"dev": True}, 1.0: {"dev": False}},
                ("gradient", 20.0): {0.5: {"dev": True}}}
    monkeypatch.setattr(rl, "_results", lambda outdir, scene, strain: finished.get((scene, strain), {}))
    monkeypatch.setattr(rl, "developing", lambda entry: entry["dev"])
    pairs = rl.continuations(tmp_path, "vorticity")
    assert [(a["Sh"], a["strain"], b["strain"]) for a, b in pairs] == [(0.5, 32.0, 64.0)]
    assert {k: v for k, v in pairs[0][0].items() if k != "strain"} == {k: v for k, v in pairs[0][1].items()
                                                                      if k != "strain"}
    assert rl.continuations(tmp_path, "gradient") == []
    # once the longer point has its row, it is not continued again
    from lubrough import sweep
    with open(rl.level_file(tmp_path, "vorticity", 64.0), "w") as fh:
        fh.write("key,strain\n" + f"{sweep.point_key(pairs[0][1])},64.0\n")
    assert rl.continuations(tmp_path, "vorticity") == []
