# The commands (and the help generated from their option descriptions) are a library of their own,
# so that tests can walk the command table; the executable is main.cpp alone.
add_library(sfx_cli_commands STATIC help.cpp run_command.cpp plugins_command.cpp skeleton_command.cpp
            synth_command.cpp preprocess_command.cpp diagram_command.cpp)
target_include_directories(sfx_cli_commands PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(sfx_cli_commands PUBLIC sfx Boost::program_options PRIVATE nlohmann_json::nlohmann_json)

add_executable(sfx-cli main.cpp)
set_target_properties(sfx-cli PROPERTIES OUTPUT_NAME sfx INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(sfx-cli PRIVATE sfx_cli_commands)
install(TARGETS sfx-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
