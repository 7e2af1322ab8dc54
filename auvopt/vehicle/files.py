"""Vehicle files: TOML in, a validated frozen :class:`~auvopt.Vehicle` out.

A vehicle file has the text keys ``name``, ``kind``, ``description`` and ``source`` and
the tables ``[limits]``, ``[power]``, for a glider ``[glide]``, and the optional
``[dynamics]``. Every number of ``[limits]``, ``[power]`` and ``[glide]`` carries its SI
unit in its key's name (``max_speed_m_s``). Which keys a kind takes, which are optional,
their defaults and their admissible ranges are one table, ``_SCHEMA``; every fault
raises :class:`~auvopt.VehicleFileError` naming the file and the dotted key.

``[dynamics]`` (optional, every key optional; absent means the paper's model)::

    [dynamics]
    max_acceleration = 0.5   # surge speed increase bound [m/s^2]; default inf (no limit)
    max_deceleration = 1.0   # surge speed decrease bound [m/s^2]; default max_acceleration
    k_yaw = 2.0              # yaw power P += k_yaw*|r|^3 [W s^3/rad^3]; default 0

The two accelerations must be > 0 and may be ``inf``; a glider takes neither (its speed
follows its buoyancy), except as ``inf``. ``k_yaw`` must be finite and >= 0 and applies to
every kind.

The bundled vehicles (Typhoon, MARTA, Remus, SeaGlider; ``docs/vehicles.md`` §1) ship inside the
package as ``auvopt.vehicle_files``.
"""

from __future__ import annotations

import dataclasses
import math
import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any

from auvopt.errors import InvalidInput, VehicleFileError
from auvopt.vehicle.params import MODEL_CLASS, Kind, Vehicle

if TYPE_CHECKING:
    from importlib.resources.abc import Traversable

__all__ = ["bundled_text", "bundled_vehicles", "load_bundled", "load_vehicle", "vehicle_tables"]

_ALL = frozenset(Kind)
_HOVER = frozenset({Kind.HOVER})
_TORPEDO = frozenset({Kind.TORPEDO})
_GLIDER = frozenset({Kind.GLIDER})
_VEHICLE_FIELDS = frozenset(f.name for f in dataclasses.fields(Vehicle))


@dataclass(frozen=True)
class _Key:
    """One numeric key of a vehicle file.

    Attributes
    ----------
    section, key : str
        Where it lives: ``[section]`` and ``key = ...``.
    attr : str
        The :class:`Vehicle` or kind-parameter field it fills.
    kinds : frozenset of Kind
        The kinds that take it; for any other kind it is an unknown key.
    default : float or None
        Value when absent; ``None`` makes the key required.
    zero_ok : bool
        Whether 0 is admissible (otherwise the value must be > 0).
    angle : bool
        A pitch angle: must also be < pi/2.
    scale : float
        Factor from the file's unit to SI (3600 for Wh to J).
    inf_ok : bool
        Whether ``inf`` is admissible (it means no limit).
    default_from : str or None
        When the key is absent, take the value of this other field (which comes earlier
        in ``_SCHEMA``) instead of ``default``.
    """

    section: str
    key: str
    attr: str
    kinds: frozenset[Kind]
    default: float | None = None
    zero_ok: bool = False
    angle: bool = False
    scale: float = 1.0
    inf_ok: bool = False
    default_from: str | None = None

    @property
    def dotted(self) -> str:
        """``"section.key"``, as error messages name it."""
        return f"{self.section}.{self.key}"


_SCHEMA: tuple[_Key, ...] = (
    _Key("limits", "max_depth_m", "max_depth", _ALL),
    _Key("limits", "cruise_speed_m_s", "cruise_speed", _ALL),
    _Key("limits", "max_speed_m_s", "max_speed", _ALL),
    _Key("limits", "max_yaw_rate_rad_s", "max_yaw_rate", _ALL),
    _Key("limits", "max_heave_speed_m_s", "max_heave_speed", _HOVER),
    _Key("limits", "min_pitch_rad", "min_pitch", _GLIDER, angle=True),
    _Key("limits", "max_pitch_rad", "max_pitch", _TORPEDO | _GLIDER, angle=True),
    _Key("limits", "max_pitch_rate_rad_s", "max_pitch_rate", _TORPEDO),
    _Key("limits", "min_speed_m_s", "min_speed", _TORPEDO, default=0.0, zero_ok=True),
    _Key("limits", "min_turn_radius_m", "min_turn_radius", _TORPEDO, default=0.0, zero_ok=True),
    _Key("power", "k_heave_W_s3_m3", "k_heave", _HOVER),
    _Key("power", "k_surge_W_s3_m3", "k_surge", _HOVER | _TORPEDO),
    _Key("power", "hotel_W", "hotel_power", _ALL, default=0.0, zero_ok=True),
    _Key("power", "battery_Wh", "battery_capacity", _ALL, default=math.inf, scale=3600.0),
    _Key("glide", "max_buoyancy_N", "max_buoyancy", _GLIDER),
    _Key("glide", "polar_a", "polar_a", _GLIDER),
    _Key("glide", "polar_b", "polar_b", _GLIDER),
    _Key("glide", "polar_c", "polar_c", _GLIDER),
    _Key("glide", "water_density_kg_m3", "water_density", _GLIDER),
    _Key("glide", "hull_length_m", "hull_length", _GLIDER),
    _Key("dynamics", "max_acceleration", "max_acceleration", _ALL, default=math.inf,
         inf_ok=True),
    _Key("dynamics", "max_deceleration", "max_deceleration", _ALL, default=math.inf,
         inf_ok=True, default_from="max_acceleration"),
    _Key("dynamics", "k_yaw", "k_yaw", _ALL, default=0.0, zero_ok=True),
)
"""Every numeric key, the kinds that take it, its default and its admissible range."""

