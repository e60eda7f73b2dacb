"""Simulated runs: a simulated iCub built from options, a behaviour, an episode; many at once.

This layer sits above ``behaviors``, ``sim`` and ``analysis`` and below the command line: it
is what the ``icub-cpg`` commands, the benchmark, the tests and the experiments call to run
the robot in MuJoCo (:mod:`icub_cpg.runs.crawl`), and to run many such episodes on a Dask
cluster (:mod:`icub_cpg.runs.sweep`).
"""
