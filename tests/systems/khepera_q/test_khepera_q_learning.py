"""Seed 002's learning loop and greedy evaluation: seeded, the check that stops
learning, and the evaluation's counts on hand-set networks."""

from __future__ import annotations

import numpy as np
import pytest
from bioavoid import QNetwork
from bioavoid.systems.khepera_q.learning import LearnConfig, evaluate, learn, passes


def _constant(action: int, n_inputs: int = 8) -> QNetwork:
    """A network whose greedy action is always ``action``."""
    net = QNetwork(n_inputs, 4, 5, seed=0)
    w = net.weights()
    w["w2"][:] = 0.0
    w["b2"][:] = 0.0
    w["b2"][action] = 1.0
    net.set_weights(w)
    return net


def test_a_robot_driving_straight_collides_and_one_spinning_does_not():
    straight = evaluate(_constant(0), "A", steps=600)
    assert straight["action_share"]["forward"] == 1.0
    assert straight["collisions"] >= 1 and straight["distance_m"] > 0.2
    assert straight["side_collision_share"] is not None
    spin = evaluate(_constant(3), "A", steps=600)
    assert spin["collisions"] == 0 and spin["action_share"]["rotate_left"] == 1.0
    assert spin["distance_m"] < 0.01 and spin["cells_visited"] == 1
    # Spinning avoids everything but does not move: not the expected behaviour.
    assert not passes(spin, 0.5) and not passes(straight, 0.5)
    assert passes({**spin, "action_share": {"forward": 0.6}}, 0.5)


def test_a_check_gives_up_as_soon_as_it_cannot_pass():
    straight = evaluate(_constant(0), "A", steps=600, give_up=("forward", 0.5))
    full = evaluate(_constant(0), "A", steps=600)
    assert straight["gave_up"] and straight["collisions"] == 1
    # It stops right after the first collision, which the whole run also meets.
    assert straight["steps"] < 600 and not full["gave_up"] and full["collisions"] > 1
    # Spinning: after 301 of 600 steps not even forward on all the rest reaches 300.
    spin = evaluate(_constant(3), "A", steps=600, give_up=("forward", 0.5))
    assert spin["gave_up"] and spin["steps"] == 301 and spin["collisions"] == 0
    assert not passes(spin, 0.0)
    band = evaluate(_constant(3), "B", steps=100, give_up=("band", 0.6))
    assert band["gave_up"] and band["steps"] == 41 and band["band_fraction"] == 0.0
    with pytest.raises(ValueError, match="give_up"):
        evaluate(_constant(3), "A", steps=10, give_up=("cells", 0.5))


def test_wall_following_passes_on_the_band_not_on_forward():
    run = {"collisions": 0, "gave_up": False, "band_fraction": 0.65, "distance_m": 2.0,
           "action_share": {"forward": 0.1}}  # fmt: skip
    assert passes(run, 0.5, 0.6, 1.0) and not passes(run, 0.5)
    # Spinning beside a wall: in the band, but following nothing.
    assert not passes({**run, "distance_m": 0.1}, 0.5, 0.6, 1.0)
    assert not passes({**run, "band_fraction": 0.55}, 0.5, 0.6)
    assert not passes({**run, "collisions": 1}, 0.5, 0.6)


def test_learning_is_seeded_and_reports_each_check():
    cfg = LearnConfig(steps=1200, check_every=600, check_steps=200, seed=3)
    a, b = learn(cfg), learn(cfg)
    np.testing.assert_array_equal(a.network.parameters(), b.network.parameters())
    assert [c["step"] for c in a.checks] == [600, 1200] and len(a.collisions) == 2
    assert a.checks == b.checks
    other = learn(LearnConfig(steps=1200, check_every=600, check_steps=200, seed=4))
    assert not np.array_equal(a.network.parameters(), other.network.parameters())


def test_the_camera_and_fused_controllers_build_their_networks():
    for controller, n_inputs, hidden in (("C", 8, 16), ("C64", 64, 16), ("D", 8, 32)):
        r = learn(LearnConfig(controller=controller, steps=50, check_every=50, check_steps=20))
        assert (r.network.n_inputs, r.network.n_hidden) == (n_inputs, hidden)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"controller": "E"}, "controller"),
        ({"steps": 0}, "steps"),
        ({"min_forward_share": 1.5}, "min_forward_share"),
    ],  # fmt: skip
)
def test_bad_settings_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        LearnConfig(**kwargs)
