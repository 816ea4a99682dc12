# Each fuzz/<name>.cpp defines LLVMFuzzerTestOneInput for one header parser.
# With FATHOM_FUZZ (clang) they become libFuzzer binaries; always, they are also linked into
# fathom_fuzz_replay, which the tests run over the seed corpus in fuzz/corpus/<name>/.
file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source ${fuzz_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name}_replay ${source} ${CMAKE_CURRENT_SOURCE_DIR}/ReplayMain.cpp)
  # DICOM is fuzzed inside GDCM's own process code (io/gdcm), where an abort is a finding.
  set(libraries fathom)
  if(name STREQUAL "fuzz_dicom")
    set(libraries fathom_gdcm)
  endif()
  target_link_libraries(${name}_replay PRIVATE ${libraries})
  if(FATHOM_BUILD_TESTS)
    add_test(NAME ${name}_corpus
             COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  endif()
  if(FATHOM_FUZZ)
    add_executable(${name} ${source})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name} PRIVATE ${libraries})
  endif()
endforeach()
