from typing import Any, Callable, Tuple, Union

from ._drbench import Odometry as Odometry, World as World, load_scene as load_scene
from .env import DriftEnv as DriftEnv
from .vector import DriftVectorEnv as DriftVectorEnv

__version__: str

def run_episode(scene: str, agent: Union[str, Callable[[dict[str, float]], Tuple[float, float]]], seed: int = 0, exact_phase: bool = False) -> dict[str, Any]: ...
