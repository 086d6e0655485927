import warnings

import numpy as np
import pytest

from flexland.fem.cache import CacheWarning, build_reduced_body, cache_key, cache_paths


@pytest.fixture(scope="module")
def built(tmp_path_factory, small_tube):
    cache = tmp_path_factory.mktemp("cache")
    part = small_tube()
    body = build_reduced_body(part, n_modes=4, cache_dir=cache)
    return part, cache, body


def _same(a, b):
    assert a.content_hash == b.content_hash
    for name in ("nodes_m", "mode_basis", "fixed_interface_frequencies_hz",
                 "free_free_frequencies_hz", "inertia_kg_m2", "surface_triangles", "tets"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    assert (a.mass_matrix != b.mass_matrix).nnz == 0
    assert (a.stiffness_matrix != b.stiffness_matrix).nnz == 0
    for ia, ib in zip(a.interfaces, b.interfaces):
        assert ia.name == ib.name
        np.testing.assert_array_equal(ia.node_indices, ib.node_indices)


def test_hit_returns_identical_arrays(built):
    part, cache, body = built
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        again = build_reduced_body(part, n_modes=4, cache_dir=cache)
    _same(body, again)
    assert body.n_static_modes == 6 and body.n_modes == 10
    assert body.mass_kg == pytest.approx(7850 * body.volume_m3, rel=1e-9)


def test_corrupt_file_is_detected_and_rebuilt(built):
    part, cache, body = built
    npz, _ = cache_paths(part, body.content_hash, cache)
    raw = bytearray(npz.read_bytes())
    raw[len(raw) // 2] ^= 0xFF  # flip one byte inside the array data
    npz.write_bytes(bytes(raw))
    with pytest.warns(CacheWarning, match="unusable"):
        rebuilt = build_reduced_body(part, n_modes=4, cache_dir=cache)
    # a rebuild agrees to solver round-off (PARDISO/ARPACK are not bit-reproducible)
    np.testing.assert_allclose(rebuilt.mode_basis, body.mode_basis, atol=1e-8 * np.abs(body.mode_basis).max())
    np.testing.assert_allclose(rebuilt.free_free_frequencies_hz, body.free_free_frequencies_hz, rtol=1e-8)
    npz.write_bytes(npz.read_bytes()[:1000])  # truncated
    with pytest.warns(CacheWarning, match="truncated"):
        build_reduced_body(part, n_modes=4, cache_dir=cache)


def test_stale_metadata_is_detected(built):
    part, cache, body = built
    _, meta = cache_paths(part, body.content_hash, cache)
    meta.write_text(meta.read_text().replace(body.content_hash, "0" * 64))
    with pytest.warns(CacheWarning, match="stale"):
        build_reduced_body(part, n_modes=4, cache_dir=cache)


def test_key_changes_with_mesh_size_modes_and_material(built):
    part, _, body = built
    assert cache_key(part, 4, 4) == body.content_hash
    assert cache_key(part.with_mesh_size(0.015), 4, 4) != body.content_hash
    assert cache_key(part, 5, 4) != body.content_hash
    from dataclasses import replace
    soft = replace(part, material=replace(part.material, youngs_modulus_pa=7e10))
    assert cache_key(soft, 4, 4) != body.content_hash


def test_env_cache_dir(monkeypatch, tmp_path, small_tube):
    monkeypatch.setenv("FLEXLAND_CACHE_DIR", str(tmp_path / "envcache"))
    part = small_tube(length_m=0.2)
    body = build_reduced_body(part, n_modes=2)
    npz, meta = cache_paths(part, body.content_hash)
    assert npz.parent == tmp_path / "envcache" and npz.exists() and meta.exists()
