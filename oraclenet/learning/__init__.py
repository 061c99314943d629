"""Learning: the step network (`network`), its training on an oracle dataset (`training`), the
self-describing checkpoint (`checkpoint`) and the versioned model store with its ACTIVE pointer (`store`)."""

from oraclenet.learning import checkpoint
from oraclenet.learning.checkpoint import Checkpoint
from oraclenet.learning.network import Normalisation, NumpyPolicy, PolicyStep, StepNetwork, input_size
from oraclenet.learning.store import ModelStore
from oraclenet.learning.training import TrainingOutcome, train

__all__ = [
    "Checkpoint",
    "ModelStore",
    "Normalisation",
    "NumpyPolicy",
    "PolicyStep",
    "StepNetwork",
    "TrainingOutcome",
    "checkpoint",
    "input_size",
    "train",
]
