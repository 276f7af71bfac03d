"""The normal contact problem: from an undeformed gap and a load to the pressure field.

Layers, each importing only those below it:

* :mod:`.problem` — :class:`~.problem.NormalProblem` and the checks every method shares;
* :mod:`.strips` — strip primitives shared by the strip method and Kik–Piotrowski
  (strip influence integrals, the strip set, strip layouts, the gap along strip lines);
* the methods: exact and tabulated Hertz (:mod:`.hertz`), the half-space grid solver
  (:mod:`.grid`, its iteration in :mod:`.polonsky_keer`), Kik–Piotrowski / KPEC
  (:mod:`.kik_piotrowski`) and the strip method (:mod:`.strip`, started from KP);
* :mod:`.methods` — the registry that lists them all for one entry point,
  :func:`.methods.solve`.
"""
