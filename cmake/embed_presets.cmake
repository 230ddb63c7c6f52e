# Writes OUT, a C++ header holding the text of every marker-set preset (markersets/*.toml), so an
# installed library always has them. Run at build time: cmake -DSRC_DIR=... -DOUT=... -P this file.
file(GLOB presets ${SRC_DIR}/*.toml)
list(SORT presets)
set(body "")
foreach(path ${presets})
  get_filename_component(name ${path} NAME_WE)
  file(READ ${path} text)
  string(FIND "${text}" ")toml\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${path}: contains the raw-string terminator )toml\"")
  endif()
  string(APPEND body "    {\"${name}\", R\"toml(${text})toml\"},\n")
endforeach()
file(WRITE ${OUT}.tmp "#pragma once
// Generated at build time by cmake/embed_presets.cmake from markersets/*.toml.
#include <string_view>

namespace gaitcmp::presets {

struct PresetText {
    std::string_view name;
    std::string_view text;
};

inline constexpr PresetText kPresets[] = {
${body}};

}  // namespace gaitcmp::presets
")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
