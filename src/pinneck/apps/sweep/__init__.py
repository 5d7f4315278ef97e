"""Parameter sweeps: many runs of one scenario with some of its keys changed.

A sweep is a base scenario (a TOML file, or a parsed dict) plus a list of runs, each a table
of *parameters*: dotted paths into the scenario's TOML dict (``excitation.x.peak_g``,
``integration.rtol``, ``model.lock``) with their values, or tissue scale factors
``tissue_scale.<joint>.<component>.<parameter>`` (``*`` for every joint or every component;
parameter ``k0 k1 c0 c1 xmin xmax``, or ``k`` for k0 and k1, ``c`` for c0 and c1), or
``tissue_scale.muscles.<kp|kd|max_moment>`` for the postural muscles. A scaled tissue set is
written into the run's folder (``tissue.toml``) and used for that run.

The runs come from a spec file (see ``docs/sweeps.md``): a full grid, a seeded Monte Carlo
sample, or an explicit list. They run on a local process pool (or in-process with one
worker) or on a Dask distributed cluster. Each run writes ``DIR/runs/<id>/`` (via
:meth:`pinneck.io.results.Result.save`) and, last and atomically, a completion marker
``run.json`` holding its parameters and peaks; a failed run writes ``failed.json`` with its
error instead and does not stop the others. A rerun skips the runs whose marker matches
their parameters, so a killed sweep resumes where it stopped. The summary (``summary.csv``
and ``summary.parquet``) has one row per run: id, status, parameters, peaks and, when
:mod:`pinneck.analysis.injury` is installed, injury criteria.
"""

from pinneck.apps.sweep.run import (
    SWEEP_FILE,
    SweepReport,
    injury_values,
    peaks,
    run_one,
    run_sweep,
)
from pinneck.apps.sweep.spec import (
    TISSUE_PREFIX,
    Sweep,
    apply_parameters,
    grid,
    load_sweep,
    monte_carlo,
    set_dotted,
    sweep_from_dict,
    sweep_tissue,
)
from pinneck.apps.sweep.summary import (
    DONE_FILE,
    FAILED_FILE,
    collect_rows,
    read_marker,
    write_summary,
)

__all__ = [
    "DONE_FILE",
    "FAILED_FILE",
    "SWEEP_FILE",
    "TISSUE_PREFIX",
    "Sweep",
    "SweepReport",
    "apply_parameters",
    "collect_rows",
    "grid",
    "injury_values",
    "load_sweep",
    "monte_carlo",
    "peaks",
    "read_marker",
    "run_one",
    "run_sweep",
    "sweep_tissue",
    "set_dotted",
    "sweep_from_dict",
    "write_summary",
]
