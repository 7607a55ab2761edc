# libFuzzer targets (clang only): configure a separate build with
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DGLINT_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
# which instruments the whole library with -fsanitize=fuzzer-no-link,address,undefined.
foreach(target scene_json obj gltf radiosity_solution)
  add_executable(${target}_fuzz ${target}_fuzz.cpp)
  target_link_libraries(${target}_fuzz PRIVATE glint_lib glint_radiosity)
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target}_fuzz PRIVATE FUZZ_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
endforeach()
