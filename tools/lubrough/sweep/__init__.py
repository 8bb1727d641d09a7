"""Parameter sweeps of LAMMPS inputs (one LAMMPS run per point), with resume and progress bar.

A *point* is a mapping of LAMMPS variable names to values, passed to LAMMPS as ``-var NAME VALUE``
(the examples declare their parameters as ``index`` variables, which ``-var`` overrides). Each point
runs in its own LAMMPS instance and work directory; its results are appended to the output file as
soon as it finishes, so an interrupted sweep loses at most the points in flight.

Running a point
---------------
The example input is never edited. For every point the driver writes into the point's work directory
a small wrapper input, ``in.sweep``::

    include /abs/path/examples/in.shear
    print "# lubrough.sweep results" file ${results} screen no
    print "dt $(dt:%.17g)" append ${results} screen no
    print "etar $(v_etar:%.17g)" append ${results} screen no
    ...
    print "sweep_done 1" append ${results} screen no

``results`` is passed as ``-var results <workdir>/results.txt``. Everything the example defines
(``f_avg``, ``v_eta22``, ...) is visible after the ``include``. Output expressions must be valid
*between runs*: fix values (``f_ID[i]``) and equal-style variables built on them are; a compute
(``c_ID``) generally is not (LAMMPS: "Compute used in variable between runs is not current").

Two runners:

* ``python`` (default when ``nprocs == 1``): ``lammps.lammps(cmdargs=['-log', ..., '-screen', 'none',
  '-var', NAME, VALUE, ...])`` from the LAMMPS Python module, ``lmp.file(wrapper)``, then every
  output is read back with ``lmp.extract_fix`` (``f_ID[i]``, ``f_ID``), ``lmp.extract_variable``
  (``v_name``) or, for any other expression, ``extract_variable`` of a temporary equal-style
  variable; then ``lmp.close()``.
* ``subprocess`` (default when ``nprocs > 1``, ``--np`` on the command line, or ``jobs > 1``):
  ``mpirun -np K build/lmp -in in.sweep -var ...`` (plain ``build/lmp`` when K = 1); the values
  are parsed from the results file the wrapper prints with ``%.17g``. Fix values come back
  exactly; an equal-style variable referenced in ``$(...)`` passes through LAMMPS's ``%.15g``
  text, so the two runners agree to ~1e-15 relative.

The working directory of a run is its point directory (relative file names written by the example,
e.g. dumps, land there). An example that *reads* auxiliary files by relative name needs them in that
directory: pass them as ``files`` (``--file`` on the command line), they are symlinked in.

Averaging modes
---------------
``window``
    the example's own average, e.g. in.shear's ``fix avg`` over the last half of the strain.
``series``
    additionally, the time series of the ``series`` quantities is recorded during the *last* ``run``
    command of the example (its production run): the driver writes a copy of the example,
    ``in.example``, into the work directory with one line inserted just before that ``run``::

        fix _sweep_ts all ave/time EVERY 1 EVERY v_sxyC ... file series.txt format " %.17g"

    (EVERY is ``series_every``, a LAMMPS expression; for in.shear ``${every}``, i.e. one sample per
    0.01 strain, the sampling of its own ``fix avg``; a series expression that is not a plain
    ``c_``/``f_``/``v_`` reference, e.g. ``xcm(mobile,y)``, is first defined as
    ``variable _sweep_NAME equal EXPR`` on a line of its own), and the wrapper includes that copy instead of
    the original. The series is post-processed by :func:`series_statistics`:

    1. derived series are formed sample by sample (``derive``; for in.shear eta_r, eta_11, eta_22,
       eta_33 from the stress parts), so that their errors include the correlations of the parts;
    2. the initial transient is discarded with the MSER-5 rule (:func:`mser_truncation`): the series
       is cut into batches of 5 samples and the truncation d minimising the squared standard error of
       the remaining mean, var(batches[d:]) / (k - d), over d <= k/2 is taken. The truncation
       applied to all quantities of a point is the largest over the ``steady`` quantities (default:
       all of them), never more than half of the samples;
    3. the mean of each quantity over the retained samples and its standard error by block averaging
       (:func:`lubrough.sbm.block_average`, 10 blocks, fewer if there are fewer than 20 samples);
    4. next to it, the error from the statistical inefficiency g of the retained samples (pymbar's
       ``timeseries.statisticalInefficiency``, Debian ``python3-pymbar``): ``NAME_err_si`` =
       sqrt(var g / n), ``NAME_g``; and ``t0_pymbar``, the largest equilibration time (in samples)
       that pymbar's ``detectEquilibration`` finds in the steady quantities, to compare with MSER's
       (``truncation="pymbar"``, the paper-scale campaign's rule, cuts there instead of at MSER's
       point; ``n_discarded_mser`` keeps MSER's).

    The row then holds the series means under the plain names, ``NAME_err`` for their errors, the
    window values as ``window_NAME``, and ``n_samples``, ``n_discarded``, ``steady_step`` (first
    retained time step).

Output file and resume
----------------------
CSV (``.csv``) or JSON lines (``.jsonl``/``.json``), one row per finished point. Columns: ``key``
(canonical "name=value;..." of the point's parameters, sorted by name, numbers as Python floats so
that "0.50", 0.5 and "5e-1" agree), ``input``, the parameters, the outputs, then ``wall_s``,
``workdir``. With ``resume`` (the default of :func:`run_points`; ``--resume`` on the command line),
points whose key is already in the file are skipped. A point that fails is not written to the
results (so a re-run retries it); its error is appended to ``<out>.errors.jsonl``. A CSV keeps the
columns of its first row: appending a row with other columns (e.g. window and series modes mixed)
raises :class:`SweepError`; use another file or JSON lines.

Points longer than a job may run: with ``checkpoint`` (``--checkpoint S``; series mode, an input
with ``checkpoint``/``resume`` variables such as examples/in.shear) each point writes a restart file
every S strain units into its work directory, and a rerun of the sweep continues every unfinished
point from its newest restart file, its series cut back to the samples up to that step (see
:func:`run_points`). Its ``wall_s`` sums its run segments (``segments.txt`` in the work directory):
each cut one up to its newest restart file (the work the cut kept), the last one whole; segments
run before this record existed count 0.

Command line: ``tools/lubrough-sweep`` (see :func:`main`)::

    tools/lubrough-sweep shear --phi 0.4 0.45 --mu 0.5 --N 500 --strain 2 --out results.csv \
        [--np 2] [--resume] [--mode series]
    tools/lubrough-sweep generic --input examples/in.X --grid Sh=0.1,0.2 --set N=1000 \
        --output eta22=v_eta22 --output f_avg[1] --out sh.csv

Modules
-------
One job a module; ``A <- B``: B imports A (every module imports ``common``; no cycle)::

    common <- inputs, store, statistics;   inputs, store <- runners;
    inputs, store, statistics, runners <- driver <- presets <- cli   (cli, presets: also inputs)
    store, runners <- continuation

``common`` (repository root, exceptions), ``inputs`` (keys, grids, the wrapper input),
``store`` (results file, locks, checkpoints), ``statistics`` (series statistics), ``runners``
(python and subprocess), ``driver`` (:func:`run_point`, :func:`run_points`), ``continuation``
(a longer run of a finished point, :func:`seed_continuation`), ``presets``
(in.shear, :func:`phi_sweep`), ``cli`` (:func:`main`). This package re-exports their names, so
``from lubrough import sweep; sweep.run_points(...)`` reads as before the split.
"""

