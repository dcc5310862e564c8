# Scenario files (docs/CONVENTIONS.md, Scenario and robot files).
tendril_layer(tendril_world STATIC DEPS tendril_planner)
