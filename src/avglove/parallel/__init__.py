"""Where work runs besides this process: spawn pools of one-thread workers and Dask clusters.

- :mod:`~avglove.parallel.processes`: the spawn pool that ``reproduce``'s sections and NSGA-II's runs
  share (:func:`~avglove.parallel.processes.process_pool`, :func:`~avglove.parallel.processes.in_processes`);
- :mod:`~avglove.parallel.cluster`: chunks sized to a Dask cluster and the runner that sends them
  (:func:`~avglove.parallel.cluster.plan_chunks`, :class:`~avglove.parallel.cluster.DaskRunner`,
  :func:`~avglove.parallel.cluster.local_cluster`);
- :mod:`~avglove.parallel.scheduler`: a client of a running Dask scheduler, refused in one line when the
  address is malformed or nothing answers in time.

Nothing here knows a study: each takes callables and arrays.
"""
