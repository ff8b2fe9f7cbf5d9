cmake_minimum_required(VERSION 3.25)
# The layering of granflow, checked on every build (cmake -P this file, with
# SOURCE_DIR set): which folders' headers each folder may include.
#   engine      src/*.hpp            OpenMP only: no files, config, CLI or drivers
#   minimisers  minimisation/*       the engine: they know no files either
#   config      src/config           the engine
#   io          src/io               the engine
#   run         src/run              io, config (the plumbing both drivers share)
#   analysis, avalanche              io, config (its errors) (+ analysis for avalanche): run files only
#   dynamics    the MD driver        io, config, run, minimisers (an energy-minimum start)
#   aqs         minimisation/aqs     io, config, run, minimisers: the drivers never include each other
#   cli         src/cli              everything
#   python      python/              io, config, analysis, avalanche (the Python module; nothing includes it)
# An include without a folder is the including file's own folder when the
# file is there, else the engine, which every layer may include.
set(allowed_engine "")
set(allowed_minimisers "")
set(allowed_config "minimisers")  # minimiser_kind.hpp: the names of aqs.minimiser
set(allowed_io "")
set(allowed_run "io;config")
set(allowed_analysis "io;config")
set(allowed_avalanche "io;analysis;config")
set(allowed_dynamics "io;config;run;minimisers")
set(allowed_aqs "io;config;run;minimisers")
set(allowed_python "io;config;analysis;avalanche")
set(layers engine minimisers config io run analysis avalanche dynamics aqs python)
set(folder_engine "src")
set(folder_minimisers "minimisation")
set(folder_config "src/config")
set(folder_io "src/io")
set(folder_run "src/run")
set(folder_analysis "src/analysis")
set(folder_avalanche "avalanche")
set(folder_dynamics "dynamics")
set(folder_aqs "minimisation/aqs")
set(folder_python "python")
set(flat_layers engine minimisers)  # their folders hold other layers' folders

# The layer of an include path written "folder/file".
function(layer_of inc out)
  if(inc MATCHES "^minimisation/aqs/")
    set(${out} aqs PARENT_SCOPE)
  elseif(inc MATCHES "^minimisation/")
    set(${out} minimisers PARENT_SCOPE)
  elseif(inc MATCHES "^(config|io|run|analysis|cli|dynamics|avalanche|python)/")
    set(${out} "${CMAKE_MATCH_1}" PARENT_SCOPE)
  else()
    set(${out} "" PARENT_SCOPE)
  endif()
endfunction()

set(violations "")
foreach(layer IN LISTS layers)
  set(folder "${SOURCE_DIR}/${folder_${layer}}")
  if(layer IN_LIST flat_layers)
    file(GLOB files "${folder}/*.hpp" "${folder}/*.cpp")
  else()
    file(GLOB_RECURSE files "${folder}/*.hpp" "${folder}/*.cpp")
  endif()
  foreach(f IN LISTS files)
    file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*" "\\1" inc "${line}")
      layer_of("${inc}" target)
      if(target STREQUAL "" OR target STREQUAL layer)
        continue()
      endif()
      if(NOT target IN_LIST allowed_${layer})
        file(RELATIVE_PATH rel "${SOURCE_DIR}" "${f}")
        list(APPEND violations "${rel} (${layer}) includes \"${inc}\" (${target})")
      endif()
    endforeach()
  endforeach()
endforeach()
if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "layering violated (cmake/check_layering.cmake says who may include what):\n  ${text}")
endif()
