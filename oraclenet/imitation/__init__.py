"""Oracle-labelled data aggregation (DAgger): the oracle labels the states the learner actually reaches
and gets wrong, and the model is fine-tuned on them, round after round. `collect` rolls the learner out
and marks its mistakes; `rounds` labels, aggregates and fine-tunes."""

from oraclenet.imitation.collect import (
    Collection,
    Visit,
    collect_visits,
    learner_rollout,
    learner_step,
    nontrivial_queries,
)
from oraclenet.imitation.rounds import aggregate, collect_shard, evaluate, finetune, improves

__all__ = [
    "Collection", "Visit", "aggregate", "collect_shard", "collect_visits", "evaluate", "finetune", "improves",
    "learner_rollout", "learner_step", "nontrivial_queries",
]
