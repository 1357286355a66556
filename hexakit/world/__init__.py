"""The 2.5D world: the only package that imports pymunk.

- :mod:`~hexakit.world.obstacles` -- boxes, circles, convex polygons over a z-range.
- :mod:`~hexakit.world.terrain` -- the ground's height: flat, heightmap, ramp, rough.
- :mod:`~hexakit.world.world` -- the pymunk space, the robot body, contacts, queries.
- :mod:`~hexakit.world.sensors` -- ray-cast proximity sensors, the paper's layout.
- :mod:`~hexakit.world.scenario` -- the scenario TOML format and the built-in scenes.

pymunk is unit-less; hexakit uses SI units in it throughout (metres, kg, seconds).
"""

from hexakit.errors import ScenarioError
from hexakit.world.obstacles import Box, Circle, Obstacle, Polygon
from hexakit.world.scenario import (
    BUILTIN_SCENARIOS,
    Scenario,
    load_scenario,
    parse_scenario,
)
from hexakit.world.sensors import (
    ProximityReading,
    ProximitySensors,
    SensorMount,
    front_extras,
    paper_layout,
    side_extras,
)
from hexakit.world.terrain import FlatGround, Heightmap, Ramp, Rough, Terrain
from hexakit.world.world import (
    ARENA_WALL,
    GROUND,
    NOTHING,
    STANDABLE_MAX_M,
    Arena,
    Contact,
    World,
    robot_radius,
)

__all__ = [
    "ARENA_WALL",
    "BUILTIN_SCENARIOS",
    "GROUND",
    "NOTHING",
    "STANDABLE_MAX_M",
    "Arena",
    "Box",
    "Circle",
    "Contact",
    "FlatGround",
    "Heightmap",
    "Obstacle",
    "Polygon",
    "ProximityReading",
    "ProximitySensors",
    "Ramp",
    "Rough",
    "Scenario",
    "ScenarioError",
    "SensorMount",
    "Terrain",
    "World",
    "front_extras",
    "load_scenario",
    "paper_layout",
    "parse_scenario",
    "robot_radius",
    "side_extras",
]
