# mesa_bench: whole frames of a glint scene through Mesa llvmpipe fixed-function GL with VBOs.
include(${CMAKE_SOURCE_DIR}/tests/mesa/glint_mesa.cmake)
add_executable(mesa_bench mesa_bench.cpp)
target_link_libraries(mesa_bench PRIVATE glint_mesa glint_lib OpenGL::OpenGL)
