"""Deprecated alias module, issue 23: MuJoCo's engine shell is compare/engines/mujoco.py, its
chain compare/engines/mujoco_chain.py."""
from .engines.mujoco import *  # noqa: F401,F403  deprecated alias, issue 23
from .engines.mujoco_chain import *  # noqa: F401,F403  deprecated alias, issue 23
