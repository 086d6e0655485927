"""On-disk cache of :class:`ReducedBody` results; :func:`build_reduced_body` is the public
entry point of ``flexland.fem``.

Layout: ``<cache_dir>/<name>-<key16>.npz`` (arrays, uncompressed zip: every member carries a
CRC-32 that is checked while reading) and ``<name>-<key16>.json`` (metadata, the full key,
each array's shape and CRC, and the npz size). The key is a SHA-256 over the part geometry,
material, mesh size, interface names, mode settings and the code version. A file that fails
any check (unreadable, truncated, CRC or key mismatch, wrong shapes) is reported in one
warning line and rebuilt; it is never used.

Cache directory: argument ``cache_dir``, else env ``FLEXLAND_CACHE_DIR``, else
``<cwd>/.flexland_cache``.
"""
from __future__ import annotations

import hashlib
import json
import logging
import os
import time
import warnings
import zipfile
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from flexland.fem.part import NAME_CHARS, Part, load_part
from flexland.fem.pipeline import CODE_VERSION, compute_reduced_body
from flexland.fem.reduced_body import Interface, ReducedBody

log = logging.getLogger(__name__)


MAX_MODES = 200  # Craig-Bampton mode counts in use are 6-30; beyond 200 the dense basis dominates


class CacheWarning(UserWarning):
    """A cache file was corrupt or stale and has been rebuilt."""


class _Corrupt(Exception):
    pass


def build_reduced_body(part: Part | str | os.PathLike, n_modes: int = 8, *,
                       mesh_size_m: float | None = None, n_free_free: int | None = None,
                       solver: str = "auto", cache_dir: str | os.PathLike | None = None,
                       use_cache: bool = True) -> ReducedBody:
    """Mesh, assemble and reduce ``part`` (a :class:`Part` or a part-file path), cached.

    ``n_modes`` fixed-interface normal modes are added to the 6 (m - 1) static modes of the m
    interfaces; ``n_free_free`` (default ``n_modes``) elastic free-free frequencies are
    computed from the full model. ``solver``: "auto", "pardiso" or "superlu"."""
    if not isinstance(part, Part):
        part = load_part(part)
    if mesh_size_m is not None:
        part = part.with_mesh_size(mesh_size_m)
    if isinstance(n_modes, bool) or int(n_modes) != n_modes or not 0 <= n_modes <= MAX_MODES:
        from flexland.errors import UserInputError
        raise UserInputError(f"n_modes = {n_modes!r}: expected an integer in [0, {MAX_MODES}]")
    n_ff = int(n_modes if n_free_free is None else n_free_free)
    key = cache_key(part, int(n_modes), n_ff)
    if not use_cache:
        return _with_key(compute_reduced_body(part, int(n_modes), n_ff, solver), key)
    paths = cache_paths(part, key, cache_dir)
    if paths[1].exists():
        t0 = time.perf_counter()
        try:
            body = load_cached(paths, key)
            log.info("%s: loaded from cache %s in %.3f s", part.name, paths[0],
                     time.perf_counter() - t0)
            return body
        except _Corrupt as exc:
            warnings.warn(f"flexland cache: {paths[0].name} is unusable ({exc}); rebuilding",
                          CacheWarning, stacklevel=2)
    body = _with_key(compute_reduced_body(part, int(n_modes), n_ff, solver), key)
    save_cached(body, paths)
    return body


def default_cache_dir() -> Path:
    env = os.environ.get("FLEXLAND_CACHE_DIR")
    return Path(env) if env else Path.cwd() / ".flexland_cache"


def cached_by_tag(name: str, tag: str, build) -> dict:
    """``build()`` (a dict), cached in the cache folder under ``name`` and the hash of the
    JSON ``tag``: a stored dict whose ``tag`` matches is returned; an unreadable or stale file
    is rebuilt; the new one is written atomically (temporary file + rename)."""
    import pickle

    path = default_cache_dir() / f"{name}-prep-{hashlib.sha256(tag.encode()).hexdigest()[:16]}.pkl"
    if path.is_file():
        try:
            with open(path, "rb") as fh:
                data = pickle.load(fh)
            if data.get("tag") == tag:
                return data
        except Exception:  # unreadable: rebuild below
            pass
    data = {**build(), "tag": tag}
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".tmp{os.getpid()}")
    with open(tmp, "wb") as fh:
        pickle.dump(data, fh, protocol=pickle.HIGHEST_PROTOCOL)
    os.replace(tmp, path)
    return data


