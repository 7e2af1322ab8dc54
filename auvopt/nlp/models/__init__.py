"""Each vehicle kind's NLP model, one module per kind (see :mod:`.base` for what a model
provides and the chord motion every kind shares; ``docs/models.md`` §3).

A new kind is one more :class:`~auvopt.nlp.models.base.KindModel` subclass in its own
module, registered in :data:`MODELS` with one line (``docs/architecture.md``); a model
that depends on the vehicle's limits says so in its ``for_vehicle``.
"""

from auvopt.nlp.models.base import KindModel
from auvopt.nlp.models.glider import GliderModel
from auvopt.nlp.models.hover import HoverModel
from auvopt.nlp.models.torpedo import TorpedoModel
from auvopt.vehicle import Kind, Vehicle

__all__ = ["MODELS", "GliderModel", "HoverModel", "KindModel", "TorpedoModel", "model_for"]

MODELS: dict[Kind, KindModel] = {
    Kind.HOVER: HoverModel(),
    Kind.TORPEDO: TorpedoModel(),
    Kind.GLIDER: GliderModel(),
}
"""The model of each kind, as registered (for a torpedo: without the turn-radius
constraints, which ``KindModel.for_vehicle`` adds)."""


def model_for(vehicle: Vehicle) -> KindModel:
    """The model of a vehicle: its kind's, with the constraints of the limits it has (a
    torpedo's turn radius)."""
    return MODELS[vehicle.kind].for_vehicle(vehicle)
