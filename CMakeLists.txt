cmake_minimum_required(VERSION 3.20)
project(glint VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GLINT_BUILD_TESTS "Build the test suite" ON)
option(GLINT_BUILD_BENCH "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra)
# GCC 12 reports false -Wrestrict positives inside libstdc++ string concatenation (GCC PR 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
# Float results must not depend on the compiler contracting a*b+c differently per call site.
add_compile_options(-ffp-contract=off)
# Let the compiler if-convert (and so vectorize) float selects and inline sqrt and lrint; results
# stay IEEE-exact (these only drop floating-point traps and errno).
add_compile_options(-fno-trapping-math -fno-math-errno)

option(GLINT_FUZZ "Build the libFuzzer targets in fuzz/ (clang; instruments everything)" OFF)
if(GLINT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GLINT_FUZZ needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(embree 3.13 REQUIRED)

# The default scene is embedded in the binary from scenes/default.json (one source of truth).
set(GLINT_DEFAULT_SCENE ${CMAKE_SOURCE_DIR}/scenes/default.json)
set(GLINT_EMBED_CPP ${CMAKE_BINARY_DIR}/generated/default_scene.cpp)
add_custom_command(
  OUTPUT ${GLINT_EMBED_CPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${GLINT_DEFAULT_SCENE} -DOUT=${GLINT_EMBED_CPP}
          -P ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${GLINT_DEFAULT_SCENE} ${CMAKE_SOURCE_DIR}/cmake/embed.cmake)

add_library(glint_lib STATIC
  src/core/compare.cpp
  src/core/error.cpp
  src/core/film.cpp
  src/core/image.cpp
  src/core/parallel.cpp
  src/scene/bounds.cpp
  src/scene/camera.cpp
  src/scene/draw_order.cpp
  src/scene/shapes.cpp
  src/scene/teapot.cpp
  src/shading/frame.cpp
  src/shading/lighting_model.cpp
  src/shading/world_lights.cpp
  src/shading/lighting_batch.cpp
  src/shading/texture.cpp
  src/shading/ggx.cpp
  src/raster/rasterizer.cpp
  src/raster/clip.cpp
  src/raster/outline.cpp
  src/raster/shadow_maps.cpp
  src/io/input_file.cpp
  src/io/json_models.cpp
  src/io/json_reader.cpp
  src/io/json_scene.cpp
  src/io/json_shapes.cpp
  src/io/obj.cpp
  src/io/gltf.cpp
  src/io/image_formats.cpp
  src/io/gltf_mapping.cpp
  src/io/gltf_materials.cpp
  src/io/gltf_meshes.cpp
  src/io/gltf_nodes.cpp
  src/io/png.cpp
  src/io/texture_image.cpp
  src/io/atomic_file.cpp
  src/io/exr.cpp
  src/io/strip.cpp
  # The Renderer interface's defaults (renderRows) and stripRows: here, beside the rasterizer that
  # implements the interface, not in glint_render.
  src/render/renderer_rows.cpp
  ${GLINT_EMBED_CPP})
target_include_directories(glint_lib PUBLIC include PRIVATE src)
target_link_libraries(glint_lib PUBLIC glm::glm Threads::Threads PRIVATE nlohmann_json::nlohmann_json
                      tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF OpenEXR::OpenEXR)
target_include_directories(glint_lib SYSTEM PRIVATE /usr/include/stb)
# Its 8-lane vector helpers are always inlined, so GCC's note that passing them by value between
# AVX and non-AVX code would change the ABI does not apply.
set_source_files_properties(src/shading/lighting_batch.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)
set_target_properties(glint_lib PROPERTIES OUTPUT_NAME glint)

# What each key and drag of glint view does to a scene, and the tutor panel's model (edits, undo,
# the scene file patched, the GL calls as text): pure, unit-tested in glint_tests.
add_library(glint_view_state STATIC src/view/view_state.cpp src/view/tutor.cpp)
target_include_directories(glint_view_state PUBLIC include PRIVATE src)
target_link_libraries(glint_view_state PUBLIC glint_lib nlohmann_json::nlohmann_json)

option(GLINT_GL "Build the OpenGL backend, glint shaders, glint view and their tests (EGL, OpenGL, GLFW)" ON)
if(GLINT_GL)
  # The gl backend: GLSL generated from the lighting state, OpenGL 3.3 core on a headless EGL context.
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
  # lighting_glsl.cpp lives in shading/ beside the equation it mirrors, but only GLSL programs use
  # its text (it needs no GL header), so it is built with them here rather than into glint_lib.
  add_library(glint_gl STATIC
    src/shading/lighting_glsl.cpp
    src/gl/glsl_layout.cpp
    src/gl/egl_context.cpp
    src/gl/glsl_program.cpp
    src/gl/gl_program.cpp
    src/gl/scene_draw.cpp
    src/gl/light_clusters.cpp
    src/gl/outline_pass.cpp
    src/gl/gl_renderer.cpp
    src/gl/shader_export.cpp
    src/gl/web_export.cpp
    src/gl/web_page.cpp)
  target_include_directories(glint_gl PUBLIC include PRIVATE src)
  target_link_libraries(glint_gl PUBLIC glint_lib OpenGL::OpenGL OpenGL::EGL PRIVATE nlohmann_json::nlohmann_json)

  # glint view: the interactive viewer, a GLFW window drawing through the gl backend's programs.
  find_package(glfw3 3.3 REQUIRED)
  # Its side panel (the lighting tutor): Dear ImGui with its GLFW and OpenGL 3 backends, as
  # Debian's libimgui-dev builds them into one static library.
  find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui)
  find_library(IMGUI_LIBRARY imgui)
  find_library(IMGUI_STB_LIBRARY stb)  # Debian's imgui uses libstb's rect packer and TrueType reader
  if(NOT IMGUI_INCLUDE_DIR OR NOT IMGUI_LIBRARY OR NOT IMGUI_STB_LIBRARY OR NOT EXISTS ${IMGUI_INCLUDE_DIR}/backends/imgui_impl_glfw.h)
    message(FATAL_ERROR "glint view needs Dear ImGui with its GLFW and OpenGL 3 backends (Debian: libimgui-dev), "
                        "or configure with -DGLINT_GL=OFF")
  endif()
  add_library(glint_view STATIC src/view/viewer.cpp src/view/tutor_panel.cpp)
  target_include_directories(glint_view PUBLIC include PRIVATE src)
  target_include_directories(glint_view SYSTEM PRIVATE /usr/include/stb ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends)
  target_link_libraries(glint_view PUBLIC glint_gl glint_render glint_view_state PRIVATE glfw ${IMGUI_LIBRARY} ${IMGUI_STB_LIBRARY} ${CMAKE_DL_LIBS})
endif()

# The Embree scene (src/accel/), shared by the ray tracers and radiosity.
add_library(glint_accel STATIC src/accel/accel_scene.cpp)
target_include_directories(glint_accel PUBLIC include PRIVATE src)
target_link_libraries(glint_accel PUBLIC glint_lib PRIVATE embree)

# The ray backends over the Embree scene: the Whitted and path tracers (src/trace/).
add_library(glint_trace STATIC
  src/shading/bsdf.cpp
  src/shading/optics.cpp
  src/trace/camera_rays.cpp
  src/trace/path.cpp
  src/trace/path_lights.cpp
  src/trace/pixel_loop.cpp
  src/trace/whitted.cpp)
target_include_directories(glint_trace PUBLIC include PRIVATE src)
target_link_libraries(glint_trace PUBLIC glint_lib glint_accel PRIVATE embree)

# Radiosity over the Embree scene (src/radiosity/): patches, form factors, solvers.
add_library(glint_radiosity STATIC
  src/radiosity/direct_light.cpp
  src/radiosity/display.cpp
  src/radiosity/form_factors.cpp
  src/radiosity/hemicube.cpp
  src/radiosity/hierarchical.cpp
  src/radiosity/patches.cpp
  src/radiosity/radiosity.cpp
  src/radiosity/radiosity_renderer.cpp
  src/radiosity/refine.cpp
  src/radiosity/solution_file.cpp
  src/radiosity/solver.cpp)
target_include_directories(glint_radiosity PUBLIC include PRIVATE src)
target_link_libraries(glint_radiosity PUBLIC glint_lib glint_accel PRIVATE nlohmann_json::nlohmann_json)

# Every backend by name (include/glint/renderer.h): the one dispatch of the CLI and the tests.
# Explain a pixel (glint explain, the viewer's overlay) beside it: it reads the gl backend's pixel.
add_library(glint_render STATIC src/render/renderer.cpp src/render/explain.cpp)
target_include_directories(glint_render PUBLIC include PRIVATE src)
target_link_libraries(glint_render PUBLIC glint_lib glint_trace glint_radiosity PRIVATE nlohmann_json::nlohmann_json)
if(GLINT_GL)
  target_link_libraries(glint_render PUBLIC glint_gl)
  target_compile_definitions(glint_render PRIVATE GLINT_HAVE_GL)
endif()

add_executable(glint src/app/main.cpp src/app/progress.cpp)
target_link_libraries(glint PRIVATE glint_render CLI11::CLI11)
target_include_directories(glint PRIVATE src)
if(GLINT_GL)
  target_link_libraries(glint PRIVATE glint_view)
  target_compile_definitions(glint PRIVATE GLINT_HAVE_GL)
endif()

if(GLINT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GLINT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GLINT_FUZZ)
  add_subdirectory(fuzz)
endif()
