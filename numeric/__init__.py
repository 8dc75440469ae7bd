"""Rank verdicts on M: exact (python-flint), high precision (mpmath) and float64, with their evidence.

`mvrank.numeric.rank` computes ranks, `mvrank.numeric.verdict` judges them against Theorem 1 and
`mvrank.numeric.scenes` makes seeded random exact scenes.
"""
