"""One module per mechanism: its case schema (frozen dataclasses) and one ``SYSTEM``
(:class:`flexland.systems.spec.SystemSpec`); :mod:`flexland.systems.registry` lists them."""
