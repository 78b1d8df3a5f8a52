"""What made a result: package and library versions and a hash of the package's source, written
into every file and into the sweep cache keys (so a code change is never mistaken for the old code)."""
from __future__ import annotations

import hashlib
import platform
from functools import lru_cache
from importlib import metadata, util
from pathlib import Path

_PACKAGES = ("boomdeploy", "boomdeploy.reduced", "boomdeploy.models", "boomdeploy.compare")


@lru_cache(maxsize=1)
def source_hash() -> str:
    """sha256 (first 12 hex) of every .py file of the four packages and their subpackages (wherever
    they are installed)."""
    h = hashlib.sha256()
    for name in _PACKAGES:
        folder = Path(util.find_spec(name).submodule_search_locations[0])
        for f in sorted(folder.rglob("*.py")):
            h.update(f"{name}/{f.relative_to(folder).as_posix()}".encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:12]


@lru_cache(maxsize=1)
def stamp() -> dict:
    def version(dist: str) -> str | None:
        try:
            return metadata.version(dist)
        except metadata.PackageNotFoundError:
            return None

    return {"boomdeploy": version("boomdeploy"), "source": source_hash(), "python": platform.python_version(),
            **{name: version(name) for name in ("numpy", "scipy", "numba", "exudyn", "sympy", "mujoco", "pandas")}}
