# Run logs: the MCAP writer and reader, and the channels and schemas of sonarvision's runs.
sv_add_library(log SOURCES mcap_writer.cc mcap_reader.cc
  PUBLIC_DEPS sonarvision::core
  PRIVATE_DEPS ZLIB::ZLIB PkgConfig::ZSTD)
sv_add_test(log mcap)
