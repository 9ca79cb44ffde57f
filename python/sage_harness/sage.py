"""SAGE from Python: ``SagePlanner(checkpoint, samples=20, stride=10, guidance_lambda=0.05)``.

Imported on demand (``from sage_harness.sage import SagePlanner``) because it loads LibTorch.
``planner.plan(observation, seed)`` gives the samples, their energies and the chosen plan as
numpy arrays; ``planner(observation, seed)`` the plan alone, so the planner drives
``sage_harness.run_episode`` or ``sage_harness.Env`` directly.
"""

from ._sage_core import SagePlanner  # noqa: F401  (re-exported)

__all__ = ["SagePlanner"]
