"""Machine-checked certificates, one module per statement id (``lemma-1`` … ``section-5.2``, ``algorithm-1``,
``section-7``).

- `mvrank.proofs.kernel`: the checked step kinds (matrix identities, one-sided inverses under stated non-vanishing
  hypotheses, block-triangular ranks, kernels, vanishing minors, ideal membership with quotients, exact witnesses,
  searches and sweeps, and `Experiment`: the measurements of a re-run simulation);
- `mvrank.proofs.claims`: `Statement` and `Claim` (quote, reading, hypotheses, checks) and the status vocabulary;
- one module per statement (`lemma_1`, `corollary_1`, …, `section_5_2`, `algorithm_1`, `section_7`), each
  opening with the statement and its main results, its proofs following the paper's own reduction;
- `mvrank.proofs.registry`: the statements in the paper's order; `mvrank.proofs.verify`: ``mvrank verify``;
- `mvrank.proofs.certificates`: the polynomial steps as standalone Macaulay2 and Singular scripts.
"""