_TEXT_KEYS: dict[str, str | None] = {"name": None, "kind": None, "description": "", "source": ""}
"""Top-level text keys and their defaults (``None``: required)."""

_ORDERED: tuple[tuple[str, str], ...] = (
    ("cruise_speed", "max_speed"),
    ("min_speed", "max_speed"),
    ("min_pitch", "max_pitch"),
)
"""Field pairs ``(low, high)`` that must satisfy ``low <= high`` when both apply."""


def _schema(kind: Kind) -> tuple[_Key, ...]:
    """The numeric keys that ``kind`` takes."""
    return tuple(k for k in _SCHEMA if kind in k.kinds)


def _type_name(value: object) -> str:
    """A TOML-flavoured name of a parsed value's type, for error messages."""
    names = {bool: "boolean", int: "integer", float: "float", str: "string", dict: "table",
             list: "array"}
    return names.get(type(value), type(value).__name__)


def _read(source: Traversable, file: str) -> dict[str, Any]:
    """Read and parse one TOML file.

    Raises
    ------
    VehicleFileError
        If the file is missing, unreadable, not UTF-8 or not valid TOML.
    """
    try:
        text = source.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise VehicleFileError(file, None, "no such file") from None
    except OSError as exc:
        raise VehicleFileError(file, None, f"cannot read the file ({exc})") from exc
    except UnicodeDecodeError as exc:
        raise VehicleFileError(file, None, f"not UTF-8 text ({exc})") from exc
    try:
        data: dict[str, Any] = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise VehicleFileError(file, None, f"not valid TOML ({exc})") from exc
    return data


def _text(data: Mapping[str, Any], key: str, file: str) -> str:
    """A top-level text value: present if required, a string, non-empty if required."""
    default = _TEXT_KEYS[key]
    value = data.get(key, default)
    if value is None:
        raise VehicleFileError(file, key, "required key is missing")
    if not isinstance(value, str):
        raise VehicleFileError(file, key, f"must be a string, got {_type_name(value)} {value!r}")
    if default is None and not value.strip():
        raise VehicleFileError(file, key, "must not be empty")
    return value


def _kind(data: Mapping[str, Any], file: str) -> Kind:
    """The ``kind`` key as a :class:`Kind`; an unknown kind lists the known ones."""
    value = _text(data, "kind", file)
    known = sorted(k.value for k in Kind)
    if value not in known:
        raise VehicleFileError(file, "kind", f"unknown kind {value!r}; known kinds: {known}")
    return Kind(value)


def _unknown(file: str, key: str, kind: Kind, where: str, known: list[str]) -> VehicleFileError:
    """The error for a key the kind does not take, listing those it does."""
    return VehicleFileError(
        file, key, f"unknown key for a {kind.value} vehicle; known keys {where}: {known}"
    )


def _tables(data: Mapping[str, Any], kind: Kind, file: str) -> dict[str, Mapping[str, Any]]:
    """The kind's tables, each checked for type and unknown keys (absent ones empty)."""
    keys = _schema(kind)
    sections = dict.fromkeys(k.section for k in keys)
    known = {s: sorted(k.key for k in keys if k.section == s) for s in sections}
    for name in data:
        if name not in _TEXT_KEYS and name not in known:
            raise _unknown(file, name, kind, "at the top level", sorted([*_TEXT_KEYS, *known]))
    tables: dict[str, Mapping[str, Any]] = {}
    for section, names in known.items():
        table = data.get(section, {})
        if not isinstance(table, dict):
            raise VehicleFileError(
                file, section, f"must be a table [{section}], got {_type_name(table)}"
            )
        for key in table:
            if key not in names:
                raise _unknown(file, f"{section}.{key}", kind, f"in [{section}]", names)
        tables[section] = table
    return tables


