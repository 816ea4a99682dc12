find_package(GTest REQUIRED)
include(GoogleTest)

# Real volumes live beside the clone in ../shared/data; tests that need them skip when it is absent.
get_filename_component(FATHOM_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

# One test binary per architectural area, so a broken area does not stop the others from building.
foreach(area core io ops pipeline render analysis document server cli)
  file(GLOB_RECURSE area_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(area_sources)
    add_executable(fathom_tests_${area} ${area_sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/TestData.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/support/SyntheticMicroscopy.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/support/ImageCompare.cpp)
    target_include_directories(fathom_tests_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
    target_link_libraries(fathom_tests_${area} PRIVATE fathom GTest::gtest_main nlohmann_json::nlohmann_json
      PkgConfig::HTTPLIB ZLIB::ZLIB)
    target_compile_definitions(fathom_tests_${area} PRIVATE
      FATHOM_SHARED_DATA="${FATHOM_SHARED_DATA}"
      FATHOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      FATHOM_BINARY="$<TARGET_FILE:fathom_app>")
    add_dependencies(fathom_tests_${area} fathom_app)
    # NO_PRETTY_VALUES: parameterized tests name themselves; the raw bytes of their parameters
    # would otherwise be appended to every CTest name.
    gtest_discover_tests(fathom_tests_${area} NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()

# The references generated from the code's own descriptions (docs tables, JSON Schema) must be
# current, and the library's folders must include only the layers below them.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME generated_references_are_current
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/update-generated.py --check $<TARGET_FILE:fathom_app>)
add_test(NAME layers_include_only_lower_layers
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-layers.py)

# The explorer page in a real browser: Node.js drives Debian's Chromium through playwright-core
# (scripts/install-deps.sh installs both); without them the test reports itself skipped.
find_program(FATHOM_NODE node)
if(FATHOM_NODE)
  add_test(NAME browser_explorer
           COMMAND ${FATHOM_NODE} ${PROJECT_SOURCE_DIR}/tests/browser/explorer.test.mjs $<TARGET_FILE:fathom_app>
                   ${PROJECT_SOURCE_DIR}/data/ct-head.nii.gz)
  set_tests_properties(browser_explorer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
else()
  message(STATUS "node not found: the browser tests are not registered")
endif()
