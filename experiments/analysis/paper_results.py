#!/usr/bin/python3
"""The paper's reported results and the authors' scoring rules, in one place.

Everything the analysis scripts compare against lives here, so no script needs a document
outside the repository. What each number means, and where it comes from, is explained in
experiments/METHOD.md (sections "Reported results" and "Scoring").

- PAPER_FIG3A: Fig. 3(a) of Ramamurthy et al., "Policy Learning Using SPSA" (ICANN 2018):
  average episodic total reward over the last 100 iterations, 10 random seeds, per method and
  task. Methods without a value were not run in the paper.
- SCORING_RULES: how the authors turned evaluation returns into those numbers. The paper says
  only "the last 100 iterations with 10 different random seeds"; the clip level, smoothing
  window and failed-run threshold come from the authors' public plotting code (see
  experiments/METHOD.md#scoring). No rule is known for MountainCar (deterministic): it is
  scored unsmoothed and unfiltered.

    import paper_results as P
    P.PAPER_FIG3A["all_spsa"]["acrobot_stochastic"]   # -121.83
    P.rule("acrobot_deterministic")["window"]          # 200
"""
from __future__ import annotations

# The window over which Fig. 3(a) averages (paper, Sect. 4.3 and the caption of Fig. 3).
LAST_ITERATIONS = 100

# Fig. 3(a) of the paper, column by column (task names as in experiments/configs/).
PAPER_FIG3A = {
    "all_spsa":         {"acrobot_deterministic": -105.56, "mountaincar_deterministic": -121.61,
                         "acrobot_stochastic": -121.83, "mountaincar_continuous": 85.34},
    "alternating_spsa": {"acrobot_deterministic": -110.07, "mountaincar_deterministic": -124.70,
                         "acrobot_stochastic": -131.01, "mountaincar_continuous": 80.41},
    "output_spsa":      {"acrobot_deterministic": -109.16, "mountaincar_deterministic": -144.88,
                         "acrobot_stochastic": -141.25, "mountaincar_continuous": 80.24},
    "output_q":         {"acrobot_deterministic": -123.72, "mountaincar_deterministic": -150.69},
    "output_sarsa":     {"acrobot_deterministic": -132.28, "mountaincar_deterministic": -163.94},
    "actor_critic":     {"acrobot_stochastic": -193.95, "mountaincar_continuous": 72.64},
}

# The authors' scoring per task (experiments/METHOD.md#scoring):
#   clip: returns below this value are raised to it before smoothing (None: no clipping);
#   window: trailing rolling mean over this many iterations (1: no smoothing);
#   fail_at_or_below: a run fails if the last value of its clipped, smoothed curve is at or
#   below this (None: no run is ever dropped).
SCORING_RULES = {
    "acrobot_deterministic": dict(clip=-500.0, window=200, fail_at_or_below=-500.0),
    "acrobot_stochastic": dict(clip=-500.0, window=200, fail_at_or_below=-500.0),
    "mountaincar_continuous": dict(clip=None, window=50, fail_at_or_below=0.0),
    "mountaincar_deterministic": dict(clip=None, window=1, fail_at_or_below=None),
}
# Tasks that are not in the paper (e.g. experiments/configs/parallel/): scored as they are.
NO_RULE = dict(clip=None, window=1, fail_at_or_below=None)


def rule(task: str) -> dict:
    """The scoring rule of `task`, or NO_RULE for a task the paper does not have."""
    return SCORING_RULES.get(task, NO_RULE)
