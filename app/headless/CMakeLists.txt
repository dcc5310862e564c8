# Frames without a display: OSMesa screenshots, montages, runs with frames, plots.
tendril_layer(tendril_headless STATIC DEPS tendril_scene)
