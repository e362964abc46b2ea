"""Tests of cam_fem.wear: Reye wear against a hand computation."""

import numpy as np
import pytest

from cam_fem import motion_laws as ml
from cam_fem import wear


def test_sliding_speed_and_pressure_angle():
    # v = omega r / cos(beta), tan(beta) = h'/r  (seed eqs. 32-33, per arc length)
    law = ml.constant_speed(0.01, 1.0)  # h' = 0.01 m/rad everywhere in the rise
    v = wear.sliding_speed(law, [0.5], 10.0, [0.03, 0.02])
    assert v.shape == (1, 2)
    assert v[0, 0] == pytest.approx(10.0 * np.sqrt(0.03**2 + 0.01**2), rel=1e-15)
    beta = wear.pressure_angle(law, 0.5, 0.03)
    assert np.tan(beta) == pytest.approx(0.01 / 0.03)
    assert v[0, 0] == pytest.approx(10.0 * 0.03 / np.cos(beta), rel=1e-14)
    # in a dwell only the tangential speed omega r is left
    assert wear.sliding_speed(law, [2.0], -10.0, [0.03])[0, 0] == pytest.approx(0.3)


def test_wear_equals_hand_computation():
    # constructed history: 3 samples, 2 nodes, cam angles in separate bins
    t = np.array([0.0, 0.1, 0.3])
    theta = np.array([0.05, 0.15, 0.25])
    p = np.array([[10.0, 0.0], [20.0, 5.0], [0.0, 40.0]])
    v = np.array([[1.0, 1.0], [2.0, 2.0], [1.0, 3.0]])
    f, c = 0.1, 2.0
    res = wear.accumulate_wear(t, theta, p, v, friction=f, coefficient=c, groove_bins=np.array([0.0, 0.1, 0.2, 0.3]))
    # rates c f p v: node 0: 2, 8, 0; node 1: 0, 2, 24
    # trapezoid: node 0: (2+8)/2*0.1 + (8+0)/2*0.2 = 0.5 + 0.8 = 1.3
    #            node 1: (0+2)/2*0.1 + (2+24)/2*0.2 = 0.1 + 2.6 = 2.7
    assert res.pin == pytest.approx([1.3, 2.7], rel=1e-14)
    assert res.pin_history[1] == pytest.approx([0.5, 0.1], rel=1e-14)
    # groove: summed rates 2, 10, 24 at the samples; interval 1 carries
    # (2 + 10)/2 * 0.1 = 0.6 spread over theta 0.05..0.15 (half in bin 0, half
    # in bin 1), interval 2 carries (10 + 24)/2 * 0.2 = 3.4 over 0.15..0.25
    # (half in bin 1, half in bin 2): bins 0.3, 0.3 + 1.7 = 2.0, 1.7
    assert res.groove == pytest.approx([0.3, 2.0, 1.7], rel=1e-14)
    assert res.groove_theta == pytest.approx([0.05, 0.15, 0.25])
    # per node in bin 2: node 0 (8 + 0)/2 * 0.2 / 2 = 0.4, node 1 (2 + 24)/2 * 0.2 / 2 = 1.3
    assert res.groove_map[2] == pytest.approx([0.4, 1.3])
    # both are the same friction work: totals agree
    assert res.groove.sum() == pytest.approx(res.pin.sum(), rel=1e-14)
    # wear% (seed): normalised to the maximum
    assert res.pin_normalised == pytest.approx([1.3 / 2.7, 1.0])
    assert res.groove_normalised == pytest.approx([0.15, 1.0, 0.85])
    # uniformity index mean/max: (1.3 + 2.7)/2/2.7
    assert res.pin_uniformity == pytest.approx(2.0 / 2.7)


def test_standing_cam_and_uniform_sweep():
    # cam at rest: all wear into the bin of that angle
    t = np.array([0.0, 1.0, 2.0])
    res = wear.accumulate_wear(
        t, np.full(3, 0.42), np.ones((3, 1)), np.ones((3, 1)), 1.0, groove_bins=np.array([0.0, 0.4, 0.5, 1.0])
    )
    assert res.groove == pytest.approx([0.0, 2.0, 0.0])
    # uniform sweep at constant rate over many coarse samples: exactly uniform
    # groove wear (no aliasing between 7 samples and 4 bins)
    th = np.linspace(0.0, 1.0, 7)
    res = wear.accumulate_wear(th, th, np.ones((7, 2)), np.ones((7, 2)), 1.0, groove_bins=4)
    assert res.groove == pytest.approx(np.full(4, 0.5), rel=1e-13)
    assert res.groove_uniformity == pytest.approx(1.0)