def cache_key(part: Part, n_modes: int, n_free_free: int) -> str:
    payload = {"part": part.geometry_dict(), "name": part.name, "n_modes": n_modes,
               "n_free_free": n_free_free, "code_version": CODE_VERSION}
    text = json.dumps(payload, sort_keys=True, default=float)
    return hashlib.sha256(text.encode()).hexdigest()


def safe_name(name: str) -> str:
    """``name`` as a file-name stem that stays inside the cache folder: characters other than
    letters, digits, '_', '.', '-' become '_', and it never starts with '.'."""
    stem = "".join(c if c in NAME_CHARS else "_" for c in str(name))[:100]
    return ("_" + stem[1:]) if stem.startswith(".") else (stem or "part")


def cache_paths(part: Part, key: str, cache_dir=None) -> tuple[Path, Path]:
    root = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    stem = f"{safe_name(part.name)}-{key[:16]}"
    return root / f"{stem}.npz", root / f"{stem}.json"


def _with_key(body: ReducedBody, key: str) -> ReducedBody:
    from dataclasses import replace

    return replace(body, content_hash=key)


# --------------------------------------------------------------------------- save / load
def _arrays(body: ReducedBody) -> dict:
    m, k = body.mass_matrix.tocsr(), body.stiffness_matrix.tocsr()
    out = {
        "nodes_m": body.nodes_m, "mode_basis": body.mode_basis,
        "mass_data": m.data, "mass_indices": m.indices, "mass_indptr": m.indptr,
        "stiffness_data": k.data, "stiffness_indices": k.indices, "stiffness_indptr": k.indptr,
        "fixed_interface_frequencies_hz": body.fixed_interface_frequencies_hz,
        "free_free_frequencies_hz": body.free_free_frequencies_hz,
        "center_of_mass_m": body.center_of_mass_m, "inertia_kg_m2": body.inertia_kg_m2,
    }
    for i, itf in enumerate(body.interfaces):
        out[f"interface_{i}_nodes"] = np.asarray(itf.node_indices)
        out[f"interface_{i}_reference_m"] = np.asarray(itf.reference_point_m)
    if body.surface_triangles is not None:
        out["surface_triangles"] = body.surface_triangles
    if body.tets is not None:
        out["tets"] = body.tets
    if body.free_free_mode_shapes is not None:
        out["free_free_mode_shapes"] = body.free_free_mode_shapes
    return out


def save_cached(body: ReducedBody, paths: tuple[Path, Path]) -> None:
    npz_path, json_path = paths
    npz_path.parent.mkdir(parents=True, exist_ok=True)
    arrays = _arrays(body)
    tmp = npz_path.with_name(npz_path.name + f".{os.getpid()}.tmp")
    with open(tmp, "wb") as fh:
        np.savez(fh, **arrays)
    with zipfile.ZipFile(tmp) as zf:
        crcs = {info.filename[:-4]: info.CRC for info in zf.infolist()}
    meta = {
        "key": body.content_hash, "name": body.name, "n_static_modes": body.n_static_modes,
        "mass_kg": body.mass_kg, "volume_m3": body.volume_m3, "n_elements": body.n_elements,
        "interfaces": [itf.name for itf in body.interfaces], "meta": body.meta,
        "npz_bytes": tmp.stat().st_size,
        "arrays": {name: {"shape": list(a.shape), "dtype": str(a.dtype), "crc32": crcs[name]}
                   for name, a in arrays.items()},
    }
    os.replace(tmp, npz_path)
    tmp_json = json_path.with_name(json_path.name + f".{os.getpid()}.tmp")
    tmp_json.write_text(json.dumps(meta, indent=1, default=_json_default))
    os.replace(tmp_json, json_path)  # the json is written last: it commits the entry


def _json_default(obj):
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    raise TypeError(f"not JSON serialisable: {type(obj)}")


def load_cached(paths: tuple[Path, Path], key: str) -> ReducedBody:
    """Load and verify a cache entry; raise ``_Corrupt`` with a short reason otherwise."""
    npz_path, json_path = paths
    try:
        meta = json.loads(json_path.read_bytes().decode("utf-8"))
    except (OSError, ValueError, RecursionError) as exc:  # UnicodeDecodeError is a ValueError
        raise _Corrupt(f"metadata unreadable: {type(exc).__name__}") from None
    _check_meta_shape(meta)
    if meta.get("key") != key:
        raise _Corrupt("key mismatch (stale entry)")
    if not npz_path.exists() or npz_path.stat().st_size != meta.get("npz_bytes"):
        raise _Corrupt("array file missing or truncated")
    arrays = _read_npz(npz_path, meta["arrays"])
    try:
        return _body_from(meta, arrays)
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as exc:
        raise _Corrupt(f"entry inconsistent: {type(exc).__name__}: {exc}") from None


