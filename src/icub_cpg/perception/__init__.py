"""Perception: camera images -> marker poses; contacts -> events."""
