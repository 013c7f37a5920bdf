//! The modelling choices of docs/MODEL.md (every "choice" note), as REPRODUCTION.md states them.

/// `(section, choice)` pairs, in docs/MODEL.md order.
pub const CHOICES: &[(&str, &str)] = &[
    (
        "§2 attenuation coefficient",
        "Eq 28 is kept as written, λ_i = ‖H(D_coupled)‖₂ / ‖H(D_coupled − A_i)‖₂, although the \
         paper's prose calls a high λ good and says λ lies in 0..1. ‖H‖₂ is the worst-case \
         ∫‖x‖² dt over unit initial states, so λ > 1 means the coupling raises the response. \
         The 0..1 range of Fig 15 is read as the min-max scaled λ over the study; λ is never \
         inverted to match the prose.",
    ),
    (
        "§3 length numbering",
        "Table 1's numbering of the lengths is canonical. The paper's eqs 38-50 number them \
         differently; the map is eq l15→l5, l20→l6, l16→l23, l17→l24, l18→l25, eq l23→l26, \
         eq l24→l27, l19→l28. Table 2 uses the equation numbering, so its l16, l17 are our \
         l23, l24 (and its l24 our l27).",
    ),
    (
        "§3 carriage mount lateral distances",
        "l25..l28 are assigned to the four carriage mount pairs front to rear: front (1, 2), \
         middle front (3, 4), middle rear (5, 6), rear (7, 8).",
    ),
    (
        "§3 assumed values",
        "The chassis mass and inertias (m_cha = 3500 kg, ix_cha = 800 kg m², iy_cha = \
         20000 kg m²) and the suspension dampings (c_sus1,2 = 12000 N s/m, c_sus3,4 = \
         24000 N s/m) are used by the paper but never given: assumed values.",
    ),
    (
        "§3 study variables",
        "The paper's §4.7 (Fig 14) and Table 2 (Iu,cha = ix_cha) vary the chassis inertia \
         although its 52 design variables leave it out, so the studies treat m_cha, ix_cha, \
         iy_cha as design variables too (±10 %): 55 in all. This departs from the paper's \
         count and changes the denominator of every contribution.",
    ),
    (
        "§4 rear suspension",
        "The rear suspensions (one pair at x = −l2) join the chassis to a massless balance \
         beam whose pivot moves with the mean of the middle and rear axle (its row on the \
         axles is ½ on each). The 15-DOF ride model's axle, tyre and tandem values are \
         assumed (the paper gives none).",
    ),
    (
        "§5 contribution",
        "Contribution of variable i from the quadratic regression on u ∈ [−1, 1]: \
         C_i = (|b_i| + |b_ii| + ½ Σ_{j≠i} |b_ij|) / Σ_terms |b| × 100 % (intercept excluded, \
         so the C_i sum to 100 %).",
    ),
    (
        "§5 network split",
        "BPNN data split: 9000 samples for training, of which 15 % (1350) are the validation \
         set for early stopping, and 1000 test samples never seen in training; the test MSE \
         is reported per output on the [0, 1] min-max scale.",
    ),
];