# the public names of the modules, and the private ones that paper.py, validate.py and the tests use
from .common import REPO, PointBusy, PointError, SweepError  # noqa: F401
from .inputs import (grid_points, inject_before_last_run, parse_results_file,  # noqa: F401
                     point_key, write_inputs, _slug)
from .store import (CHECKPOINT_GLOB, FINAL_RESTART, META_COLUMNS, ResultsWriter,  # noqa: F401
                    checkpoints, drop_repeated_samples, plain_outputs, read_results,
                    rewrite_results, truncate_series, _csv_text, _default_workdir, _PointLock)
from .statistics import (inefficiency_stats, mser_truncation, read_ave_time,  # noqa: F401
                         series_statistics, _block_stats, _timeseries)
from .runners import (DEFAULT_LMP, LMP_ENV, MPIEXEC_ENV, extract_output, lmp_binary,  # noqa: F401
                      run_python, run_subprocess, subprocess_command, _prepare_point)
from .driver import SweepResult, make_job, recompute_statistics, run_point, run_points  # noqa: F401
from .continuation import restart_step, seed_continuation  # noqa: F401
from .presets import (SHEAR_INPUT, SHEAR_OUTPUTS, SHEAR_SERIES, SHEAR_SERIES_EVERY,  # noqa: F401
                      phi_sweep, shear_derive)
from .cli import build_parser, main, _parse_assign, _parse_outputs  # noqa: F401
