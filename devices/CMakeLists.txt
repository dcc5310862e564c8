# Host side of the prototype link: protocols, serial clients with their threads, and the
# prototype as a Plant (docs/DEVICES.md).
tendril_layer(tendril_devices STATIC DEPS tendril_estimate EXTERNAL Threads::Threads)
add_subdirectory(input)
add_subdirectory(emulator)
