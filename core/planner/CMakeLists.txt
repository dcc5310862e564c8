# PlanStep: the paper's planner, its baselines and the whole-body options
# (docs/CONVENTIONS.md, Planner). A pure function of model, parameters, state and world.
tendril_layer(tendril_planner STATIC DEPS tendril_model tendril_geometry)
