# Turns the default scene JSON into a C++ source with one string constant.
file(READ ${IN} content HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${content}")
file(WRITE ${OUT} "// Generated from scenes/default.json by cmake/embed.cmake; do not edit.\n#include <string_view>\nnamespace glint {\nstatic const char kBytes[] = {${bytes} 0};\nstd::string_view defaultSceneJson() { return {kBytes, sizeof(kBytes) - 1}; }\n}\n")
