# Device side: an Aurora and three EPOS4 on pseudo-terminals, written apart from the host side
# so that each checks the other (docs/DEVICES.md, Decisions).
tendril_layer(tendril_emulator STATIC DEPS tendril_devices)
