# The Python module: the extension _shaker (pybind11) and the pure-Python package around it, assembled in
# ${PROJECT_BINARY_DIR}/python/shaker so that PYTHONPATH=build/release/python imports it.
pybind11_add_module(_shaker NO_EXTRAS shaker_module.cpp)  # NO_EXTRAS: no LTO (its serial-compilation warning), no strip
target_link_libraries(_shaker PRIVATE shaker_commands)
set(package_dir ${PROJECT_BINARY_DIR}/python/shaker)
set_target_properties(_shaker PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
# The pure-Python files, copied whenever one changes (a step after the extension's link missed an edit of
# reader.py alone).
set(python_files "")
foreach(name __init__.py reader.py analysis.py trajectory.py)
  add_custom_command(OUTPUT ${package_dir}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/shaker/${name}
                             ${package_dir}/${name}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaker/${name})
  list(APPEND python_files ${package_dir}/${name})
endforeach()
add_custom_target(shaker_python_files ALL DEPENDS ${python_files})
set(SHAKER_PYTHON_FILES ${python_files} PARENT_SCOPE)  # for cmake/install.cmake
add_dependencies(_shaker shaker_python_files)
