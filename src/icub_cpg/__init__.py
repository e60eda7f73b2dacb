"""icub-cpg: central pattern generators for the iCub humanoid (RobotCub D3.8)."""

__version__ = "0.1.0"
