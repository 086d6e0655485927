"""Designs: counts, bounds, seed reproducibility, LHS stratification, distributions."""
import numpy as np
import pytest
from scipy import stats

from flexland.errors import UserInputError
from flexland.study import design as D
from flexland.study.parse import parse_dist, parse_vary


def test_grid_full_factorial_order_and_count():
    d = D.grid({"a": [1.0, 2.0, 3.0], "b": np.linspace(0, 1, 4)})
    assert d.n_samples == 12 and d.keys == ("a", "b")
    assert d.values[0].tolist() == [1.0, 0.0] and d.values[3].tolist() == [1.0, 1.0]
    assert d.values[4].tolist() == [2.0, 0.0]           # last key varies fastest
    assert len({tuple(r) for r in d.values}) == 12      # every combination once


def test_lhs_bounds_stratification_and_seed():
    dists = {"v": D.Distribution("uniform", (1.5, 3.0)),
             "m": D.Distribution("uniform", (1000.0, 1600.0))}
    n = 40
    a = D.latin_hypercube(dists, n, seed=7)
    b = D.latin_hypercube(dists, n, seed=7)
    c = D.latin_hypercube(dists, n, seed=8)
    assert a.values.shape == (n, 2)
    assert np.array_equal(a.values, b.values) and a.fingerprint() == b.fingerprint()
    assert not np.allclose(a.values, c.values) and a.fingerprint() != c.fingerprint()
    for j, (lo, hi) in enumerate([(1.5, 3.0), (1000.0, 1600.0)]):
        col = a.values[:, j]
        assert col.min() >= lo and col.max() <= hi
        strata = np.floor((col - lo) / (hi - lo) * n).astype(int)
        assert sorted(strata.tolist()) == list(range(n))   # one sample per stratum


def test_monte_carlo_distributions_and_seed():
    dists = {"u": D.Distribution("uniform", (2.0, 4.0)),
             "n": D.Distribution("normal", (300.0, 30.0)),
             "t": D.Distribution("truncnormal", (2.0, 0.5, 1.5, 2.5))}
    a = D.monte_carlo(dists, 4000, seed=3)
    assert np.array_equal(a.values, D.monte_carlo(dists, 4000, seed=3).values)
    u, nn, t = a.values.T
    assert 2.0 <= u.min() and u.max() <= 4.0
    assert abs(nn.mean() - 300) < 3 and abs(nn.std() - 30) < 2
    assert 1.5 <= t.min() and t.max() <= 2.5
    ref = stats.truncnorm((1.5 - 2) / 0.5, (2.5 - 2) / 0.5, loc=2, scale=0.5)
    assert stats.kstest(t, ref.cdf).pvalue > 1e-3
    assert stats.kstest(nn, stats.norm(300, 30).cdf).pvalue > 1e-3


def test_sample_seeds_are_stable_and_distinct():
    s = D.sample_seeds(5, 50)
    assert np.array_equal(s, D.sample_seeds(5, 50)) and len(set(s)) == 50
    assert np.all(s == np.round(s))


@pytest.mark.parametrize("text", ["k", "k=", "k=1:2:3:4", "k=a:2", "k=2:1:3", "k=1:2:0", "=1:2:3"])
def test_parse_vary_rejects(text):
    with pytest.raises(UserInputError) as e:
        parse_vary(text)
    assert "--vary" in str(e.value) and "\n" not in str(e.value)


def test_parse_vary_and_dist_forms():
    assert parse_vary("a.b=1:2:3") == ("a.b", {"start": 1.0, "stop": 2.0, "num": 3})
    assert parse_vary("a.b=1:2") == ("a.b", {"start": 1.0, "stop": 2.0})
    assert parse_vary("a.b=1,5,7") == ("a.b", {"values": [1.0, 5.0, 7.0]})
    k, d = parse_dist("x.y=truncnormal:2:0.5:1.5:2.5")
    assert k == "x.y" and d.kind == "truncnormal" and d.params == (2.0, 0.5, 1.5, 2.5)
    for bad in ("x=normal:1", "x=normal:1:-1", "x=weird:1:2", "x=uniform:2:1"):
        with pytest.raises(UserInputError):
            parse_dist(bad)
