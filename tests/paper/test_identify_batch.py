"""repro identify's batched scoring against its reference, the Jacobian readings against
finite differences, the behaviours, the zero-likelihood verdict computed from the
probabilities, and Table 4's inconsistencies computed from the paper's numbers."""

from __future__ import annotations

import dataclasses
from collections import Counter

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from repro.kernels.field import arc_point
from repro.paper import data as paper
from repro.paper.identify import table4
from repro.paper.identify.batch import RANKED, Batch, FieldJob
from repro.paper.identify.jacobian import arm_jacobians, keys
from repro.paper.identify.ranking import Local, Rule, arc_points, vt_targets
from repro.paper.identify.run import Identification, behaviours
from repro.paper.identify.scoring import (
    Probe,
    _streams,
    score_reading,
    score_transition,
    stream_uniforms,
)
from repro.paper.identify.space import jacobian_of, params_of, readings, split
from repro.paper.identify.states import SINGLE, STATES, TUBE_WALK, joints, position
from repro.paper.identify.walks import tube_walks
from repro.paper.report.identify import class_verdict, counts
from repro.planners.field import potential
from repro.planners.improved.virtual_target import virtual_target
from repro.planners.neighbours import OFFSETS
from repro.robot.kinematics import arm_points

SEED = 11


@pytest.fixture(scope="module")
def probe() -> Probe:
    return Probe()


def test_arm_jacobians_match_finite_differences() -> None:
    """The closed-form Jacobians of the four arm points against central differences of
    arm_points (h = 1e-6 rad)."""
    rng = np.random.default_rng(0)
    h = 1e-6
    for q in [np.zeros(3), joints(20), joints(64), *rng.uniform(-2.5, 2.5, (6, 3))]:
        J = arm_jacobians(q)
        fd = np.empty((4, 3, 3))
        for j in range(3):
            e = np.zeros(3)
            e[j] = h
            fd[:, :, j] = (arm_points(q + e) - arm_points(q - e)) / (2 * h)
        assert_allclose(J, fd, atol=1e-8)


def test_virtual_work_is_the_first_order_fall_of_the_potential(probe: Probe) -> None:
    """tau = J^T F with F the resultant at the wrist centre: U(T + h o) - U(T) = -h tau.o to
    first order (F = -grad U outside the balls), so the 'work' rule ranks the neighbours by
    the potential's first-order change."""
    st = probe.setup(params_of(()))
    f = st.search.field
    for row in (0, 20, 64):
        T, x = joints(row), position(row)
        tau = f.forces(x[None, :], st.goal)[0] @ arm_jacobians(T)[3]
        h = 1e-6
        for o in OFFSETS[[0, 5, 13, 22, 26]]:
            xa = arm_points(T + h * o)[3]
            xb = arm_points(T - h * o)[3]
            dU = (
                potential(xa, st.goal, f.centers, f.radii, f.rho0, f.k_att, f.eta)
                - potential(xb, st.goal, f.centers, f.radii, f.rho0, f.k_att, f.eta)
            ) / (2 * h)
            assert dU == pytest.approx(-(tau @ o), rel=1e-5, abs=1e-6)


def test_jacobian_rules_choose_as_defined() -> None:
    tau = np.array([[1.0, 0.6, -0.2]])
    best = {
        rule: tuple(OFFSETS[int(np.argmin(keys(rule, tau)[0]))])
        for rule in ("work", "direction", "gradient")
    }
    assert best["work"] == (1.0, 1.0, -1.0)  # every component's sign
    assert best["gradient"] == (1.0, 1.0, 0.0)  # nearest to tau / |tau|_inf = (1, 0.6, -0.2)
    cos = (OFFSETS @ tau[0]) / (np.linalg.norm(OFFSETS, axis=1) * np.linalg.norm(tau) + 1e-300)
    assert best["direction"] == tuple(OFFSETS[int(np.argmax(cos))])
    assert keys("direction", np.zeros((1, 3)))[0].max() == 0.0  # no torque: all tie, stay


