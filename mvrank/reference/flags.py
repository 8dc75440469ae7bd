"""The flags of the reference vectors, each explained once (Wycheproof's `notes`): what the vector exercises and
which mistake it exposes. Every flag a vector carries must be here (`mvrank.reference.corpus` checks)."""

from __future__ import annotations

NOTES: dict[str, dict[str, str]] = {
    "generic": {"bugType": "BASIC",
                "description": "A generic configuration: every rank equals Theorem 1's bound. Any correct "
                               "implementation passes; a failure here is a plain bug (a transposed matrix, a "
                               "swapped view, a sign)."},
    "minimal-sample": {"bugType": "EDGE_CASE",
                       "description": "The fewest correspondences the problem takes: 5 for E, 7 for F, 4 for a "
                                      "homography, 3 for P3P. The true solution is one of up to 10, 3, 1, 4: a "
                                      "returned list must contain it."},
    "nonlinear-sample": {"bugType": "EDGE_CASE",
                         "description": "More than the minimal 5 but fewer than the 8 correspondences of the linear "
                                        "algorithm: only the cubic constraints of E (det E = 0, 2EEᵀE − tr(EEᵀ)E = 0) "
                                        "fix the answer."},
    "too-few-points": {"bugType": "EDGE_CASE",
                       "description": "Fewer correspondences than the problem needs for finitely many answers (4 "
                                      "for E, 6 for F, 3 for H, 2 for a pose): the implementation must decline, not "
                                      "return a matrix or pose (uninitialised memory, an identity pose)."},
    "point-on-baseline": {"bugType": "DEGENERATE",
                          "description": "The point lies on the baseline o_1o_2: its images are the epipoles and "
                                         "its 2-view M_p has rank 0 (Corollary 2, Fig. 2). Its epipolar constraint "
                                         "is empty; in two views its depth is undetermined."},
    "baseline-two-views": {"bugType": "DEGENERATE",
                           "description": "Three views, the point on the baseline of two of them (Corollary 1 "
                                          "(2)): only the third view fixes it. A triangulation that drops that "
                                          "view fails."},
    "far-points": {"bugType": "EDGE_CASE",
                   "description": "Points at depths 100–300, the baseline at most 1.7 (beyond 58 baselines): a "
                                  "hidden cutoff (OpenCV's recoverPose discards points beyond 50 baseline units) "
                                  "loses them."},
    "pure-rotation": {"bugType": "DEGENERATE",
                      "description": "T = 0: the essential matrix is zero and every t̂R fits the data; a "
                                     "homography is then R for every plane."},
    "coplanar-points": {"bugType": "DEGENERATE",
                        "description": "All points on one plane: the linear 8-point system has a 3-D kernel (F "
                                       "is not unique); the essential matrix is fixed only by its cubic "
                                       "constraints; PnP must take the planar branch."},
    "forward": {"bugType": "EDGE_CASE",
                "description": "Mostly forward translation: the epipoles lie inside the image."},
    "four-fold": {"bugType": "AMBIGUITY",
                  "description": "E = t̂R has four decompositions (R, ±t), (R_t(π)R, ±t) with R_t(π) = "
                                 "2ttᵀ/tᵀt − I the half-turn about t; all four must be returned."},
    "cheirality": {"bugType": "AMBIGUITY",
                   "description": "Exactly one of the four decompositions puts the points in front of both "
                                  "cameras; returning another member is wrong."},
    "h33-zero": {"bugType": "EDGE_CASE",
                 "description": "The true H has H₃₃ = 0: an implementation that normalises by H₃₃ divides by "
                                "zero."},
    "collinear-points": {"bugType": "DEGENERATE",
                         "description": "Collinear points on the plane: no unique homography. Declining passes; a "
                                        "returned H must be invertible and map every x₁ to x₂ (a rank-1 H from "
                                        "collinear points fails)."},
    "plane-through-o1": {"bugType": "DEGENERATE",
                         "description": "π² = 0: the plane contains o_1, the view-1 images are collinear and "
                                        "H = R − Tπ¹/π² (46) is undefined. Declining passes; a returned H is held "
                                        "to the checks of collinear-points."},
    "point-at-infinity": {"bugType": "EDGE_CASE",
                          "description": "X = [d, 0] (Remark 1): the kernel of M_p is [1, 0]. An implementation "
                                         "that can only return Euclidean points cannot represent it."},
    "line-at-infinity": {"bugType": "EDGE_CASE", "description": "A line at infinity (Remark 1)."},
    "point-line-line": {"bugType": "BASIC",
                        "description": "A point in view 1 and lines through its images in views 2 and 3: the "
                                       "incidence l₂ᵀ(Σ x₁ᵢT_i)l₃ = 0 of (41), a minor of M_pl."},
    "line-line-line": {"bugType": "BASIC",
                       "description": "Coimages of one line in three views: (l₂ᵀT_i l₃)_i ∥ l₁, the line "
                                      "trilinear constraint (26), minors of M_l."},
    "mismatched": {"bugType": "MISMATCH",
                   "description": "One feature belongs to another point or line: the rank exceeds Theorem 1's "
                                  "bound (Remark 2). The implementation must reject it (or, for a tensor, its "
                                  "incidence must not vanish)."},
    "moved": {"bugType": "MISMATCH",
              "description": "One image coordinate moved by 10⁻ᵏ: a mismatch when k = 3 (invalid); below float64 "
                             "resolution when k = 14 (acceptable either way)."},
    "near-degenerate": {"bugType": "EDGE_CASE",
                        "description": "A point 10⁻⁶ off a baseline: a true track close to the degenerate set."},
    "line-coplanar-centres": {"bugType": "DEGENERATE",
                              "description": "The line is coplanar with the optical centres (Corollary 4, Fig. 3): "
                                             "rank M_l = 0, and the track is still a true one."},
    "line-parallel-translation": {"bugType": "DEGENERATE",
                                  "description": "The line is parallel to a translation (Section 3.2): a zero row "
                                                 "of M_l."},
    "coincident-centres": {"bugType": "DEGENERATE",
                           "description": "All optical centres coincide: rank M_p = 0, any rays meet."},
    "m-lp-rank-one": {"bugType": "DEGENERATE",
                      "description": "Section 5.2 (b): rank M_lp = 1, the line of view 1 still contains the "
                                     "point."},
}
