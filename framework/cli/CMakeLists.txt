add_executable(sfx-cli main.cpp run_command.cpp plugins_command.cpp skeleton_command.cpp synth_command.cpp preprocess_command.cpp diagram_command.cpp)
set_target_properties(sfx-cli PROPERTIES OUTPUT_NAME sfx INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(sfx-cli PRIVATE sfx Boost::program_options nlohmann_json::nlohmann_json)
install(TARGETS sfx-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
