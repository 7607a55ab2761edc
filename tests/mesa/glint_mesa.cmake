# The glint_mesa library: glint scenes through Mesa's legacy fixed-function OpenGL (EGL surfaceless).
# Included by tests/mesa and bench/llvmpipe; the library is defined by whichever comes first.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
if(NOT TARGET glint_mesa)
  add_library(glint_mesa STATIC ${CMAKE_CURRENT_LIST_DIR}/mesa_gl.cpp)
  target_include_directories(glint_mesa PUBLIC ${CMAKE_CURRENT_LIST_DIR})
  # libOpenGL (GLVND) exports every GL entry point of the compatibility profile, legacy ones included.
  target_link_libraries(glint_mesa PUBLIC glint_lib glint_gl OpenGL::OpenGL OpenGL::EGL)
  # The EGL context and framebuffer are the gl backend's (src/gl/egl_context.h).
  target_include_directories(glint_mesa PRIVATE ${CMAKE_SOURCE_DIR}/src)
endif()
