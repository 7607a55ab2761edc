# The gl backend: the generated GLSL against glint::shade (transform feedback), the gl backend
# against the rasterizer and against Mesa's legacy fixed function, the shader export round trip,
# the CLI, and unlit objects (radiosity's display by gl against raster). Needs EGL and an OpenGL
# 3.3 driver (Mesa llvmpipe: libegl-mesa0 libgl1-mesa-dri).
include(${CMAKE_CURRENT_SOURCE_DIR}/../mesa/glint_mesa.cmake)

add_executable(glint_gl_tests
  lighting_glsl_test.cpp
  glsl_program_test.cpp
  gl_backend_test.cpp
  shader_export_test.cpp
  gl_cli_test.cpp
  doc_sample_test.cpp
  unlit_test.cpp
  texture_test.cpp
  alpha_test.cpp
  emission_texture_test.cpp
  material_maps_test.cpp
  gltf_samples_test.cpp
  web_export_test.cpp
  explain_gl_test.cpp
  toon_test.cpp
  outline_gl_test.cpp
  shadow_gl_test.cpp
  light_range_gl_test.cpp
  clustered_gl_test.cpp
  exported_program.cpp
  gl_test_util.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/../mesa/mesa_test_util.cpp)
target_link_libraries(glint_gl_tests PRIVATE glint_render glint_gl glint_mesa glint_lib nlohmann_json::nlohmann_json OpenEXR::OpenEXR GTest::gtest_main)
target_include_directories(glint_gl_tests PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(glint_gl_tests PRIVATE
  GLINT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GLINT_BINARY="$<TARGET_FILE:glint>")
add_dependencies(glint_gl_tests glint)

# docs/glsl.md's sample program, extracted so that it is compiled (and tested) as documented.
set(GLINT_DOC_SAMPLE ${CMAKE_CURRENT_BINARY_DIR}/generated/glsl_doc_sample.inc)
add_custom_command(
  OUTPUT ${GLINT_DOC_SAMPLE}
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_SOURCE_DIR}/docs/glsl.md "-DHEADING=## A minimal program"
          -DOUT=${GLINT_DOC_SAMPLE} -P ${CMAKE_SOURCE_DIR}/cmake/extract_doc_block.cmake
  DEPENDS ${CMAKE_SOURCE_DIR}/docs/glsl.md ${CMAKE_SOURCE_DIR}/cmake/extract_doc_block.cmake)
target_sources(glint_gl_tests PRIVATE ${GLINT_DOC_SAMPLE})
target_include_directories(glint_gl_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
gtest_discover_tests(glint_gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT TEST_TMPDIR=${GLINT_TEST_TMPDIR} LABELS gl)
