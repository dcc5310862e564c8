# The planner in a worker thread and what crosses to the UI (docs/ARCHITECTURE.md, Threads). No
# GL, so its tests run under ThreadSanitizer without a display.
tendril_layer(tendril_worker STATIC DEPS tendril_plant EXTERNAL Threads::Threads)