_META_TYPES = {"key": str, "name": str, "n_static_modes": int, "mass_kg": (int, float),
               "volume_m3": (int, float), "n_elements": int, "interfaces": list, "meta": dict,
               "npz_bytes": int, "arrays": dict}


def _check_meta_shape(meta) -> None:
    """Metadata that is valid JSON of the wrong shape is corrupt too (never a traceback)."""
    if not isinstance(meta, dict):
        raise _Corrupt(f"metadata is a JSON {type(meta).__name__}, expected an object")
    for k, t in _META_TYPES.items():
        if not isinstance(meta.get(k), t) or isinstance(meta.get(k), bool):
            raise _Corrupt(f"metadata key {k!r} missing or of the wrong type")
    for name, spec in meta["arrays"].items():
        if (not isinstance(spec, dict) or not isinstance(spec.get("shape"), list)
                or not isinstance(spec.get("dtype"), str) or not isinstance(spec.get("crc32"), int)):
            raise _Corrupt(f"metadata of array {name!r} malformed")
    if not all(isinstance(n, str) for n in meta["interfaces"]):
        raise _Corrupt("metadata interfaces malformed")


def _read_npz(path: Path, expected: dict) -> dict:
    try:
        with np.load(path, allow_pickle=False) as npz:
            if set(npz.files) != set(expected):
                raise _Corrupt("array names differ from metadata")
            with zipfile.ZipFile(path) as zf:
                crcs = {info.filename[:-4]: info.CRC for info in zf.infolist()}
            arrays = {}
            for name, spec in expected.items():
                if crcs.get(name) != spec["crc32"]:
                    raise _Corrupt(f"checksum of {name!r} differs from metadata")
                a = npz[name]  # zipfile verifies the member CRC-32 while reading
                if list(a.shape) != spec["shape"] or str(a.dtype) != spec["dtype"]:
                    raise _Corrupt(f"array {name!r} has shape {a.shape}, expected {spec['shape']}")
                arrays[name] = a
    except _Corrupt:
        raise
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile) as exc:
        raise _Corrupt(f"array file unreadable: {type(exc).__name__}: {exc}") from None
    return arrays


def _body_from(meta: dict, a: dict) -> ReducedBody:
    n = a["nodes_m"].shape[0]
    if a["nodes_m"].shape != (n, 3) or a["mode_basis"].shape[0] != 3 * n:
        raise _Corrupt("mode basis rows do not match 3 x nodes")
    mats = [_csr(a, name, 3 * n) for name in ("mass", "stiffness")]
    interfaces = tuple(
        Interface(name=nm, node_indices=a[f"interface_{i}_nodes"],
                  reference_point_m=a[f"interface_{i}_reference_m"])
        for i, nm in enumerate(meta["interfaces"]))
    return ReducedBody(
        name=meta["name"], nodes_m=a["nodes_m"], mass_matrix=mats[0], stiffness_matrix=mats[1],
        mode_basis=a["mode_basis"], n_static_modes=int(meta["n_static_modes"]),
        fixed_interface_frequencies_hz=a["fixed_interface_frequencies_hz"],
        free_free_frequencies_hz=a["free_free_frequencies_hz"], interfaces=interfaces,
        mass_kg=float(meta["mass_kg"]), center_of_mass_m=a["center_of_mass_m"],
        inertia_kg_m2=a["inertia_kg_m2"], volume_m3=float(meta["volume_m3"]),
        n_elements=int(meta["n_elements"]), surface_triangles=a.get("surface_triangles"),
        tets=a.get("tets"), free_free_mode_shapes=a.get("free_free_mode_shapes"),
        content_hash=meta["key"], meta=meta["meta"])


def _csr(a: dict, name: str, n_dof: int) -> sp.csr_matrix:
    data, indices, indptr = a[f"{name}_data"], a[f"{name}_indices"], a[f"{name}_indptr"]
    if indptr.shape != (n_dof + 1,) or indptr[-1] != data.size or indices.size != data.size:
        raise _Corrupt(f"{name} matrix structure inconsistent")
    if indices.size and (indices.min() < 0 or indices.max() >= n_dof):
        raise _Corrupt(f"{name} matrix indices out of range")
    return sp.csr_matrix((data, indices, indptr), shape=(n_dof, n_dof))
