# Opens the plant a run or the GUI drives: simulated, emulated prototype or the prototype.
tendril_layer(tendril_plant STATIC DEPS tendril_record tendril_emulator)
