# A recording on a timeline: the playhead logic (no GL) and the replay window.
tendril_layer(tendril_replay STATIC DEPS tendril_gui)
