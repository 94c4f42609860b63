"""The four-bar through the Python API against its closed form, computed here from the link
lengths alone (circle intersection, open assembly), not from the solver or the graph file's
expressions."""

import math

import numpy as np
import pytest

import screwkit as sk

D, A, B, C = 0.10, 0.04, 0.12, 0.09  # frame, crank, coupler, rocker (graphs/four-bar.toml)
P_DIST, P_ANGLE = 0.08, math.radians(30)
THETA0 = math.radians(60)


def closed_form(theta, a=A):
    """Rocker angle, coupler angle and coupler point P at crank angle theta (open assembly)."""
    ax, ay = a * math.cos(theta), a * math.sin(theta)
    # B on the circle of radius B about A and of radius C about O4 = (D, 0).
    dx, dy = D - ax, -ay
    e = math.hypot(dx, dy)
    along = (B * B - C * C + e * e) / (2 * e)
    h = math.sqrt(B * B - along * along)
    ux, uy = dx / e, dy / e
    # The open assembly: B to the left of A->O4.
    bx, by = ax + along * ux - h * uy, ay + along * uy + h * ux
    rocker = math.atan2(by, bx - D)
    coupler = math.atan2(by - ay, bx - ax)
    px = ax + P_DIST * math.cos(coupler + P_ANGLE)
    py = ay + P_DIST * math.sin(coupler + P_ANGLE)
    return rocker, coupler, np.array([px, py, 0.0])


def wrap(x):
    return (x + math.pi) % (2 * math.pi) - math.pi


@pytest.fixture(scope="module")
def m():
    return sk.load("graphs/four-bar.toml")


def test_the_mechanism_is_described(m):
    assert m.name == "planar four-bar, crank-rocker"
    assert m.freedoms == ["O2", "A", "B", "O4"]
    assert m.points == ["P"]
    assert m.inputs == ["O2"]
    assert "O2" in m.loops_text()


@pytest.mark.parametrize("q2_deg", [-120, -45, 0, 30, 90, 200])
def test_positions_match_the_closed_form(m, q2_deg):
    q2 = math.radians(q2_deg)
    s = m.solve(set={"O2": q2})
    assert s.q.shape == (4,) and s.q.dtype == np.float64
    rocker0, coupler0, _ = closed_form(THETA0)
    rocker, coupler, p = closed_form(THETA0 + q2)
    i = m.freedoms.index
    assert abs(wrap(s.q[i("O2")] - q2)) < 1e-12
    assert abs(wrap(s.q[i("O4")] - (rocker - rocker0))) < 1e-9
    # The coupler turns by q_O2 + q_A relative to the frame.
    assert abs(wrap(s.q[i("O2")] + s.q[i("A")] - (coupler - coupler0))) < 1e-9
    np.testing.assert_allclose(s.point("P")["position"], p, atol=1e-10)


def test_velocities_and_accelerations_match_derivatives_of_the_closed_form(m):
    q2, w, al = math.radians(40), 2.0, -3.0
    s = m.solve(set={"O2": q2}, rate={"O2": w}, accel={"O2": al})
    h = 1e-5
    th = THETA0 + q2
    r_m, _, p_m = closed_form(th - h)
    r_0, _, p_0 = closed_form(th)
    r_p, _, p_p = closed_form(th + h)
    d1 = wrap(r_p - r_m) / (2 * h)
    d2 = wrap(r_p - 2 * r_0 + r_m) / (h * h)
    i = m.freedoms.index("O4")
    assert abs(s.qd[i] - d1 * w) < 1e-7
    assert abs(s.qdd[i] - (d2 * w * w + d1 * al)) < 1e-4
    pv = (p_p - p_m) / (2 * h) * w
    pa = (p_p - 2 * p_0 + p_m) / (h * h) * w * w + (p_p - p_m) / (2 * h) * al
    point = s.point("P")
    assert point["velocity"].shape == (3,)
    np.testing.assert_allclose(point["velocity"], pv, atol=1e-8)
    np.testing.assert_allclose(point["acceleration"], pa, atol=1e-4)


def test_values_with_units_are_expressions(m):
    a = m.solve(set={"O2": "90 deg"}, rate={"O2": "1"})
    b = m.solve(set={"O2": math.pi / 2}, rate={"O2": 1})
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.qd, b.qd)


def test_params_override_the_file():
    same = sk.load("graphs/four-bar.toml", params={"theta": "60 deg"})
    longer = sk.load("graphs/four-bar.toml", params={"a": 0.05})
    q2 = math.radians(25)
    np.testing.assert_allclose(
        same.solve(set={"O2": q2}).q, sk.load("graphs/four-bar.toml").solve(set={"O2": q2}).q
    )
    rocker0, _, _ = closed_form(THETA0, a=0.05)
    rocker, _, p = closed_form(THETA0 + q2, a=0.05)
    s = longer.solve(set={"O2": q2})
    assert abs(wrap(s.q[3] - (rocker - rocker0))) < 1e-9
    np.testing.assert_allclose(s.point("P")["position"], p, atol=1e-10)


def test_simulate_has_the_contract_shapes(m):
    tr = m.simulate(input="O2", start=0.0, stop="300 deg", duration=2.0, steps=50, profile="cycloidal")
    assert tr.t.shape == (51,)
    assert tr.q.shape == tr.qd.shape == tr.qdd.shape == (51, 4)
    assert tr.point("P")["position"].shape == (51, 3)
    np.testing.assert_allclose(tr.t[[0, -1]], [0.0, 2.0])
    assert abs(tr.q[-1, 0] - math.radians(300)) < 1e-12
    # Each sample is the single solve at that input.
    k = 17
    s = m.solve(set={"O2": float(tr.q[k, 0])})
    np.testing.assert_allclose(tr.q[k], s.q, atol=1e-9)


def test_html_summaries(m):
    assert "<table" in m._repr_html_() and "O2" in m._repr_html_()
    assert "<table" in m.solve(set={"O2": 0.3})._repr_html_()
    assert "<table" in m.simulate("O2", 0, 1, 1.0, 4)._repr_html_()

