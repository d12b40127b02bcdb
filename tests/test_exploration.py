"""Tests of zmpq.learning.exploration: decision readings, exploit rules, ties."""

from __future__ import annotations

import numpy as np
import pytest

from zmpq.exceptions import InvalidParameterError, UnknownChoiceError
from zmpq.learning.exploration import (
    EXPLOIT_RULES,
    READINGS,
    Exploration,
    random_argmax,
    select_action,
)


def test_the_two_readings_of_the_paper_are_opposite() -> None:
    below = Exploration(reading="explore-below-epsilon")
    above = Exploration(reading="exploit-below-epsilon")
    for draw, epsilon in [(0.1, 0.5), (0.7, 0.5), (0.45, 0.45), (0.0, 0.0)]:
        assert below.explores(draw, epsilon) == (draw < epsilon)
        assert above.explores(draw, epsilon) == (not draw < epsilon)


def test_epsilon_greedy_explores_with_probability_epsilon() -> None:
    rng = np.random.default_rng(3)
    q_row, counts = np.array([0.0, 1.0, 0.0]), np.zeros(3, dtype=np.int64)
    n, epsilon = 20_000, 0.3
    choices = [
        select_action(Exploration.epsilon_greedy(), q_row, counts, epsilon, rng) for _ in range(n)
    ]
    explored = np.mean([c.explored for c in choices])
    sigma = np.sqrt(epsilon * (1 - epsilon) / n)
    assert abs(explored - epsilon) < 5 * sigma
    # Exploring is uniform over all actions, so the greedy one is taken
    # 1 - epsilon + epsilon / 3 of the time.
    greedy = np.mean([c.action == 1 for c in choices])
    assert abs(greedy - (1 - epsilon + epsilon / 3)) < 5 * sigma


def test_draws_stay_in_the_range_and_case_two_stops_exploring() -> None:
    rng = np.random.default_rng(0)
    rule = Exploration.paper(draw_range=(0.4, 0.6))
    q_row, counts = np.zeros(2), np.array([5, 1], dtype=np.int64)
    draws = [select_action(rule, q_row, counts, 0.5, rng).draw for _ in range(2000)]
    assert min(draws) >= 0.4 and max(draws) < 0.6
    late = [select_action(rule, q_row, counts, 0.39, rng) for _ in range(500)]
    assert not any(c.explored for c in late)
    assert {c.action for c in late} == {0}


def test_exploit_rules_pick_highest_value_or_most_chosen() -> None:
    rng = np.random.default_rng(0)
    q_row, counts = np.array([0.0, 2.0, 1.0]), np.array([7, 0, 3], dtype=np.int64)
    by_value = select_action(Exploration(exploit="argmax-q"), q_row, counts, 0.0, rng)
    by_count = select_action(Exploration.paper(), q_row, counts, 0.0, rng)
    assert (by_value.action, by_count.action) == (1, 0)
    assert not by_value.explored and not by_count.explored


def test_ties_are_broken_uniformly_and_reproducibly() -> None:
    values = np.array([1.0, 3.0, 3.0, 0.0, 3.0])
    picks = [random_argmax(values, np.random.default_rng(seed)) for seed in range(3000)]
    frequencies = np.bincount(picks, minlength=5) / len(picks)
    assert frequencies[0] == frequencies[3] == 0.0
    assert np.allclose(frequencies[[1, 2, 4]], 1 / 3, atol=0.04)
    again = [random_argmax(values, np.random.default_rng(seed)) for seed in range(3000)]
    assert picks == again


def test_a_unique_maximum_consumes_no_random_numbers() -> None:
    rng, reference = np.random.default_rng(5), np.random.default_rng(5)
    assert random_argmax(np.array([0.0, 1.0]), rng) == 1
    assert rng.random() == reference.random()


@pytest.mark.parametrize("draw_range", [(0.6, 0.4), (-0.1, 0.5), (0.2, 1.5), (0.3, 0.3)])
def test_bad_draw_range_is_rejected(draw_range: tuple[float, float]) -> None:
    with pytest.raises(InvalidParameterError, match="draw_range"):
        Exploration(draw_range=draw_range)


def test_unknown_reading_and_exploit_rule_list_the_choices() -> None:
    with pytest.raises(UnknownChoiceError, match="sideways") as reading:
        Exploration(reading="sideways")
    assert reading.value.choices == tuple(sorted(READINGS))
    with pytest.raises(UnknownChoiceError, match="most-chosen") as exploit:
        Exploration(exploit="least-chosen")
    assert exploit.value.choices == tuple(sorted(EXPLOIT_RULES))
