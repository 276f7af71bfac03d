"""Imported last by a local pool's forkserver: freezes what its imports made for the garbage collector.

``tcontact.local_pool.FORKSERVER_PRELOAD`` lists this module after the worker's imports, so
the forkserver imports it once, before it forks any worker. Importing it calls ``gc.freeze()``
in that process, as Python's documentation of ``gc.freeze`` advises for a process that forks
without exec: the workers' collections then leave the forkserver's ~80 000 objects (numpy,
scipy, Taichi, tcontact) alone, and the forkserver's own exit, when the driver has gone, frees
them without collecting them. Measured on the 210-case A-2.2 study (2026-12-25,
benchmarks/RESULTS.md): the time from ``run_study``'s return to the end of the driver's
process and its forkserver, 0.55–0.62 s, fell to 0.27–0.32 s with the console script's freeze
(``tcontact.cli.console_main``) and to 0.08 s with this one as well.

Do not import it elsewhere: every object of the importing process would stay uncollected.
"""

import gc

gc.freeze()
