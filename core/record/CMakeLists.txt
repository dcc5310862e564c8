# Recordings (docs/CONVENTIONS.md, Recordings), their exact re-run and the paper figures' data.
tendril_layer(tendril_record STATIC DEPS tendril_loop EXTERNAL Threads::Threads)