def _sample() -> list[tuple]:
    """Readings of every kind: the planner's rules, Jacobian ones, the virtual target with
    both ranges, the inflated ball, a fixed rho0, the repeat tests."""
    space = readings()
    d = [dict(o) for o in space]
    want = [
        lambda x: "virtual_target" not in x and "jacobian" not in x,
        lambda x: x.get("jacobian") == "work" and x.get("virtual_target") is False,
        lambda x: x.get("jacobian") == "gradient" and x.get("jacobian_at") == "links",
        lambda x: x.get("jacobian") == "direction" and "virtual_target" not in x,
        lambda x: x.get("repulse_inflated") and x.get("selection") == "eq17",
        lambda x: "vt_range_min" in x and x.get("selection") == "potential",
        lambda x: x.get("rho0_variable") is False and x.get("selection") == "scalar_abs",
        lambda x: x.get("force_at") == "links" and x.get("repeat_tolerance") == 0.005,
        lambda x: x.get("repeat_window") == 2 and x.get("b") == 0.3,
        lambda x: x.get("invisible_at") == "start_end" and x.get("eta") == 10.0,
    ]
    out = [()]
    for pick in want:
        hits = [o for o, x in zip(space, d, strict=True) if pick(x)]
        out += [hits[0], hits[len(hits) // 2], hits[-1]]
    return list(dict.fromkeys(out))


@pytest.mark.slow
def test_batch_equals_the_reference(probe: Probe) -> None:
    """Reading by reading, the batched scoring's counts are the reference scorer's (the
    planner's own neighbour search, or the Jacobian search), with 4 draws."""
    batch = Batch(probe, 4, SEED)
    for over in _sample():
        got = batch.score(FieldJob(split(over).field, [0], [over]))
        ref = score_reading(probe, params_of(over), RANKED, 4, SEED, jacobian_of(over))
        want = [[ref[t.name].hits for t in RANKED], [ref[t.name].draws for t in RANKED]]
        assert [got.hits[0].tolist(), got.draws[0].tolist()] == want, over


@pytest.mark.slow
def test_tube_walks_end_where_the_references_do(probe: Probe) -> None:
    """Each tube walk of the batch ends at the step and for the reason the reference's
    walk does (stuck, a repeat, leaving the tube), draw by draw."""
    for over in _sample():
        p = params_of(over)
        st = probe.setup(p)
        nodes, f, cache = Batch(probe, 3, SEED).nodes(st), st.search.field, {}

        def local(node, nodes=nodes, f=f, cache=cache):
            if node not in cache:
                cache[node] = Local(nodes(node), f)
            return cache[node]

        k = 3 if p.virtual_target else 1
        walks = tube_walks(local, [Rule.of(split(over).rule)], p, st.goal, k, SEED)
        got = Counter(walks.outcome(w, p) for w in range(k))
        ref = score_transition(probe, p, TUBE_WALK, 3, SEED, jacobian_of(over)).chosen
        assert got == ref, over


@pytest.mark.slow
def test_one_field_at_once_equals_reading_by_reading(probe: Probe) -> None:
    """A field's readings scored together give each reading's counts alone."""
    space = readings()
    field = split(space[1]).field
    mine = [o for o in space if split(o).field == field][::7]
    batch = Batch(probe, 3, SEED)
    together = batch.score(FieldJob(field, list(range(len(mine))), mine))
    for k, over in enumerate(mine):
        alone = batch.score(FieldJob(field, [0], [over]))
        assert_array_equal(together.hits[k], alone.hits[0])
        assert together.lattice[k] == alone.lattice[0]


def test_vt_targets_are_the_planners_virtual_target(probe: Probe) -> None:
    """The batch's virtual targets (one point path, numpy's arc points) are the planner's
    virtual_target under the same streams, bit for bit."""
    moved = 0
    for over in ((), (("b", 0.5), ("vt_range_max", 0.06), ("vt_range_min", 0.02))):
        p = params_of(over)
        st = probe.setup(p)
        f = st.search.field
        for row in (0, 19, 23, 64):
            tag = [row, row + 1]
            u = stream_uniforms(25, SEED, tag, 1)[:, 0]
            nodes = Batch(probe, 25, SEED).nodes(st)
            got = vt_targets(Local(nodes(STATES[row]), f), st.goal, p, u)
            want = [
                virtual_target(position(row), st.goal, f, p, rng) for rng in _streams(25, SEED, tag)
            ]
            assert_array_equal(got, np.array(want))
            moved += int((np.linalg.norm(got - st.goal, axis=1) > 0).sum())
    assert moved > 50  # most draws are points of the path, not the goal


def test_arc_points_are_the_kernels() -> None:
    rng = np.random.default_rng(4)
    path = np.cumsum(rng.normal(0, 0.02, (9, 3)), axis=0)
    path[4] = path[3]  # a zero-length segment
    s = np.concatenate([rng.uniform(0, 0.3, 40), [0.0, 1.0]])
    length, pts = arc_points(path, s)
    for k, v in enumerate(s):
        L, p = arc_point(path, len(path), v)
        assert L == length and np.array_equal(p, pts[k])


def test_behaviours_merge_identical_vectors() -> None:
    P = np.array([[1, 0, 0.5], [0, 0, 0], [1, 0, 0.5], [1, 1, 1], [0, 0, 0], [1, 0, 0.5]])
    score = np.log(np.maximum(P, 0.01)).sum(axis=1)
    order = np.lexsort((np.arange(len(P)), -score))
    got = [b.members.tolist() for b in behaviours(P, order)]
    assert got == [[3], [0, 2, 5], [1, 4]]  # best first, members in the space's order
    assert len(got) == len(np.unique(P, axis=0))


def _fake(P: np.ndarray) -> Identification:
    """An identification of the first readings of the space with probabilities P."""
    space = readings()[: len(P)]
    trials = np.ones_like(P, dtype=np.int64)
    ident = Identification(space, P.astype(np.int64), trials, [{}] * len(P), [], [], [], {}, 1, {})
    return dataclasses.replace(ident, behaviours=behaviours(ident.P, ident.order))


def test_the_zero_likelihood_statement_follows_the_probabilities() -> None:
    n = len(SINGLE)
    P = np.zeros((4, len(RANKED)))
    P[0, :5] = 1  # 5 single steps possible
    P[1, 2:8] = 1  # 6
    P[3, :5] = 1  # the same as reading 0
    ident = _fake(P)
    c = counts(ident)
    assert c["best_possible"] == 6 and c["readings_at_best"] == 1 and c["behaviours"] == 3
    assert c["zero_likelihood_everywhere"]
    text = class_verdict(ident)
    assert f"No reading of the class gives all {n} single steps" in text
    assert "(the best gives 6)" in text and "likelihood zero under every reading" in text
    P[2, : len(RANKED) - 1] = 1  # every single step possible (the tube is no single step)
    c = counts(_fake(P))
    assert c["best_possible"] == n and not c["zero_likelihood_everywhere"]
    assert f"give all {n} single steps" in class_verdict(_fake(P))


def test_table4_inconsistencies_are_computed(monkeypatch) -> None:
    c = table4.table4_check()
    assert c.rows == max(k for k, _ in paper.TABLE4) == 66 and c.s_sum == 59
    assert c.repeats == [(20, 21), (24, 25)] and c.repeat_steps == [21, 25]
    assert c.dtheta_bound > c.dtheta_sum > c.dtheta_bound_without_jumps
    said = table4.inconsistencies(c)
    assert any("66" in s and "59" in s for s in said) and any("20 = 21" in s for s in said)
    # the sentences follow the numbers: a table without the repeats has none about them
    rows = [(k, xyz) for k, xyz in paper.TABLE4 if k not in (21, 25)]
    monkeypatch.setattr(paper, "TABLE4", rows)
    assert not any("identical" in s for s in table4.inconsistencies())
