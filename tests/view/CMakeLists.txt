# glint view in a real window: an Xvfb server per test, input through XTEST, screenshots and the
# window's pixels against the gl backend. Needs xvfb, libx11-dev and libxtst-dev.
find_package(X11 REQUIRED)
if(NOT X11_XTest_FOUND)
  message(FATAL_ERROR "the viewer tests need the XTEST extension library (Debian: libxtst-dev)")
endif()
add_executable(glint_view_tests
  viewer_window.cpp
  x11_session.cpp
  ../gl/gl_test_util.cpp
  ../mesa/mesa_test_util.cpp)
target_link_libraries(glint_view_tests PRIVATE glint_render glint_gl glint_view_state glint_lib X11::X11 X11::Xtst GTest::gtest_main)
target_include_directories(glint_view_tests PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(glint_view_tests PRIVATE
  GLINT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GLINT_BINARY="$<TARGET_FILE:glint>")
add_dependencies(glint_view_tests glint)
# Each test starts its own Xvfb (-displayfd picks a free display), so they may run in parallel.
gtest_discover_tests(glint_view_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT TEST_TMPDIR=${GLINT_TEST_TMPDIR} LABELS view TIMEOUT 300)
