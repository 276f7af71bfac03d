"""The elastic half-space, shared by every problem that loads its surface.

Influence coefficients of uniform loads on rectangular surface cells (:mod:`.influence`),
the non-periodic DC-FFT convolution that applies them on a grid (:mod:`.convolution`) and
the real transforms behind it (:mod:`.transforms`). The normal solver uses them today; the
tangential and subsurface problems use the same operators.
"""
