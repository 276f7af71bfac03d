"""What a study's worker needs to run its cases, and nothing more.

A worker process of a study (:mod:`tcontact.sweep.execute`'s local pool, a Dask worker)
receives :class:`~tcontact.casework.cases.Case` objects and runs
:func:`~tcontact.casework.cases.run_cases`; its pool initializer is
:func:`tcontact.casework.worker.init_local_worker`. Unpickling them imports this package,
so it stays below the study's driver side (:mod:`tcontact.sweep`: the study files, the
store, the tables, the plots, the recording, the report, the CLI): its modules import the
solvers, the geometry and the tangential and subsurface packages, never matplotlib, rerun or
``tcontact.sweep`` (``tests/test_pool_start.py`` checks the closure).

Modules: :mod:`~tcontact.casework.cases` (the case and its pure solve),
:mod:`~tcontact.casework.wheel_rail` (wheel/rail and wheelset cases, the per-worker geometry
caches), :mod:`~tcontact.casework.tangential` (the ``[tangential]`` section of a case),
:mod:`~tcontact.casework.columns` (the columns of a row), :mod:`~tcontact.casework.worker`
(a pool worker's start).
"""
