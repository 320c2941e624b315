# The Python module: the extension _shaker (pybind11) and the pure-Python package around it, assembled in
# ${PROJECT_BINARY_DIR}/python/shaker so that PYTHONPATH=build/release/python imports it.
pybind11_add_module(_shaker NO_EXTRAS shaker_module.cpp)  # NO_EXTRAS: no LTO (its serial-compilation warning), no strip
target_link_libraries(_shaker PRIVATE shaker_commands)
set(package_dir ${PROJECT_BINARY_DIR}/python/shaker)
set_target_properties(_shaker PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
add_custom_command(TARGET _shaker POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/shaker/__init__.py
                           ${CMAKE_CURRENT_SOURCE_DIR}/shaker/reader.py ${package_dir})
