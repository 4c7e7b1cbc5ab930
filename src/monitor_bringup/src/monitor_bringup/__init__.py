"""The main job of the MONITOR stack and the glue between its offline tools."""