def _number(spec: _Key, table: Mapping[str, Any], file: str) -> float:
    """One numeric value, range-checked and scaled to SI."""
    if spec.key not in table:
        if spec.default is None:
            raise VehicleFileError(file, spec.dotted, "required key is missing")
        return spec.default
    value = table[spec.key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise VehicleFileError(
            file, spec.dotted, f"must be a number, got {_type_name(value)} {value!r}"
        )
    x = float(value)
    if spec.inf_ok:  # a bound that inf switches off
        if not x > 0:
            raise VehicleFileError(file, spec.dotted, f"must be > 0 (inf: no limit), got {x}")
        return x * spec.scale
    if not math.isfinite(x):
        hint = " (leave the key out for an unlimited battery)" if spec.default == math.inf else ""
        raise VehicleFileError(file, spec.dotted, f"must be finite, got {x}{hint}")
    if x < 0 or (x == 0 and not spec.zero_ok):
        bound = ">= 0" if spec.zero_ok else "> 0"
        raise VehicleFileError(file, spec.dotted, f"must be {bound}, got {x}")
    if spec.angle and x >= math.pi / 2:
        raise VehicleFileError(file, spec.dotted, f"must be < pi/2 ({math.pi / 2:.6g}), got {x}")
    return x * spec.scale


def _check_order(values: Mapping[str, float], keys: Mapping[str, _Key], file: str) -> None:
    """Reject ``low > high`` for every :data:`_ORDERED` pair the kind has."""
    for low, high in _ORDERED:
        if low in values and high in values and values[low] > values[high]:
            raise VehicleFileError(
                file, keys[low].dotted,
                f"{values[low]} exceeds {keys[high].dotted} = {values[high]}",
            )


def _check_surge_dynamics(kind: Kind, values: Mapping[str, float],
                          keys: Mapping[str, _Key], file: str) -> None:
    """A kind without surge acceleration (a glider: its speed follows its buoyancy)
    takes no finite acceleration bound."""
    if MODEL_CLASS[kind].surge_acceleration:
        return
    for attr in ("max_acceleration", "max_deceleration"):
        if math.isfinite(values[attr]):
            raise VehicleFileError(
                file, keys[attr].dotted,
                f"{values[attr]} m/s^2 is not supported for a {kind.value}, whose speed "
                f"follows its buoyancy; leave the key out (no limit)",
            )


def _build(data: Mapping[str, Any], file: str) -> Vehicle:
    """Validate parsed TOML against ``_SCHEMA`` and build the :class:`Vehicle`."""
    kind = _kind(data, file)
    tables = _tables(data, kind, file)
    name, description, source = (_text(data, k, file) for k in ("name", "description", "source"))
    keys = {spec.attr: spec for spec in _schema(kind)}
    values: dict[str, float] = {}
    for attr, spec in keys.items():
        table = tables[spec.section]
        if spec.default_from is not None and spec.key not in table:
            values[attr] = values[spec.default_from]
        else:
            values[attr] = _number(spec, table, file)
    _check_order(values, keys, file)
    _check_surge_dynamics(kind, values, keys, file)
    model = MODEL_CLASS[kind](**{a: v for a, v in values.items() if a not in _VEHICLE_FIELDS})
    shared = {a: v for a, v in values.items() if a in _VEHICLE_FIELDS}
    return Vehicle(name=name, kind=kind, model=model, description=description, source=source,
                   file=file, **shared)


def vehicle_tables(vehicle: Vehicle) -> dict[str, Any]:
    """A vehicle as the keys and tables of its vehicle file.

    Parameters
    ----------
    vehicle : Vehicle

    Returns
    -------
    dict
        The text keys ``name``, ``kind``, ``description``, ``source`` and one dict per
        table (``limits``, ``power``, ``glide`` for a glider, ``dynamics``) holding every
        key of the vehicle's kind in the file's units (the unit is in the key's name,
        ``battery_Wh`` in Wh); written as TOML, the same vehicle loads back.
    """
    out: dict[str, Any] = {"name": vehicle.name, "kind": vehicle.kind.value,
                           "description": vehicle.description, "source": vehicle.source}
    for spec in _schema(vehicle.kind):
        owner = vehicle if spec.attr in _VEHICLE_FIELDS else vehicle.model
        value = float(getattr(owner, spec.attr)) / spec.scale
        out.setdefault(spec.section, {})[spec.key] = value
    return out


def _load_file(source: Traversable, file: str) -> Vehicle:
    """Read, validate and build the vehicle in one file."""
    return _build(_read(source, file), file)


def _bundled_dir() -> Traversable:
    """The folder of bundled vehicle files.

    The data package ``auvopt.vehicle_files`` in an installed wheel. In a source
    checkout, or an editable install (whose import hook does not resolve that
    ``__init__``-less data package), the repository's ``vehicles/`` folder next to the
    package.
    """
    try:
        return resources.files("auvopt.vehicle_files")
    except ModuleNotFoundError:
        return Path(__file__).resolve().parents[2] / "vehicles"


def _bundled_files() -> dict[str, Traversable]:
    """Bundled vehicle files by lower-case name (the file stem)."""
    folder = _bundled_dir()
    if not folder.is_dir():
        return {}
    files = (f for f in folder.iterdir() if f.is_file() and f.name.lower().endswith(".toml"))
    return {f.name[: -len(".toml")].lower(): f for f in files}


def bundled_vehicles() -> list[str]:
    """Names of the vehicles that ship with auvopt.

    Returns
    -------
    list of str
        Lower-case names, sorted, each accepted by :func:`load_vehicle`
        (``["marta", "remus", "seaglider", "typhoon"]``).
    """
    return sorted(_bundled_files())


def bundled_text(name: str) -> str:
    """The text of a bundled vehicle file, to start a vehicle file of one's own from.

    Parameters
    ----------
    name : str
        A bundled name, case-insensitive (see :func:`bundled_vehicles`).

    Returns
    -------
    str
        The TOML file as shipped, comments included.

    Raises
    ------
    InvalidInput
        If ``name`` is not a bundled vehicle (the message lists the bundled names).
    """
    files = _bundled_files()
    if name.lower() not in files:
        raise InvalidInput(f"unknown bundled vehicle {name!r}; bundled vehicles: "
                           f"{sorted(files)}")
    return files[name.lower()].read_text(encoding="utf-8")


def load_bundled() -> list[Vehicle]:
    """Load every bundled vehicle.

    Returns
    -------
    list of Vehicle
        In the order of :func:`bundled_vehicles`.
    """
    files = _bundled_files()
    return [_load_file(files[name], str(files[name])) for name in sorted(files)]


def _is_path_text(text: str) -> bool:
    """Whether a string is meant as a path: it ends in ``.toml`` or holds a separator."""
    separators = [s for s in (os.sep, os.altsep) if s]
    return text.lower().endswith(".toml") or any(s in text for s in separators)


def _load_named(name: str) -> Vehicle:
    """A bundled vehicle by case-insensitive name, else an existing file of that name."""
    files = _bundled_files()
    if name.lower() in files:
        source = files[name.lower()]
        return _load_file(source, str(source))
    if Path(name).is_file():
        return _load_file(Path(name), name)
    if not files:
        raise InvalidInput(
            f"unknown vehicle {name!r}: no bundled vehicle files found in {_bundled_dir()} "
            "(a broken installation?); give the path of a .toml vehicle file"
        )
    raise InvalidInput(
        f"unknown vehicle {name!r}; bundled vehicles: {sorted(files)} "
        "(or give the path of a .toml vehicle file)"
    )


def load_vehicle(name_or_path: str | os.PathLike[str]) -> Vehicle:
    """Load a bundled vehicle by name or a vehicle file by path.

    Parameters
    ----------
    name_or_path : str or os.PathLike
        A bundled name, case-insensitive (``"remus"``; see :func:`bundled_vehicles`),
        or the path of a TOML vehicle file. A string that ends in ``.toml`` or holds a
        path separator is always taken as a path.

    Returns
    -------
    Vehicle
        Frozen, every quantity in SI units; ``file`` records where it was read from.

    Raises
    ------
    InvalidInput
        If the argument is neither a bundled name nor an existing file (the message
        lists the bundled names), or is neither a string nor a path.
    VehicleFileError
        If the file is missing, unreadable or malformed; the message names the file and
        the dotted key (``limits.max_speed_m_s``).

    Examples
    --------
    A bundled vehicle by name, in SI units:

    >>> import auvopt
    >>> remus = auvopt.load_vehicle("remus")
    >>> remus.name, remus.kind.value, remus.max_depth, remus.max_speed
    ('Remus', 'torpedo', 100.0, 2.3)

    Your own file, here the bundled one with a shallower envelope:

    >>> import tempfile
    >>> from pathlib import Path
    >>> from auvopt.vehicle.files import bundled_text
    >>> path = Path(tempfile.mkdtemp()) / "shallow.toml"
    >>> text = bundled_text("remus").replace("max_depth_m = 100.0", "max_depth_m = 50.0")
    >>> _ = path.write_text(text)
    >>> auvopt.load_vehicle(path).max_depth
    50.0
    """
    if isinstance(name_or_path, str) and not _is_path_text(name_or_path):
        return _load_named(name_or_path)
    if not isinstance(name_or_path, (str, os.PathLike)):
        raise InvalidInput(
            f"a vehicle is a bundled name or a path, got {type(name_or_path).__name__}"
        )
    path = Path(name_or_path)
    return _load_file(path, str(path))
