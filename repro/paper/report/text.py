"""The report's fixed prose: the table of the paper's ambiguities and the figure captions,
as format strings filled in from the runs."""

AMBIGUITIES = """## The paper's ambiguities and inconsistencies, and the readings chosen

| where | what the paper says | reading used here (parameter) | why |
|---|---|---|---|
| Table 2, last row | no collision when both roots < 0 *and* both > 1 | *or* | no pair of roots satisfies the literal condition; the segment misses the ball only when both roots lie on the same side outside [0, 1] |
| Eq. (8) | attraction angles taken to "the obstacle centre" | the target | a copy of Eq. (14)'s wording; attraction points at the target |
| Eq. (15) | F_j = F_jx + F_jy + F_jz | the vector sum and its magnitude \\|F\\| | the scalar sum is no magnitude and can vanish for a large force |
| Sec. 4.2.2 | ρ0,i = b·r_i, b unstated | b = {p.b:g} (`b`), ρ0 measured from the ball's surface | with ρ0 from the surface, b ≥ {b_goal} puts the 5.1 goal inside the obstacle's influence zone, where the goal is no longer the potential's minimum and the arm stalls short of it; the planner warns when that happens |
| Sec. 3.2 | a link radius, value unstated | {p.link_radius:g} m (`link_radius`) | a plausible PUMA560 link; every check uses it |
| Sec. 4.3 step (8) | "reaches the vicinity" of the goal | {p.goal_tolerance:g} m (`goal_tolerance`) | Table 4 stops at row 65, {tol_hi:.4f} m from the goal, and went on at row 64, {tol_lo:.4f} m away: the tolerance lies between |
| Sec. 4.3 step (7) | choose the candidate with the smallest resultant force | literal rule by default (`selection = "min_force"`); `eq17` offered | only `eq17` (the candidate nearest the Eq. 17 point) reproduces Table 4's first moves; on Sec. 5.1 (means over 10 seeds) {sel_note} |
| Sec. 4.2.1 | virtual target on the point path "within the specified range"; "small" path length | arc length uniform in [{p.vt_range_min:g}, {p.vt_range_max:g}] m, goal when the path is shorter than {p.vt_threshold:g} m, point step {p.vt_point_step:g} m (`vt_range_min`, `vt_range_max`, `vt_threshold`, `vt_point_step`) | unstated; a range of one to five arm steps ahead |
| Sec. 4.2.3 | an invisible obstacle at "the initial joint angle portion" | a ball of {p.invisible_factor:g} × link radius at the arm's first joint (the base at the shoulder) (`invisible_factor`) | the literal alternative, a ball at the start end point, puts the end at the ball's centre, makes the arm flee its start and contradicts Table 4 |
| Sec. 4.2.4, BQGA step (7) | "if fit(BX) < fit(GX), update BX ← GX … otherwise GX ← BX" | the global best only improves | read literally the global best would get worse |
| Sec. 4.2.4, BQGA and RRT settings | population, generations, search box, Δl, iterations unstated | {p.bqga_population} × {p.bqga_generations} generations in ±{bqga_box:.2f}π; Δl = {p.rrt_step:g} m, {p.rrt_iterations} iterations; X_ggg the tree node nearest the goal (`bqga_*`, `rrt_*`) | small and cheap; the paper's "node at the end of the path" needs a path, taken to the node nearest the goal |
| Sec. 5.3 | the commonly used method's settings | the same field, neighbour search and RRT; a random node of the RRT grown from the end, to be reached within {p.baseline_vt_tolerance:g} m (`baseline_vt_tolerance`) in {p.baseline_vt_steps} steps (`baseline_vt_steps`) | the paper compares "under the same conditions" |
| Table 4 vs text | Table 4 lists {t4_steps} steps; the text says {s52_paper} | both reported; neither matches our 5.2 runs | an inconsistency of the paper |
| Table 4, last row | x = 0.2000 | — | the goal's x is 0.30, and 0.2000 is 0.12 m from the previous row, far more than one step: a typo |
| Table 4, rows 20/21 and 24/25 | identical rows, although the text says repeated positions are not shown | the jump-out step is recorded as a step of its own | the table contradicts the text |
| Table 5 vs Sec. 5.1 | the 5.1 run (52 steps) is in no row of Table 5 | Tables 5–7 use generated scenarios | the paper's comparison scenarios are not given |
| Tables 5, 6 | Δθ 4.0527 appears twice in Table 5, ΔX 1.3254 in both Table 5 and Table 6 | noted | coincidences or copy errors |
| Tables 5–7 | scenarios never given | the seeded `paper-like` family (seed 2020), its balls placed by the features of the two published scenarios (`repro/scenarios/families.py`); the former generator kept as the `head-on` family | the first generator put many balls on the straight start–goal line, which neither published scenario does |
| Sec. 4.2.2 | from where ρ0,i = b·r_i is measured | the surface (`rho0_from = "surface"`); `"centre"` offered | searched by `repro calibrate`; see the identifiability section |
| Sec. 4.3 step (7) | "the resultant force is the smallest" | `min_force`; `eq17` and `potential` (the smallest U_att + ΣU_rep) offered | searched by `repro calibrate` |
| Table 4, last row; Sec. 5.2 | the path seems to end on the goal itself; "the adjusted information covers the repeated information" | no snap (`goal_snap`), jump-out moves counted (`count_jumpouts`), repeats not recorded (`record_repeat`), BQGA continuous (`bqga_quantum = 0`); each alternative offered | searched by `repro calibrate` |
"""

FIGURES_SECTION = """## Figures

![Fig. 2](figures/fig02.png)

*Fig. 2 (Sec. 5.1): the arm at six steps of the improved planner's path round the ball, the
end path in red. As in the paper the arm passes the obstacle on its side and reaches the goal
without a collision; the paper's drawing cannot be compared in more detail. PyBullet's own
rendering of the same scene: `figures/fig02_bullet.png`.*

![Fig. 3](figures/fig03.png)

*Fig. 3: θ1–θ3 against the step number for that run ({ext51}); the angles change in
steps of at most λ per joint, continuously, as in the paper's figure.*

![Fig. 4](figures/fig04.png)

*Fig. 4 (Sec. 5.2): the three-ball scene; the arm reaches the goal in {s52} steps (the
paper: 59) without touching a ball (every path is re-checked densely in the tests). PyBullet's
rendering: `figures/fig04_bullet.png`.*

![Fig. 5](figures/fig05.png)

*Fig. 5: the joint angles of the 5.2 run ({ext52}; the paper had jump-outs at steps 21
and 24); jump-out steps, when there are any, are dashed lines.*

| | $s_{{sum}}$ | $\\Delta\\theta_{{sum}}$ | $\\Delta X_{{sum}}$ |
|---|---|---|---|
| one obstacle | ![Fig. 6](figures/fig06.png) | ![Fig. 7](figures/fig07.png) | ![Fig. 8](figures/fig08.png) |
| two obstacles | ![Fig. 9](figures/fig09.png) | ![Fig. 10](figures/fig10.png) | ![Fig. 11](figures/fig11.png) |
| three or more | ![Fig. 12](figures/fig12.png) | ![Fig. 13](figures/fig13.png) | ![Fig. 14](figures/fig14.png) |

*Figs. 6–14: our Tables 5–7 as grouped bars, improved beside baseline, failed runs as
hatched bars marked ∞, as in the paper's histograms.*
"""
