"""Rank verdicts on M: exact (python-flint), certified high precision (python-flint arb balls) and float64.

`mvrank.numeric.rank` computes ranks, `mvrank.numeric.verdict` judges them against Theorem 1 and
`mvrank.numeric.scenes` makes seeded random exact scenes.
"""
