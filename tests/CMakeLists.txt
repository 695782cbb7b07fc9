add_subdirectory(plugins)
add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(interop)
