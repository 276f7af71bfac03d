"""The normal contact problem: from an undeformed gap and a load to the pressure field.

Methods: exact and tabulated Hertz (:mod:`.hertz`), the half-space grid solver
(:mod:`.grid`), the strip method (:mod:`.strip`) and Kik–Piotrowski / KPEC
(:mod:`.kik_piotrowski`), all reached through one entry point, :func:`.methods.solve`.
"""
