# Operator input devices the app reads for teleoperation (docs/TELEOP.md): the SpaceMouse through
# libspnav (Debian libspnav-dev; its static library uses Xlib for the X11 protocol it also offers).
find_package(X11 REQUIRED)
tendril_layer(tendril_input STATIC DEPS tendril_base EXTERNAL spnav X11::X11 Threads::Threads)
