# Recordings (docs/CONVENTIONS.md, Recordings), their exact re-run and the paper figures' data.
# Version 3 recordings are compressed in blocks with zstd (Debian libzstd-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
tendril_layer(tendril_record STATIC DEPS tendril_loop EXTERNAL Threads::Threads PkgConfig::ZSTD)
