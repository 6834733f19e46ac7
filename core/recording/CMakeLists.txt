find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

parallax_add_module(NAME recording SOURCES
  base64.cpp
  internal/mcap_bytes.cpp
  mcap_reader.cpp
  mcap_writer.cpp
)
target_link_libraries(parallax_recording PUBLIC parallax::common PRIVATE PkgConfig::ZSTD)
