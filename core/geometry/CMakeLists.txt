# Exact distances from the arm's body (points and constant-curvature arc tubes) to obstacle
# shapes, with BVH broad phases (docs/ARCHITECTURE.md, Distances).
tendril_layer(tendril_geometry STATIC DEPS tendril_model)