@pytest.mark.parametrize("seed", range(4))
def test_groove_map_is_the_step_by_step_share_of_each_sweep(seed):
    """Each step's wear goes to the bins its cam-angle sweep crosses, in proportion to the overlaps (a step
    at rest: all to its bin). Random histories with rests, steps landing on bin edges, steps across several
    bins and angles beyond the given edges, against that rule applied step by step."""
    rng = np.random.default_rng(seed)
    count, nodes = 400, 3
    t = np.cumsum(rng.uniform(1e-5, 1e-4, count))
    steps = rng.choice([0.0, 0.01, 0.05, 0.3], count) * rng.choice([-1.0, 1.0], count)
    theta = np.round(np.cumsum(steps), 2)  # on the edges' 0.01 grid: rests and steps ending on edges
    edges = np.linspace(theta.min() + 0.05, theta.max() - 0.05, 13)  # some angles beyond the edges
    loads, speeds = rng.uniform(0.0, 50.0, (count, nodes)), rng.uniform(0.0, 2.0, (count, nodes))
    result = wear.accumulate_wear(t, theta, loads, speeds, 0.1, groove_bins=edges)
    rates = 0.1 * loads * speeds
    expected = np.zeros((edges.size - 1, nodes))
    for k in range(count - 1):
        step_wear = 0.5 * (rates[k] + rates[k + 1]) * (t[k + 1] - t[k])
        low, high = sorted((theta[k], theta[k + 1]))
        if high == low:
            expected[min(max(np.searchsorted(edges, low, side="right") - 1, 0), edges.size - 2)] += step_wear
            continue
        for b in range(edges.size - 1):
            overlap = min(high, edges[b + 1]) - max(low, edges[b])
            if overlap > 0.0:
                expected[b] += step_wear * overlap / (high - low)
    np.testing.assert_allclose(result.groove_map, expected, rtol=1e-12, atol=1e-15 * expected.max())


def test_speed_per_sample_broadcasts():
    t = np.linspace(0.0, 1.0, 5)
    p = np.ones((5, 3))
    res = wear.accumulate_wear(t, np.zeros(5), p, np.full(5, 2.0), friction=0.5)
    # rate 0.5 * 1 * 2 = 1 per node over 1 s
    assert res.pin == pytest.approx(np.ones(3))
    assert res.pin_uniformity == pytest.approx(1.0)


def test_uniformity_index_and_normalised():
    assert wear.uniformity_index([2.0, 2.0, 2.0]) == (1.0, 0.0)
    # zeros included: mean 4/3, max 3; deviations -4/3, -1/3, 5/3, so
    # std = sqrt((16 + 1 + 25) / 27) = sqrt(14)/3 and cov = sqrt(14)/4
    U, cov = wear.uniformity_index([0.0, 1.0, 3.0])
    assert U == pytest.approx(4.0 / 9.0, rel=1e-15)
    assert cov == pytest.approx(np.sqrt(14.0) / 4.0, rel=1e-15)
    assert wear.uniformity_index([0.0, 0.0, 0.0, 4.0])[0] == pytest.approx(0.25)  # 1/n
    assert wear.uniformity_index([0.0, 0.0]) == (1.0, 0.0)  # no wear counts as uniform
    assert wear.normalised([0.0, 0.0]).tolist() == [0.0, 0.0]
    assert wear.normalised([1.0, 4.0]).tolist() == [0.25, 1.0]


@pytest.mark.parametrize("bad", [[], [1.0, -0.5]])
def test_uniformity_index_refuses_empty_or_negative(bad):
    with pytest.raises(ValueError):
        wear.uniformity_index(bad)


def test_rise_wear_of_two_laws():
    # same lift, rise angle, cam speed and a constant load: the groove wear
    # follows the sliding speed, larger where h' is larger; the cycloidal law
    # has the larger peak h' (2H/beta vs H/beta) but the same mean over the rise
    H, beta, omega, r = 9e-3, np.radians(100), 29.0, np.array([0.035, 0.030])
    thetas = np.linspace(0.0, beta, 2001)
    t = thetas / omega
    out = {}
    for name in ("cycloidal", "constant_speed"):
        law = ml.by_name(name, H, beta)
        v = wear.sliding_speed(law, thetas, omega, r)
        out[name] = wear.accumulate_wear(t, thetas, np.full((t.size, 2), 100.0), v, 0.1)
    cyc, cst = out["cycloidal"], out["constant_speed"]
    assert cyc.groove.max() > cst.groove.max()
    assert cst.groove_uniformity > cyc.groove_uniformity
    # h'/r is small (<0.2): total wear differs by less than 1 % between the laws
    assert cyc.pin.sum() == pytest.approx(cst.pin.sum(), rel=0.01)
    # the outer node slides faster: more wear there
    assert cyc.pin[0] > cyc.pin[1]


def test_bad_input():
    with pytest.raises(ValueError):
        wear.accumulate_wear([0.0, 1.0], [0.0, 0.0], [[1.0], [-1.0]], [[1.0], [1.0]], 0.1)
    with pytest.raises(ValueError):
        wear.accumulate_wear([0.0, 1.0], [0.0], [[1.0], [1.0]], [[1.0], [1.0]], 0.1)
    with pytest.raises(ValueError):
        wear.trapezoid_weights([1.0, 0.0])
