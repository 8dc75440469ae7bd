"""The status `mvrank verify --quick` gives every claim (seed 0): one table for `tests/test_verify.py` and the
statement groups' tests, so that a change of any status is deliberate and made in one place.

The claims whose evidence is computed by Singular (`IDEAL_CLAIMS`) are `open` ("not computed: Singular not found")
on a machine without it: `expected()` gives the table for this machine."""

from mvrank.symbolic.singular import find_singular

EXPECTED = {
    "lemma-1/rank-identity": "proved",
    "lemma-1/upper-bound": "proved",
    "lemma-1/generic-rank": "proved",
    "lemma-1/ideal": "verified",
    "comment-1/epipolar-normals": "proved",
    "comment-1/kernel-depth": "proved",
    "corollary-1/two-and-three-view": "holds-set-theoretically",
    "corollary-1/trilinear-implies-bilinear": "proved",
    "corollary-1/trilinear-form": "proved",
    "corollary-1/generators": "verified",
    "corollary-1/generators-as-written": "false-as-stated",
    "corollary-1/quadrilinear": "holds-after-saturation",
    "corollary-2/rank-one-unique": "proved",
    "corollary-2/rank-zero-line": "proved",
    "lemma-2/rank-identity": "proved",
    "lemma-2/upper-bound": "proved",
    "lemma-2/generic-rank": "proved",
    "lemma-2/ideal": "holds-after-saturation",
    "comment-2/direction": "proved",
    "comment-2/distance-scale": "proved",
    "comment-2/distance": "false-as-stated",
    "corollary-3/three-view": "holds-set-theoretically",
    "corollary-3/trilinear-forms": "proved",
    "corollary-3/trilinear-not-sufficient": "proved",
    "corollary-3/no-two-view": "proved",
    "corollary-3/only-constraints": "verified",
    "comment-3/rotation-only": "proved",
    "comment-3/contained": "proved",
    "corollary-4/rank-one-unique": "proved",
    "corollary-4/rank-zero-plane": "proved",
    "lemma-3/upper-bound": "proved",
    "lemma-3/lower-bound": "proved",
    "lemma-3/rank-relation": "proved",
    "lemma-3/generic-rank": "proved",
    "lemma-3/degree-five": "proved",
    "lemma-3/not-multilinear": "false-as-stated",
    "lemma-3/four-view": "proved",
    "lemma-4/upper-bound": "proved",
    "lemma-4/generic-rank": "proved",
    "lemma-4/point-line-line": "proved",
    "lemma-4/lines-need-not-correspond": "proved",
    "corollary-5/bounds": "proved",
    "corollary-5/homography": "proved",
    "corollary-6/points-to-line": "proved",
    "corollary-6/lines-to-point": "proved",
    "theorem-1/case-51-upper": "proved",
    "theorem-1/case-51-lower": "proved",
    "theorem-1/case-52-upper": "proved",
    "theorem-1/bounds-attained": "proved",
    "theorem-1/sweep": "verified",
    "theorem-1/no-quadrilinear": "verified",
    "corollary-7/bounds": "proved",
    "corollary-7/all-constraints": "verified",
    "corollary-7/multi-quadratic": "false-as-stated",
    "corollary-7/coplanar-rank": "verified",
    "remark-1/same-bounds": "proved",
    "remark-1/projective": "proved",
    "remark-1/incidence-preserving": "open",
    "remark-2/occlusion": "proved",
    "remark-2/lines-for-point": "proved",
    "remark-2/mismatch": "holds-generically",
    "section-5.1/generic": "verified",
    "section-5.1/rank-zero-points": "proved",
    "section-5.1/rank-zero-lines": "proved",
    "section-5.1/eq55": "verified",
    "section-5.1/m-pl-unique-line": "false-as-stated",
    "section-5.2/never-zero": "proved",
    "section-5.2/rank-one-iff": "false-as-stated",
    "section-5.2/eq59": "verified",
    "section-5.2/generic-rank-two": "proved",
    "algorithm-1/kernel": "proved",
    "algorithm-1/p-rank": "holds-generically",
    "algorithm-1/recovery": "verified",
    # measured (6 trials per noise level with --quick; mvrank.proofs.section_7)
    "section-7/mixed-improves": "not-reproduced",
    "section-7/converges": "not-reproduced",
}

# verified by Gröbner bases (mvrank.proofs.ideal_steps); without Singular they stay open
IDEAL_CLAIMS = ("lemma-1/ideal", "corollary-1/generators", "lemma-2/ideal", "corollary-3/only-constraints",
                "theorem-1/no-quadrilinear", "corollary-7/all-constraints")


def expected() -> dict[str, str]:
    """EXPECTED on this machine: the ideal claims are open where Singular is not found."""
    if find_singular()[0] is not None:
        return dict(EXPECTED)
    return {**EXPECTED, **{c: "open" for c in IDEAL_CLAIMS}}


def skip_without_singular(steps: list) -> None:
    """Skip a test that checks these steps when one of them needs Singular and it is not found."""
    import pytest

    if any(s.kind == "ideal" for s in steps) and find_singular()[0] is None:
        pytest.skip(f"{find_singular()[1]}: the ideal steps are not computed")
