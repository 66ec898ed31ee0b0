"""Movies of runs with very low or high frame rates play within [10, 60] frames/s."""

from motes.render.movie import movie_rate


def test_movie_rate_keeps_ordinary_rates_and_clamps_the_rest():
    assert movie_rate(30.0) == 30.0
    assert movie_rate(0.2) == 10.0  # the Vicsek scene writes a frame every 5 time units
    assert movie_rate(1000.0) == 60.0
