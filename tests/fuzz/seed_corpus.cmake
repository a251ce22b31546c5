# Writes the fuzz target's seed corpus (tests/fuzz/input_parts.hpp for the layout) into OUT_DIR
# from the shipped files: every scene, every propeller geometry, and a few scenes with `--set`
# lines (a small build, a refusal, the override forms the reader knows).
# cmake -DSOURCE_DIR=<repo> -DOUT_DIR=<dir> -P seed_corpus.cmake
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR})
file(GLOB scenes ${SOURCE_DIR}/assets/scenes/*.toml)
file(GLOB geometries ${SOURCE_DIR}/assets/propellers/*.toml)
foreach(scene IN LISTS scenes)
  get_filename_component(name ${scene} NAME_WE)
  file(READ ${scene} text)
  file(WRITE ${OUT_DIR}/scene-${name} "%% scene\n${text}")
endforeach()
foreach(geometry IN LISTS geometries)
  get_filename_component(name ${geometry} NAME_WE)
  file(READ ${geometry} text)
  file(WRITE ${OUT_DIR}/geometry-${name} "%% geometry\n${text}")
endforeach()

# Scene + `--set` lines: name@scene@lines, the lines separated by "|".
set(with_overrides
    "small-build@milling@ice.dx=0.01|time.steps=10"
    "small-sphere@disk_impact@ice.dx=0.002|output.camera=side"
    "refused@milling@ice.dx=1e-5"
    "refused-time@milling@time.duration=1e6"
    "body-index@milling@body.0.rotation_rate=20|body.0.radial_panels=4|body.0.chordwise_panels=4"
    "new-table@bar_wave@boundary.held_face=\"-x\"|ice.extent=auto"
    "bare-word@disk_impact@output.camera=shaft|precision=float|time.steps=3")
foreach(entry IN LISTS with_overrides)
  string(REPLACE "@" ";" entry "${entry}")
  list(GET entry 0 name)
  list(GET entry 1 scene)
  list(GET entry 2 lines)
  string(REPLACE "|" "\n" lines "${lines}")
  file(READ ${SOURCE_DIR}/assets/scenes/${scene}.toml text)
  file(WRITE ${OUT_DIR}/set-${name} "%% scene\n${text}%% set\n${lines}\n")
endforeach()
# A scene and a geometry in one input, as cross-over makes them.
file(READ ${SOURCE_DIR}/assets/scenes/milling.toml scene_text)
file(READ ${SOURCE_DIR}/assets/propellers/dtmb4119.toml geometry_text)
file(WRITE ${OUT_DIR}/both "%% scene\n${scene_text}%% geometry\n${geometry_text}%% set\nice.dx=0.01\n")

# A libFuzzer dictionary (DICT, when given): the markers, every key and table name of the
# shipped files and of docs/scene-format.md and docs/propeller-format.md, so that mutations
# write whole keys the readers know.
if(DICT)
  set(words "%% scene" "%% geometry" "%% set" "[[body]]" "=")
  foreach(file IN LISTS scenes geometries)
    file(STRINGS ${file} lines REGEX "^ *(\\[+[a-z_.]+\\]+|[A-Za-z_]+ *=)")
    foreach(line IN LISTS lines)
      string(REGEX MATCH "(\\[+[a-z_.]+\\]+|[A-Za-z_]+)" word "${line}")
      list(APPEND words "${word}")
    endforeach()
  endforeach()
  # The keys the format pages list, shipped files or not (`key` in their tables).
  foreach(page scene-format propeller-format)
    file(STRINGS ${SOURCE_DIR}/docs/${page}.md lines REGEX "^\\| `")
    foreach(line IN LISTS lines)
      string(REGEX MATCHALL "`[A-Za-z_]+`" keys "${line}")
      foreach(key IN LISTS keys)
        string(REPLACE "`" "" key "${key}")
        list(APPEND words "${key}")
      endforeach()
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES words)
  set(dict "")
  foreach(word IN LISTS words)
    string(APPEND dict "\"${word}\"\n")
  endforeach()
  file(WRITE ${DICT} "${dict}")
endif()
