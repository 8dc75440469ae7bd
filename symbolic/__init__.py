"""Derivations: the constraint families of the paper as minors of M (eq. 50), their classical forms, exports, ideals.

- `mvrank.symbolic.symbols`: M with symbolic images, cameras and plane (sympy or python-flint);
- `mvrank.symbolic.minors` and `mvrank.symbolic.families`: the named families — bilinear (18), trilinear (19),
  line (25)/(26), point-line-line (41), homography (45)–(47), inclusion (Lemma 3), coplanar (49), four-view;
- `mvrank.symbolic.classical`: the classical forms (T̂R, trifocal, quadrifocal, R − Tπ¹/π²) and the identities
  that match each minor to them; `mvrank.symbolic.export`: LaTeX, sympy, JSON, Macaulay2, Singular, NumPy, C;
- `mvrank.symbolic.singular`, `ideals`, `multiview`, `questions`: the ideal-theoretic questions, with Singular.
"""
