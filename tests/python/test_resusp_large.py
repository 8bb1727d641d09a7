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


def test_the_progress_of_a_point_counts_its_windows(tmp_path):
    # a window file as the examples write it (fix ave/time mode vector, one block per strain
    # unit, written at its end): two blocks, two strain units run
    p = rl.points("vorticity", strain=64.0)[0]
    wd = rl._workdir(tmp_path, "vorticity", p)
    wd.mkdir(parents=True)
    assert rl._progress(tmp_path, "vorticity", p) is None
    (wd / "phi.vorticity.windows.txt").write_text(
        "# Time-averaged data for fix phiw\n# TimeStep Number-of-rows\n# Row c_phi[1] c_phi[2]\n"
        "61620 2\n1 2.5 0.1\n2 3.5 0.2\n123240 2\n1 2.5 0.1\n2 3.5 0.2\n")
    assert rl._progress(tmp_path, "vorticity", p) == 2.0
