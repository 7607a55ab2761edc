# Differential tests against Mesa (llvmpipe) legacy fixed-function OpenGL.
include(${CMAKE_CURRENT_SOURCE_DIR}/glint_mesa.cmake)

add_executable(glint_mesa_tests
  differential_test.cpp
  feedback_test.cpp
  conversion_test.cpp
  fill_rule_test.cpp
  fog_test.cpp
  normalize_test.cpp
  polygon_mode_test.cpp
  color_material_test.cpp
  mesa_test_util.cpp)
target_link_libraries(glint_mesa_tests PRIVATE glint_mesa glint_lib OpenGL::OpenGL OpenGL::EGL GTest::gtest_main)
target_compile_definitions(glint_mesa_tests PRIVATE GLINT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(glint_mesa_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT TEST_TMPDIR=${GLINT_TEST_TMPDIR} LABELS mesa)
