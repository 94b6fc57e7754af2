# MCAP tests: the writer's bytes by hand-computed expectations (and, in tests/mcap/, the export of
# a golden session read back by an independent reader, @mcap/core).
if(TARGET surgauto_mcap)
  surgauto_add_test(test_mcap_writer SOURCES unit/test_mcap_writer.cpp LIBS surgauto::mcap PkgConfig::ZSTD)
endif()
