"""Campaigns on Dask (``dask.distributed``): Monte Carlo dispersions and design optimisation.

- ``paths``: scenario parameters by dotted path (check, nominal value, write a value in);
- ``distributions``, ``wind_profiles``, ``dispersions``: the dispersion file;
- ``sampling``: seeding and sampling, a pure function of (campaign seed, run index);
- ``runner``: one run on a worker (batch engine, or the graph as a subprocess), one row;
- ``cluster``: the Dask client (a loopback LocalCluster or a scheduler) and the run loop;
- ``progress``: the progress line;
- ``results``, ``plots``, ``report``: the results table, its plots and ``index.html``;
- ``montecarlo``: a Monte Carlo campaign, resumable;
- ``constraints``, ``optimise``, ``design_plots``, ``design_report``: design optimisation
  with inequality constraints (SLSQP; a target as a least-squares residual: the Stanford
  paper's method) with its trade-space and sensitivity plots and its outputs.

Plotting lives here and in ``io``, never in ``models`` or ``components``.
"""
