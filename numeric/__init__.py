"""Rank verdicts on M: exact (python-flint), certified high precision (python-flint arb balls) and float64.

`mvrank.numeric.rank` computes ranks, `mvrank.numeric.verdict` judges them against Theorem 1 and
`mvrank.numeric.scenes` makes seeded random exact scenes. `mvrank.numeric.reconstruct` is Algorithm 1 (Section 6),
with `eightpoint` (its initialisation) and `bundle` (the nonlinear baseline) beside it; `section7` runs the
paper's simulation (Section 7) and `section7_plots` draws Figs. 13–15.
"""
