"""riser."""
