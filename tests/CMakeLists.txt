find_package(GTest REQUIRED)
include(GoogleTest)

# Scratch files go under the build directory (GoogleTest's TempDir() follows TEST_TMPDIR), so two
# builds' test runs at the same time never share a directory.
set(GLINT_TEST_TMPDIR ${CMAKE_BINARY_DIR}/test-tmp)
file(MAKE_DIRECTORY ${GLINT_TEST_TMPDIR})

# Unit and CLI tests: every tests/<area>/*_test.cpp except the Mesa differential suite.
file(GLOB_RECURSE GLINT_UNIT_TESTS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/scene/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/shading/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/raster/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/accel/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/trace/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/radiosity/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/view/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/app/*_test.cpp)
# progress.cpp: the CLI's progress bar, unit-tested without a terminal (tests/app/progress_test.cpp).
add_executable(glint_tests ${GLINT_UNIT_TESTS} ${CMAKE_SOURCE_DIR}/src/app/progress.cpp)
target_link_libraries(glint_tests PRIVATE glint_lib glint_trace glint_radiosity glint_render glint_view_state OpenEXR::OpenEXR GTest::gtest_main)  # OpenEXR: reading back .exr
target_include_directories(glint_tests PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(glint_tests PRIVATE
  GLINT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GLINT_BINARY="$<TARGET_FILE:glint>")
add_dependencies(glint_tests glint)
gtest_discover_tests(glint_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT TEST_TMPDIR=${GLINT_TEST_TMPDIR})

option(GLINT_MESA_TESTS "Build the differential tests against Mesa (needs EGL and llvmpipe)" ON)
if(GLINT_GL)
  if(GLINT_MESA_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mesa/CMakeLists.txt)
    add_subdirectory(mesa)
  endif()
  add_subdirectory(gl)  # the gl backend (EGL, OpenGL 3.3): tests/gl
  add_subdirectory(view)  # glint view in a real window under Xvfb: tests/view
endif()
